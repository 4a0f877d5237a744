// pipewalker/core/kinematic_pass.cpp — the exact speed limit's first stage: every foot law of a
// design sampled in the phase theta = t/T (docs/MODEL.md#exact-v-the-scaling-law), one table per
// distinct (x2, gamma).
//
//   foot law (3.6), (3.10), (3.11) -> (1.5) -> rates through the Jacobian of (1.4) -> (2.5)
//   and, after the reach check, the motion terms of (2.16)
//
// Each step is a loop over samples calling the per-sample functions of core/gait.hpp,
// kinematics.hpp and leg_dynamics.hpp, the ones the time-domain step calls: the physics is
// written there once. The loops without trig vectorise (core/simd.hpp).
#include <cmath>

#include "core/gait.hpp"
#include "core/leg_setup.hpp"
#include "core/simd.hpp"
#include "core/speed_limit.hpp"
#include "core/speed_stages.hpp"
#include "core/speed_tables.hpp"

namespace pw::detail {
namespace {

// (1.6) holds at a sample and its numbers are numbers (a NaN foot is out of reach too).
inline bool in_reach(const ReachedTrig& ik) { return ik.reached & (ik.r2 == ik.r2) & (ik.A2 == ik.A2); }

// The foot law at the leg's phase of every sample n / N (one leg_phase per sample).
void sample_foot_law(const Model& mo, int N, LawTable& L) {
  const int S = N + 1;
  for (Array* a : {&L.x, &L.dx, &L.ddx, &L.y, &L.dy, &L.ddy}) a->resize(S);
  L.supporting.resize(S);
  const FootLaw law = foot_law_of(mo, L.x2);
  for (int n = 0; n < S; ++n) {
    const FootState f = foot_law(law, leg_phase(L.pair, double(n) / double(N)));
    L.x[n] = f.x;
    L.dx[n] = f.dx;
    L.ddx[n] = f.ddx;
    L.y[n] = f.y;
    L.dy[n] = f.dy;
    L.ddy[n] = f.ddy;
    L.supporting[n] = f.supporting;
  }
}

struct FootIn {
  const double *x, *y, *dx, *dy, *ddx, *ddy;
};
struct LegOut {
  double *s1, *c1, *s2, *c2, *sp, *cp;      // (1.5)
  double *dq1, *dq2, *ddq1, *ddq2;          // rates in theta
  double *Mx, *dMx1, *dMx2, *dMy1, *dMy2, *Mx_dd;  // (2.5)
};
// (1.5), the rates and (2.5) per sample; returns how many samples are out of reach (1.6) or
// not a number (their values are meaningless).
PW_SIMD_CLONES double leg_samples(const LegLengths& len, const LegInertia& inertia, double g, const FootIn& in, int S,
                                  const LegOut& out) {
  const double *__restrict x = in.x, *__restrict y = in.y, *__restrict dx = in.dx, *__restrict dy = in.dy;
  const double *__restrict ddx = in.ddx, *__restrict ddy = in.ddy;
  double *__restrict s1 = out.s1, *__restrict c1 = out.c1, *__restrict s2 = out.s2, *__restrict c2 = out.c2;
  double *__restrict sp = out.sp, *__restrict cp = out.cp;
  double *__restrict dq1 = out.dq1, *__restrict dq2 = out.dq2, *__restrict ddq1 = out.ddq1, *__restrict ddq2 = out.ddq2;
  double *__restrict Mx = out.Mx, *__restrict dMx1 = out.dMx1, *__restrict dMx2 = out.dMx2;
  double *__restrict dMy1 = out.dMy1, *__restrict dMy2 = out.dMy2, *__restrict Mx_dd = out.Mx_dd;
  const LegLengths leg = len;
  const LegInertia I = inertia;
  double bad = 0.0;
  PW_IVDEP
  for (int i = 0; i < S; ++i) {
    const ReachedTrig ik = inverse_kinematics_trig(leg, x[i], y[i], g);
    bad += in_reach(ik) ? 0.0 : 1.0;
    const JointTrig& t = ik.trig;
    const JointRates r = joint_rates(leg, t, dx[i], dy[i], ddx[i], ddy[i]);
    const LegMassMoment m = leg_mass_moment(I, t);
    s1[i] = t.s1;
    c1[i] = t.c1;
    s2[i] = t.s2;
    c2[i] = t.c2;
    sp[i] = t.sp;
    cp[i] = t.cp;
    dq1[i] = r.dq1;
    dq2[i] = r.dq2;
    ddq1[i] = r.ddq1;
    ddq2[i] = r.ddq2;
    Mx[i] = m.Mx;
    dMx1[i] = m.dMx_dq1;
    dMx2[i] = m.dMx_dq2;
    dMy1[i] = m.dMy_dq1;
    dMy2[i] = m.dMy_dq2;
    Mx_dd[i] = leg_mass_moment_x_dd(I, t, r);
  }
  return bad;
}

}  // namespace

int compute_law(const Model& mo, int N, LawTable& L) {
  const int S = N + 1;
  sample_foot_law(mo, N, L);
  for (Array* a : {&L.s1, &L.c1, &L.s2, &L.c2, &L.sp, &L.cp, &L.dq1, &L.dq2, &L.ddq1, &L.ddq2, &L.Mx, &L.dMx1,
                   &L.dMx2, &L.dMy1, &L.dMy2, &L.Mx_dd})
    a->resize(S);
  const LegLengths len = leg_lengths(mo);
  const double g = L.gamma >= 0 ? 1.0 : -1.0;
  const double bad = leg_samples(len, leg_inertia(mo),
                                 g, {L.x.data(), L.y.data(), L.dx.data(), L.dy.data(), L.ddx.data(), L.ddy.data()}, S,
                                 {L.s1.data(), L.c1.data(), L.s2.data(), L.c2.data(), L.sp.data(), L.cp.data(),
                                  L.dq1.data(), L.dq2.data(), L.ddq1.data(), L.ddq2.data(), L.Mx.data(), L.dMx1.data(),
                                  L.dMx2.data(), L.dMy1.data(), L.dMy2.data(), L.Mx_dd.data()});
  if (bad > 0.0)  // the first sample out of reach
    for (int n = 0; n < S; ++n) {
      const ReachedTrig ik = inverse_kinematics_trig(len, L.x[n], L.y[n], g);
      if (!in_reach(ik)) return n;
    }
  return -1;
}

namespace {

struct MotionIn {
  const double *s1, *c1, *s2, *c2, *sp, *cp, *dq1, *dq2, *ddq1, *ddq2;
};
struct MotionOut {
  double *inertial0, *inertial1, *arm_F0, *arm_F1, *arm_N0, *arm_N1;
};
// (2.16) per sample, gravity apart (motion_terms).
PW_SIMD_CLONES void motion_samples(const LegInertia& inertia, const MotionIn& in, int S, const MotionOut& out) {
  const double *__restrict s1 = in.s1, *__restrict c1 = in.c1, *__restrict s2 = in.s2, *__restrict c2 = in.c2;
  const double *__restrict sp = in.sp, *__restrict cp = in.cp, *__restrict dq1 = in.dq1, *__restrict dq2 = in.dq2;
  const double *__restrict ddq1 = in.ddq1, *__restrict ddq2 = in.ddq2;
  double *__restrict in0 = out.inertial0, *__restrict in1 = out.inertial1, *__restrict aF0 = out.arm_F0;
  double *__restrict aF1 = out.arm_F1, *__restrict aN0 = out.arm_N0, *__restrict aN1 = out.arm_N1;
  const LegInertia I = inertia;
  PW_IVDEP
  for (int i = 0; i < S; ++i) {
    const TorqueTerms k = motion_terms(I, {s1[i], c1[i], s2[i], c2[i], sp[i], cp[i]}, {dq1[i], dq2[i], ddq1[i], ddq2[i]});
    in0[i] = k.inertial[0];
    in1[i] = k.inertial[1];
    aF0[i] = k.arm_F[0];
    aF1[i] = k.arm_F[1];
    aN0[i] = k.arm_N[0];
    aN1[i] = k.arm_N[1];
  }
}

}  // namespace

void compute_motion_terms(const Model& mo, LawTable& L) {
  const int S = int(L.s1.size());
  for (int j = 0; j < 2; ++j) {
    L.inertial[j].resize(S);
    L.arm_F[j].resize(S);
    L.arm_N[j].resize(S);
  }
  motion_samples(leg_inertia(mo),
                 {L.s1.data(), L.c1.data(), L.s2.data(), L.c2.data(), L.sp.data(), L.cp.data(), L.dq1.data(),
                  L.dq2.data(), L.ddq1.data(), L.ddq2.data()},
                 S,
                 {L.inertial[0].data(), L.inertial[1].data(), L.arm_F[0].data(), L.arm_F[1].data(), L.arm_N[0].data(),
                  L.arm_N[1].data()});
}

}  // namespace pw::detail

namespace pw {

bool kinematic_pass(const Model& mo, SpeedWorkspace& ws) {
  const Design& d = mo.design;
  detail::SpeedScratch& sc = ws.scratch();
  const int N = d.solver.samples;
  sc.samples = N;
  // Distinct foot laws: pairs with the same x2 and gamma share one; pairs (5,6), (7,8) read it
  // half a period later when N is even (the phases n/N + 1/2 are then samples too).
  sc.n_laws = 0;
  for (int k = 0; k < kPairs; ++k) {
    const bool shifted = k >= 2 && N % 2 == 0;
    int found = -1;
    for (int l = 0; l < sc.n_laws; ++l)
      if (sc.laws[l].x2 == d.x2[k] && sc.laws[l].gamma == d.gamma[k] && (sc.laws[l].pair >= 2) == (k >= 2 && !shifted))
        found = l;
    if (found < 0) {
      found = sc.n_laws++;
      sc.laws[found].x2 = d.x2[k];
      sc.laws[found].gamma = d.gamma[k];
      sc.laws[found].pair = shifted ? 0 : k;
    }
    sc.pairs[k] = {found, shifted};
  }
  sc.bad_sample = sc.bad_pair = -1;
  bool bad[kPairs] = {};  // per law: some sample out of reach
  bool any = false;
  for (int l = 0; l < sc.n_laws; ++l) {
    bad[l] = detail::compute_law(mo, N, sc.laws[l]) >= 0;
    any = any || bad[l];
  }
  if (!any) return true;
  // The first sample of the step, and the first pair there, whose foot is out of reach (a
  // shifted pair reads its law half a period later).
  const LegLengths len = leg_lengths(mo);
  for (int n = 0; n <= N; ++n)
    for (int k = 0; k < kPairs; ++k) {
      const detail::LawTable& L = sc.laws[sc.pairs[k].law];
      if (!bad[sc.pairs[k].law]) continue;
      const int i = detail::law_index(sc, k, n);
      const ReachedTrig ik = inverse_kinematics_trig(len, L.x[i], L.y[i], L.gamma >= 0 ? 1.0 : -1.0);
      if (!detail::in_reach(ik)) {
        sc.bad_sample = n;
        sc.bad_pair = k;
        return false;
      }
    }
  return false;
}

}  // namespace pw
