// pipewalker/core/sample_statics.cpp — the exact speed limit's second stage: the speed-free part
// of every sample's support problem (4.7)-(4.22), and the segments the later stages loop over.
//
// Per sample: S (4.7), Phi (4.9), nu (4.13) and the nu-term of (4.22) from support_statics
// (core/reactions.hpp, the function the time-domain step calls), D2 = d2(sum of Mx)/dtheta2, and
// the kappa 1/4 terms: E0 = sqrt(Phi^2 + (P sin(delta) / 4)^2) per side and the screen's terms.
#include <cmath>
#include <cstring>
#include <limits>

#include "core/leg_setup.hpp"
#include "core/reactions.hpp"
#include "core/simd.hpp"
#include "core/speed_stages.hpp"
#include "core/speed_tables.hpp"

namespace pw::detail {
namespace {

// Runs of samples with the same supporting plane (typically three: [0, N/2), [N/2, N), {N}).
void plane_runs(SpeedScratch& sc) {
  sc.runs.clear();
  const bool* sup = sc.laws[sc.pairs[0].law].supporting.data();  // [S] true: legs 1-4 support
  const int S = sc.samples + 1;
  for (int start = 0; start < S;) {
    const bool v = sup[start];
    const void* next = std::memchr(sup + start, !v, std::size_t(S - start));  // a bool is the byte 0 or 1
    const int end = next ? int(static_cast<const bool*>(next) - sup) : S;
    sc.runs.push_back({start, end - start, v ? 0 : 1});
    start = end;
  }
}

// Segments: the runs, split where shifted pairs wrap (n = N - N/2), so that over each one every
// pair reads its law at n + offset[k].
void make_segments(SpeedScratch& sc) {
  const int N = sc.samples, h = N / 2, wrap = N - h;
  bool shifted = false;
  for (const PairView& pv : sc.pairs) shifted = shifted || pv.shift;
  sc.segments.clear();
  auto push = [&](int a, int b, int plane) {
    Segment g{a, b - a, plane, {}};
    for (int k = 0; k < kPairs; ++k) g.offset[k] = !sc.pairs[k].shift ? 0 : a < wrap ? h : h - N;
    sc.segments.push_back(g);
  };
  for (const Run& r : sc.runs) {
    const int a = r.start, b = r.start + r.len;
    if (shifted && a < wrap && wrap < b) {
      push(a, wrap, r.plane);
      push(wrap, b, r.plane);
    } else {
      push(a, b, r.plane);
    }
  }
}

// One segment of the statics, sample by sample: the law arrays each pair reads there [len each].
struct StaticsIn {
  const double* Mx[kPairs];        // (2.5) of each pair's foot law
  const double* Mx_dd[kPairs];     // its d2/dtheta2
  const double *x_front, *x_rear;  // foot x of the plane's front and rear pairs [m]
};
struct StaticsOut {
  double *D2, *Phi[4], *N_offset[4], *E0[2];
  double *cEN[2], *ND[2], *kD2, *gN;  // the kappa 1/4 screen's terms (SampleStatics)
};

// Returns the number of samples whose E0 is not finite (the caller recomputes them).
PW_SIMD_CLONES double statics_segment(const StaticsIn& in, const PlaneConstants& plane_constants, int plane, double f0,
                                      double inv_mu, int len, const StaticsOut& out) {
  const double *__restrict Mx0 = in.Mx[0], *__restrict Mx1 = in.Mx[1], *__restrict Mx2 = in.Mx[2], *__restrict Mx3 = in.Mx[3];
  const double *__restrict Md0 = in.Mx_dd[0], *__restrict Md1 = in.Mx_dd[1], *__restrict Md2 = in.Mx_dd[2],
               *__restrict Md3 = in.Mx_dd[3];
  const double *__restrict xf = in.x_front, *__restrict xr = in.x_rear;
  double *__restrict D2 = out.D2, *__restrict Phi0 = out.Phi[0], *__restrict Phi1 = out.Phi[1];
  double *__restrict Phi2 = out.Phi[2], *__restrict Phi3 = out.Phi[3];
  double *__restrict N0 = out.N_offset[0], *__restrict N1 = out.N_offset[1], *__restrict N2 = out.N_offset[2],
         *__restrict N3 = out.N_offset[3];
  double *__restrict E0f = out.E0[0], *__restrict E0r = out.E0[1];
  double *__restrict cENf = out.cEN[0], *__restrict cENr = out.cEN[1], *__restrict NDf = out.ND[0], *__restrict NDr = out.ND[1];
  double *__restrict kD2 = out.kD2, *__restrict gN = out.gN;
  const PlaneConstants c = plane_constants;
  const double gN_scale = inv_mu * kQuarter;
  double nonfinite = 0.0;
  PW_IVDEP
  for (int i = 0; i < len; ++i) {
    const double d2 = sum_over_legs(Md0[i], Md1[i], Md2[i], Md3[i]);
    const SupportStatics st = support_statics(c, plane, xf[i], xr[i], sum_over_legs(Mx0[i], Mx1[i], Mx2[i], Mx3[i]));
    D2[i] = d2;
    Phi0[i] = st.Phi[0];
    Phi1[i] = st.Phi[1];
    Phi2[i] = st.Phi[2];
    Phi3[i] = st.Phi[3];
    N0[i] = st.N_offset[0];
    N1[i] = st.N_offset[1];
    N2[i] = st.N_offset[2];
    N3[i] = st.N_offset[3];
    const double n0 = N0[i], n1 = N1[i], n2 = N2[i], n3 = N3[i];  // (as stored: GCC if-converts these)
    // kappa 1/4: F = (Q0 + D2 u^2)/4 per pair, N = E(u)/mu + offset, E = sqrt(Phi^2 + F^2).
    const double ef = hyp_direct(st.Phi[0], f0), er = hyp_direct(st.Phi[2], f0);
    E0f[i] = ef;
    E0r[i] = er;
    cENf[i] = inv_mu * ef + 0.5 * (n0 + n1);
    cENr[i] = inv_mu * er + 0.5 * (n2 + n3);
    NDf[i] = 0.5 * (n0 - n1);
    NDr[i] = 0.5 * (n2 - n3);
    kD2[i] = kQuarter * d2;
    gN[i] = gN_scale * std::abs(d2);
    nonfinite += (std::abs(ef) <= std::numeric_limits<double>::max() ? 0.0 : 1.0) +
                 (std::abs(er) <= std::numeric_limits<double>::max() ? 0.0 : 1.0);
  }
  return nonfinite;
}

}  // namespace

void build_statics(const Model& mo, SpeedScratch& sc) {
  const Design& d = mo.design;
  const int S = sc.samples + 1;
  SampleStatics& st = sc.statics;
  // The supporting plane per sample (pair (1,2) is never shifted), its runs and segments.
  st.plane = (!sc.laws[sc.pairs[0].law].supporting).cast<int>();
  plane_runs(sc);
  make_segments(sc);
  for (int k = 0; k < kPairs; ++k) sc.gravity[k] = {mo.g_leg[leg_of(k, 0)][0], mo.g_leg[leg_of(k, 0)][1]};
  st.D2.resize(S);
  for (int i = 0; i < 4; ++i) {
    st.Phi[i].resize(S);
    st.N_offset[i].resize(S);
  }
  for (int side = 0; side < 2; ++side) {
    st.E0[side].resize(S);
    st.cEN[side].resize(S);
    st.ND[side].resize(S);
  }
  st.kD2.resize(S);
  st.gN.resize(S);
  const double f0 = kQuarter * mo.P * mo.sin_delta, inv_mu = 1.0 / d.mu;
  const PlaneConstants planes[2] = {plane_constants(mo, 0), plane_constants(mo, 1)};
  double nonfinite = 0.0;
  for (const Segment& g : sc.segments) {
    const int a = g.start;
    StaticsIn in{};
    for (int k = 0; k < kPairs; ++k) {
      const LawTable& L = sc.laws[sc.pairs[k].law];
      in.Mx[k] = L.Mx.data() + a + g.offset[k];
      in.Mx_dd[k] = L.Mx_dd.data() + a + g.offset[k];
    }
    const int kf = front_pair(g.plane), kr = rear_pair(g.plane);
    in.x_front = sc.laws[sc.pairs[kf].law].x.data() + a + g.offset[kf];
    in.x_rear = sc.laws[sc.pairs[kr].law].x.data() + a + g.offset[kr];
    const StaticsOut out{st.D2.data() + a,
                         {st.Phi[0].data() + a, st.Phi[1].data() + a, st.Phi[2].data() + a, st.Phi[3].data() + a},
                         {st.N_offset[0].data() + a, st.N_offset[1].data() + a, st.N_offset[2].data() + a,
                          st.N_offset[3].data() + a},
                         {st.E0[0].data() + a, st.E0[1].data() + a},
                         {st.cEN[0].data() + a, st.cEN[1].data() + a},
                         {st.ND[0].data() + a, st.ND[1].data() + a},
                         st.kD2.data() + a,
                         st.gN.data() + a};
    nonfinite += statics_segment(in, planes[g.plane], g.plane, f0, inv_mu, g.len, out);
  }
  if (nonfinite > 0.0)  // overflow in Phi^2: the scaled hypotenuse
    for (int side = 0; side < 2; ++side)
      for (int n = 0; n < S; ++n)
        if (!std::isfinite(st.E0[side][n])) {
          st.E0[side][n] = hyp(st.Phi[2 * side][n], f0);
          st.cEN[side][n] = inv_mu * st.E0[side][n] + 0.5 * (st.N_offset[2 * side][n] + st.N_offset[2 * side + 1][n]);
        }
}

}  // namespace pw::detail
