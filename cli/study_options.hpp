// pipewalker/cli/study_options.hpp — the options every sweep-like command shares (sweep,
// sensitivity, and the studies after them): the job, --set, -o, -j, --resume, --force, --quiet,
// --shard. Declared once here, mapped once onto the run's options (app::sweep_options), and
// given back as the command that continues an interrupted run.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>

#include "app/sweep.hpp"
#include "cli/shell.hpp"

namespace pw::cli {

struct StudyCliOptions {
  std::string job;
  std::vector<std::string> sets;
  app::SweepRequest request;
  bool json = false;  // for the commands that take --json
};

// Adds the shared options to `cmd`: `what_job` describes the positional job ("with a [sweep]
// table"), `what_output` the -o file; `json` adds --json.
inline void add_study_options(CLI::App* cmd, StudyCliOptions& o, std::string_view what_job, std::string_view what_output,
                              bool json = false) {
  cmd->add_option("job", o.job, "Job file (TOML) " + std::string(what_job))->required()->check(refuse_empty);
  cmd->add_option("-o,--output", o.request.output, std::string(what_output))->check(refuse_empty);
  if (json) cmd->add_flag("--json", o.json, "Print the result as JSON");
  cmd->add_option("-j,--threads", o.request.threads, "Threads computing designs (default: all cores); with 2 or more, one more writes the chunks alongside, -j 1 is one thread")->check(CLI::Range(1, 4096));
  cmd->add_flag("--resume", o.request.resume, "Continue an interrupted run of this job, reusing its finished chunks");
  cmd->add_flag("--force", o.request.force, "Overwrite an existing output / discard an interrupted run");
  cmd->add_flag("-q,--quiet", o.request.quiet, "No progress or summary on stderr");
  cmd->add_option("--shard", o.request.shard, "Compute only shard K of N (chunks c with c mod N = K-1), 1-based; "
                                              "merge the shards with pipewalker merge")
      ->type_name("K/N")
      ->check(refuse_empty);
  cmd->add_option("--set", o.sets, "Override a job key, KEY=VALUE with VALUE in TOML syntax (repeatable)")
      ->allow_extra_args(false)
      ->type_name("KEY=VALUE");
}

// The command that continues an interrupted `pipewalker COMMAND` run as it was given.
inline std::string resume_command(std::string_view command, const StudyCliOptions& o) {
  return resume_command(command, o.job, o.sets, o.request.output, o.request.shard, o.request.force);
}

}  // namespace pw::cli
