// optimize_job: `pipewalker optimize` without its command line (app/) — refine V_exact over
// the job's [optimize] variables with NLopt, from the best designs of a sweep file or the job's
// listed starts, and write /optimum (io/HDF5_LAYOUT.md).
#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdarg>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/optimize.hpp"
#include "app/design_outputs.hpp"
#include "app/speed.hpp"
#include "core/drive_limits.hpp"
#include "core/model.hpp"
#include "core/parameters.hpp"
#include "core/speed_limit.hpp"
#include "core/step.hpp"
#include "io/job.hpp"
#include "io/optimize_file.hpp"
#include "io/output_safety.hpp"
#include "optim/nlopt_adapter.hpp"
#include "optim/objective.hpp"
#include "optim/refine.hpp"
#include "sweep/evaluate.hpp"
#include "sweep/scenarios.hpp"

#include <nlohmann/json.hpp>

namespace pw::app {
namespace {

namespace fs = std::filesystem;

void appendf(std::string& out, const char* fmt, ...) __attribute__((format(printf, 2, 3)));
void appendf(std::string& out, const char* fmt, ...) {
  char buf[1024];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, args);
  va_end(args);
  out += buf;
}

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// A point as {key: value}; null when it has no values (a refused start).
nlohmann::ordered_json json_point(const std::vector<optim::Variable>& vars, const std::vector<double>& x) {
  if (x.size() != vars.size()) return nullptr;
  nlohmann::ordered_json p = nlohmann::ordered_json::object();
  for (std::size_t i = 0; i < vars.size(); ++i) p[vars[i].key] = x[i];
  return p;
}

std::string text_point(const std::vector<optim::Variable>& vars, const std::vector<double>& x) {
  std::string s;
  for (std::size_t i = 0; i < vars.size() && i < x.size(); ++i) s += (i ? ", " : "") + vars[i].key + " = " + num(x[i]);
  return s;
}


// -o, else [output] file, else results/<job stem>.h5.
std::string output_path(const OptimizeRequest& o, const Job& job) {
  if (!o.output.empty()) return o.output;
  if (!job.output.file.empty()) return job.output.file;
  return (fs::path("results") / (fs::path(job.path).stem().string() + ".h5")).string();
}

// The starts: the best designs of --from (sweep axes that are not variables fix the start's
// other parameters; variables that are not axes take the job's values), else [optimize] starts,
// else the job's own design.
std::vector<optim::Start> make_starts(const OptimizeRequest& o, const Job& job,
                                      const std::vector<optim::Variable>& vars, std::string& described) {
  std::vector<optim::Start> starts;
  if (!o.from.empty()) {
    const SweepBest best = read_sweep_best(o.from, job.optimize.best);
    if (best.designs.empty()) throw InputError(o.from + ": no feasible design in the sweep to start from");
    std::vector<const ParameterSpec*> axis_specs;
    for (const auto& key : best.axes) {
      const ParameterSpec* spec = find_parameter(key);
      if (!spec) throw InputError(o.from + ": unknown sweep axis '" + key + "'");
      axis_specs.push_back(spec);
    }
    for (const auto& d : best.designs) {
      optim::Start s;
      s.base = job.design;
      for (std::size_t a = 0; a < best.axes.size(); ++a) axis_specs[a]->set(s.base, d.axis_values[a]);
      for (const auto& v : vars) s.x.push_back(find_parameter(v.key)->get(s.base));
      s.origin = "sweep design " + std::to_string(d.index) + ", V = " + num(d.V) + " m/s";
      starts.push_back(std::move(s));
    }
    std::string fixed;
    for (const auto& key : best.axes) {
      bool is_var = false;
      for (const auto& v : vars) is_var = is_var || v.key == key;
      if (!is_var) fixed += (fixed.empty() ? "" : ", ") + key;
    }
    described = std::to_string(starts.size()) + " best of " + o.from + " (" + std::to_string(best.n_designs) +
                " designs)" + (fixed.empty() ? "" : "; fixed at each start's grid values: " + fixed);
  } else if (!job.optimize.starts.empty()) {
    for (std::size_t i = 0; i < job.optimize.starts.size(); ++i)
      starts.push_back({job.design, job.optimize.starts[i], "starts[" + std::to_string(i) + "]"});
    described = std::to_string(starts.size()) + " from [optimize] starts";
  } else {
    optim::Start s{job.design, {}, "the job's design"};
    for (const auto& v : vars) s.x.push_back(find_parameter(v.key)->get(job.design));
    starts.push_back(std::move(s));
    described = "1: the job's design (no --from, no [optimize] starts)";
  }
  return starts;
}

}  // namespace

OptimizeRun optimize_job(const Job& job, const OptimizeRequest& o) {
  OptimizeRun run;
  std::string& text = run.text;
  const OptimizeSpec& spec = job.optimize;
  if (!spec.present) throw InputError(job.path + ": no [optimize] table (variables, method, starts)");

  std::vector<optim::Variable> vars;
  for (const auto& v : spec.variables) vars.push_back({v.key, v.lower, v.upper});
  // The goal: [optimize]'s objective and constraints over the sweep's outputs (app/design_outputs.hpp).
  auto goal = std::make_shared<optim::GoalSpec>();
  goal->objectives = {spec.objective};
  goal->constraints = spec.constraints;
  goal->evaluator = std::make_shared<SweepDesignEvaluator>(scenario_set(job));
  try {
    (void)optim::make_speed_objective(job.design, vars, job.define, goal);
  } catch (const std::invalid_argument& e) {
    throw InputError(job.path + ": [optimize] variables: " + e.what());
  }
  optim::Options options;
  options.method = spec.method;
  options.xtol_rel = spec.xtol_rel;
  options.ftol_rel = spec.ftol_rel;
  options.max_evaluations = spec.max_evaluations;
  if (auto why = options.invalid()) throw InputError(job.path + ": [optimize]: " + *why);

  const std::string out = o.write_file ? output_path(o, job) : std::string();
  if (o.write_file) {
    check_output_path(out, {{"job file", job.path}, {"--from file", o.from}}, "output");  // never the job or the --from file, even with --force
    std::error_code ec;
    if (fs::exists(out, ec) && !o.force) throw InputError("output '" + out + "' exists; use --force to overwrite");
    remove_stale_part_files(out);
  }

  std::string described;
  const std::vector<optim::Start> starts = make_starts(o, job, vars, described);
  // With [scenarios], V of a design is its worst scenario's (sweep/evaluate.hpp), each in exact
  // mode as the objective's own evaluation.
  const ScenarioSet scenarios = scenario_set(job);
  auto exact = [](Design d) {
    d.solver.mode = SpeedMode::Exact;
    return d;
  };
  optim::DesignSpeed speed;
  if (scenarios.present())
    speed = [&](const Design& d, SpeedWorkspace& ws) {
      return evaluate_scenarios(exact(d), scenarios, ws, {.margins = false}).worst_result();
    };
  const optim::Refinement ref = optim::refine(vars, starts, options, job.define, goal, speed);

  // Every start refused or failed: nothing to report.
  if (ref.best < 0) {
    std::string why;
    for (std::size_t i = 0; i < ref.starts.size(); ++i)
      why += "\n  start " + std::to_string(i + 1) + " (" + starts[i].origin + "): " + ref.starts[i].summary.message;
    throw InputError(job.path + ": no start could be refined:" + why);
  }
  const optim::StartOutcome& best = ref.starts[static_cast<std::size_t>(ref.best)];
  const SpeedResult& r = best.end_result;
  ScenarioRun at_best;  // every scenario at the optimum; the step is the worst scenario's
  if (scenarios.present()) {
    SpeedWorkspace ws;
    at_best = evaluate_scenarios(exact(best.end_design), scenarios, ws, {.margins = false});
  }
  const Model model = make_model(scenarios.apply(best.end_design, at_best.worst));
  // The goal at the reported point: its outputs, objective and constraints, as `speed` gives them.
  optim::GoalState at = optim::make_goal_state(goal);
  optim::evaluate_goal(at, best.end_design);
  const double objective_value = optim::objective_value(at, 0);
  const bool feasible = best.summary.feasible;
  // The adapter maximises: a minimised objective's values come back negated.
  const double sign = spec.objective.sense == Sense::Maximize ? 1.0 : -1.0;
  const std::string& oname = spec.objective.expr;

  // The step at the optimum's speed V (V = 0 when the design cannot move: no step).
  std::unique_ptr<StepTrajectory> step;
  if (r.V > 0.0) {
    SpeedWorkspace ws;
    step = std::make_unique<StepTrajectory>(scaled_step(model, r.V, ws));  // as a sweep stores it
    if (!step->ok) {
      std::string w;
      appendf(w, "cannot simulate the optimum at V = %g m/s: %s", r.V, step->problem.c_str());
      run.warnings.push_back(w);
      step.reset();
    } else if (const LimitsCheck lim = check_limits(model, *step, kRoundingTolerance); !lim.ok) {
      std::string w;
      appendf(w, "a drive limit is broken at V = %g m/s (leg %d, %s)", r.V, lim.leg + 1, joint_name(lim.joint).data());
      run.warnings.push_back(w);
    }
  }

  OptimumRecord rec;
  rec.method = std::string(word(options.method));
  for (const auto& v : vars) {
    rec.variables.push_back(v.key);
    rec.units.push_back(std::string(find_parameter(v.key)->unit));
  }
  rec.point = best.summary.x;
  rec.V_exact = r.V_exact;
  rec.V = r.V;
  rec.evaluations = ref.evaluations();
  rec.seconds = ref.seconds;
  rec.binding = r.binding;
  rec.starts_from = o.from.empty() ? "job" : o.from;
  rec.objective = spec.objective.expr;
  rec.sense = std::string(word(spec.objective.sense));
  rec.objective_value = objective_value;
  rec.feasible = feasible;
  rec.worst_scenario = static_cast<std::int32_t>(at_best.worst);
  rec.V_exact_mean = scenarios.present() ? at_best.V_exact_mean : (std::isfinite(r.V_exact) ? r.V_exact : std::nan(""));
  for (const auto& s : at_best.results) rec.scenario_V_exact.push_back(s.feasible && std::isfinite(s.V_exact) ? s.V_exact : std::nan(""));
  const std::vector<double> nan_point(vars.size(), std::nan(""));
  for (std::size_t i = 0; i < ref.starts.size(); ++i) {
    const auto& s = ref.starts[i].summary;
    rec.start_points.push_back(starts[i].x);
    rec.end_points.push_back(s.ok ? s.x : nan_point);
    rec.start_V_exact.push_back(s.ok ? sign * s.start_value : std::nan(""));
    rec.end_V_exact.push_back(s.ok ? sign * s.value : std::nan(""));
    rec.start_evaluations.push_back(s.evaluations);
    for (std::size_t e = 0; e < s.history.size(); ++e) {
      rec.history_V_exact.push_back(sign * s.history[e]);
      rec.history_start.push_back(static_cast<std::int64_t>(i));
      // the path of every evaluation: its design vector (empty rows never: one per value)
      rec.history_points.push_back(e < s.history_x.size() ? s.history_x[e] : nan_point);
    }
  }
  if (o.write_file) write_optimize_file(out, o.force, job, rec, model, step.get());

  {  // --json: counts and indices 1-based, as in the text output
    using nlohmann::ordered_json;
    ordered_json j;
    j["objective"] = {{"expr", spec.objective.expr}, {"sense", std::string(word(spec.objective.sense))}, {"value", objective_value}};
    j["feasible"] = feasible;
    j["violation"] = feasible ? 0.0 : best.summary.violation;
    j["V_exact"] = r.V_exact;
    j["V"] = r.V;
    if (scenarios.present()) {  // V and V_exact are the worst scenario's
      j["V_exact_mean"] = std::isfinite(rec.V_exact_mean) ? ordered_json(rec.V_exact_mean) : ordered_json(nullptr);
      j["worst_scenario"] = at_best.worst;
    }
    j["point"] = json_point(vars, best.summary.x);
    ordered_json outputs = ordered_json::object();
    for (std::size_t k = 0; k < at.outputs.size(); ++k) outputs[design_output_names()[k]] = at.outputs[k];
    j["outputs"] = std::move(outputs);
    ordered_json cons = ordered_json::array();
    for (std::size_t c = 0; c < spec.constraints.size(); ++c) {
      const GoalConstraint& g = spec.constraints[c];
      const double e = at.expressions.value(1 + c);
      double worst = -std::numeric_limits<double>::infinity();
      for (std::size_t s = 0; s < at.sides.size(); ++s)
        if (at.sides[s].constraint == c) worst = std::max(worst, optim::side_c(at, s));
      const double tol = 1e-6 * std::max({1.0, std::isnan(g.min) ? 0.0 : std::abs(g.min), std::isnan(g.max) ? 0.0 : std::abs(g.max)});
      ordered_json item = {{"expr", g.expr}};
      item["min"] = std::isnan(g.min) ? ordered_json(nullptr) : ordered_json(g.min);
      item["max"] = std::isnan(g.max) ? ordered_json(nullptr) : ordered_json(g.max);
      item["value"] = e;
      item["active"] = worst >= -tol;  // at its bound (or beyond it)
      item["violation"] = std::max(0.0, worst);
      cons.push_back(std::move(item));
    }
    j["constraints"] = std::move(cons);
    j["evaluations"] = ref.evaluations();
    j["seconds"] = ref.seconds;
    j["binding"] = binding_json(r.binding);
    j["method"] = rec.method;
    j["best_start"] = ref.best + 1;
    j["output"] = o.write_file ? ordered_json(out) : ordered_json(nullptr);
    ordered_json list = ordered_json::array();
    for (std::size_t i = 0; i < ref.starts.size(); ++i) {
      const auto& s = ref.starts[i].summary;
      list.push_back({{"start_index", i + 1},
                      {"origin", starts[i].origin},
                      {"start", json_point(vars, starts[i].x)},
                      {"end", s.ok ? json_point(vars, s.x) : ordered_json(nullptr)},
                      {"start_V_exact", s.ok && oname == "V_exact" ? ordered_json(sign * s.start_value) : ordered_json(nullptr)},
                      {"end_V_exact", s.ok && oname == "V_exact" ? ordered_json(sign * s.value) : ordered_json(nullptr)},
                      {"start_objective", s.ok ? ordered_json(sign * s.start_value) : ordered_json(nullptr)},
                      {"end_objective", s.ok ? ordered_json(sign * s.value) : ordered_json(nullptr)},
                      {"feasible", s.ok && s.feasible},
                      {"evaluations", s.evaluations},
                      {"seconds", s.seconds},
                      {"exit_reason", s.exit_reason},
                      {"message", s.message}});
    }
    j["starts"] = std::move(list);
    if (scenarios.present()) {  // the optimum in each scenario
      ordered_json sl = ordered_json::array();
      const PointSet& p = scenarios.points;
      for (std::size_t k = 0; k < at_best.results.size(); ++k) {
        ordered_json point = ordered_json::object();
        for (std::size_t c = 0; c < p.rank(); ++c) point[p.keys[c]] = p.value(k, c);
        const SpeedResult& sr = at_best.results[k];
        sl.push_back({{"scenario", k},
                      {"point", std::move(point)},
                      {"V_exact", sr.feasible && std::isfinite(sr.V_exact) ? ordered_json(sr.V_exact) : ordered_json(nullptr)},
                      {"status", std::string(word(sr.status))}});
      }
      j["scenarios"] = std::move(sl);
    }
    ordered_json units = {{"V_exact", "m/s"}, {"V", "m/s"}, {"seconds", "s"}};  // last: the values come first
    if (scenarios.present()) units["V_exact_mean"] = "m/s";
    for (const auto& v : vars) units[v.key] = std::string(find_parameter(v.key)->unit);
    for (std::size_t c = 0; c < scenarios.points.rank(); ++c)
      units[scenarios.points.keys[c]] = std::string(scenarios.points.specs[c]->unit);
    j["units"] = std::move(units);
    run.json = j.dump() + "\n";
  }

  appendf(text, "job        %s\n", job.path.c_str());
  appendf(text, "method     %s (xtol_rel %g, ftol_rel %g, at most %d evaluations per start)\n", rec.method.c_str(),
              options.xtol_rel, options.ftol_rel, options.max_evaluations);
  std::string vtext;
  for (const auto& v : vars)
    vtext += (vtext.empty() ? "" : ", ") + v.key + " in [" + num(v.lower) + ", " + num(v.upper) + "] " +
             std::string(find_parameter(v.key)->unit);
  appendf(text, "variables  %s\n", vtext.c_str());
  appendf(text, "starts     %s\n", described.c_str());
  for (std::size_t i = 0; i < ref.starts.size(); ++i) {
    const auto& s = ref.starts[i].summary;
    appendf(text, "\nstart %zu (%s)\n", i + 1, starts[i].origin.c_str());
    if (!s.ok) {
      appendf(text, "  refused  %s\n", s.message.c_str());
      continue;
    }
    appendf(text, "  from     %s: %s %.6g\n", text_point(vars, s.x0).c_str(), oname.c_str(), sign * s.start_value);
    appendf(text, "  to       %s: %s %.6g%s\n", text_point(vars, s.x).c_str(), oname.c_str(), sign * s.value,
            s.feasible ? "" : " (breaks a constraint)");
    appendf(text, "  %d evaluations (%d infeasible), %d runs, %.3f s, %s\n", s.evaluations, s.infeasible_evaluations,
                s.runs, s.seconds, s.exit_reason.c_str());
    if (!s.message.empty()) appendf(text, "  note     %s\n", s.message.c_str());
  }
  appendf(text, "\nbest       start %d: V_exact = %.6f m/s, V = %.6g m/s\n", ref.best + 1, r.V_exact, r.V);
  appendf(text, "objective  %s %s = %.10g\n", std::string(word(spec.objective.sense)).c_str(), spec.objective.expr.c_str(),
          objective_value);
  for (std::size_t c = 0; c < spec.constraints.size(); ++c) {
    const GoalConstraint& g = spec.constraints[c];
    std::string bounds;
    if (!std::isnan(g.min)) bounds += ">= " + num(g.min);
    if (!std::isnan(g.max)) bounds += (bounds.empty() ? "" : ", ") + std::string("<= ") + num(g.max);
    appendf(text, "constraint %s = %.10g (%s)\n", g.expr.c_str(), at.expressions.value(1 + c), bounds.c_str());
  }
  if (!feasible)
    appendf(text, "INFEASIBLE no design found keeps every constraint: the closest (above) breaks them by %.6g\n",
            best.summary.violation);
  for (std::size_t i = 0; i < vars.size(); ++i)
    appendf(text, "  %-12s %.6f %s\n", vars[i].key.c_str(), best.summary.x[i], std::string(find_parameter(vars[i].key)->unit).c_str());
  if (r.binding.named())
    appendf(text, "binding    leg %d, %s, %s, at t/T = %.4g\n", r.binding.leg + 1, joint_name(r.binding.joint).data(),
                std::string(word(r.binding.condition)).c_str(), r.binding.phase);
  if (scenarios.present()) {
    appendf(text, "worst      scenario %zu of %zu (%s); V_exact_mean %.6f m/s\n", at_best.worst, scenarios.count(),
            scenarios.describe(at_best.worst).c_str(), rec.V_exact_mean);
    appendf(text, "total      %ld evaluations, each in %zu scenarios (%ld of V), %.3f s\n", ref.evaluations(),
            scenarios.count(), ref.evaluations() * long(scenarios.count()), ref.seconds);
  } else {
    appendf(text, "total      %ld evaluations, %.3f s\n", ref.evaluations(), ref.seconds);
  }
  if (o.write_file) appendf(text, "wrote %s\n", out.c_str());
  run.output = out;
  if (!o.write_file) {  // the caller builds /optimum from these (io/optimize_file.hpp: optimum_group)
    run.record = std::move(rec);
    run.model = model;
    run.step = std::move(step);
  }
  return run;
}

}  // namespace pw::app
