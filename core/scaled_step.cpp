// pipewalker/core/scaled_step.cpp — one step at speed v from the exact speed limit's tables.
//
// The kinematic pass (core/kinematic_pass.cpp) samples every foot law in the phase theta = t/T
// and the statics (core/sample_statics.cpp) every sample's support problem, independent of the
// speed. The scaling law (docs/MODEL.md#exact-v-the-scaling-law) with u = v/s = 1/T gives the
// step at any v from them:
//   t = theta T,  q' = u dq/dtheta,  q'' = u^2 d2q/dtheta2,  D = u^2 D2              (4.7)
//   reactions (4.9)-(4.22) at D: support_reactions (core/reactions.hpp), the time-domain step's
//   torques (2.16): inertial u^2 + dPi/dq + arm_F F + arm_N N, the exact pass's form (speed_torque.hpp)
// Each sample is the same physics as the time-domain step (core/step.cpp), by the same per-sample
// functions, only derived in theta and scaled: the two agree to rounding (tests/core/
// scaled_step_test.cpp), and at V the torques are those the speed limit decided on. A step the
// tables cannot give (a foot out of reach: no tables; a value beyond double's range) is the
// time-domain step's, with its reason.
#include <cmath>

#include "core/leg_setup.hpp"
#include "core/reactions.hpp"
#include "core/speed_limit.hpp"
#include "core/speed_stages.hpp"
#include "core/speed_tables.hpp"
#include "core/step.hpp"

namespace pw {
namespace {

// Fills `out` from the tables; false if the kinematic pass fails or a value is not finite (then
// `out` holds nothing of use).
bool from_tables(const Model& mo, double v, SpeedWorkspace& ws, const StepSpans& out) {
  using namespace detail;
  if (!build_tables(mo, ws)) return false;
  SpeedScratch& sc = ws.scratch();
  for (int l = 0; l < sc.n_laws; ++l) {  // (1.5)'s angles, once a law
    LawTable& L = sc.laws[l];
    const int S = int(L.s1.size());
    L.q1.resize(S);
    L.q2.resize(S);
    for (int i = 0; i < S; ++i) angles_of({L.s1[i], L.c1[i], L.s2[i], L.c2[i], L.sp[i], L.cp[i]}, L.q1[i], L.q2[i]);
  }
  const SampleStatics& st = sc.statics;
  const Design& d = mo.design;
  const int N = d.solver.samples;
  const double T = d.s / v, u = v / d.s, u2 = u * u;
  bool finite = std::isfinite(T) && std::isfinite(u2);
  for (int n = 0; n <= N; ++n) {
    out.t[n] = double(n) / double(N) * T;  // as the time-domain step: theta, then theta T
    // (4.9)-(4.22) at D = u^2 D2 for the sample's supporting plane
    const int plane = st.plane[n];
    const std::array<FootReaction, kLegs> reac = support_reactions(mo, support_statics_at(st, n), u2 * st.D2[n]);
    for (int k = 0; k < kPairs; ++k) {
      const LawTable& L = sc.laws[sc.pairs[k].law];
      const int i = law_index(sc, k, n);
      const double q[2] = {L.q1[i], L.q2[i]};
      const double qd[2] = {u * L.dq1[i], u * L.dq2[i]}, qdd[2] = {u2 * L.ddq1[i], u2 * L.ddq2[i]};
      const double fp[2] = {L.x[i], L.y[i]};
      const bool loaded = plane_of_pair(k) == plane;
      for (int l = 0; l < 2; ++l) {
        const int leg = leg_of(k, l);
        const FootReaction& f = reac[leg];  // zero for a swinging leg
        for (int j = 0; j < 2; ++j) {
          const JointAt J = joint_at_law(sc, k, j, i);
          const double M = loaded ? loaded_torque(J.inertial, J.gravity(l), J.arm_F, J.arm_N, u, f.F, f.N)
                                  : swing_torque(J.inertial, J.gravity(l), u);  // (2.16)
          const std::size_t idx = StepTrajectory::at(n, leg, j);
          out.q[idx] = q[j];
          out.qdot[idx] = qd[j];
          out.qddot[idx] = qdd[j];
          out.torque[idx] = M;
          out.foot[idx] = fp[j];
          finite = finite && std::isfinite(qd[j]) && std::isfinite(qdd[j]) && std::isfinite(M);
        }
        const std::size_t r = (std::size_t(n) * kLegs + std::size_t(leg)) * 3;
        out.reaction[r] = f.F;
        out.reaction[r + 1] = f.N;
        out.reaction[r + 2] = f.Phi;
        out.supporting[std::size_t(n) * kLegs + std::size_t(leg)] = loaded ? 1 : 0;
        finite = finite && std::isfinite(f.F) && std::isfinite(f.N) && std::isfinite(f.Phi);
      }
    }
  }
  return finite;
}

}  // namespace

bool scaled_step(const Model& mo, double v, const StepSpans& out, SpeedWorkspace& ws, std::string* problem) {
  check_step_spans(mo, out);
  if (v > 0.0 && from_tables(mo, v, ws, out)) return true;
  return simulate_step(mo, v, out, problem);  // the time-domain step says where and why it breaks
}

StepTrajectory scaled_step(const Model& mo, double v, SpeedWorkspace& ws) {
  StepTrajectory st = empty_step(mo, v);
  st.ok = scaled_step(mo, v, spans_of(st), ws, &st.problem);
  return st;
}

}  // namespace pw
