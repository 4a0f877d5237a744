// pipewalker/core/speed_solve.cpp — the exact speed limit's roots for kappa 1/4, the speed limit
// (5.5) in closed form, and the rest check.
//
// The screen at the bound U from (5.5) and the cap leaves few samples; their entries (sample,
// pair, joint, leg) get a closed-form lower bound on their first violation (entry_bound) and are
// visited by increasing bound; an entry is solved exactly (first_violation: quadratic or quartic
// roots, polished on the condition itself; core/envelope_roots.hpp) only while its bound is
// below the best root so far.
#include <algorithm>
#include <cmath>

#include "core/envelope_roots.hpp"
#include "core/speed_stages.hpp"

namespace pw::detail {

void speed_limit_bound(const Model& mo, const SpeedScratch& sc, Candidate& best) {
  const int N = sc.samples;
  for (int j = 0; j < 2; ++j) {
    double dq_max = 0.0;
    int n_max = -1, k_max = -1;
    // The largest |dq| (a vector reduction per law: the pairs read every law sample, as
    // law[N] = law[0]), then its first sample, and the first pair there.
    for (int l = 0; l < sc.n_laws; ++l) dq_max = std::max(dq_max, dq_of(sc.laws[l], j).abs().maxCoeff());
    if (dq_max > 0.0)
      for (int l = 0; l < sc.n_laws; ++l) {
        const double* dq = dq_of(sc.laws[l], j).data();
        for (int i = 0; i <= N; ++i) {
          if (std::abs(dq[i]) != dq_max) continue;
          for (int k = 0; k < kPairs; ++k) {
            if (sc.pairs[k].law != l) continue;
            int n = i;  // the first sample at which pair k reads law sample i
            if (sc.pairs[k].shift) {
              if (i == N) continue;  // not read (law[N] = law[0])
              n = i >= N / 2 ? i - N / 2 : i + (N - N / 2);
            }
            if (n_max < 0 || n < n_max || (n == n_max && k < k_max)) {
              n_max = n;
              k_max = k;
            }
          }
        }
      }
    if (n_max >= 0)
      take(best, drive_of(mo, j).max_speed / dq_max, j - 2, n_max, leg_of(k_max, 0), j, LimitCondition::SpeedLimit, N);
  }
}

std::optional<BindingLimit> rest_violation(const Model& mo, const SpeedScratch& sc, bool quarter, bool flagged) {
  const int N = sc.samples;
  auto at = [&](int n, int columns) -> std::optional<BindingLimit> {
    PlaceForces f{};
    if (!quarter) f = flagged ? rest_forces(sc, n) : minmax_forces(mo, sc.statics, n, 0.0);
    for (int k = 0; k < kPairs; ++k)
      for (int j = 0; j < 2; ++j) {
        if (!(columns >> column_bit(k, j) & 1)) continue;
        const JointAt J = joint_at(sc, k, j, n);
        for (int l = 0; l < 2; ++l) {
          const double M = quarter ? torque_quarter(mo, sc, n, k, l, J, 0.0) : torque_minmax(sc, n, k, l, J, 0.0, f);
          const EnvelopeSlack s = envelope_slack(drive_of(mo, j), 0.0, M);  // q' = 0
          if (!(s.torque >= 0.0)) return BindingLimit{leg_of(k, l), j, s.torque_condition, n, double(n) / double(N)};
        }
      }
    return std::nullopt;
  };
  if (flagged) {
    for (const int n : sc.flagged)
      if (auto r = at(n, failed_columns(sc, n))) return r;
  } else {
    for (int n = 0; n <= N; ++n)
      if (auto r = at(n, ~0)) return r;
  }
  return std::nullopt;
}

Candidate solve_quarter(const Model& mo, SpeedScratch& sc, Candidate best) {
  const int N = sc.samples;
  const SampleStatics& st = sc.statics;
  sc.entries.clear();
  for (const int n : sc.flagged) {
    const double kD = kQuarter * std::abs(st.D2[n]);
    const int columns = failed_columns(sc, n);
    for (int k = 0; k < kPairs; ++k) {
      const double E0 = st.E0[int(side_of_pair(k))][n];
      for (int j = 0; j < 2; ++j) {
        if (!(columns >> column_bit(k, j) & 1)) continue;
        const JointAt J = joint_at(sc, k, j, n);
        for (int l = 0; l < 2; ++l) {
          const QuarterCoefficients c = quarter_coefficients(mo, sc, n, k, l, J);
          const double growth = std::abs(c.C) * kD;
          const double lb = entry_bound(drive_of(mo, j), J.dq, c.A + c.C * E0, c.B + growth, growth - c.B);
          if (lb < best.u) sc.entries.push_back({lb, n, k, j, l});
        }
      }
    }
  }
  std::sort(sc.entries.begin(), sc.entries.end(), [](const Entry& x, const Entry& y) { return x.lb < y.lb; });
  Condition conds[3];
  for (const Entry& e : sc.entries) {
    if (!(e.lb < best.u)) break;
    const JointAt J = joint_at(sc, e.k, e.j, e.n);
    const QuarterCoefficients c = quarter_coefficients(mo, sc, e.n, e.k, e.l, J);
    const Reaction r = c.C != 0.0 ? reaction_of(mo, st, e.n, int(side_of_pair(e.k))) : Reaction{};
    const int nc = joint_conditions(drive_of(mo, e.j), c.A, c.B, c.C, J.dq, r, conds);
    for (int m = 0; m < nc; ++m)
      take(best, first_violation(conds[m], best.u), entry_key(e.n, e.k, e.j, e.l, m), e.n, leg_of(e.k, e.l), e.j,
           conds[m].kind, N);
  }
  return best;
}

}  // namespace pw::detail
