// pipewalker/core/reactions.hpp — support reactions of section 4, (4.1)-(4.22).
//
// The four supporting legs of one plane (legs 1-4 on [0, T/2), legs 5-8 on [T/2, T) with
// alpha replaced by alpha - pi/2) share the load:
//   Phi (4.9): across the leg plane, from the minimum of the joints' bending energy (4.8);
//   F  (4.10): along the pipe, F1 = F2 = kappa1 Q, F3 = F4 = (1/2 - kappa1) Q, Q = P sin(delta) + D;
//   nu (4.13) and N (4.22): the normal forces that minimise the largest one.
// Phi and nu do not depend on the speed; Q does, through D (4.7). Swinging legs carry nothing.
#pragma once

#include <array>
#include <cmath>

#include "core/model.hpp"

namespace pw {

// Wall force on foot i in its leg frame [N]: along x_i, y_i (normal), z_i.
struct FootReaction {
  double F = 0.0, N = 0.0, Phi = 0.0;
};

// The speed-independent part of one sample's support problem.
struct SupportStatics {
  int plane;                       // 0: legs 1-4 support, 1: legs 5-8
  std::array<double, 4> Phi;       // (4.9) for the plane's legs in order (1,2,3,4) or (5,6,7,8) [N]
  std::array<double, 4> N_offset;  // the nu-term of (4.22) [N]
  std::array<double, 2> nu;        // (4.13): nu1, nu2
};

// The constants of one supporting plane's statics (4.7)-(4.13).
struct PlaneConstants {
  double g, mass_term;       // gravity [m/s^2]; 4 (m1 + m2) (a + b) of (4.7) [kg m]
  double a, b, P, cos_delta;  // hips [m], weight [N], cos(delta)
  double sin_alpha, cos_alpha;  // the plane's inclination (alpha, or alpha - pi/2 for legs 5-8)
};
inline PlaneConstants plane_constants(const Model& mo, int plane) {
  const Design& d = mo.design;
  return {d.g, 4.0 * (d.m1 + d.m2) * (d.a + d.b), d.a, d.b, mo.P, mo.cos_delta, mo.sin_alpha_plane[plane],
          mo.cos_alpha_plane[plane]};
}

// The sum over all 8 legs of a per-leg quantity, both legs of a pair alike (3.2): sum_Mx of (4.7)
// and D = d2(sum_Mx)/dt2.
inline double sum_over_legs(double pair0, double pair1, double pair2, double pair3) {
  return 2.0 * pair0 + 2.0 * pair1 + 2.0 * pair2 + 2.0 * pair3;
}

// (4.7), (4.9), (4.13) and the nu-term of (4.22) for one sample: the one place they are written
// (support_statics and the exact speed limit's vectorised statics call it). x_front, x_rear:
// current foot x of legs 1 and 3 (or 5 and 7) in their leg frames [m]; sum_Mx: sum over all 8 legs
// of (m1 + m2) x_Ci [kg m], giving S of (4.7).
inline SupportStatics support_statics(const PlaneConstants& c, int plane, double x_front, double x_rear,
                                      double sum_Mx) {
  const double a = c.a, b = c.b, P = c.P, cd = c.cos_delta;
  const double S = c.g * (sum_Mx + c.mass_term);  // (4.7)
  const double num_r = S - P * (x_rear + b), num_f = S - P * (x_front + a);
  const double gap = x_front - x_rear + a - b, rgap = x_rear - x_front + b - a;
  SupportStatics st;
  st.plane = plane;
  // (4.9)
  const double phi1 = num_r * cd * c.sin_alpha / (2.0 * rgap);
  const double phi3 = num_f * cd * c.sin_alpha / (2.0 * gap);
  st.Phi = {phi1, -phi1, phi3, -phi3};
  // (4.13)
  st.nu = {num_r / (P * gap), num_f / (P * rgap)};
  // The nu-term of (4.22): |X|/2 (1 + (-1)^(i-1) sign X), X = nu P cos(delta) cos(alpha): max(X, 0)
  // for legs 1, 3 (5, 7), max(-X, 0) for legs 2, 4 (6, 8).
  const double X1 = st.nu[0] * P * cd * c.cos_alpha, X3 = st.nu[1] * P * cd * c.cos_alpha;
  const double n1 = X1 > 0.0 ? X1 : 0.0, n2 = -X1 > 0.0 ? -X1 : 0.0, n3 = X3 > 0.0 ? X3 : 0.0, n4 = -X3 > 0.0 ? -X3 : 0.0;
  st.N_offset = {n1, n2, n3, n4};
  return st;
}
SupportStatics support_statics(const Model& model, int plane, double x_front, double x_rear,
                               double sum_Mx);

// (4.22): N = sqrt(Phi^2 + F^2) / mu + the nu-term [N].
inline double normal_force(double Phi, double F, double mu, double nu_term) {
  return std::sqrt(Phi * Phi + F * F) / mu + nu_term;
}
// F (4.10), (4.12), Phi (4.9) and N (4.22) of the plane's leg j (0..3, order (1,2,3,4)) for kappa1 = k1
// and Q = P sin(delta) + D (4.1).
inline FootReaction support_reaction(const SupportStatics& st, int j, double k1, double Q, double mu) {
  FootReaction f;
  f.F = (j < 2 ? k1 : 0.5 - k1) * Q;
  f.Phi = st.Phi[j];
  f.N = normal_force(f.Phi, f.F, mu, st.N_offset[j]);
  return f;
}

// kappa1 of (4.10) for a given Q = P sin(delta) + D [N]: 1/4, or the minimiser of max N in [0, 1/2].
double choose_kappa(const Model& model, const SupportStatics& statics, double Q);

// F, N, Phi for all 8 legs at one instant; D = sum over all legs of d2(Mx)/dt2 [N].
std::array<FootReaction, kLegs> support_reactions(const Model& model, const SupportStatics& statics,
                                                  double D);

}  // namespace pw
