// pipewalker keys [--json] — every job key with its unit, default and description
// (io/job_keys.hpp; the Python module's pw.keys() gives the same table).
#include <cstdio>
#include <memory>
#include <string>

#include "cli/commands.hpp"
#include "io/job_keys.hpp"

#include <nlohmann/json.hpp>

namespace pw::cli {
namespace {

void run_keys(bool json) {
  const auto keys = job_keys();
  if (!json) {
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
  auto json = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand("keys", "Every job key with its unit, default and description");
  cmd->add_flag("--json", *json, "Print a JSON array instead of a table");
  cmd->callback([json] { run_keys(*json); });
});

}  // namespace
}  // namespace pw::cli
