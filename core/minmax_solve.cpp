// pipewalker/core/minmax_solve.cpp — the exact speed limit's roots for kappa "minmax", and its
// reactions at u (core/reactions.hpp's choose_kappa and (4.10), (4.22) at Q(u)).
//
// kappa1 in [0, 1/2] minimising max N (4.22), in closed form per instant (choose_kappa: at a
// bound, or the interior value equalising the pairs' largest normal forces). With Q = P sin(delta)
// + D2 u^2 and F1 + F3 = Q/2 the minimiser moves each pair's F with 0 <= dF/dQ <= 1/2, and N
// follows F with slope <= 1/mu, so |M(u) - M(0)| <= (|inertial| + (|arm_F| + |arm_N|/mu) |D2|/2) u^2:
// closed-form lower bounds on each entry's first violation prune samples and entries. A sample
// that may bind is searched for the first sign change of its smallest slack h_n(u) (over the
// entries that can break below the best root) by certified subdivision with an explicit
// interval stack: [a, b] holds no root when h(a) + h(b) > L (b - a), L the Lipschitz constant
// of h_n on [0, U]; otherwise it is split, left half first, down to a width kRootTol U.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/envelope_roots.hpp"
#include "core/reactions.hpp"
#include "core/speed_stages.hpp"

namespace pw::detail {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kRootTol = 1e-13;
}  // namespace

PlaceForces minmax_forces(const Model& mo, const SampleStatics& st, int n, double u) {
  const SupportStatics s = support_statics_at(st, n);
  const double Q = mo.P * mo.sin_delta + st.D2[n] * u * u;  // (4.1)
  const double k1 = choose_kappa(mo, s, Q);
  const double inv_mu = 1.0 / mo.design.mu;
  PlaceForces f;
  for (int j = 0; j < 4; ++j) {
    // support_reaction (core/reactions.hpp) with N's 1/mu as a product: one rounding apart from
    // normal_force's quotient. Kept so that minmax results stay bit for bit what they were
    // (dividing changes the margins of 452 of 1,500 random minmax designs by up to 2e-13).
    f.F[j] = support_reaction(s, j, k1, Q, mo.design.mu).F;                              // (4.10)
    f.N[j] = std::sqrt(s.Phi[j] * s.Phi[j] + f.F[j] * f.F[j]) * inv_mu + s.N_offset[j];  // (4.22)
  }
  return f;
}

void build_rest_forces(const Model& mo, SpeedScratch& sc) {
  const int S = sc.samples + 1;
  for (int p = 0; p < 4; ++p) {
    sc.rest_F[p].resize(S);
    sc.rest_N[p].resize(S);
  }
  for (int n = 0; n < S; ++n) {
    const PlaceForces f = minmax_forces(mo, sc.statics, n, 0.0);
    for (int p = 0; p < 4; ++p) {
      sc.rest_F[p][n] = f.F[p];
      sc.rest_N[p][n] = f.N[p];
    }
  }
}

Candidate solve_minmax(const Model& mo, SpeedScratch& sc, Candidate best) {
  const int N = sc.samples;
  const SampleStatics& st = sc.statics;
  const double inv_mu = 1.0 / mo.design.mu;
  // Per flagged sample: the entries of its failed columns with their growth constant and lower
  // bound (contiguous, [begin, end)), samples by smallest bound.
  sc.entries.clear();
  sc.growth.clear();
  std::vector<SampleEntries>& order = sc.order;
  order.clear();
  for (const int n : sc.flagged) {
    const PlaceForces f = rest_forces(sc, n);
    const double hD = 0.5 * std::abs(st.D2[n]);
    const int columns = failed_columns(sc, n);
    const int begin = int(sc.entries.size());
    double lb_min = kInf;
    for (int k = 0; k < kPairs; ++k)
      for (int j = 0; j < 2; ++j) {
        if (!(columns >> column_bit(k, j) & 1)) continue;
        const JointAt J = joint_at(sc, k, j, n);
        const bool loaded = st.plane[n] == plane_of_pair(k);
        const double K = std::abs(J.inertial) + (loaded ? (std::abs(J.arm_F) + std::abs(J.arm_N) * inv_mu) * hD : 0.0);
        for (int l = 0; l < 2; ++l) {
          const double lb = entry_bound(drive_of(mo, j), J.dq, torque_minmax(sc, n, k, l, J, 0.0, f), K, K);
          lb_min = std::min(lb_min, lb);
          sc.entries.push_back({lb, n, k, j, l});
          sc.growth.push_back(K);
        }
      }
    if (lb_min < best.u) order.push_back({lb_min, n, begin, int(sc.entries.size())});
  }
  std::sort(order.begin(), order.end(), [](const SampleEntries& x, const SampleEntries& y) {
    return x.lb < y.lb || (x.lb == y.lb && x.n < y.n);
  });
  std::vector<Interval>& stack = sc.stack;
  for (const SampleEntries& se : order) {
    const double bound = se.lb, U = best.u;
    const int n = se.n;
    if (!(bound < U)) break;
    // Entries that can break below U, and the Lipschitz constant of their smallest slack.
    struct Active {
      int k, j, l;
      JointAt J;
    };
    Active active[kPairs * 4];
    int na = 0;
    double L = 0.0;
    for (int i = se.begin; i < se.end; ++i) {
      const Entry& e = sc.entries[std::size_t(i)];
      if (!(e.lb < U)) continue;
      active[na++] = {e.k, e.j, e.l, joint_at(sc, e.k, e.j, n)};
      const double K = sc.growth[std::size_t(i)];
      L = std::max(L, 2.0 * U * K + motor_slope(drive_of(mo, e.j), active[na - 1].J.dq));
    }
    L *= 1.0 + 1e-12;  // round-off in the bound itself
    auto slack = [&](double u, int* which, LimitCondition* cond) {
      const PlaceForces f = minmax_forces(mo, st, n, u);
      double h = kInf;
      for (int i = 0; i < na; ++i) {
        const Active& a = active[i];
        const double M = torque_minmax(sc, n, a.k, a.l, a.J, u, f);
        const EnvelopeSlack s = envelope_slack(drive_of(mo, a.j), u * a.J.dq, M);
        if (s.torque < h) {
          h = s.torque;
          if (which) *which = i;
          if (cond) *cond = s.torque_condition;
        }
      }
      return h;
    };
    auto h = [&](double u) { return slack(u, nullptr, nullptr); };
    const double tol = kRootTol * U;
    // h >= 0 on [0, bound) by the lower bounds: start there.
    double a0 = std::max(0.0, bound);
    double ha0 = h(a0);
    if (ha0 < 0.0) {
      a0 = 0.0;
      ha0 = h(0.0);
    }
    double root = -1.0;
    stack.clear();
    stack.push_back({a0, ha0, U, h(U)});
    while (!stack.empty()) {
      const Interval iv = stack.back();
      stack.pop_back();
      if (iv.hb >= 0.0 && iv.ha + iv.hb > L * (iv.b - iv.a)) continue;  // certified root-free
      if (iv.b - iv.a <= tol) {
        if (iv.hb < 0.0) {
          root = iv.a;
          break;
        }
        continue;
      }
      const double m = 0.5 * (iv.a + iv.b), hm = h(m);
      if (hm < 0.0) stack.clear();  // a violation at m: nothing right of m matters
      else stack.push_back({m, hm, iv.b, iv.hb});
      stack.push_back({iv.a, iv.ha, m, hm});  // left half first
    }
    if (root >= 0.0) {
      // Name the limit that breaks just past the root.
      const double past = std::min(U, root + std::max(tol, 4.0 * std::numeric_limits<double>::epsilon() * root));
      int which = 0;
      LimitCondition cond = LimitCondition::None;
      slack(past, &which, &cond);
      const Active& a = active[which];
      take(best, root, entry_key(n, a.k, a.j, a.l, 0), n, leg_of(a.k, a.l), a.j, cond, N);
    }
  }
  return best;
}

}  // namespace pw::detail
