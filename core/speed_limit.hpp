// pipewalker/core/speed_limit.hpp — V(design): the largest admissible speed, and what limits it.
//
// A speed v* is admissible if every v in [0, v*] meets the drive envelope (5.5)-(5.6) at every
// sample of the step (section 5). Two methods:
//  - Exact (default): one kinematic pass in the phase theta = t/T gives, for every sample, leg
//    and joint, the torque as a function of u = v/s (MODEL.md section 5):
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

// One leg pair at one sample of the kinematic pass, derivatives in the phase theta = t/T.
struct PairSample {
  JointTrig trig;
  JointRates rates;  // dq/dtheta, d2q/dtheta2
  double x;          // foot x_i [m]
  double Mx, Mx_dd;  // (m1 + m2) x_C [kg m] and its d2/dtheta2
  bool supporting;
};

// Torque of one joint at one sample as a function of u = v/s = 1/T (MODEL.md section 5):
//   M(u) = A + B u^2 + C sqrt(e0 + e1 u^2 + e2 u^4),   q'(u) = u dq.
struct JointCoefficients {
  double A, B, C;    // [N m], [N m s^2], [1]
  double dq;         // dq/dtheta [rad]
  int reaction;      // index into SpeedWorkspace::reaction_e, or -1 (swinging: C = 0)
};

// Per-thread scratch memory for max_speed (MuJoCo's mjData): reuse one per thread.
struct SpeedWorkspace {
  std::vector<PairSample> pairs;             // [samples+1][4]
  std::vector<JointCoefficients> joints;     // [samples+1][8][2]
  std::vector<std::array<double, 3>> reaction_e;  // [samples+1][2] (front, rear pair): e0, e1, e2
  // For kappa "minmax" (reactions not of the closed form above): per-joint torque terms and
  // per-sample support statics, evaluated at each trial u.
  std::vector<TorqueTerms> terms;            // [samples+1][8]
  std::vector<SupportStatics> statics;       // [samples+1]
  std::vector<double> D2;                    // [samples+1] d2(sum Mx)/dtheta2 [kg m]
  int bad_sample = -1, bad_pair = -1;        // where the kinematic pass left the reach
};

// V of a model, by model.design.solver.mode.
SpeedResult max_speed(const Model& model, SpeedWorkspace& ws);
SpeedResult max_speed(const Model& model);

// The two methods directly.
SpeedResult max_speed_exact(const Model& model, SpeedWorkspace& ws);
SpeedResult max_speed_scan(const Model& model);

// The kinematic pass alone (the floor exact mode is measured against): fills ws, returns false
// if a foot leaves reach. Exposed for benchmarks.
bool kinematic_pass(const Model& model, SpeedWorkspace& ws);

}  // namespace pw
