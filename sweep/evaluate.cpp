// pipewalker/sweep/evaluate.cpp — the evaluation loop of sweeps and design lists.
#include "sweep/evaluate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include "core/model.hpp"
#include "core/user_keys.hpp"
#include "expr/definitions.hpp"
#include "job/job.hpp"
#include "sweep/threads.hpp"

namespace pw {
namespace {

// (design, scenario) evaluations per block of a run with [scenarios]: a block's results are
// combined once all its pairs are in (about 0.5 s of work on one core; a chunk is about one).
constexpr std::size_t kBlockEvaluations = 16384;

}  // namespace

SpeedResult sweep_evaluate(const Model& model, SpeedWorkspace& ws, const std::atomic<bool>* stop) {
  return max_speed(model, ws, {.margins = false, .explain = false, .stop = stop});  // scan mode honours stop
}

void record_result(SweepColumns& c, std::size_t i, const SpeedResult& s) {
  const bool bound = s.feasible && s.binding.named();
  const double nan = std::nan("");
  c.V[i] = s.feasible ? s.V : nan;
  c.V_exact[i] = s.feasible && std::isfinite(s.V_exact) ? s.V_exact : nan;
  c.feasible[i] = s.feasible ? 1 : 0;
  c.status[i] = static_cast<std::int8_t>(s.status);
  c.binding_leg[i] = static_cast<std::int8_t>(bound ? s.binding.leg + 1 : 0);
  c.binding_joint[i] = static_cast<std::int8_t>(bound ? s.binding.joint : -1);
  c.binding_condition[i] = static_cast<std::int8_t>(bound ? int(s.binding.condition) : 0);
  c.binding_phase[i] = bound ? s.binding.phase : nan;
  c.V_exact_mean[i] = c.V_exact[i];  // the design's one scenario (sweep/scenarios.hpp)
  c.worst_scenario[i] = 0;
}

bool evaluate_design(const Design& design, const ScenarioSet& scenarios, SpeedWorkspace& ws, SweepColumns& columns,
                     std::size_t i, const std::atomic<bool>* stop) {
  if (!scenarios.present()) {
    const SpeedResult s = sweep_evaluate(make_model(design), ws, stop);
    if (s.interrupted) return false;
    record_result(columns, i, s);
    return true;
  }
  const std::size_t k = scenarios.count();
  SweepColumns per;
  per.resize(k);
  for (std::size_t j = 0; j < k; ++j) {
    const SpeedResult s = sweep_evaluate(make_model(scenarios.apply(design, j)), ws, stop);
    if (s.interrupted) return false;
    record_result(per, j, s);
  }
  combine_scenarios(per, 0, k, columns, i);
  return true;
}

struct Evaluator::Impl {
  int threads;
  ScenarioSet scenarios;
  EvaluateOptions options;
  std::optional<tbb::global_control> allow;  // only to oversubscribe: -j above the core count
  std::optional<tbb::task_arena> arena;
  tbb::enumerable_thread_specific<SpeedWorkspace> workspaces;
};

Evaluator::Evaluator(int threads, ScenarioSet scenarios, EvaluateOptions options) : impl_(std::make_unique<Impl>()) {
  check_threads(threads, "threads");
  impl_->threads = threads > 0 ? threads : tbb::info::default_concurrency();
  impl_->scenarios = std::move(scenarios);
  impl_->options = options;
  if (impl_->threads > tbb::info::default_concurrency())
    impl_->allow.emplace(tbb::global_control::max_allowed_parallelism, std::size_t(impl_->threads));
  impl_->arena.emplace(impl_->threads);
}

Evaluator::~Evaluator() = default;
int Evaluator::threads() const { return impl_->threads; }
const ScenarioSet& Evaluator::scenarios() const { return impl_->scenarios; }
tbb::task_arena& Evaluator::arena() { return *impl_->arena; }
SpeedWorkspace& Evaluator::workspace() { return impl_->workspaces.local(); }

bool Evaluator::run(std::uint64_t first, std::size_t n, const DesignAt& design_at, SweepColumns& c,
                    const std::atomic<bool>* stop, const OnResult& on_result, const std::function<void(std::size_t)>& done) {
  const ScenarioSet& sc = impl_->scenarios;
  c.scenarios = sc.present() ? sc.count() : 0;
  c.resize(n);
  std::atomic<bool> aborted{false};
  auto stopped = [&] { return stop && stop->load(std::memory_order_relaxed); };
  if (!sc.present()) {  // one scenario a design: evaluated and recorded in place
    impl_->arena->execute([&] {
      tbb::parallel_for(
          tbb::blocked_range<std::size_t>(0, n, 16),
          [&](const tbb::blocked_range<std::size_t>& r) {
            if (aborted.load(std::memory_order_relaxed) || stopped()) {
              aborted.store(true, std::memory_order_relaxed);
              return;
            }
            SpeedWorkspace& ws = impl_->workspaces.local();
            for (std::size_t i = r.begin(); i != r.end(); ++i) {
              Model model = make_model(design_at(first + i));
              const SpeedResult s = impl_->options.margins
                                        ? max_speed(model, ws, {.margins = true, .explain = false, .stop = stop})
                                        : sweep_evaluate(model, ws, stop);
              if (s.interrupted) return aborted.store(true, std::memory_order_relaxed);  // scan stopped mid-design
              record_result(c, i, s);
              if (on_result) on_result(i, model, s);
            }
            if (done) done(r.size());
          },
          tbb::simple_partitioner());
    });
    return !aborted.load();
  }
  // Blocks of designs: every (design, scenario) pair of a block evaluated in parallel into its own
  // row of `per` (pair f = design f / k, scenario f % k), then each design's k rows combined.
  const std::size_t k = sc.count(), block = std::max<std::size_t>(1, kBlockEvaluations / k);
  SweepColumns per;
  for (std::size_t b0 = 0; b0 < n; b0 += block) {
    const std::size_t nb = std::min(block, n - b0);
    per.resize(nb * k);
    impl_->arena->execute([&] {
      tbb::parallel_for(
          tbb::blocked_range<std::size_t>(0, nb * k, 16),
          [&](const tbb::blocked_range<std::size_t>& r) {
            if (aborted.load(std::memory_order_relaxed) || stopped()) {
              aborted.store(true, std::memory_order_relaxed);
              return;
            }
            SpeedWorkspace& ws = impl_->workspaces.local();
            for (std::size_t f = r.begin(); f != r.end(); ++f) {
              const Model model = make_model(sc.apply(design_at(first + b0 + f / k), f % k));
              const SpeedResult s = sweep_evaluate(model, ws, stop);
              if (s.interrupted) return aborted.store(true, std::memory_order_relaxed);
              record_result(per, f, s);
            }
          },
          tbb::simple_partitioner());
      if (aborted.load()) return;
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nb, 64), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
          combine_scenarios(per, i * k, k, c, b0 + i);
          if (on_result) {
            Model model = make_model(sc.apply(design_at(first + b0 + i), std::size_t(c.worst_scenario[b0 + i])));
            const SpeedResult worst = impl_->options.margins
                                          ? max_speed(model, impl_->workspaces.local(),
                                                      {.margins = true, .explain = false, .stop = nullptr})
                                          : SpeedResult{};
            on_result(b0 + i, model, worst);
          }
        }
      });
    });
    if (aborted.load()) return false;
    if (done) done(nb);
  }
  return true;
}

ScenarioRun Evaluator::run_scenarios(const Design& design, const SpeedOptions& options) {
  const ScenarioSet& sc = impl_->scenarios;
  ScenarioRun run;
  run.results.resize(sc.count());
  impl_->arena->execute([&] {
    tbb::parallel_for(std::size_t(0), sc.count(), [&](std::size_t j) {
      run.results[j] = max_speed(make_model(sc.apply(design, j)), impl_->workspaces.local(), options);
    });
  });
  rank_scenarios(run);
  return run;
}

ScenarioRun evaluate_scenarios(const Design& design, const ScenarioSet& sc, SpeedWorkspace& ws, const SpeedOptions& options) {
  ScenarioRun run;
  run.results.reserve(sc.count());
  for (std::size_t j = 0; j < sc.count(); ++j) run.results.push_back(max_speed(make_model(sc.apply(design, j)), ws, options));
  rank_scenarios(run);
  return run;
}

PointSet points_from_columns(const std::vector<std::string>& keys, const std::vector<std::vector<double>>& columns) {
  if (keys.size() != columns.size()) throw InputError("design list: one array of values per key");
  PointSet p;
  for (std::size_t k = 0; k < keys.size(); ++k) {
    const std::string& key = keys[k];
    const ParameterSpec* spec = find_parameter(key);
    if (!spec) throw InputError(key + ": unknown parameter (expected a numeric job key, see `pipewalker keys`)");
    for (std::size_t j = 0; j < k; ++j)
      if (keys_overlap(key, keys[j])) throw InputError(key + ": overlaps '" + keys[j] + "' (each parameter at most once)");
    if (columns[k].size() != columns.front().size())
      throw InputError(key + ": expected " + std::to_string(columns.front().size()) + " values (as many as " +
                       keys.front() + "), got " + std::to_string(columns[k].size()));
    for (std::size_t i = 0; i < columns[k].size(); ++i)
      if (auto why = check_value(*spec, columns[k][i])) {
        char buf[40];
        for (int digits = 1; digits <= 17; ++digits) {  // the shortest text that reads back
          std::snprintf(buf, sizeof buf, "%.*g", digits, columns[k][i]);
          if (std::strtod(buf, nullptr) == columns[k][i]) break;
        }
        throw InputError(key + "[design " + std::to_string(i) + "] = " + buf + ": " + *why);
      }
    p.keys.push_back(key);
    p.specs.push_back(spec);
  }
  const std::size_t n = columns.empty() ? 0 : columns.front().size(), d = keys.size();
  p.values.resize(n * d);  // (n, d) row-major
  for (std::size_t k = 0; k < d; ++k)
    for (std::size_t i = 0; i < n; ++i) p.values[i * d + k] = columns[k][i];
  return p;
}

bool evaluate_design_list(const Design& base, const ScenarioSet& scenarios, const PointSet& points, int threads,
                          SweepColumns& columns, const std::atomic<bool>* stop, DesignMargins* margins,
                          const DefineSpec& define) {
  for (const auto& key : points.keys) {
    for (const auto& s : scenarios.points.keys)
      if (keys_overlap(key, s))
        throw InputError(key + ": '" + s + "' is a [scenarios] key of the job (every scenario sets its own value); "
                         "a key is either varied or a scenario key, not both");
    if (is_user_key(key) && !define.declares(key))
      throw InputError(key + ": unknown key (not declared in the job's [define])");
    if (const Definition* def = define.definition_of(key))
      throw InputError(key + ": derived by [define] (" + def->where + "); a key is either derived or varied, not both");
  }
  Evaluator ev(threads, scenarios, {.margins = margins != nullptr});
  const std::size_t n = std::size_t(points.size());
  Evaluator::OnResult keep_margins;
  if (margins) {
    margins->speed.assign(n * kLegs * 2, std::nan(""));
    margins->torque.assign(n * kLegs * 2, std::nan(""));
    keep_margins = [margins](std::size_t i, Model&, const SpeedResult& r) {
      for (int leg = 0; leg < kLegs && r.feasible; ++leg)
        for (int j = 0; j < 2; ++j) {
          margins->speed[(i * kLegs + std::size_t(leg)) * 2 + std::size_t(j)] = r.speed_margin[leg][j];
          margins->torque[(i * kLegs + std::size_t(leg)) * 2 + std::size_t(j)] = r.torque_margin[leg][j];
        }
    };
  }
  const bool derived = !define.derived.empty();
  return ev.run(
      0, n,
      [&](std::uint64_t i) {
        Design d = design_at(base, points, i);
        if (derived)
          if (auto why = apply_definitions(define, d)) throw InputError("design " + std::to_string(i) + ": " + *why);
        return d;
      },
      columns, stop, keep_margins);
}

bool evaluate_design_list(const Job& job, const PointSet& points, int threads, SweepColumns& columns,
                          const std::atomic<bool>* stop, DesignMargins* margins) {
  return evaluate_design_list(job.design, scenario_set(job), points, threads, columns, stop, margins, job.define);
}

}  // namespace pw
