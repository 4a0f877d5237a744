// pipewalker/core/leg_dynamics.hpp — the Lagrange equations (2.13)-(2.16) of one leg.
//
// Solved for the drive torques M1 (hip) and M2 (knee) given the leg's motion, gravity in the
// leg frame and the wall's force (F, N) on the foot along (x_i, y_i):
//   M1 = J11 q1'' - J12 q2'' + m2 l1 c' (2 q1' q2' - q2'^2) + dPi/dq1
//        - F (l1 cos q1 + l2 cos p) - N (l1 sin q1 + l2 sin p)
//   M2 = I2 q2'' - J12 q1'' - m2 l1 c' q1'^2 + dPi/dq2 + F l2 cos p + N l2 sin p
// with c = a2 cos q2 + b2 sin q2, c' = dc/dq2, J11 = I1 + I2 + m2 l1^2 + 2 m2 l1 c,
// J12 = I2 + m2 l1 c, and Pi = -(g_leg . (Mx, My)) the potential (2.14) with (Mx, My) the leg's
// centre of mass times (m1 + m2), (2.5).
// The per-sample formulas are inline here, the one place they are written: the time-domain step
// and the exact speed limit's vectorised passes (core/kinematic_pass.cpp) both call them.
#pragma once

#include <array>

#include "core/kinematics.hpp"

namespace pw {

// Mass properties of one leg [m, kg, kg m^2].
struct LegInertia {
  double l1, l2;
  double a1, b1, a2, b2;
  double m1, m2;
  double I1, I2;
};

// (2.5): (m1 + m2) times the leg's centre of mass in the leg frame, and its derivatives.
struct LegMassMoment {
  double Mx, My;            // [kg m]
  double dMx_dq1, dMx_dq2;  // [kg m / rad]
  double dMy_dq1, dMy_dq2;
};
inline LegMassMoment leg_mass_moment(const LegInertia& L, const JointTrig& t) {
  // (2.5) times (m1 + m2): Mx = k1 s1 + m1 b1 c1 + m2 (a2 sp + b2 cp), k1 = m1 a1 + m2 l1.
  const double k1 = L.m1 * L.a1 + L.m2 * L.l1;
  LegMassMoment m;
  m.Mx = k1 * t.s1 + L.m1 * L.b1 * t.c1 + L.m2 * (L.a2 * t.sp + L.b2 * t.cp);
  m.My = -k1 * t.c1 + L.m1 * L.b1 * t.s1 - L.m2 * (L.a2 * t.cp - L.b2 * t.sp);
  m.dMx_dq1 = -m.My;  // rotation of (Mx, My) by q1
  m.dMy_dq1 = m.Mx;
  m.dMx_dq2 = -L.m2 * (L.a2 * t.cp - L.b2 * t.sp);  // dp/dq2 = -1
  m.dMy_dq2 = -L.m2 * (L.a2 * t.sp + L.b2 * t.cp);
  return m;
}

// d2(Mx)/ds2 along a motion with rates (dq, ddq) in any parameter s, for the reactions' D (4.7).
inline double leg_mass_moment_x_dd(const LegInertia& L, const JointTrig& t, const JointRates& r) {
  // Mx = R1(q1) + R2(p):  d2Mx = R1' ddq1 + R1'' dq1^2 + R2' ddp + R2'' dp^2.
  const double k1 = L.m1 * L.a1 + L.m2 * L.l1;
  const double R1d = k1 * t.c1 - L.m1 * L.b1 * t.s1;
  const double R1dd = -(k1 * t.s1 + L.m1 * L.b1 * t.c1);
  const double R2d = L.m2 * (L.a2 * t.cp - L.b2 * t.sp);
  const double R2dd = -L.m2 * (L.a2 * t.sp + L.b2 * t.cp);
  const double dp = r.dq1 - r.dq2, ddp = r.ddq1 - r.ddq2;
  return R1d * r.ddq1 + R1dd * r.dq1 * r.dq1 + R2d * ddp + R2dd * dp * dp;
}

// The pieces of (2.16), so that callers can scale the inertial part with speed
// (docs/MODEL.md#exact-v-the-scaling-law).
struct TorqueTerms {
  std::array<double, 2> inertial;  // J q'' + Coriolis terms, for rates as given [N m]
  std::array<double, 2> gravity;   // dPi/dq [N m]
  std::array<double, 2> arm_F;     // torque per unit F: -(l1 c1 + l2 cp), +l2 cp  [m]
  std::array<double, 2> arm_N;     // torque per unit N: -(l1 s1 + l2 sp), +l2 sp  [m]
};
// g_leg: gravity (x_i, y_i) in the leg frame [m/s^2]. Rates in time give torques in N m; rates in
// phase give the inertial coefficient of (1/T)^2.
TorqueTerms torque_terms(const LegInertia& leg, const JointTrig& trig, const JointRates& rates,
                         const std::array<double, 2>& g_leg);

// The same without gravity (gravity = 0), for callers that add gravity_torque themselves.
inline TorqueTerms motion_terms(const LegInertia& L, const JointTrig& t, const JointRates& r) {
  // (2.13)-(2.16)
  const double c = L.a2 * t.c2 + L.b2 * t.s2;
  const double cd = -L.a2 * t.s2 + L.b2 * t.c2;  // dc/dq2
  const double J11 = L.I1 + L.I2 + L.m2 * L.l1 * L.l1 + 2.0 * L.m2 * L.l1 * c;
  const double J12 = L.I2 + L.m2 * L.l1 * c;
  TorqueTerms out;
  out.inertial[0] = J11 * r.ddq1 - J12 * r.ddq2 + L.m2 * L.l1 * cd * (2.0 * r.dq1 * r.dq2 - r.dq2 * r.dq2);
  out.inertial[1] = L.I2 * r.ddq2 - J12 * r.ddq1 - L.m2 * L.l1 * cd * r.dq1 * r.dq1;
  // Pi = -(gx Mx + gy My) (2.14): added by gravity_torque.
  out.gravity = {0.0, 0.0};
  // Generalised forces of the wall's (F, N) on the foot, (2.15), moved to the torque side.
  out.arm_F = {-(L.l1 * t.c1 + L.l2 * t.cp), L.l2 * t.cp};
  out.arm_N = {-(L.l1 * t.s1 + L.l2 * t.sp), L.l2 * t.sp};
  return out;
}

// dPi/dq of (2.14) for one joint: Pi = -(gx Mx + gy My), gravity (gx, gy) in the leg frame
// [m/s^2], (dMx/dq, dMy/dq) of (2.5) [kg m / rad]; in N m.
inline double gravity_torque(double gx, double gy, double dMx_dq, double dMy_dq) { return -(gx * dMx_dq + gy * dMy_dq); }
// dPi/dq1, dPi/dq2 for gravity g_leg in the leg frame [N m].
inline std::array<double, 2> gravity_torque(const LegMassMoment& m, const std::array<double, 2>& g_leg) {
  return {gravity_torque(g_leg[0], g_leg[1], m.dMx_dq1, m.dMy_dq1), gravity_torque(g_leg[0], g_leg[1], m.dMx_dq2, m.dMy_dq2)};
}

// (2.16): M = inertial + gravity + arm_F F + arm_N N for one joint [N m].
inline double drive_torque(double inertial, double gravity, double arm_F, double arm_N, double F, double N) {
  return inertial + gravity + arm_F * F + arm_N * N;
}
// ... for both joints.
inline std::array<double, 2> drive_torques(const TorqueTerms& k, double F, double N) {
  return {drive_torque(k.inertial[0], k.gravity[0], k.arm_F[0], k.arm_N[0], F, N),
          drive_torque(k.inertial[1], k.gravity[1], k.arm_F[1], k.arm_N[1], F, N)};
}

}  // namespace pw
