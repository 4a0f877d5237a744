// pipewalker sensitivity JOB.toml [-o OUT.h5] [--json] [-j N] [--resume] [--force] [--quiet]
//                       [--set KEY=VALUE]... — global sensitivity of V over the job's
// [sensitivity] parameters: Sobol indices (Saltelli sampling; S1 Saltelli 2010, ST Jansen 1999)
// or Morris elementary effects, with bootstrap confidence intervals.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <tuple>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "app/stop_signal.hpp"
#include "app/sweep.hpp"
#include "cli/interrupted.hpp"
#include "cli/study_json.hpp"
#include "cli/study_options.hpp"
#include "io/job.hpp"
#include "sweep/run.hpp"
#include "sweep/sensitivity_run.hpp"
#include "sweep/sensitivity_study.hpp"

namespace pw::cli::cmd_sensitivity {
namespace {

// {"output", "method", "parameters": {KEY: {S1, S1_conf, ST, ST_conf | mu_star, ...}} ranked,
// "evaluations", "feasible_fraction"} (nlohmann-json: shortest round-trip numbers, NaN as null).
std::string json_result(const SensitivityResult& r) {
  using nlohmann::ordered_json;
  const auto num = json_number;
  ordered_json j;
  j["output"] = r.output;
  j["method"] = std::string(word(r.method));
  ordered_json params = ordered_json::object();
  for (std::size_t i : r.ranking()) {
    ordered_json p;
    if (r.method == SensitivityMethod::Sobol) {
      p["S1"] = num(r.sobol.S1[i]);
      p["S1_conf"] = num(r.sobol.S1_conf[i]);
      p["ST"] = num(r.sobol.ST[i]);
      p["ST_conf"] = num(r.sobol.ST_conf[i]);
    } else {
      p["mu_star"] = num(r.morris.mu_star[i]);
      p["mu_star_conf"] = num(r.morris.mu_star_conf[i]);
      p["mu"] = num(r.morris.mu[i]);
      p["sigma"] = num(r.morris.sigma[i]);
    }
    p.update(distribution_json(r.parameters[i]));  // distribution, its fields, lower, upper
    params[r.parameters[i].key] = p;
  }
  j["parameters"] = params;
  j["evaluations"] = r.evaluations;
  j["feasible_fraction"] = num(r.feasible_fraction);
  j["notes"] = r.notes;
  return j.dump();
}

void run(const StudyCliOptions& o) {
  SweepOptions opt = app::sweep_options(o.request);
  Job job = load_job(o.job, o.sets);
  job.study = Study::Sensitivity;  // its output and checks are this study's
  app::check_sweep_output(job, opt);  // the output refused before any computing, as for sweep
  opt.stop = &app::install_stop_handlers();
  const SensitivityRun run = run_sensitivity(job, opt);
  const SweepSummary& s = run.sweep;
  if (s.interrupted) {
    report_interrupted(s, resume_command("sensitivity", o));
    return;
  }
  if (!o.request.quiet && (s.computed > 0 || s.skipped > 0)) std::fprintf(stderr, "%s\n", summary_line(s).c_str());
  if (!run.have_result) {  // a shard: no indices yet (stdout stays JSON with --json)
    const std::string hint = "merge the shards with pipewalker merge, then read the indices with pipewalker sensitivity " +
                             shell_quote(o.job) + " -o MERGED.h5 --resume";
    if (o.json) {
      nlohmann::json j;
      j["shard"] = o.request.shard;
      j["output"] = s.output;
      j["indices"] = nullptr;
      j["next"] = hint;
      std::printf("%s\n", j.dump().c_str());
    } else {
      std::printf("wrote %s (shard %s; %s)\n", s.output.c_str(), o.request.shard.c_str(), hint.c_str());
    }
    return;
  }
  const SensitivityResult& r = run.result;
  if (o.json) {
    std::printf("%s\n", json_result(r).c_str());
    return;
  }
  std::printf("%s indices of %s over %zu parameters: %llu evaluations, %.1f %% of the designs walk\n",
              r.method == SensitivityMethod::Sobol ? "Sobol" : "Morris", r.output.c_str(),
              r.parameters.size(), static_cast<unsigned long long>(r.evaluations), 100 * r.feasible_fraction);
  std::printf("%s", sensitivity_table(r).c_str());
  for (const auto& n : r.notes) std::printf("note: %s\n", n.c_str());
  std::printf("wrote %s\n", s.output.c_str());
}

const CommandRegistration registration(35, "sensitivity", [](CLI::App& app) {
  auto o = std::make_shared<StudyCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "sensitivity", "Which parameters matter for V, and how much: Sobol indices or Morris effects over [sensitivity]");
  add_study_options(cmd, *o, "with a [sensitivity] table",
                    "Output HDF5 file: samples, V and the indices (default: [output] file, else results/<job stem>.h5)",
                    /*json=*/true);
  cmd->callback([o] { run(*o); });
});

}  // namespace
}  // namespace pw::cli::cmd_sensitivity
