#include "core/reactions.hpp"

#include "core/polynomial.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pw {

SupportStatics support_statics(const Model& mo, int plane, double x_front, double x_rear, double sum_Mx) {
  return support_statics(plane_constants(mo, plane), plane, x_front, x_rear, sum_Mx);
}

namespace {
// Largest normal force of the front and rear pair for kappa1 = k, (4.22).
struct PairMax {
  double front, rear;
};
PairMax pair_max(const SupportStatics& st, double mu, double Q, double k) {
  const double off_f = std::max(st.N_offset[0], st.N_offset[1]);
  const double off_r = std::max(st.N_offset[2], st.N_offset[3]);
  const double Ff = k * Q, Fr = (0.5 - k) * Q;
  return {normal_force(st.Phi[0], Ff, mu, off_f), normal_force(st.Phi[2], Fr, mu, off_r)};
}
}  // namespace

double choose_kappa(const Model& mo, const SupportStatics& st, double Q) {
  if (mo.design.solver.kappa == KappaRule::Quarter) return 0.25;
  // max(N1..N4) over kappa1 in [0, 1/2]: the front pair's grows with kappa1, the rear's falls
  // (both for kappa1 in [0, 1/2]); the minimum of the max is at an end or where they cross.
  const double mu = mo.design.mu;
  if (Q == 0.0) return 0.25;
  const PairMax at0 = pair_max(st, mu, Q, 0.0);
  if (at0.front >= at0.rear) return 0.0;
  const PairMax at1 = pair_max(st, mu, Q, 0.5);
  if (at1.rear >= at1.front) return 0.5;
  // Interior: sqrt(Phi_f^2 + F_f^2) - sqrt(Phi_r^2 + F_r^2) = c, c = mu (off_r - off_f), with
  // F_f + F_r = H = Q/2. With z = F_f - F_r: z H + K0 = 2 c E_r, K0 = Phi_f^2 - Phi_r^2 - c^2,
  // squared a quadratic in z:  (H^2 - c^2) z^2 + 2 H (Phi_f^2 - Phi_r^2) z
  //                            + K0^2 - 4 c^2 Phi_r^2 - c^2 H^2 = 0,
  // its root with z H + K0 of the sign of c and |z| <= |H|. Scaled by the largest magnitude so
  // that no square overflows; kappa1 = (H + z) / (2 Q).
  const double off_f = std::max(st.N_offset[0], st.N_offset[1]);
  const double off_r = std::max(st.N_offset[2], st.N_offset[3]);
  const double scale = std::max({std::abs(st.Phi[0]), std::abs(st.Phi[2]), std::abs(0.5 * Q), mu * std::abs(off_r - off_f)});
  const double pf = st.Phi[0] / scale, pr = st.Phi[2] / scale, H = 0.5 * Q / scale;
  const double c = mu * (off_r - off_f) / scale;
  const double dphi = (pf - pr) * (pf + pr);
  const double K0 = dphi - c * c;
  double z;
  if (c == 0.0) {
    z = -K0 / H;
  } else {
    const double qa = (H - c) * (H + c), qb = 2.0 * H * dphi, qc = K0 * K0 - 4.0 * c * c * pr * pr - c * c * H * H;
    const double disc = std::max(0.0, qb * qb - 4.0 * qa * qc);
    const double q = -0.5 * (qb + std::copysign(std::sqrt(disc), qb));
    double best = std::nan(""), best_err = std::numeric_limits<double>::infinity();
    for (double r : {q / qa, qc / q}) {  // the root that solves the unsquared equation
      if (!std::isfinite(r) || std::abs(r) > std::abs(H) * (1.0 + 1e-12)) continue;
      const double Ff = 0.5 * (H + r), Fr = 0.5 * (H - r);
      const double err = std::abs(std::sqrt(pf * pf + Ff * Ff) - std::sqrt(pr * pr + Fr * Fr) - c);
      if (err < best_err) {
        best_err = err;
        best = r;
      }
    }
    z = best;
  }
  const double k = (H + z) / (4.0 * H);
  if (std::isfinite(k) && k > 0.0 && k < 0.5) return k;
  // Round-off at the regime ends: fall back to refining the crossing itself.
  auto gap = [&](double kk) {
    const PairMax m = pair_max(st, mu, Q, kk);
    return m.front - m.rear;
  };
  return refine_root(gap, 0.0, 0.5, at0.front - at0.rear, at1.front - at1.rear);
}

std::array<FootReaction, kLegs> support_reactions(const Model& mo, const SupportStatics& st, double D) {
  std::array<FootReaction, kLegs> r{};
  const double Q = mo.P * mo.sin_delta + D;  // (4.1)
  const double k1 = choose_kappa(mo, st, Q);
  const int first = st.plane == 0 ? 0 : 4;
  for (int j = 0; j < 4; ++j) r[first + j] = support_reaction(st, j, k1, Q, mo.design.mu);
  return r;
}

}  // namespace pw
