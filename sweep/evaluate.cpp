#include "sweep/evaluate.hpp"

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

namespace pw {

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
}

void evaluate_design(const Design& design, SpeedWorkspace& ws, SweepColumns& columns, std::size_t i) {
  record_result(columns, i, sweep_evaluate(make_model(design), ws));
}

void check_design_list(const DesignList& list) {
  if (list.keys.size() != list.values.size()) throw InputError("design list: one array of values per key");
  for (std::size_t k = 0; k < list.keys.size(); ++k) {
    const std::string& key = list.keys[k];
    const ParameterSpec* spec = find_parameter(key);
    if (!spec) throw InputError(key + ": unknown parameter (expected a numeric job key, see `pipewalker keys`)");
    for (std::size_t j = 0; j < k; ++j)
      if (keys_overlap(key, list.keys[j]))
        throw InputError(key + ": overlaps '" + list.keys[j] + "' (each parameter at most once)");
    if (list.values[k].size() != list.values.front().size())
      throw InputError(key + ": expected " + std::to_string(list.values.front().size()) + " values (as many as " +
                       list.keys.front() + "), got " + std::to_string(list.values[k].size()));
    for (std::size_t i = 0; i < list.values[k].size(); ++i)
      if (auto why = check_value(*spec, list.values[k][i])) {
        char buf[40];
        for (int digits = 1; digits <= 17; ++digits) {  // the shortest text that reads back
          std::snprintf(buf, sizeof buf, "%.*g", digits, list.values[k][i]);
          if (std::strtod(buf, nullptr) == list.values[k][i]) break;
        }
        throw InputError(key + "[design " + std::to_string(i) + "] = " + buf + ": " + *why);
      }
  }
}

bool evaluate_design_list(const Design& base, const DesignList& list, int threads, SweepColumns& columns,
                          const std::atomic<bool>* stop, const DefineSpec& define) {
  check_design_list(list);
  for (const auto& key : list.keys) {
    if (is_user_key(key) && !define.declares(key))
      throw InputError(key + ": unknown key (not declared in the job's [define])");
    if (const Definition* def = define.definition_of(key))
      throw InputError(key + ": derived by [define] (" + def->where + "); a key is either derived or varied, not both");
  }
  std::vector<const ParameterSpec*> specs;
  for (const auto& key : list.keys) specs.push_back(find_parameter(key));
  const std::size_t n = list.size();
  columns.resize(n);
  const int t = threads > 0 ? threads : tbb::info::default_concurrency();
  std::optional<tbb::global_control> allow;
  if (t > tbb::info::default_concurrency()) allow.emplace(tbb::global_control::max_allowed_parallelism, std::size_t(t));
  tbb::task_arena arena(t);
  tbb::enumerable_thread_specific<SpeedWorkspace> workspaces;
  std::atomic<bool> aborted{false};
  arena.execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, n, 16),
        [&](const tbb::blocked_range<std::size_t>& r) {
          if (aborted.load(std::memory_order_relaxed) || (stop && stop->load(std::memory_order_relaxed))) {
            aborted.store(true, std::memory_order_relaxed);
            return;
          }
          SpeedWorkspace& ws = workspaces.local();
          for (std::size_t i = r.begin(); i != r.end(); ++i) {
            Design d = base;
            for (std::size_t k = 0; k < specs.size(); ++k) specs[k]->set(d, list.values[k][i]);
            if (auto why = apply_definitions(define, d)) throw InputError("design " + std::to_string(i) + ": " + *why);
            evaluate_design(d, ws, columns, i);
          }
        },
        tbb::simple_partitioner());
  });
  return !aborted.load();
}

}  // namespace pw
