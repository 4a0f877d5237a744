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
LegMassMoment leg_mass_moment(const LegInertia& leg, const JointTrig& trig);

// d2(Mx)/ds2 along a motion with rates (dq, ddq) in any parameter s, for the reactions' D (4.7).
double leg_mass_moment_x_dd(const LegInertia& leg, const JointTrig& trig, const JointRates& rates);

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
TorqueTerms motion_terms(const LegInertia& leg, const JointTrig& trig, const JointRates& rates);

// dPi/dq1, dPi/dq2 of (2.14) for gravity g_leg in the leg frame [N m].
std::array<double, 2> gravity_torque(const LegMassMoment& mm, const std::array<double, 2>& g_leg);

// M = inertial + gravity + arm_F F + arm_N N for both joints [N m].
std::array<double, 2> drive_torques(const TorqueTerms& terms, double F, double N);

}  // namespace pw
