// pipewalker/core/speed_margins.cpp — every joint's margins at a speed u = v/s: the smallest
// slack of (5.5) and of (5.6) over the samples of the step, per leg and joint.
//
// One loop per (pair, joint) column and segment evaluates both legs' torque by the rule's form
// (core/speed_torque.hpp) and the envelope's slacks (speed_slack, torque_slack of
// core/drive_limits.hpp), sample by sample; the smallest over samples is then taken in sample order.
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/simd.hpp"
#include "core/speed_stages.hpp"

namespace pw::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// kRule: 0 a swinging pair, 1 a loaded pair under kappa 1/4 (M = A + B u^2 + C E(u)), 2 a
// loaded pair under minmax (reactions given).
struct MarginIn {
  const double *off0, *off1;  // kappa 1/4: nu-terms of the two legs' places; minmax: their F
  const double *N0, *N1;      // minmax: their N
  const double *phi, *D2;     // kappa 1/4: the side's Phi, and D2
};
struct MarginConstants {
  double u, Q0, f0, mu;  // u; P sin(delta); Q0/4 (kappa 1/4); mu
  DriveLimits drive;
};
struct MarginOut {
  double *speed, *torque0, *torque1;
};
// Returns the number of samples where E's operands reach 1e150 (kappa 1/4): there hyp() scales
// them, and the caller recomputes the column on the scalar path.
template <int kRule>
PW_SIMD_CLONES double margin_column(const ScreenColumn& c, const MarginIn& in, const MarginConstants& k, int len,
                                    const MarginOut& out) {
  const double *__restrict dq = c.dq, *__restrict dMx = c.dMx, *__restrict dMy = c.dMy;
  const double *__restrict inertial = c.inertial, *__restrict arm_F = c.arm_F, *__restrict arm_N = c.arm_N;
  const double *__restrict off0 = in.off0, *__restrict off1 = in.off1, *__restrict N0 = in.N0, *__restrict N1 = in.N1;
  const double *__restrict phi = in.phi, *__restrict D2 = in.D2;
  double *__restrict speed = out.speed, *__restrict torque0 = out.torque0, *__restrict torque1 = out.torque1;
  const double gx = c.gx, gy = c.gy, u = k.u, Q0 = k.Q0, f0 = k.f0, mu = k.mu;
  const DriveLimits dl = k.drive;
  double big = 0.0;
  PW_IVDEP
  for (int i = 0; i < len; ++i) {
    const double g0 = gravity_torque(gx, gy, dMx[i], dMy[i]), g1 = gravity_torque(gx, -gy, dMx[i], dMy[i]);
    double M0, M1;
    if constexpr (kRule == 1) {
      const QuarterCoefficients c0 = quarter_coefficients(g0, inertial[i], arm_F[i], arm_N[i], true, off0[i], Q0, D2[i], mu);
      const QuarterCoefficients c1 = quarter_coefficients(g1, inertial[i], arm_F[i], arm_N[i], true, off1[i], Q0, D2[i], mu);
      // E(u) = hyp(Phi, f0 + f1 u^2), f1 = D2/4, directly below 1e150 (Reaction::at)
      const double a = std::abs(phi[i]), b = std::abs(f0 + (kQuarter * D2[i]) * (u * u));
      big += (a < b ? b : a) < 1e150 ? 0.0 : 1.0;
      const double E = hyp_direct(a, b);
      M0 = quarter_torque(c0, u, E);
      M1 = quarter_torque(c1, u, E);
    } else if constexpr (kRule == 2) {
      M0 = loaded_torque(inertial[i], g0, arm_F[i], arm_N[i], u, off0[i], N0[i]);
      M1 = loaded_torque(inertial[i], g1, arm_F[i], arm_N[i], u, off1[i], N1[i]);
    } else {
      M0 = swing_torque(inertial[i], g0, u);
      M1 = swing_torque(inertial[i], g1, u);
    }
    const double qd = u * dq[i];
    speed[i] = speed_slack(dl, qd);
    torque0[i] = torque_slack(dl, qd, M0);
    torque1[i] = torque_slack(dl, qd, M1);
  }
  return big;
}

}  // namespace

void fill_margins(const Model& mo, SpeedScratch& sc, double u, SpeedResult& r) {
  const bool quarter = mo.design.solver.kappa == KappaRule::Quarter;
  const SampleStatics& st = sc.statics;
  const int S = sc.samples + 1;
  for (auto& a : r.speed_margin) a = {kInf, kInf};
  for (auto& a : r.torque_margin) a = {kInf, kInf};
  // minmax: the reactions at u, per sample and support place.
  Array* F = &sc.tmp[1];   // [4]
  Array* Nf = &sc.tmp[5];  // [4]
  if (!quarter) {
    for (int p = 0; p < 4; ++p) {
      F[p].resize(S);
      Nf[p].resize(S);
    }
    for (int n = 0; n < S; ++n) {
      const PlaceForces f = minmax_forces(mo, st, n, u);
      for (int p = 0; p < 4; ++p) {
        F[p][n] = f.F[p];
        Nf[p][n] = f.N[p];
      }
    }
  }
  Array& speed = sc.tmp[9];
  Array& t0 = sc.tmp[10];
  Array& t1 = sc.tmp[11];
  speed.resize(S);
  t0.resize(S);
  t1.resize(S);
  for (const Segment& sg : sc.segments) {
    const int a = sg.start, len = sg.len;
    for_each_column(mo, sc, sg, 0.0, [&](int k, int j, const ScreenColumn& col, bool loaded) {
      const DriveLimits& dl = drive_of(mo, j);
      const MarginConstants kc{u, mo.P * mo.sin_delta, kQuarter * mo.P * mo.sin_delta, mo.design.mu, dl};
      const int p0 = support_place(k, 0), p1 = support_place(k, 1), side = int(side_of_pair(k));
      const MarginOut out{speed.data() + a, t0.data() + a, t1.data() + a};
      if (!loaded) {
        margin_column<0>(col, {}, kc, len, out);
      } else if (quarter) {
        const double big = margin_column<1>(col, {st.N_offset[p0].data() + a, st.N_offset[p1].data() + a, nullptr,
                                                  nullptr, st.Phi[2 * side].data() + a, st.D2.data() + a},
                                            kc, len, out);
        if (big > 0.0)  // the scalar path (hyp() scales what would overflow)
          for (int n = a; n < a + len; ++n) {
            const JointAt J = joint_at_law(sc, k, j, n + sg.offset[k]);
            const EnvelopeSlack s0 = envelope_slack(dl, u * J.dq, torque_quarter(mo, sc, n, k, 0, J, u));
            const EnvelopeSlack s1 = envelope_slack(dl, u * J.dq, torque_quarter(mo, sc, n, k, 1, J, u));
            speed[n] = s0.speed;
            t0[n] = s0.torque;
            t1[n] = s1.torque;
          }
      } else {
        margin_column<2>(col, {F[p0].data() + a, F[p1].data() + a, Nf[p0].data() + a, Nf[p1].data() + a, nullptr, nullptr},
                         kc, len, out);
      }
      // The smallest over samples, in sample order.
      for (int l = 0; l < 2; ++l) {
        const int i = leg_of(k, l);
        const double* t = (l == 0 ? t0 : t1).data() + a;
        for (int n = 0; n < len; ++n) {
          r.speed_margin[i][j] = std::min(r.speed_margin[i][j], speed[a + n]);
          r.torque_margin[i][j] = std::min(r.torque_margin[i][j], t[n]);
        }
      }
    });
  }
}

}  // namespace pw::detail
