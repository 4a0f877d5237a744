// pipewalker uncertainty JOB.toml [-o OUT.h5] [--json] [-j N] [--resume] [--force] [--quiet]
//                       [--shard K/N] [--set KEY=VALUE]... — how sure is V? The job's
// [uncertainty] parameters (tolerances, masses, friction, ...) as distributions, propagated by a
// sampled set of designs: P(walks), the output's mean, sd and quantiles, P(output >= t) for each
// threshold, every figure with its interval, and which inputs the designs that cannot walk share.
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "app/stop_signal.hpp"
#include "app/sweep.hpp"
#include "cli/commands.hpp"
#include "cli/interrupted.hpp"
#include "cli/study_json.hpp"
#include "cli/study_options.hpp"
#include "io/job.hpp"
#include "sweep/run.hpp"
#include "sweep/uncertainty_run.hpp"

namespace pw::cli::cmd_uncertainty {
namespace {

// {"output", "n", "P_walk": {"value", "interval": [lower, upper]}, "mean", "std",
//  "quantiles": {"0.05": {...}, ...}, "exceedance": {"0.079": {...}}, "confidence", "walking",
//  "failing": {KEY: {ks, critical, lower, upper, share_all, median_level}} (the telling ones, most
//  different first), "parameters": {KEY: {distribution, ...}}, "notes"}.
std::string json_result(const UncertaintyResult& r) {
  using nlohmann::ordered_json;
  auto estimate = [](const Estimate& e) {
    ordered_json j;
    j["value"] = json_number(e.value);
    j["interval"] = ordered_json::array({json_number(e.lower), json_number(e.upper)});
    return j;
  };
  const Propagation& e = r.estimates;
  ordered_json j;
  j["output"] = r.output;
  j["n"] = e.n;
  j["P_walk"] = estimate(e.event);
  j["mean"] = estimate(e.mean);
  j["std"] = estimate(e.sd);
  ordered_json q = ordered_json::object(), x = ordered_json::object(), failing = ordered_json::object(),
               params = ordered_json::object();
  for (std::size_t i = 0; i < e.levels.size(); ++i) q[shortest(e.levels[i])] = estimate(e.quantiles[i]);
  for (std::size_t i = 0; i < e.thresholds.size(); ++i) x[shortest(e.thresholds[i])] = estimate(e.exceedance[i]);
  j["quantiles"] = q;
  j["exceedance"] = x;
  j["confidence"] = r.confidence;
  j["walking"] = e.events;
  j["used"] = e.used;
  for (const auto& s : r.telling()) {
    ordered_json f;
    f["ks"] = s.ks;
    f["critical"] = s.critical;
    f["lower"] = json_number(s.lower);
    f["upper"] = json_number(s.upper);
    f["share_all"] = s.share_all;
    f["median_level"] = s.median_unit;
    failing[r.parameters[s.input].key] = f;
  }
  j["failing"] = failing;
  for (const auto& p : r.parameters) params[p.key] = distribution_json(p);
  j["parameters"] = params;
  j["method"] = std::string(word(r.method));
  j["notes"] = r.notes;
  return j.dump();
}

void run(const StudyCliOptions& o) {
  SweepOptions opt = app::sweep_options(o.request);
  Job job = load_job(o.job, o.sets);
  job.study = Study::Uncertainty;
  app::check_sweep_output(job, opt);  // the output refused before any computing, as for sweep
  opt.stop = &app::install_stop_handlers();
  const UncertaintyRun run = run_uncertainty(job, opt);
  const SweepSummary& s = run.sweep;
  if (s.interrupted) {
    report_interrupted(s, resume_command("uncertainty", o));
    return;
  }
  if (!o.request.quiet && (s.computed > 0 || s.skipped > 0)) std::fprintf(stderr, "%s\n", summary_line(s).c_str());
  if (!run.have_result) {  // a shard
    std::printf("wrote %s (shard %s; merge the shards with pipewalker merge, then read the estimates with "
                "pipewalker uncertainty %s -o MERGED.h5 --resume)\n",
                s.output.c_str(), o.request.shard.c_str(), o.job.c_str());
    return;
  }
  if (o.json) {
    std::printf("%s\n", json_result(run.result).c_str());
    return;
  }
  std::printf("%s", uncertainty_report(run.result).c_str());
  std::printf("wrote %s\n", s.output.c_str());
}

const CommandRegistration registration(37, "uncertainty", [](CLI::App& app) {
  auto o = std::make_shared<StudyCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "uncertainty", "How sure is V: the [uncertainty] inputs' distributions propagated to P(walks), quantiles and "
                     "P(output >= threshold), with intervals");
  add_study_options(cmd, *o, "with an [uncertainty] table",
                    "Output HDF5 file: samples, outputs and the estimates (default: [output] file, else "
                    "results/<job stem>.h5)",
                    /*json=*/true);
  cmd->callback([o] { run(*o); });
});

}  // namespace
}  // namespace pw::cli::cmd_uncertainty
