// pipewalker/core/envelope_roots.hpp — the drive envelope (5.6) along u = v/s at one sample, and
// the first speed at which a torque leaves it (private to the core; the exact speed limit's roots).
//
// With kappa 1/4 a leg's torque is M(u) = A + B u^2 + C E(u), E(u) = sqrt(phi^2 + (f0 + f1 u^2)^2)
// (core/speed_torque.hpp), and each piece b0 - b1 u of the envelope (envelope_pieces,
// core/drive_limits.hpp) turns into a condition g(u) = c0 + c1 u + c2 u^2 + gamma E(u) >= 0.
// first_violation finds its first sign change on (0, U]: the candidates are the real roots of g,
// a quadratic, or of the quartic (c0 + c1 u + c2 u^2)^2 - gamma^2 E^2 (core/polynomial.hpp), and
// g itself decides between them. violation_bound and entry_bound give closed-form lower bounds
// on that first violation from a growth bound |M(u) - M(0)| <= K u^2, for pruning.
#pragma once

#include "core/drive_limits.hpp"
#include "core/speed_torque.hpp"

namespace pw::detail {

// One envelope condition g(u) = c0 + c1 u + c2 u^2 + gamma E(u) >= 0 (E absent: gamma = 0).
struct Condition {
  double c0, c1, c2, gamma;
  Reaction e;
  LimitCondition kind;

  double operator()(double u) const {
    double g = c0 + u * (c1 + c2 * u);
    if (gamma != 0.0) g += gamma * e.at(u);
    return g;
  }
};

// Cheap certificate that g > 0 on [0, U]: min of the polynomial part plus min of gamma E.
bool certainly_positive(const Condition& g, double U);

// First u in (0, U] at which g turns negative, or +inf. Requires g(0) >= 0.
double first_violation(const Condition& g, double U);

// The conditions of (5.6) for one leg, torque M(u) = A + B u^2 + C E(u), q' = u dq: one per piece
// of envelope_pieces(dl, dq), upper pieces first. Returns their number (2 or 3).
int joint_conditions(const DriveLimits& dl, double A, double B, double C, double dq, const Reaction& e, Condition* out);

// Lower bound on the first u > 0 at which slack - b1 u - K u^2 turns negative: the positive root
// of K u^2 + b1 u = max(slack, 0) (+inf if nothing closes the slack).
double violation_bound(double slack, double K, double b1);

// Lower bound on the first u > 0 at which a torque starting at M0 (within the envelope at rest)
// and moving by at most Kup u^2 upwards, Klo u^2 downwards, leaves (5.6): the smallest
// violation_bound over the pieces that apply for the sign of dq, less 1e-9 relative for the
// bound's own round-off (0 when undefined).
double entry_bound(const DriveLimits& dl, double dq, double M0, double Kup, double Klo);

}  // namespace pw::detail
