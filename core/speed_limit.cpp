#include "core/speed_limit.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>

#include "core/gait.hpp"
#include "core/leg_setup.hpp"
#include "core/polynomial.hpp"
#include "core/step.hpp"

namespace pw {

std::string_view status_name(SpeedStatus s) {
  switch (s) {
    case SpeedStatus::Feasible: return "feasible";
    case SpeedStatus::Infeasible: return "infeasible";
    case SpeedStatus::AtRest: return "at_rest";
    case SpeedStatus::Capped: return "capped";
  }
  return "infeasible";
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

inline std::size_t pair_index(int n, int k) { return std::size_t(n) * kPairs + k; }
inline std::size_t joint_index(int n, int k, int j) { return (std::size_t(n) * kPairs + k) * 2 + j; }

SpeedResult infeasible(std::string why) {
  SpeedResult r;
  r.status = SpeedStatus::Infeasible;
  r.feasible = false;
  r.V = std::nan("");
  r.V_exact = std::nan("");
  r.condition = std::move(why);
  return r;
}

// The largest multiple of dv not above v: what the paper's scan reports (section 5).
double round_down_to_dv(double v, double dv) {
  double k = std::floor(v / dv);
  if (k * dv > v) k -= 1.0;
  if ((k + 1.0) * dv <= v) k += 1.0;
  return std::max(0.0, k) * dv;
}

struct Candidate;
// Per design: 1/w0 and min(Mc, Mb) per joint type.
struct QuarterConstants {
  double inv_w0[2], M_cb[2];
  explicit QuarterConstants(const Design& d)
      : inv_w0{1.0 / d.hip.max_speed, 1.0 / d.knee.max_speed},
        M_cb{std::min(d.hip.current_torque, d.hip.braking_torque), std::min(d.knee.current_torque, d.knee.braking_torque)} {}
};

void solve_quarter_sample(const Model& mo, const SpeedWorkspace& ws, int n, Candidate& best, const QuarterConstants& qc);

// What the coefficient pass finds on its way: the first joint beyond its envelope at rest
// (|M| <= Mc at q' = 0).
struct BuildSummary {
  bool rest_broken = false;
  BindingLimit rest;
};

// Builds the coefficients of M(u) for every sample, leg and joint
// (docs/MODEL.md#exact-v-the-scaling-law), and
// E at rest per supporting pair.
// With `best` (kappa 1/4), each sample's conditions are solved as soon as its coefficients
// are built, while they are in cache.
BuildSummary build_coefficients(const Model& mo, SpeedWorkspace& ws, Candidate* best) {
  const Design& d = mo.design;
  const int N = d.solver.samples;
  const LegInertia inertia = leg_inertia(mo);
  const bool quarter = d.solver.kappa == KappaRule::Quarter;
  ws.joints.resize(std::size_t(N + 1) * kLegs * 2);
  ws.reaction_e.resize(std::size_t(N + 1) * 2);
  ws.E0.resize(std::size_t(N + 1) * 2);
  ws.statics.resize(std::size_t(N + 1));
  ws.D2.resize(std::size_t(N + 1));
  if (!quarter) ws.terms.resize(std::size_t(N + 1) * kLegs);
  const double Q0 = mo.P * mo.sin_delta;  // the speed-free part of (4.1)'s right side
  constexpr double kq = 0.25;             // kappa1 = kappa2 = 1/4 (4.10), (4.12)
  const double inv_mu = 1.0 / d.mu;
  const double Mc[2] = {d.hip.current_torque, d.knee.current_torque};
  // Inertial and force-arm terms (2.16) once per law sample: each serves two pairs.
  ws.law_terms.resize(ws.laws.size());
  for (std::size_t s = 0; s < ws.laws.size(); ++s)
    ws.law_terms[s] = motion_terms(inertia, ws.laws[s].trig, ws.laws[s].rates);
  BuildSummary sum;
  const QuarterConstants qc(d);
  for (int n = 0; n <= N; ++n) {
    const PairSample* ps[kPairs];
    std::size_t slot[kPairs];
    double sum_Mx = 0.0, D2 = 0.0;
    for (int k = 0; k < kPairs; ++k) {
      slot[k] = pair_slot(ws, N, n, k);
      ps[k] = &ws.laws[slot[k]];
      sum_Mx += 2.0 * ps[k]->mm.Mx;  // both legs of a pair: same x-moment (3.2)
      D2 += 2.0 * ps[k]->Mx_dd;
    }
    const int plane = ps[0]->supporting ? 0 : 1;
    const SupportStatics st = support_statics(mo, plane, ps[front_pair(plane)]->x, ps[rear_pair(plane)]->x, sum_Mx);
    ws.statics[n] = st;
    ws.D2[n] = D2;
    // F = (Q0 + D2 u^2)/4, N = sqrt(Phi^2 + F^2)/mu + offset (4.22).
    double E0[2];
    for (int side = 0; side < 2; ++side) {
      const double phi = st.Phi[2 * side];
      const double e0 = phi * phi + kq * kq * Q0 * Q0;
      ws.reaction_e[std::size_t(n) * 2 + side] = {e0, 2.0 * kq * kq * Q0 * D2, kq * kq * D2 * D2};
      E0[side] = ws.E0[std::size_t(n) * 2 + side] = std::sqrt(e0);
    }
    for (int k = 0; k < kPairs; ++k) {
      const PairSample& p = *ps[k];
      TorqueTerms terms = ws.law_terms[slot[k]];
      const double dq[2] = {p.rates.dq1, p.rates.dq2};
      // Gravity: the partner leg's frame mirrors y (G2 = diag(1, -1, -1), ...), (1.1).
      const double gx = mo.g_leg[2 * k][0], gy = mo.g_leg[2 * k][1];
      const double grav_x[2] = {-gx * p.mm.dMx_dq1, -gx * p.mm.dMx_dq2};
      const double grav_y[2] = {-gy * p.mm.dMy_dq1, -gy * p.mm.dMy_dq2};
      const bool loaded = plane_of_leg(2 * k) == plane;
      const int jj = 2 * k - (plane == 0 ? 0 : 4);  // first leg's place among the supporting four
      const int side = jj < 2 ? 0 : 1;
      for (int j = 0; j < 2; ++j) {
        JointCoefficients& c = ws.joints[joint_index(n, k, j)];
        c.dq = dq[j];
        for (int l = 0; l < 2; ++l) {
          const double grav = grav_x[j] + (l == 0 ? grav_y[j] : -grav_y[j]);
          c.A[l] = loaded ? grav + terms.arm_F[j] * kq * Q0 + terms.arm_N[j] * st.N_offset[jj + l] : grav;
        }
        if (loaded) {
          c.B = terms.inertial[j] + terms.arm_F[j] * kq * D2;
          c.C = terms.arm_N[j] * inv_mu;
          c.reaction = n * 2 + side;
        } else {
          c.B = terms.inertial[j];
          c.C = 0.0;
          c.reaction = -1;
        }
        if (quarter && !sum.rest_broken) {
          const double CE = loaded ? c.C * E0[side] : 0.0;
          for (int l = 0; l < 2; ++l)
            if (!(std::abs(c.A[l] + CE) <= Mc[j])) {
              sum.rest_broken = true;
              sum.rest = {2 * k + l, j, LimitCondition::CurrentLimit, n, double(n) / double(N)};
              break;
            }
        }
      }
      if (!quarter)
        for (int l = 0; l < 2; ++l) {
          terms.gravity = {grav_x[0] + (l == 0 ? grav_y[0] : -grav_y[0]), grav_x[1] + (l == 0 ? grav_y[1] : -grav_y[1])};
          ws.terms[std::size_t(n) * kLegs + 2 * k + l] = terms;
        }
    }
    if (best && quarter && !sum.rest_broken) solve_quarter_sample(mo, ws, n, *best, qc);
  }
  return sum;
}

// E(u) of reaction entry r.
inline double reaction_E(const SpeedWorkspace& ws, int r, double u) {
  const auto& e = ws.reaction_e[r];
  const double w = u * u;
  return std::sqrt(std::max(0.0, e[0] + w * (e[1] + e[2] * w)));
}

// All 16 torques of sample n at u, for any kappa rule (reactions evaluated in full).
void torques_general(const Model& mo, const SpeedWorkspace& ws, int n, double u, double* M) {
  const auto reac = support_reactions(mo, ws.statics[n], ws.D2[n] * u * u);
  for (int i = 0; i < kLegs; ++i) {
    const TorqueTerms& t = ws.terms[std::size_t(n) * kLegs + i];
    for (int j = 0; j < 2; ++j)
      M[2 * i + j] = t.inertial[j] * u * u + t.gravity[j] + t.arm_F[j] * reac[i].F + t.arm_N[j] * reac[i].N;
  }
}

// One envelope condition written as g(u) = c0 + c1 u + c2 u^2 + gamma E(u) >= 0,
// E(u) = sqrt(e0 + e1 u^2 + e2 u^4) (or absent).
struct Condition {
  double c0, c1, c2, gamma;
  const std::array<double, 3>* e;  // nullptr: no square-root term
  LimitCondition kind;

  double operator()(double u) const {
    double g = c0 + u * (c1 + c2 * u);
    if (e) {
      const double w = u * u;
      g += gamma * std::sqrt(std::max(0.0, (*e)[0] + w * ((*e)[1] + (*e)[2] * w)));
    }
    return g;
  }
};

// Cheap certificate that g > 0 on [0, U]: min of the polynomial part plus min of gamma E.
bool certainly_positive(const Condition& g, double U) {
  auto p = [&](double u) { return g.c0 + u * (g.c1 + g.c2 * u); };
  double pmin = std::min(p(0.0), p(U));
  if (g.c2 > 0.0) {
    const double uv = -g.c1 / (2.0 * g.c2);
    if (uv > 0.0 && uv < U) pmin = std::min(pmin, p(uv));
  }
  double term = 0.0;
  if (g.e && g.gamma != 0.0) {
    const auto& e = *g.e;
    const double W = U * U;
    const double E0 = std::sqrt(std::max(0.0, e[0]));
    const double EU = std::sqrt(std::max(0.0, e[0] + W * (e[1] + e[2] * W)));
    if (g.gamma > 0.0) {
      double Emin = std::min(E0, EU);
      if (e[2] > 0.0) {
        const double wv = -e[1] / (2.0 * e[2]);
        if (wv > 0.0 && wv < W) Emin = std::sqrt(std::max(0.0, e[0] - e[1] * e[1] / (4.0 * e[2])));
      }
      term = g.gamma * Emin;
    } else {
      term = g.gamma * std::max(E0, EU);
    }
  }
  return pmin + term > 0.0;
}

// Bisection on g between lo (g >= 0) and hi (g < 0); returns the last admissible point.
double bisect_condition(const Condition& g, double lo, double hi) {
  return refine_root(g, lo, hi, g(lo), g(hi));
}

// First u in (0, U] at which g turns negative, or +inf. Requires g(0) >= 0.
double first_violation(const Condition& g, double U) {
  if (certainly_positive(g, U)) return kInf;
  // Candidates: real roots of g, or of the squared form p^2 - gamma^2 E^2 (a quartic).
  double poly[5] = {0, 0, 0, 0, 0};
  int degree = 2;
  const bool sqrt_term = g.e && g.gamma != 0.0 && ((*g.e)[1] != 0.0 || (*g.e)[2] != 0.0);
  if (!sqrt_term) {
    poly[0] = g.c0 + (g.e ? g.gamma * std::sqrt(std::max(0.0, (*g.e)[0])) : 0.0);
    poly[1] = g.c1;
    poly[2] = g.c2;
  } else {
    const auto& e = *g.e;
    const double g2 = g.gamma * g.gamma;
    degree = 4;
    poly[0] = g.c0 * g.c0 - g2 * e[0];
    poly[1] = 2.0 * g.c0 * g.c1;
    poly[2] = g.c1 * g.c1 + 2.0 * g.c0 * g.c2 - g2 * e[1];
    poly[3] = 2.0 * g.c1 * g.c2;
    poly[4] = g.c2 * g.c2 - g2 * e[2];
  }
  double roots[4];
  const int nr = real_roots_in(poly, degree, 0.0, U, roots);
  // g changes sign only at candidates: test each interval between them at its midpoint.
  double last_ok = 0.0, a = 0.0;
  for (int k = 0; k <= nr; ++k) {
    const double b = k < nr ? roots[k] : U;
    if (b <= a) continue;
    const double mid = 0.5 * (a + b);
    if (g(mid) < 0.0) return bisect_condition(g, last_ok, mid);
    last_ok = mid;
    a = b;
  }
  if (g(U) < 0.0) return bisect_condition(g, last_ok, U);
  return kInf;
}

// Conditions of (5.6) for leg l of a pair, torque M(u) = A[l] + B u^2 + C E(u), q' = u dq.
int joint_conditions(const DriveLimits& dl, const JointCoefficients& c, int l, const std::array<double, 3>* e,
                     Condition* out) {
  const double A = c.A[l], B = c.B, C = c.C;
  const double Mc = dl.current_torque, Mb = dl.braking_torque, M0 = dl.stall_torque;
  const double k = M0 * std::abs(c.dq) / dl.max_speed;  // slope of the motor line in u
  auto upper = [&](double b0, double b1, LimitCondition kind) {  // b0 - b1 u - M >= 0
    return Condition{b0 - A, -b1, -B, -C, e, kind};
  };
  auto lower = [&](double b0, double b1, LimitCondition kind) {  // M + b0 - b1 u >= 0
    return Condition{A + b0, -b1, B, C, e, kind};
  };
  int n = 0;
  if (c.dq > 0.0) {
    out[n++] = upper(Mc, 0.0, LimitCondition::CurrentLimit);
    out[n++] = upper(M0, k, LimitCondition::MotorLine);
    out[n++] = lower(Mb, 0.0, LimitCondition::BrakingLimit);
  } else if (c.dq < 0.0) {
    out[n++] = upper(Mb, 0.0, LimitCondition::BrakingLimit);
    out[n++] = lower(Mc, 0.0, LimitCondition::CurrentLimit);
    out[n++] = lower(M0, k, LimitCondition::MotorLine);
  } else {
    out[n++] = upper(Mc, 0.0, LimitCondition::CurrentLimit);
    out[n++] = lower(Mc, 0.0, LimitCondition::CurrentLimit);
  }
  return n;
}

struct Candidate {
  double u = kInf;
  BindingLimit binding;
};

void take(Candidate& best, double u, int n, int i, int j, LimitCondition cond, int N) {
  if (u < best.u) {
    best.u = u;
    best.binding = {i, j, cond, n, double(n) / double(N)};
  }
}

// Torque of leg 2k + l, joint j at u, kappa 1/4; E: E(u) of the sample's two supporting pairs.
inline double torque_quarter(const JointCoefficients& c, int l, double u, const double* E) {
  return c.A[l] + c.B * u * u + (c.reaction >= 0 ? c.C * E[c.reaction & 1] : 0.0);
}

// Margins at u for every joint: smallest slack over samples.
void fill_margins(const Model& mo, const SpeedWorkspace& ws, double u, SpeedResult& r) {
  const int N = mo.design.solver.samples;
  const bool quarter = mo.design.solver.kappa == KappaRule::Quarter;
  for (auto& a : r.speed_margin) a = {kInf, kInf};
  for (auto& a : r.torque_margin) a = {kInf, kInf};
  double M[kLegs * 2];
  for (int n = 0; n <= N; ++n) {
    if (!quarter) torques_general(mo, ws, n, u, M);
    const double E[2] = {reaction_E(ws, 2 * n, u), reaction_E(ws, 2 * n + 1, u)};
    for (int k = 0; k < kPairs; ++k)
      for (int j = 0; j < 2; ++j) {
        const JointCoefficients& c = ws.joints[joint_index(n, k, j)];
        for (int l = 0; l < 2; ++l) {
          const int i = 2 * k + l;
          const double Mij = quarter ? torque_quarter(c, l, u, E) : M[2 * i + j];
          const EnvelopeSlack s = envelope_slack(drive_of(mo, j), u * c.dq, Mij);
          r.speed_margin[i][j] = std::min(r.speed_margin[i][j], s.speed);
          r.torque_margin[i][j] = std::min(r.torque_margin[i][j], s.torque);
        }
      }
  }
}

// At rest (u = 0, q' = 0) the envelope is |M| <= Mc: the first violation found, if any.
bool rest_violation(const Model& mo, const SpeedWorkspace& ws, BindingLimit& where) {
  const int N = mo.design.solver.samples;
  const bool quarter = mo.design.solver.kappa == KappaRule::Quarter;
  double M[kLegs * 2];
  for (int n = 0; n <= N; ++n) {
    if (!quarter) torques_general(mo, ws, n, 0.0, M);
    const double E[2] = {ws.E0[2 * n], ws.E0[2 * n + 1]};
    for (int k = 0; k < kPairs; ++k)
      for (int j = 0; j < 2; ++j)
        for (int l = 0; l < 2; ++l) {
          const int i = 2 * k + l;
          const double Mij = quarter ? torque_quarter(ws.joints[joint_index(n, k, j)], l, 0.0, E) : M[2 * i + j];
          if (!(std::abs(Mij) <= drive_of(mo, j).current_torque)) {
            where = {i, j, LimitCondition::CurrentLimit, n, double(n) / double(N)};
            return true;
          }
        }
  }
  return false;
}

// Kappa 1/4: every condition of sample n in closed form. Bounds of M over [0, U] certify most
// joints at once; the rest go condition by condition to first_violation.
void solve_quarter_sample(const Model& mo, const SpeedWorkspace& ws, int n, Candidate& best, const QuarterConstants& qc) {
  const int N = mo.design.solver.samples;
  const double* inv_w0 = qc.inv_w0;
  const double* M_cb = qc.M_cb;
  Condition conds[3];
  {
    double U = best.u, W = U * U;
    // Range of E over [0, U] per supporting pair: E^2 is a convex quadratic in u^2.
    double Emin[2], Emax[2];
    auto e_range = [&]() {
      for (int side = 0; side < 2; ++side) {
        const int r = 2 * n + side;
        const auto& e = ws.reaction_e[r];
        const double E0 = ws.E0[r], EU = reaction_E(ws, r, U);
        Emin[side] = std::min(E0, EU);
        Emax[side] = std::max(E0, EU);
        if (e[2] > 0.0) {
          const double wv = -e[1] / (2.0 * e[2]);
          if (wv > 0.0 && wv < W) Emin[side] = std::sqrt(std::max(0.0, e[0] - e[1] * e[1] / (4.0 * e[2])));
        }
      }
    };
    e_range();
    for (int k = 0; k < kPairs; ++k)
      for (int j = 0; j < 2; ++j) {
        // Both legs of a pair share B, C, dq and E; only A differs (gravity, nu-offset).
        const JointCoefficients& c = ws.joints[joint_index(n, k, j)];
        const DriveLimits& dl = drive_of(mo, j);
        double lo = std::min(0.0, c.B * W), hi = std::max(0.0, c.B * W);
        if (c.reaction >= 0) {
          const int side = c.reaction & 1;
          if (c.C >= 0.0) {
            lo += c.C * Emin[side];
            hi += c.C * Emax[side];
          } else {
            lo += c.C * Emax[side];
            hi += c.C * Emin[side];
          }
        }
        const double line = dl.stall_torque * (1.0 - U * std::abs(c.dq) * inv_w0[j]);
        // A sign-free first screen for both legs at once: |M| below every piece that can apply.
        const double bound = std::min(M_cb[j], line);
        if (std::max(c.A[0], c.A[1]) + hi < bound && -(std::min(c.A[0], c.A[1]) + lo) < bound) continue;
        for (int l = 0; l < 2; ++l) {
          const double Mlo = c.A[l] + lo, Mhi = c.A[l] + hi;  // bounds of M(u) on [0, U]
          bool safe;
          if (c.dq > 0.0) safe = Mhi < dl.current_torque && Mhi < line && Mlo > -dl.braking_torque;
          else if (c.dq < 0.0) safe = Mhi < dl.braking_torque && Mlo > -dl.current_torque && Mlo > -line;
          else safe = Mhi < dl.current_torque && Mlo > -dl.current_torque;
          if (safe) continue;
          const std::array<double, 3>* e = c.reaction >= 0 ? &ws.reaction_e[c.reaction] : nullptr;
          const int nc = joint_conditions(dl, c, l, e, conds);
          for (int m = 0; m < nc; ++m) take(best, first_violation(conds[m], best.u), n, 2 * k + l, j, conds[m].kind, N);
        }
        if (best.u < U) {  // a tighter bound: shrink the interval for the rest of this sample
          U = best.u;
          W = U * U;
          e_range();
        }
      }
  }
}

// Kappa "minmax": the reactions have no closed form in u, but they are Lipschitz in it. With
// Q = P sin(delta) + D2 u^2 and F1 + F3 = Q/2, the minimiser moves each pair's F with
// 0 <= dF/dQ <= 1/2 (both F share the sign of Q inside [0, 1/2], and at the ends one is 0), and
// N = sqrt(Phi^2 + F^2)/mu + offset follows F with slope <= 1/mu. So on [0, U]
//   |dM/du| <= 2U (|inertial| + (|arm_F| + |arm_N|/mu) |D2| / 2),
// plus the motor line's slope M0 |dq| / w0. Each sample's smallest slack h_n(u) is then searched
// for its first sign change by certified subdivision: an interval [a, b] holds no root when
// h(a) + h(b) > L (b - a); otherwise it is split, left half first, down to a relative width
// kRootTol. Starts from a uniform grid of kGrid intervals.
constexpr int kGrid = 64;
constexpr double kRootTol = 1e-13;
void solve_general(const Model& mo, const SpeedWorkspace& ws, Candidate& best) {
  const int N = mo.design.solver.samples;
  const double inv_mu = 1.0 / mo.design.mu;
  double M[kLegs * 2];
  auto slack = [&](int n, double u, int& leg, int& joint, LimitCondition& cond) {
    torques_general(mo, ws, n, u, M);
    double h = kInf;
    for (int i = 0; i < kLegs; ++i)
      for (int j = 0; j < 2; ++j) {
        const JointCoefficients& c = ws.joints[joint_index(n, i / 2, j)];
        const EnvelopeSlack s = envelope_slack(drive_of(mo, j), u * c.dq, M[2 * i + j]);
        if (s.torque < h) {
          h = s.torque;
          leg = i;
          joint = j;
          cond = s.torque_condition;
        }
      }
    return h;
  };
  auto h_of = [&](int n, double u) {
    int l, j;
    LimitCondition c;
    return slack(n, u, l, j, c);
  };
  for (int n = 0; n <= N; ++n) {
    const double U = best.u;
    // Lipschitz constant of h_n on [0, U].
    double L = 0.0;
    const double D2 = std::abs(ws.D2[n]);
    for (int i = 0; i < kLegs; ++i)
      for (int j = 0; j < 2; ++j) {
        const TorqueTerms& t = ws.terms[std::size_t(n) * kLegs + i];
        const DriveLimits& dl = drive_of(mo, j);
        const double dq = std::abs(ws.joints[joint_index(n, i / 2, j)].dq);
        const double LM = 2.0 * U * (std::abs(t.inertial[j]) + 0.5 * (std::abs(t.arm_F[j]) + std::abs(t.arm_N[j]) * inv_mu) * D2);
        L = std::max(L, LM + dl.stall_torque * dq / dl.max_speed);
      }
    L *= 1.0 + 1e-12;  // round-off in the bound itself
    // First u in [a, b] with h < 0 (h(a) >= 0 known), or -1: certified subdivision, left first.
    const double tol = kRootTol * U;
    std::function<double(double, double, double, double)> first = [&](double a, double ha, double b, double hb) {
      if (hb >= 0.0 && ha + hb > L * (b - a)) return -1.0;
      if (b - a <= tol) return hb < 0.0 ? a : -1.0;
      const double m = 0.5 * (a + b), hm = h_of(n, m);
      if (hm < 0.0) {
        const double r = first(a, ha, m, hm);
        return r >= 0.0 ? r : (m - a <= tol ? a : refine_root([&](double u) { return h_of(n, u); }, a, m, ha, hm));
      }
      const double r = first(a, ha, m, hm);
      return r >= 0.0 ? r : first(m, hm, b, hb);
    };
    double a = 0.0, ha = h_of(n, 0.0);
    for (int k = 1; k <= kGrid; ++k) {
      const double b = U * double(k) / kGrid, hb = h_of(n, b);
      const double r = first(a, ha, b, hb);
      if (r >= 0.0) {
        int leg = -1, joint = -1;
        LimitCondition cond = LimitCondition::None;
        // Name the limit that breaks just past the root.
        const double past = std::min(U, r + std::max(tol, 4.0 * std::numeric_limits<double>::epsilon() * r));
        slack(n, past, leg, joint, cond);
        take(best, r, n, leg, joint, cond, N);
        break;
      }
      a = b;
      ha = hb;
    }
  }
}

}  // namespace

std::size_t pair_slot(const SpeedWorkspace& ws, int N, int n, int k) {
  int idx = n;
  if (ws.pair_shift[k]) {
    idx = n + N / 2;
    if (idx >= N) idx -= N;
  }
  return std::size_t(ws.pair_law[k]) * (N + 1) + idx;
}

const PairSample& pair_sample(const SpeedWorkspace& ws, int N, int n, int k) { return ws.laws[pair_slot(ws, N, n, k)]; }

bool kinematic_pass(const Model& mo, SpeedWorkspace& ws) {
  const Design& d = mo.design;
  const int N = d.solver.samples;
  const LegLengths len = leg_lengths(mo);
  const LegInertia inertia = leg_inertia(mo);
  // Distinct foot laws: pairs with the same x2 and gamma share one; pairs (5,6), (7,8) read it
  // half a period later when N is even (the phases n/N + 1/2 are then samples too).
  struct Law {
    double x2;
    int gamma, pair;  // pair: the pair whose leg_phase it is evaluated with
  };
  Law laws[kPairs];
  ws.n_laws = 0;
  for (int k = 0; k < kPairs; ++k) {
    const bool shifted = k >= 2 && N % 2 == 0;
    int found = -1;
    for (int l = 0; l < ws.n_laws; ++l)
      if (laws[l].x2 == d.x2[k] && laws[l].gamma == d.gamma[k] && (laws[l].pair >= 2) == (k >= 2 && !shifted))
        found = l;
    if (found < 0) {
      found = ws.n_laws++;
      laws[found] = {d.x2[k], d.gamma[k], shifted ? 0 : k};
    }
    ws.pair_law[k] = found;
    ws.pair_shift[k] = shifted;
  }
  ws.laws.resize(std::size_t(ws.n_laws) * (N + 1));
  ws.bad_sample = ws.bad_pair = -1;
  for (int l = 0; l < ws.n_laws; ++l) {
    const int pk = laws[l].pair;
    for (int n = 0; n <= N; ++n) {
      const double theta = double(n) / double(N);
      const double phase = leg_phase(pk, theta);
      const FootState f = foot_law_at(mo, laws[l].x2, phase);
      const auto ik = inverse_kinematics(len, f.x, f.y, laws[l].gamma);
      if (!ik) {
        ws.bad_sample = n;
        ws.bad_pair = pk;
        return false;
      }
      PairSample& p = ws.laws[std::size_t(l) * (N + 1) + n];
      p.trig = *ik;
      p.rates = joint_rates(len, p.trig, f.dx, f.dy, f.ddx, f.ddy);
      p.mm = leg_mass_moment(inertia, p.trig);
      p.Mx_dd = leg_mass_moment_x_dd(inertia, p.trig, p.rates);
      p.x = f.x;
      p.supporting = f.supporting;
    }
  }
  return true;
}

namespace {
// The speed limit (5.5) in closed form, u <= w0 / |dq|, from the kinematic pass: the first
// sample and pair where |dq| is largest, per joint type. Both legs of a pair share dq (3.2).
void speed_limit_candidate(const Model& mo, const SpeedWorkspace& ws, Candidate& best) {
  const int N = mo.design.solver.samples;
  for (int j = 0; j < 2; ++j) {
    double dq_max = 0.0;
    int n_max = -1, k_max = -1;
    for (int n = 0; n <= N; ++n)
      for (int k = 0; k < kPairs; ++k) {
        const JointRates& r = pair_sample(ws, N, n, k).rates;
        const double a = std::abs(j == 0 ? r.dq1 : r.dq2);
        if (a > dq_max) {
          dq_max = a;
          n_max = n;
          k_max = k;
        }
      }
    if (n_max >= 0) take(best, drive_of(mo, j).max_speed / dq_max, n_max, 2 * k_max, j, LimitCondition::SpeedLimit, N);
  }
}

// Gait constraints, then the kinematic pass, then the coefficients (solving kappa-1/4 conditions
// on the way when `best` is given).
SpeedResult gait_or_reach_problem(const Model& mo, SpeedWorkspace& ws, bool& ok, BuildSummary& summary,
                                  Candidate* best, bool explain) {
  ok = false;
  const GaitCheck gc = check_gait(mo, explain);
  if (!gc.feasible) return infeasible(gc.condition);
  if (!kinematic_pass(mo, ws)) {
    if (!explain) return infeasible("");
    char b[128];
    std::snprintf(b, sizeof b, "(1.6) foot of pair %d out of reach at t/T = %.6g", ws.bad_pair + 1,
                  double(ws.bad_sample) / mo.design.solver.samples);
    return infeasible(b);
  }
  if (best) speed_limit_candidate(mo, ws, *best);
  summary = build_coefficients(mo, ws, best);
  ok = true;
  return {};
}
}  // namespace

SpeedResult max_speed_exact(const Model& mo, SpeedWorkspace& ws, const SpeedOptions& options) {
  const bool margins = options.margins;
  const Design& d = mo.design;
  Candidate best;
  best.u = d.solver.v_max / d.s;  // the cap, in u = v/s
  bool ok = false;
  BuildSummary sum;
  // (5.5) in closed form and, for kappa 1/4, (5.6) sample by sample during the coefficient pass.
  SpeedResult r = gait_or_reach_problem(mo, ws, ok, sum, &best, options.explain);
  if (!ok) return r;
  r.feasible = true;
  r.trials = 1;

  BindingLimit rest = sum.rest;
  if (d.solver.kappa == KappaRule::Quarter ? sum.rest_broken : rest_violation(mo, ws, rest)) {
    r.status = SpeedStatus::AtRest;
    r.V = r.V_exact = 0.0;
    r.binding = rest;
    if (margins) fill_margins(mo, ws, 0.0, r);
    return r;
  }

  // (5.6) for kappa "minmax": sample by sample on the finished coefficients.
  if (d.solver.kappa != KappaRule::Quarter) solve_general(mo, ws, best);

  if (best.binding.leg < 0) {
    r.status = SpeedStatus::Capped;
    r.V_exact = r.V = d.solver.v_max;
    best.u = d.solver.v_max / d.s;
  } else {
    r.status = SpeedStatus::Feasible;
    r.V_exact = best.u * d.s;
    r.V = round_down_to_dv(r.V_exact, d.solver.dv);
    r.binding = best.binding;
  }
  if (margins) fill_margins(mo, ws, best.u, r);
  return r;
}

SpeedResult max_speed_scan(const Model& mo) {
  SpeedWorkspace ws;
  bool ok = false;
  BuildSummary unused;
  SpeedResult r = gait_or_reach_problem(mo, ws, ok, unused, nullptr, true);
  if (!ok) return r;
  const Design& d = mo.design;
  r.feasible = true;
  r.V_exact = std::nan("");
  BindingLimit rest;
  if (rest_violation(mo, ws, rest)) {  // v_0 = 0
    r.status = SpeedStatus::AtRest;
    r.V = 0.0;
    r.binding = rest;
    fill_margins(mo, ws, 0.0, r);
    return r;
  }
  // v_k = k dv until a limit breaks; V = v_(K-1) (section 5).
  StepTrajectory last;
  for (long k = 1;; ++k) {
    const double v = double(k) * d.solver.dv;
    r.trials = int(k);
    if (v > d.solver.v_max) {
      r.status = SpeedStatus::Capped;
      r.V = double(k - 1) * d.solver.dv;
      break;
    }
    StepTrajectory step = simulate_step(mo, v);
    const LimitsCheck c = check_limits(mo, step);
    if (!c.ok) {
      r.status = SpeedStatus::Feasible;
      r.V = double(k - 1) * d.solver.dv;
      r.binding = {c.leg, c.joint, static_cast<LimitCondition>(c.condition), c.sample,
                   double(c.sample) / d.solver.samples};
      break;
    }
    last = std::move(step);
  }
  // Margins at V, from the step simulated there.
  if (r.V > 0.0 && last.n_samples > 0) {
    for (auto& a : r.speed_margin) a = {kInf, kInf};
    for (auto& a : r.torque_margin) a = {kInf, kInf};
    for (int n = 0; n < last.n_samples; ++n)
      for (int i = 0; i < kLegs; ++i)
        for (int j = 0; j < 2; ++j) {
          const std::size_t idx = StepTrajectory::at(n, i, j);
          const EnvelopeSlack s = envelope_slack(drive_of(mo, j), last.qdot[idx], last.torque[idx]);
          r.speed_margin[i][j] = std::min(r.speed_margin[i][j], s.speed);
          r.torque_margin[i][j] = std::min(r.torque_margin[i][j], s.torque);
        }
  } else {
    fill_margins(mo, ws, 0.0, r);
  }
  return r;
}

SpeedResult max_speed(const Model& mo, SpeedWorkspace& ws, const SpeedOptions& options) {
  return mo.design.solver.mode == SpeedMode::Scan ? max_speed_scan(mo) : max_speed_exact(mo, ws, options);
}

SpeedResult max_speed(const Model& mo) {
  SpeedWorkspace ws;
  return max_speed(mo, ws);
}

}  // namespace pw
