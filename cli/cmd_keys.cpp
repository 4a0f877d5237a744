// pipewalker keys [--json | --markdown] — every job key with its unit, default and description
// (job/keys.hpp; the Python module's pw.keys() gives the same table, docs/KEYS.md is --markdown).
#include <cstdio>
#include <memory>
#include <string>

#include "cli/commands.hpp"
#include "job/keys.hpp"

#include <nlohmann/json.hpp>

namespace pw::cli::cmd_keys {
namespace {

struct KeysOptions {
  bool json = false, markdown = false;
};

void run_keys(const KeysOptions& o) {
  const auto keys = job_keys();
  if (o.markdown) {
    std::fputs(job_keys_markdown(keys).c_str(), stdout);
    return;
  }
  if (!o.json) {
    std::fputs(format_job_keys(keys).c_str(), stdout);
    return;
  }
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const auto& k : keys)
    list.push_back({{"key", k.key}, {"unit", k.unit}, {"default", k.default_value}, {"description", k.description},
                    {"table", k.table}, {"numeric", k.numeric}});
  std::printf("%s\n", list.dump().c_str());
}

const CommandRegistration registration(5, "keys", [](CLI::App& app) {
  auto o = std::make_shared<KeysOptions>();
  CLI::App* cmd = app.add_subcommand("keys", "Every job key with its unit, default and description");
  auto* json = cmd->add_flag("--json", o->json, "Print a JSON array instead of a table");
  cmd->add_flag("--markdown", o->markdown, "Print a Markdown table (docs/KEYS.md)")->excludes(json);
  cmd->callback([o] { run_keys(*o); });
});

}  // namespace
}  // namespace pw::cli::cmd_keys
