#include "optim/nlopt_adapter.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace pw::optim {
namespace {

nlopt::algorithm algorithm_of(Method m) {
  switch (m) {
    case Method::Cobyla: return nlopt::LN_COBYLA;
    case Method::NelderMead: return nlopt::LN_NELDERMEAD;
    case Method::Bobyqa: return nlopt::LN_BOBYQA;
    case Method::Sbplx: return nlopt::LN_SBPLX;
  }
  return nlopt::LN_COBYLA;
}

std::string result_name(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS: return "success";
    case nlopt::STOPVAL_REACHED: return "stopval_reached";
    case nlopt::FTOL_REACHED: return "ftol_reached";
    case nlopt::XTOL_REACHED: return "xtol_reached";
    case nlopt::MAXEVAL_REACHED: return "maxeval_reached";
    case nlopt::MAXTIME_REACHED: return "maxtime_reached";
    case nlopt::FAILURE: return "failure";
    case nlopt::INVALID_ARGS: return "invalid_args";
    case nlopt::OUT_OF_MEMORY: return "out_of_memory";
    case nlopt::ROUNDOFF_LIMITED: return "roundoff_limited";
    case nlopt::FORCED_STOP: return "forced_stop";
    default: return "unknown";
  }
}

struct Run {
  Objective& obj;
  const Options& opt;
  std::size_t n, m;
  std::size_t k;  // the last k constraints are the solver's (Objective::solver_constraint_count)
  std::vector<double> lb, ub, width;
  Summary& sum;

  // Constraint values of the last point the objective saw (COBYLA asks f, then c, at one x).
  std::vector<double> cache_x, cache_c;
  bool have_best = false;
  std::string error;
  // The point breaking the solver's constraints least (while no point keeps them all).
  bool have_closest = false;
  std::vector<double> closest_x;
  double closest_value = 0.0, closest_violation = 0.0;

  Run(Objective& o, const Options& op, Summary& s)
      : obj(o), opt(op), n(o.dimension()), m(o.constraint_count()), k(std::min(o.solver_constraint_count(), m)),
        lb(o.lower_bounds()),
        ub(o.upper_bounds()), width(n), sum(s) {
    for (std::size_t i = 0; i < n; ++i) width[i] = ub[i] - lb[i];
  }

  const std::vector<double>& constraints_at(const double* x) {
    if (cache_x.size() != n || !std::equal(cache_x.begin(), cache_x.end(), x)) {
      cache_x.assign(x, x + n);
      cache_c.assign(m, 0.0);
      obj.constraints(cache_x, cache_c);
    }
    return cache_c;
  }

  bool in_bounds(const double* x) const {
    for (std::size_t i = 0; i < n; ++i)
      if (!(x[i] >= lb[i] && x[i] <= ub[i])) return false;
    return true;
  }

  bool constraints_hold(const double* x) {
    if (!in_bounds(x)) return false;
    const auto& c = constraints_at(x);
    return std::all_of(c.begin(), c.end(), [](double v) { return v <= 0.0; });
  }
  // Bounds and the constraints move_inside mends (all but the solver's k).
  bool mapped_hold(const double* x) {
    if (!in_bounds(x)) return false;
    const auto& c = constraints_at(x);
    return std::all_of(c.begin(), c.end() - std::ptrdiff_t(k), [](double v) { return v <= 0.0; });
  }
  // How much x breaks the solver's constraints: the sum of their positive parts.
  double solver_violation(const double* x) {
    const auto& c = constraints_at(x);
    double v = 0.0;
    for (std::size_t j = m - k; j < m; ++j) v += std::max(0.0, c[j]);
    return v;
  }

  // Value at x where it is defined (bounds and the mended constraints hold): the solver's
  // constraints may be broken there, and the solver sees the true value. Records the best point
  // keeping every constraint, and while there is none the one breaking the solver's least.
  std::optional<double> feasible_value(const double* x) {
    if (have_best && std::equal(sum.x.begin(), sum.x.end(), x)) return sum.value;  // a run's first point
    if (!mapped_hold(x)) return std::nullopt;
    ++sum.value_calls;
    std::span<const double> xs(x, n);
    auto v = obj.value(xs, nullptr);
    if (v && !std::isfinite(*v)) v.reset();
    if (!v) return v;
    const double viol = k ? solver_violation(x) : 0.0;
    if (viol <= 0.0) {
      if (!have_best || *v > sum.value) {
        have_best = true;
        sum.x.assign(x, x + n);
        sum.value = *v;
      }
    } else if (!have_closest || viol < closest_violation || (viol == closest_violation && *v > closest_value)) {
      have_closest = true;
      closest_x.assign(x, x + n);
      closest_value = *v;
      closest_violation = viol;
    }
    return v;
  }
  // Where the next run starts: the best point, else the closest, else x0.
  std::vector<double> current(const std::vector<double>& x0) const { return have_best ? sum.x : have_closest ? closest_x : x0; }

  // Bound-normalised distance and violation.
  double distance(const double* x, const std::vector<double>& y) const {
    double d2 = 0.0;
    for (std::size_t i = 0; i < n; ++i) d2 += std::pow((x[i] - y[i]) / width[i], 2);
    return std::sqrt(d2);
  }
  double violation(const double* x) {
    double mean_width = 0.0;
    for (double w : width) mean_width += w / double(n);
    double v = 0.0;
    for (std::size_t i = 0; i < n; ++i)
      v += (std::max(0.0, lb[i] - x[i]) + std::max(0.0, x[i] - ub[i])) / width[i];
    for (double c : constraints_at(x)) v += std::max(0.0, c) / mean_width;
    return v;
  }

  // What the solver maximises: the value where feasible, the mapped penalty elsewhere.
  double extended(const double* x) {
    ++sum.evaluations;
    if (opt.record_history) sum.history_x.emplace_back(x, x + n);
    if (auto v = feasible_value(x)) {
      if (opt.record_history) sum.history.push_back(*v);
      return *v;
    }
    ++sum.infeasible_evaluations;
    if (opt.record_history) sum.history.push_back(std::numeric_limits<double>::quiet_NaN());
    const double viol = violation(x);  // before move_inside's point replaces the cache
    if (auto y = obj.move_inside(std::span<const double>(x, n), nullptr); y && y->size() == n) {
      const std::vector<double> yy = *y;
      if (auto vy = feasible_value(yy.data())) return *vy - opt.penalty * std::max(distance(x, yy), 1e-12);
    }
    return obj.value_floor() - opt.penalty * (1.0 + viol);
  }

  static double f_cb(unsigned, const double* x, double*, void* data) {
    auto* r = static_cast<Run*>(data);
    try {
      return r->extended(x);
    } catch (const std::exception& e) {
      r->error = e.what();
    } catch (...) {
      r->error = "unknown exception in the objective";
    }
    throw nlopt::forced_stop();
  }

  static void c_cb(unsigned mm, double* result, unsigned, const double* x, double*, void* data) {
    auto* r = static_cast<Run*>(data);
    try {
      const auto& c = r->constraints_at(x);
      std::copy(c.end() - mm, c.end(), result);  // all (COBYLA) or the solver's last k (AUGLAG)
      return;
    } catch (const std::exception& e) {
      r->error = e.what();
    } catch (...) {
      r->error = "unknown exception in the constraints";
    }
    throw nlopt::forced_stop();
  }
};

std::string fmt_point(const std::vector<double>& x) {
  std::string s = "(";
  char buf[32];
  for (std::size_t i = 0; i < x.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%s%.6g", i ? ", " : "", x[i]);
    s += buf;
  }
  return s + ")";
}

}  // namespace

std::optional<std::string> Options::invalid() const {
  if (!(std::isfinite(xtol_rel) && xtol_rel >= 0.0)) return "xtol_rel must be a number >= 0";
  if (!(std::isfinite(ftol_rel) && ftol_rel >= 0.0)) return "ftol_rel must be a number >= 0";
  if (xtol_rel == 0.0 && ftol_rel == 0.0 && max_evaluations <= 0)
    return "xtol_rel, ftol_rel and max_evaluations are all off: the solver would never stop";
  if (max_evaluations < 1) return "max_evaluations must be >= 1";
  if (!(std::isfinite(max_seconds) && max_seconds >= 0.0)) return "max_seconds must be >= 0 (0: no limit)";
  if (!(initial_step > 0.0 && initial_step <= 1.0)) return "initial_step must be in (0, 1]";
  if (!(std::isfinite(penalty) && penalty > 0.0)) return "penalty must be > 0";
  if (restarts < 0) return "restarts must be >= 0";
  return std::nullopt;
}

namespace {

// The work of maximize(), filling run.sum; may throw if the objective does.
void solve(Run& run, Objective& objective, const std::vector<double>& start, const Options& options) {
  Summary& sum = run.sum;
  const std::size_t n = run.n;
  // The start: used as is if feasible, else moved in, else refused.
  std::vector<double> x0 = start;
  std::optional<double> v0 = std::all_of(x0.begin(), x0.end(), [](double v) { return std::isfinite(v); })
                                 ? run.feasible_value(x0.data())
                                 : std::nullopt;
  if (!v0) {
    std::string reason = describe_violations(objective, start);
    std::string why;
    auto moved = objective.move_inside(start, &why);
    if (moved && moved->size() == n) {
      v0 = run.feasible_value(moved->data());
      if (v0) {
        x0 = *moved;
        sum.start_moved = true;
        sum.message = "start " + fmt_point(start) + " moved into the feasible set to " + fmt_point(x0) +
                      (reason.empty() ? "" : " (" + reason + ")");
      } else {
        why = describe_violations(objective, *moved);
        if (why.empty()) {
          std::string vwhy;
          objective.value(*moved, &vwhy);
          why = vwhy.empty() ? "value undefined" : vwhy;
        }
      }
    }
    if (!v0) {
      if (reason.empty()) {
        std::string vwhy;
        if (std::all_of(start.begin(), start.end(), [](double v) { return std::isfinite(v); }))
          objective.value(start, &vwhy);
        reason = vwhy.empty() ? "not finite or value undefined" : vwhy;
      }
      sum.ok = false;
      sum.exit_reason = "start_refused";
      sum.message = "start " + fmt_point(start) + " is not feasible (" + reason +
                    ") and could not be moved in" + (why.empty() ? "" : ": " + why);
      return;
    }
  }
  sum.x0 = x0;
  sum.start_value = *v0;
  // The start is the best so far (feasible_value recorded it).

  // Runs: the first from x0, then restarts from the best point while they improve it (a
  // restart rebuilds the simplex or model, which helps past kinks). One evaluation budget.
  const auto t_start = std::chrono::steady_clock::now();
  std::vector<double> step(n);
  for (std::size_t i = 0; i < n; ++i) step[i] = options.initial_step * run.width[i];
  for (int r = 0; r <= options.restarts; ++r) {
    const int budget = options.max_evaluations - sum.evaluations;
    double seconds_left = 0.0;
    if (options.max_seconds > 0.0) {
      seconds_left = options.max_seconds -
                     std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
      if (seconds_left <= 0.0) break;
    }
    if (budget <= 0) break;
    const double before = sum.value, before_violation = run.closest_violation;
    const bool had_best = run.have_best;
    std::vector<double> x = run.current(x0);
    // COBYLA takes every constraint; the others the solver's k through NLopt's augmented
    // Lagrangian (AUGLAG) with the method as its subsidiary solver.
    const bool auglag = options.method != Method::Cobyla && run.k > 0;
    nlopt::opt solver(auglag ? nlopt::AUGLAG : algorithm_of(options.method), static_cast<unsigned>(n));
    try {
      solver.set_lower_bounds(run.lb);
      solver.set_upper_bounds(run.ub);
      solver.set_max_objective(&Run::f_cb, &run);
      if (options.method == Method::Cobyla && run.m > 0)
        solver.add_inequality_mconstraint(&Run::c_cb, &run, std::vector<double>(run.m, 0.0));
      if (auglag) {
        nlopt::opt local(algorithm_of(options.method), static_cast<unsigned>(n));
        local.set_xtol_rel(options.xtol_rel);
        local.set_ftol_rel(options.ftol_rel);
        local.set_maxeval(budget);
        local.set_initial_step(step);
        solver.set_local_optimizer(local);
        solver.add_inequality_mconstraint(&Run::c_cb, &run, std::vector<double>(run.k, 0.0));
      }
      solver.set_xtol_rel(options.xtol_rel);
      solver.set_ftol_rel(options.ftol_rel);
      solver.set_maxeval(budget);
      if (seconds_left > 0.0) solver.set_maxtime(seconds_left);
      solver.set_initial_step(step);
      double f = 0.0;
      sum.exit_reason = result_name(solver.optimize(x, f));
    } catch (const nlopt::roundoff_limited&) {
      sum.exit_reason = "roundoff_limited";
    } catch (const nlopt::forced_stop&) {
      sum.exit_reason = run.error.empty() ? "forced_stop" : "error";
    } catch (const std::invalid_argument& e) {
      sum.exit_reason = "invalid_args";
      run.error = e.what();
    } catch (const std::exception& e) {
      sum.exit_reason = "failure";
      run.error = e.what();
    }
    ++sum.runs;
    sum.solver_end_feasible = x.size() == n && run.constraints_hold(x.data());
    if (!run.error.empty() || sum.exit_reason == "maxeval_reached" || sum.exit_reason == "maxtime_reached") break;
    const bool gain = run.have_best ? !had_best || sum.value - before > options.ftol_rel * std::abs(before) + 1e-300
                                    : run.have_closest && run.closest_violation < before_violation * (1 - 1e-9);
    if (!gain) break;  // no gain: done
  }

  // No point keeps the solver's constraints: the answer is the closest one, and by how much it misses.
  sum.feasible = run.have_best;
  if (!run.have_best && run.have_closest) {
    sum.x = run.closest_x;
    sum.value = run.closest_value;
    sum.violation = run.closest_violation;
  }
  // Re-check the reported point from scratch.
  try {
    std::vector<double> c(run.m);
    objective.constraints(sum.x, c);
    ++sum.value_calls;
    const auto vr = objective.value(sum.x, nullptr);
    const bool holds = run.in_bounds(sum.x.data()) &&
                       std::all_of(c.begin(), c.end() - std::ptrdiff_t(sum.feasible ? 0 : run.k), [](double v) { return v <= 0.0; });
    sum.ok = holds && vr && *vr == sum.value;
    if (!sum.ok) sum.message = "the best point failed its re-check: " + describe_violations(objective, sum.x);
    else if (!sum.feasible)
      sum.message = "no point found that keeps every constraint; the closest breaks them (" +
                    describe_violations(objective, sum.x) + ")";
  } catch (const std::exception& e) {
    sum.ok = false;
    sum.message = std::string("the best point could not be re-checked: ") + e.what();
  }
  if (!run.error.empty()) sum.message += (sum.message.empty() ? "" : "; ") + ("solver stopped: " + run.error);
  if (!sum.solver_end_feasible && sum.ok && sum.feasible)
    sum.message += (sum.message.empty() ? "" : "; ") + std::string("solver ended infeasible: best feasible point reported");
}

}  // namespace

Summary maximize(Objective& objective, const std::vector<double>& start, const Options& options) {
  if (auto why = options.invalid()) throw std::invalid_argument("optimiser options: " + *why);
  const std::size_t n = objective.dimension();
  if (start.size() != n)
    throw std::invalid_argument("start has " + std::to_string(start.size()) + " values for " +
                                std::to_string(n) + " variables");
  const auto t0 = std::chrono::steady_clock::now();
  Summary sum;
  sum.method = options.method;
  sum.start = start;
  Run run(objective, options, sum);
  for (std::size_t i = 0; i < n; ++i)
    if (!(run.width[i] > 0.0) || !std::isfinite(run.width[i]))
      throw std::invalid_argument("bounds of " + objective.variable_name(i) + " must be finite with lower < upper");
  try {
    solve(run, objective, start, options);
  } catch (const std::exception& e) {  // the objective failed outside the solver (at the start)
    sum.ok = false;
    sum.exit_reason = "error";
    sum.message = std::string("objective failed: ") + e.what();
  }
  sum.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sum;
}

}  // namespace pw::optim
