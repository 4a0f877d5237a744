// pipewalker/core/envelope_roots.cpp — the first violation of one envelope condition in u, and
// closed-form lower bounds on it (core/envelope_roots.hpp).
#include "core/envelope_roots.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/polynomial.hpp"

namespace pw::detail {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}

bool certainly_positive(const Condition& g, double U) {
  auto p = [&](double u) { return g.c0 + u * (g.c1 + g.c2 * u); };
  double pmin = std::min(p(0.0), p(U));
  if (g.c2 > 0.0) {
    const double uv = -g.c1 / (2.0 * g.c2);
    if (uv > 0.0 && uv < U) pmin = std::min(pmin, p(uv));
  }
  double term = 0.0;
  if (g.gamma != 0.0) {
    const double F0 = g.e.f0, FU = g.e.f0 + g.e.f1 * (U * U);
    const double E0 = hyp(g.e.phi, F0), EU = hyp(g.e.phi, FU);
    if (g.gamma > 0.0) {
      const double Emin = (F0 > 0.0) != (FU > 0.0) ? std::abs(g.e.phi) : std::min(E0, EU);
      term = g.gamma * Emin;
    } else {
      term = g.gamma * std::max(E0, EU);
    }
  }
  return pmin + term > 0.0;
}

// Candidates: real roots of g, or of the squared form p^2 - gamma^2 E^2 (a quartic), found in
// t = u / U with every coefficient divided by the largest one, so nothing overflows.
double first_violation(const Condition& g, double U) {
  if (certainly_positive(g, U)) return kInf;
  double poly[5] = {0, 0, 0, 0, 0};
  int degree = 2;
  const double a1 = g.c1 * U, a2 = (g.c2 * U) * U;
  const bool sqrt_term = g.gamma != 0.0 && g.e.f1 != 0.0;
  if (!sqrt_term) {
    const double p0 = g.c0 + (g.gamma != 0.0 ? g.gamma * hyp(g.e.phi, g.e.f0) : 0.0);
    const double G = std::max({std::abs(p0), std::abs(a1), std::abs(a2)});
    if (G > 0.0) {
      poly[0] = p0 / G;
      poly[1] = a1 / G;
      poly[2] = a2 / G;
    }
  } else {
    const double F1 = (g.e.f1 * U) * U;
    const double ga = std::abs(g.gamma);
    const double G = std::max({std::abs(g.c0), std::abs(a1), std::abs(a2), ga * std::abs(g.e.phi), ga * std::abs(g.e.f0),
                               ga * std::abs(F1)});
    const double q0 = g.c0 / G, q1 = a1 / G, q2 = a2 / G;
    const double P = ga * g.e.phi / G, R0 = ga * g.e.f0 / G, R1 = ga * F1 / G;
    degree = 4;
    poly[0] = q0 * q0 - P * P - R0 * R0;
    poly[1] = 2.0 * q0 * q1;
    poly[2] = q1 * q1 + 2.0 * q0 * q2 - 2.0 * R0 * R1;
    poly[3] = 2.0 * q1 * q2;
    poly[4] = q2 * q2 - R1 * R1;
  }
  double roots[4];
  const int nr = real_roots_in(poly, degree, 0.0, 1.0, roots);
  // g changes sign only at candidates: test each interval between them at its midpoint.
  double last_ok = 0.0, a = 0.0;
  for (int k = 0; k <= nr; ++k) {
    const double b = k < nr ? std::min(U, roots[k] * U) : U;
    if (b <= a) continue;
    const double mid = 0.5 * (a + b);
    if (g(mid) < 0.0) return refine_root(g, last_ok, mid, g(last_ok), g(mid));
    last_ok = mid;
    a = b;
  }
  if (g(U) < 0.0) return refine_root(g, last_ok, U, g(last_ok), g(U));
  return kInf;
}

int joint_conditions(const DriveLimits& dl, double A, double B, double C, double dq, const Reaction& e, Condition* out) {
  const EnvelopePieces p = envelope_pieces(dl, dq, motor_slope(dl, dq));
  int n = 0;
  for (int i = 0; i < p.n_upper; ++i)  // b0 - b1 u - M >= 0
    out[n++] = Condition{p.upper[i].b0 - A, -p.upper[i].b1, -B, -C, e, p.upper[i].kind};
  for (int i = 0; i < p.n_lower; ++i)  // M + b0 - b1 u >= 0
    out[n++] = Condition{A + p.lower[i].b0, -p.lower[i].b1, B, C, e, p.lower[i].kind};
  return n;
}

double violation_bound(double slack, double K, double b1) {
  const double s = std::max(slack, 0.0);
  if (K > 0.0) {
    const double den = b1 + std::sqrt(b1 * b1 + 4.0 * K * s);
    return den > 0.0 ? 2.0 * s / den : 0.0;
  }
  return b1 > 0.0 ? s / b1 : kInf;  // K <= 0: only the motor line's slope can close the slack
}

double entry_bound(const DriveLimits& dl, double dq, double M0, double Kup, double Klo) {
  const EnvelopePieces p = envelope_pieces(dl, dq, motor_rate(dl) * std::abs(dq));
  auto upper = [&](const EnvelopePiece& e) { return violation_bound(e.b0 - M0, Kup, e.b1); };
  auto lower = [&](const EnvelopePiece& e) { return violation_bound(M0 + e.b0, Klo, e.b1); };
  double lb = std::min(upper(p.upper[0]), lower(p.lower[0]));
  if (p.n_upper > 1) lb = std::min(lb, upper(p.upper[1]));
  if (p.n_lower > 1) lb = std::min(lb, lower(p.lower[1]));
  lb *= 1.0 - 1e-9;  // round-off in the bound itself
  return lb == lb ? lb : 0.0;  // NaN: no bound
}

}  // namespace pw::detail
