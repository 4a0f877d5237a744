// pipewalker/core/speed_limit.hpp — V(design): the largest admissible speed, and what limits it.
//
// A speed v* is admissible if every v in [0, v*] meets the drive envelope (5.5)-(5.6) at every
// sample of the step (section 5). Two methods:
//  - Exact (default): one kinematic pass in the phase theta = t/T gives, for every sample, leg
//    and joint, the torque as a function of u = v/s (docs/MODEL.md#exact-v-the-scaling-law):
//        M(u) = A + B u^2 + C sqrt(e0 + e1 u^2 + e2 u^4),     q' = u dq/dtheta,
//    and each envelope piece becomes a scalar condition g(u) >= 0 whose first root is found in
//    closed form (quadratic) or from the real roots of a quartic, then polished by bisection on
//    g itself. V_exact is the smallest such root; V is the largest multiple of dv not above it.
//  - Scan: the paper's method, re-simulating the step at v = dv, 2 dv, ... (kept as reference).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/drive_limits.hpp"
#include "core/kinematics.hpp"
#include "core/leg_dynamics.hpp"
#include "core/reactions.hpp"
#include "core/model.hpp"

namespace pw {

enum class SpeedStatus {
  Feasible,    // 0 < V_exact < v_max
  Infeasible,  // gait constraints (3.12), (3.14), (3.17), (5.7), (5.8) or reach (1.6) broken
  AtRest,      // limits broken even at v = 0 (static torques beyond Mc): V = 0
  Capped,      // no limit binds below solver.v_max: V = V_exact = v_max
};
std::string_view status_name(SpeedStatus s);  // "feasible", "infeasible", "at_rest", "capped"

struct BindingLimit {
  int leg = -1;    // 0..7 (legs 1..8)
  int joint = -1;  // 0 hip, 1 knee
  LimitCondition condition = LimitCondition::None;
  int sample = -1;      // n
  double phase = 0.0;   // t/T = n / samples
};

struct SpeedResult {
  SpeedStatus status = SpeedStatus::Infeasible;
  bool feasible = false;    // gait feasible and V > 0 defined (status Feasible, Capped or AtRest)
  double V = 0.0;           // [m/s] largest multiple of dv admissible (exact: floor of V_exact); NaN if infeasible
  double V_exact = 0.0;     // [m/s] exact mode: first violation speed; scan mode: NaN
  std::string condition;    // infeasible: the gait condition broken
  BindingLimit binding;     // the limit that binds at V_exact (scan: at the first violating v)
  // At V_exact (scan: at V), per leg and joint [8][2]: smallest slack over samples.
  std::array<std::array<double, 2>, kLegs> speed_margin{};   // w0 - |q'| [rad/s]
  std::array<std::array<double, 2>, kLegs> torque_margin{};  // torque slack [N m]
  int trials = 0;           // scan: speeds simulated; exact: 1
};

// One leg pair at one phase of the kinematic pass, derivatives in the phase theta = t/T.
// It depends on the pair's x2 and gamma and the phase only.
struct PairSample {
  JointTrig trig;
  JointRates rates;   // dq/dtheta, d2q/dtheta2
  LegMassMoment mm;   // (m1 + m2) times the leg's centre of mass (2.5), and its q-derivatives
  double Mx_dd;       // d2(Mx)/dtheta2 [kg m]
  double x;           // foot x_i [m]
  bool supporting;
};

// Torque of one joint (hip or knee) of the two legs of a pair at one sample as a function of
// u = v/s = 1/T (docs/MODEL.md#exact-v-the-scaling-law):
//   M(u) = A[leg] + B u^2 + C E(u),  E(u) = sqrt(e0 + e1 u^2 + e2 u^4),   q'(u) = u dq.
// The legs of a pair move alike (3.2) and share the same F and |Phi|; they differ in gravity
// (mirrored frames) and the nu-term of N (4.22), which are speed-free: only A differs.
struct JointCoefficients {
  std::array<double, 2> A;  // [N m] first and second leg of the pair
  double B, C;              // [N m s^2], [m] x [1/mu]
  double dq;                // dq/dtheta [rad]
  int reaction;             // index into SpeedWorkspace::reaction_e, or -1 (swinging: C = 0)
};

// Per-thread scratch memory for max_speed (MuJoCo's mjData): reuse one per thread.
struct SpeedWorkspace {
  // Kinematic pass: one foot law per distinct (x2, gamma) ("law"), sampled at the phases n/N,
  // n = 0..N. Pair k reads law pair_law[k], shifted by N/2 samples if pair_shift[k] (pairs
  // (5,6), (7,8) run the law half a period later; with N odd they get laws of their own).
  std::vector<PairSample> laws;              // [n_laws][N+1]
  std::array<int, kPairs> pair_law{};
  std::array<bool, kPairs> pair_shift{};
  int n_laws = 0;
  int bad_sample = -1, bad_pair = -1;        // where the kinematic pass left the reach

  std::vector<TorqueTerms> law_terms;        // [n_laws][N+1] motion terms (gravity 0) per law sample
  std::vector<JointCoefficients> joints;     // [N+1][4 pairs][2 joints]
  std::vector<std::array<double, 3>> reaction_e;  // [N+1][2] (front, rear pair): e0, e1, e2
  std::vector<double> E0;                    // [N+1][2] sqrt(e0): E at rest
  // For kappa "minmax" (reactions not of the closed form above): per-leg torque terms and
  // per-sample support statics, evaluated at each trial u.
  std::vector<TorqueTerms> terms;            // [N+1][8]
  std::vector<SupportStatics> statics;       // [N+1]
  std::vector<double> D2;                    // [N+1] d2(sum of Mx)/dtheta2 [kg m]
};

// Pair k at sample n of the last kinematic pass: its index into ws.laws, and the sample.
std::size_t pair_slot(const SpeedWorkspace& ws, int samples, int n, int k);
const PairSample& pair_sample(const SpeedWorkspace& ws, int samples, int n, int k);

// V of a model, by model.design.solver.mode.
// What to compute besides V, V_exact, the status and the binding limit.
struct SpeedOptions {
  bool margins = true;  // per-joint margins at V_exact (false: left at zero; sweeps do not store them)
  bool explain = true;  // words for a broken gait condition (false: SpeedResult::condition empty)
};

SpeedResult max_speed(const Model& model, SpeedWorkspace& ws, const SpeedOptions& options = {});
SpeedResult max_speed(const Model& model);

// The two methods directly.
SpeedResult max_speed_exact(const Model& model, SpeedWorkspace& ws, const SpeedOptions& options = {});
SpeedResult max_speed_scan(const Model& model);

// The kinematic pass alone (the floor exact mode is measured against): fills ws, returns false
// if a foot leaves reach. Exposed for benchmarks.
bool kinematic_pass(const Model& model, SpeedWorkspace& ws);

}  // namespace pw
