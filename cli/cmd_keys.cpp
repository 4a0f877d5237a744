// pipewalker keys [--json] — every job key with its unit, default and description
// (io/job_keys.hpp; the Python module's pw.keys() gives the same table).
#include <cstdio>
#include <memory>
#include <string>

#include "cli/commands.hpp"
#include "cli/json.hpp"
#include "io/job_keys.hpp"

namespace pw::cli {
namespace {

void run_keys(bool json) {
  const auto keys = job_keys();
  if (!json) {
    std::fputs(format_job_keys(keys).c_str(), stdout);
    return;
  }
  std::string s = "[";
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const auto& k = keys[i];
    s += std::string(i ? ",\n " : "") + "{\"key\": " + json_string(k.key) + ", \"unit\": " + json_string(k.unit) +
         ", \"default\": " + json_string(k.default_value) + ", \"description\": " + json_string(k.description) +
         ", \"table\": " + json_string(k.table) + ", \"numeric\": " + (k.numeric ? "true" : "false") + "}";
  }
  s += "]\n";
  std::fputs(s.c_str(), stdout);
}

const CommandRegistration registration(5, "keys", [](CLI::App& app) {
  auto json = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand("keys", "Every job key with its unit, default and description");
  cmd->add_flag("--json", *json, "Print a JSON array instead of a table");
  cmd->callback([json] { run_keys(*json); });
});

}  // namespace
}  // namespace pw::cli
