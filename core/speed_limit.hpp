// pipewalker/core/speed_limit.hpp — V(design): the largest admissible speed, and what limits it.
//
// A speed v* is admissible if every v in [0, v*] meets the drive envelope (5.5)-(5.6) at every
// sample of the step (section 5). Two methods:
//  - Exact (default): one kinematic pass in the phase theta = t/T gives, for every sample, leg
//    and joint, the torque as a function of u = v/s (docs/MODEL.md#exact-v-the-scaling-law):
//        M(u) = A + B u^2 + C sqrt(e0 + e1 u^2 + e2 u^4),     q' = u dq/dtheta,
//    and each envelope piece becomes a scalar condition g(u) >= 0 whose first root is found in
//    closed form (quadratic) or from the real roots of a quartic, then polished on g itself.
//    V_exact is the smallest such root; V is the largest multiple of dv not above it, as the
//    double of the decimal k dv (core/speed_steps.hpp: 0.051, not 51 * 0.001 = 0.051000000000000004).
//  - Scan: the paper's method, re-simulating the step at v = dv, 2 dv, ... (kept as reference).
// The stages, one file each (kinematic pass, statics, screen, envelope roots, solvers, margins,
// scan), are listed in core/speed_stages.hpp; their tables in core/speed_tables.hpp, private to
// the core. The physics they evaluate is written once, in the per-sample functions of
// core/gait.hpp, kinematics.hpp, leg_dynamics.hpp, reactions.hpp and drive_limits.hpp that the
// time-domain step (core/step.cpp) calls too.
#pragma once

#include <array>
#include <atomic>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "core/drive_limits.hpp"
#include "core/model.hpp"

namespace pw {

// Codes are stored in sweep files: append only.
enum class SpeedStatus {
  Feasible,    // 0 < V_exact < v_max and dv <= V_exact
  Infeasible,  // gait constraints (3.12), (3.14), (3.17), (5.7), (5.8) or reach (1.6) broken
  AtRest,      // limits broken even at v = 0 (static torques beyond Mc): V = 0
  Capped,      // no limit binds below solver.v_max: V = V_exact = v_max
  BelowDv,     // 0 < V_exact < dv: V = 0 (no multiple of dv is admissible), V_exact reported
};
PW_ENUM_WORDS(SpeedStatus, "feasible", "infeasible", "at_rest", "capped", "below_dv");

struct BindingLimit {
  int leg = -1;    // 0..7 (legs 1..8)
  int joint = -1;  // 0 hip, 1 knee
  LimitCondition condition = LimitCondition::None;
  int sample = -1;      // n
  double phase = 0.0;   // t/T = n / samples
  bool named() const { return leg >= 0 && condition != LimitCondition::None; }  // a limit binds
};

struct SpeedResult {
  SpeedStatus status = SpeedStatus::Infeasible;
  bool feasible = false;    // gait feasible and V defined (status Feasible, Capped, AtRest or BelowDv)
  double V = 0.0;           // [m/s] largest multiple of dv admissible (exact: floor of V_exact), the decimal k dv; NaN if infeasible
  double V_exact = 0.0;     // [m/s] exact mode: first violation speed; scan mode: NaN
  std::string condition;    // infeasible: the gait condition broken
  BindingLimit binding;     // the limit that binds at V_exact (scan: at the first violating v)
  // At V_exact (scan: at V), per leg and joint [8][2]: smallest slack over samples.
  std::array<std::array<double, 2>, kLegs> speed_margin{};   // w0 - |q'| [rad/s]
  std::array<std::array<double, 2>, kLegs> torque_margin{};  // torque slack [N m]
  int trials = 0;           // scan: speeds simulated; exact: 1
  bool interrupted = false; // scan: stopped by SpeedOptions::stop before the end (result unusable)
};

// Per-thread scratch memory for max_speed (MuJoCo's mjData): reuse one per thread. Its tables
// are private to the core (core/speed_tables.hpp). Copying gives a fresh, empty workspace.
namespace detail {
struct SpeedScratch;
}
class SpeedWorkspace {
 public:
  SpeedWorkspace();
  ~SpeedWorkspace();
  SpeedWorkspace(const SpeedWorkspace&);
  SpeedWorkspace& operator=(const SpeedWorkspace&);
  SpeedWorkspace(SpeedWorkspace&&) noexcept;
  SpeedWorkspace& operator=(SpeedWorkspace&&) noexcept;
  detail::SpeedScratch& scratch() { return *scratch_; }
  const detail::SpeedScratch& scratch() const { return *scratch_; }

 private:
  std::unique_ptr<detail::SpeedScratch> scratch_;
};

// What to compute besides V, V_exact, the status and the binding limit.
struct SpeedOptions {
  bool margins = true;  // per-joint margins at V_exact (false: left at zero; sweeps do not store them)
  bool explain = true;  // words for a broken gait condition (false: SpeedResult::condition empty)
  // Scan mode: checked before every velocity step; when set, the scan returns at once with
  // `interrupted` (SIGINT/SIGTERM in a sweep). nullptr: never stops.
  const std::atomic<bool>* stop = nullptr;
};

// V of a model, by model.design.solver.mode.
SpeedResult max_speed(const Model& model, SpeedWorkspace& ws, const SpeedOptions& options = {});
SpeedResult max_speed(const Model& model);

// The two methods directly.
SpeedResult max_speed_exact(const Model& model, SpeedWorkspace& ws, const SpeedOptions& options = {});
SpeedResult max_speed_scan(const Model& model, const SpeedOptions& options = {});

// The kinematic pass alone (the floor exact mode is measured against): fills ws, returns false
// if a foot leaves reach. Exposed for benchmarks.
bool kinematic_pass(const Model& model, SpeedWorkspace& ws);

// Solver settings that cannot give an honest V, checked once where a job is read (io calls it):
// the key at fault and why, or nullopt.
//  - solver.samples below max(20, ceil(1 / tau1)): some safety interval tau1 T (3.10) would hold
//    no sample, so the gait's fastest phases go unseen;
//  - scan mode with solver.v_max / solver.dv above 10^6 velocity steps.
struct SettingsProblem {
  std::string key;  // e.g. "solver.samples", "solver.v_max / solver.dv"
  std::string why;
};
std::optional<SettingsProblem> check_solver_settings(const Design& design);
int min_samples(const Design& design);  // max(20, ceil(1 / tau1))
inline constexpr double kMaxScanSteps = 1e6;

}  // namespace pw
