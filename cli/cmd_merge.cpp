// pipewalker merge OUT.h5 SHARD.h5... [--force] — shards of one sweep into the file one run writes.
#include <csignal>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "app/stop_signal.hpp"
#include "cli/commands.hpp"
#include "cli/shell.hpp"
#include "io/output_safety.hpp"
#include "sweep/run.hpp"

namespace pw::cli::cmd_merge {
namespace {

void run(MergeOptions o) {
  std::vector<InputFile> inputs;
  for (const auto& s : o.shards) inputs.push_back({"shard", s});
  check_output_path(o.output, inputs, "output");  // never one of the shards, even with --force
  remove_stale_part_files(o.output);
  o.stop = &app::install_stop_handlers();
  const SweepSummary s = merge_shards(o);
  if (s.interrupted) {  // nothing written: run the same merge again
    std::fprintf(stderr, "pipewalker: merge interrupted: nothing written\n");
    const int sig = app::stop_signal();
    set_exit_code(128 + (sig > 0 ? sig : SIGINT));
    return;
  }
  if (!o.quiet)
    std::fprintf(stderr, "merged %zu shards, %llu designs; writing %.3g s\n", o.shards.size(),
                 static_cast<unsigned long long>(s.n_designs), s.write_seconds);
  std::printf("wrote %s\n", s.output.c_str());
}

const CommandRegistration registration(50, "merge", [](CLI::App& app) {
  auto o = std::make_shared<MergeOptions>();
  CLI::App* cmd = app.add_subcommand("merge", "Assemble the shard files of one sweep (sweep --shard K/N) into one file");
  cmd->add_option("output", o->output, "Output HDF5 file")->required()->check(refuse_empty);
  cmd->add_option("shards", o->shards, "Shard files, one per shard 1..N, any order")->required()->check(refuse_empty);
  cmd->add_flag("--force", o->force, "Overwrite an existing output");
  cmd->add_flag("-q,--quiet", o->quiet, "No summary on stderr");
  cmd->callback([o] { run(*o); });
});

}  // namespace
}  // namespace pw::cli::cmd_merge
