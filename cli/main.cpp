// pipewalker — design-space exploration of an eight-legged in-pipe walking robot.

#include <algorithm>
#include <cstdio>
#include <exception>
#include <vector>

#include "cli/commands.hpp"
#include "io/file_attributes.hpp"
#include "io/hdf5_chunk_codec.hpp"
#include "io/job.hpp"
#include "io/large_buffer.hpp"

namespace pw::cli {
namespace {
struct Entry {
  int order;
  std::string name;
  CommandSetup setup;
};
std::vector<Entry>& registry() {
  static std::vector<Entry> entries;
  return entries;
}
int g_exit_code = 0;
}  // namespace

CommandRegistration::CommandRegistration(int order, std::string name, CommandSetup setup) {
  registry().push_back({order, std::move(name), std::move(setup)});
}
void set_exit_code(int code) { g_exit_code = code; }
}  // namespace pw::cli

int main(int argc, char** argv) {
  using namespace pw::cli;
  // Memory freed stays in the heap, in huge pages (io/large_buffer.hpp): a sweep of trajectories
  // "all" touches less memory for the first time (bench/trajectory_write.sh).
  pw::configure_heap();
  // HDF5 is linked in statically (CMakeLists.txt): LZ4 chunks through the program's own filter,
  // never a plugin (which would load the shared libhdf5 as well).
  try {
    pw::use_own_lz4_filter();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pipewalker: failed: %s\n", e.what());
    return 1;
  }
  pw::set_invocation(pw::command_line(argc, argv));  // the files' `history`
  CLI::App app{"pipewalker: maximum speed and design optimisation of an eight-legged robot walking in a pipe"};
  app.set_version_flag("--version", std::string("pipewalker ") + PIPEWALKER_VERSION);
  app.require_subcommand(1);
  auto entries = registry();
  std::sort(entries.begin(), entries.end(), [](const auto& x, const auto& y) { return x.order < y.order; });
  for (auto& e : entries) e.setup(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const pw::InputError& e) {
    std::fprintf(stderr, "pipewalker: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pipewalker: failed: %s\n", e.what());
    return 1;
  }
  return g_exit_code;
}
