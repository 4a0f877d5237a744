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

// x_front, x_rear: current foot x of legs 1 and 3 (or 5 and 7) in their leg frames [m];
// sum_Mx: sum over all 8 legs of (m1 + m2) x_Ci [kg m], giving S of (4.7).
SupportStatics support_statics(const Model& model, int plane, double x_front, double x_rear,
                               double sum_Mx);

// kappa1 of (4.10) for a given Q = P sin(delta) + D [N]: 1/4, or the minimiser of max N in [0, 1/2].
double choose_kappa(const Model& model, const SupportStatics& statics, double Q);

// F, N, Phi for all 8 legs at one instant; D = sum over all legs of d2(Mx)/dt2 [N].
std::array<FootReaction, kLegs> support_reactions(const Model& model, const SupportStatics& statics,
                                                  double D);

}  // namespace pw
