// pipewalker/cli/commands.hpp — how each `pipewalker` subcommand plugs into the executable.
//
// Each cli/cmd_<name>.cpp defines one static CommandRegistration that adds its subcommand to the
// CLI11 app; main.cpp runs them in `order`. Handlers throw pw::InputError for bad input
// (exit code 2); other failures exit 1.
#pragma once

#include <functional>
#include <string>

#include <CLI/CLI.hpp>

namespace pw::cli {

// Adds a subcommand to `app` and sets its callback.
using CommandSetup = std::function<void(CLI::App& app)>;

struct CommandRegistration {
  CommandRegistration(int order, std::string name, CommandSetup setup);
};

// Exit code the chosen subcommand asked for (0 by default); set from within callbacks.
void set_exit_code(int code);

}  // namespace pw::cli
