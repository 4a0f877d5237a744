#include "core/leg_dynamics.hpp"

namespace pw {

LegMassMoment leg_mass_moment(const LegInertia& L, const JointTrig& t) {
  // (2.5) times (m1 + m2): Mx = k1 s1 + m1 b1 c1 + m2 (a2 sp + b2 cp), k1 = m1 a1 + m2 l1.
  const double k1 = L.m1 * L.a1 + L.m2 * L.l1;
  LegMassMoment m{};
  m.Mx = k1 * t.s1 + L.m1 * L.b1 * t.c1 + L.m2 * (L.a2 * t.sp + L.b2 * t.cp);
  m.My = -k1 * t.c1 + L.m1 * L.b1 * t.s1 - L.m2 * (L.a2 * t.cp - L.b2 * t.sp);
  m.dMx_dq1 = -m.My;                                    // rotation of (Mx, My) by q1
  m.dMy_dq1 = m.Mx;
  m.dMx_dq2 = -L.m2 * (L.a2 * t.cp - L.b2 * t.sp);      // dp/dq2 = -1
  m.dMy_dq2 = -L.m2 * (L.a2 * t.sp + L.b2 * t.cp);
  return m;
}

double leg_mass_moment_x_dd(const LegInertia& L, const JointTrig& t, const JointRates& r) {
  // Mx = R1(q1) + R2(p):  d2Mx = R1' ddq1 + R1'' dq1^2 + R2' ddp + R2'' dp^2.
  const double k1 = L.m1 * L.a1 + L.m2 * L.l1;
  const double R1d = k1 * t.c1 - L.m1 * L.b1 * t.s1;
  const double R1dd = -(k1 * t.s1 + L.m1 * L.b1 * t.c1);
  const double R2d = L.m2 * (L.a2 * t.cp - L.b2 * t.sp);
  const double R2dd = -L.m2 * (L.a2 * t.sp + L.b2 * t.cp);
  const double dp = r.dq1 - r.dq2, ddp = r.ddq1 - r.ddq2;
  return R1d * r.ddq1 + R1dd * r.dq1 * r.dq1 + R2d * ddp + R2dd * dp * dp;
}

TorqueTerms torque_terms(const LegInertia& L, const JointTrig& t, const JointRates& r,
                         const std::array<double, 2>& g_leg) {
  TorqueTerms out = motion_terms(L, t, r);
  out.gravity = gravity_torque(leg_mass_moment(L, t), g_leg);
  return out;
}

TorqueTerms motion_terms(const LegInertia& L, const JointTrig& t, const JointRates& r) {
  // (2.13)-(2.16)
  const double c = L.a2 * t.c2 + L.b2 * t.s2;
  const double cd = -L.a2 * t.s2 + L.b2 * t.c2;  // dc/dq2
  const double J11 = L.I1 + L.I2 + L.m2 * L.l1 * L.l1 + 2.0 * L.m2 * L.l1 * c;
  const double J12 = L.I2 + L.m2 * L.l1 * c;
  TorqueTerms out{};
  out.inertial[0] = J11 * r.ddq1 - J12 * r.ddq2 + L.m2 * L.l1 * cd * (2.0 * r.dq1 * r.dq2 - r.dq2 * r.dq2);
  out.inertial[1] = L.I2 * r.ddq2 - J12 * r.ddq1 - L.m2 * L.l1 * cd * r.dq1 * r.dq1;
  // Pi = -(gx Mx + gy My) (2.14)
  out.gravity = {0.0, 0.0};
  // Generalised forces of the wall's (F, N) on the foot, (2.15), moved to the torque side.
  out.arm_F = {-(L.l1 * t.c1 + L.l2 * t.cp), L.l2 * t.cp};
  out.arm_N = {-(L.l1 * t.s1 + L.l2 * t.sp), L.l2 * t.sp};
  return out;
}

std::array<double, 2> gravity_torque(const LegMassMoment& m, const std::array<double, 2>& g_leg) {
  return {-(g_leg[0] * m.dMx_dq1 + g_leg[1] * m.dMy_dq1), -(g_leg[0] * m.dMx_dq2 + g_leg[1] * m.dMy_dq2)};
}

std::array<double, 2> drive_torques(const TorqueTerms& k, double F, double N) {
  return {k.inertial[0] + k.gravity[0] + k.arm_F[0] * F + k.arm_N[0] * N,
          k.inertial[1] + k.gravity[1] + k.arm_F[1] * F + k.arm_N[1] * N};
}

}  // namespace pw
