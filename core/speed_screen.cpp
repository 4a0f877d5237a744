// pipewalker/core/speed_screen.cpp — the exact speed limit's screens: at the bound U (the speed
// limit (5.5) or the cap), which (pair, joint) columns may leave the drive envelope on [0, U] at
// which samples. Only those are solved; the screens decide what is solved, never a root.
//
// The terms of (2.16) per pair and joint are read from the laws in place, segment by segment.
// kappa 1/4: with kappa1 = 1/4, |E(u) - E(0)| <= |D2| u^2 / 4 (E is 1-Lipschitz in F), so the
// torque stays within M(0) - Klo u^2 .. M(0) + Kup u^2, Kup = B + |C| |D2|/4, Klo = -B + |C| |D2|/4;
// both legs of a pair share B, C, dq and E, only A differs (by the gravity and nu-terms: their
// mean and half difference bound both legs at once). minmax: per leg, M within M_l(0) +- K u^2,
// K = |inertial| + (|arm_F| + |arm_N| / mu) |D2| / 2 (core/minmax_solve.cpp). Either way the
// bounds meet the envelope's floor over [0, U] (EnvelopeFloor); a NaN fails.
#include <cmath>

#include "core/simd.hpp"
#include "core/speed_stages.hpp"

namespace pw::detail {
namespace {

// The samples with a nonzero fail mask, ascending.
void list_flagged(SpeedScratch& sc) {
  sc.flagged.clear();
  const int S = sc.samples + 1;
  for (int n = 0; n < S; ++n)
    if (sc.fail_mask[n] != 0.0) sc.flagged.push_back(n);
}

// The kappa 1/4 reaction terms of one side of the supporting plane, per sample [len each]:
// cEN = E0/mu + the mean nu-term of the side's two legs, ND = half their difference; and
// kD2 = D2/4, gN = |D2|/(4 mu) for both sides.
struct ScreenSide {
  const double *cEN, *ND, *kD2, *gN;
};

// Adds `bit` to fail[i] where column c may leave its envelope on [0, U] (W = U^2): its torque
// bounds M(0) + Kup u^2 above and M(0) - Klo u^2 below against the envelope's floor. With the
// legs' gravity grav_x +- grav_y (the partner's frame mirrors y), their mean and half difference.
template <bool kLoaded>
PW_SIMD_CLONES void screen_column(const ScreenColumn& c, const ScreenSide& s, int len, double W, double c1, double bit,
                                  double* __restrict fail) {
  const double *__restrict dq = c.dq, *__restrict dMx = c.dMx, *__restrict dMy = c.dMy;
  const double *__restrict inertial = c.inertial, *__restrict arm_F = c.arm_F, *__restrict arm_N = c.arm_N;
  const double *__restrict cEN = s.cEN, *__restrict ND = s.ND, *__restrict kD2 = s.kD2, *__restrict gN = s.gN;
  const double gx = c.gx, gy = c.gy;
  const EnvelopeFloor floor = c.floor;
  for (int i = 0; i < len; ++i) {
    const double bound = floor.at(dq[i]);
    const double grav_x = -gx * dMx[i], grav_y = -gy * dMy[i];
    double up, down;  // largest torque above and below
    if constexpr (kLoaded) {
      const double mid = grav_x + arm_F[i] * c1 + arm_N[i] * cEN[i];
      const double hd = std::abs(grav_y + arm_N[i] * ND[i]);
      const double B = inertial[i] + arm_F[i] * kD2[i];
      const double g = std::abs(arm_N[i]) * gN[i];
      up = mid + hd + std::max(B + g, 0.0) * W;
      down = hd - mid + std::max(g - B, 0.0) * W;
    } else {
      const double hd = std::abs(grav_y);
      up = grav_x + hd + std::max(inertial[i], 0.0) * W;
      down = hd - grav_x - std::min(inertial[i], 0.0) * W;
    }
    const bool clear = (bound - up > 0.0) & (bound - down > 0.0);
    fail[i] += clear ? 0.0 : bit;
  }
}

// The minmax rule's column: per leg M_l(0) +- K u^2, the reactions at u = 0 by support place.
struct MinmaxPlaces {
  const double *F0, *N0, *F1, *N1;  // the pair's two legs' F, N at u = 0 [len each]
  const double* hD;                 // |D2| / 2
};
template <bool kLoaded>
PW_SIMD_CLONES void screen_minmax_column(const ScreenColumn& c, const MinmaxPlaces& p, int len, double W, double inv_mu,
                                         double bit, double* __restrict fail) {
  const double *__restrict dq = c.dq, *__restrict dMx = c.dMx, *__restrict dMy = c.dMy;
  const double *__restrict inertial = c.inertial, *__restrict arm_F = c.arm_F, *__restrict arm_N = c.arm_N;
  const double *__restrict F0 = p.F0, *__restrict N0 = p.N0, *__restrict F1 = p.F1, *__restrict N1 = p.N1;
  const double* __restrict hD = p.hD;
  const double gx = c.gx, gy = c.gy;
  const EnvelopeFloor floor = c.floor;
  for (int i = 0; i < len; ++i) {
    const double bound = floor.at(dq[i]);
    double m0 = gravity_torque(gx, gy, dMx[i], dMy[i]), m1 = gravity_torque(gx, -gy, dMx[i], dMy[i]);
    double K = std::abs(inertial[i]);
    if constexpr (kLoaded) {
      m0 += arm_F[i] * F0[i] + arm_N[i] * N0[i];
      m1 += arm_F[i] * F1[i] + arm_N[i] * N1[i];
      K += (std::abs(arm_F[i]) + std::abs(arm_N[i]) * inv_mu) * hD[i];
    }
    const double reach = K * W;
    const bool clear = (bound - (m0 + reach) > 0.0) & (bound + (m0 - reach) > 0.0) & (bound - (m1 + reach) > 0.0) &
                       (bound + (m1 - reach) > 0.0);
    fail[i] += clear ? 0.0 : bit;
  }
}

}  // namespace

// Per segment, the side terms once, then each column over the segment's samples.
void screen_quarter(const Model& mo, SpeedScratch& sc, double U) {
  const SampleStatics& st = sc.statics;
  const int S = sc.samples + 1;
  const double W = U * U, c1 = kQuarter * mo.P * mo.sin_delta;
  Array& fail = sc.fail_mask;
  fail.setZero(S);
  for (const Segment& sg : sc.segments) {
    const int a = sg.start, len = sg.len;
    for_each_column(mo, sc, sg, U, [&](int k, int j, const ScreenColumn& col, bool loaded) {
      const int side = int(side_of_pair(k));
      const ScreenSide terms{st.cEN[side].data() + a, st.ND[side].data() + a, st.kD2.data() + a, st.gN.data() + a};
      const double bit = double(1 << column_bit(k, j));
      if (loaded) screen_column<true>(col, terms, len, W, c1, bit, fail.data() + a);
      else screen_column<false>(col, terms, len, W, c1, bit, fail.data() + a);
    });
  }
  list_flagged(sc);
}

void screen_minmax(const Model& mo, SpeedScratch& sc, double U) {
  const int S = sc.samples + 1;
  const double W = U * U, inv_mu = 1.0 / mo.design.mu;
  Array& fail = sc.fail_mask;
  Array& hD = sc.tmp[0];
  fail.setZero(S);
  hD = 0.5 * sc.statics.D2.abs();
  for (const Segment& sg : sc.segments) {
    const int a = sg.start, len = sg.len;
    for_each_column(mo, sc, sg, U, [&](int k, int j, const ScreenColumn& col, bool loaded) {
      const int p0 = support_place(k, 0), p1 = support_place(k, 1);
      const MinmaxPlaces places{sc.rest_F[p0].data() + a, sc.rest_N[p0].data() + a, sc.rest_F[p1].data() + a,
                                sc.rest_N[p1].data() + a, hD.data() + a};
      const double bit = double(1 << column_bit(k, j));
      if (loaded) screen_minmax_column<true>(col, places, len, W, inv_mu, bit, fail.data() + a);
      else screen_minmax_column<false>(col, places, len, W, inv_mu, bit, fail.data() + a);
    });
  }
  list_flagged(sc);
}

}  // namespace pw::detail
