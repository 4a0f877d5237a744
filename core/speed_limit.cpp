// pipewalker/core/speed_limit.cpp — exact V in named stages, and the paper's scan.
//
//   kinematic_pass      foot laws (3.6), (3.10), (3.11) -> (1.5) -> rates -> (2.5), per law  [SoA]
//   build_statics       per sample: S (4.7), Phi (4.9), nu (4.13), the nu-term of (4.22)    [SoA]
//   build_joint_table   per pair and joint: the terms of (2.16), aligned to the samples       [SoA]
//   speed_limit_bound   (5.5) in closed form: the first bound U on u = v/s
//   screen_quarter      kappa 1/4: which samples can leave the envelope on [0, U]          [SoA]
//   rest_violation      |M| <= Mc at u = 0
//   solve_quarter       kappa 1/4: closed-form lower bounds order and prune, quartic roots decide
//   solve_minmax        kappa "minmax": lower bounds prune, certified subdivision (interval stack)
// The kinematic pass keeps the scalar formulas' operation order (identical results without
// FMA); the screens only decide what is solved, never the roots themselves.
#include "core/speed_limit.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <new>
#include <numbers>

#include "core/gait.hpp"
#include "core/leg_setup.hpp"
#include "core/polynomial.hpp"
#include "core/reactions.hpp"
#include "core/speed_tables.hpp"
#include "core/step.hpp"

namespace pw {

// ---- status words ---------------------------------------------------------------------------

namespace {
constexpr std::string_view kStatusNames[] = {"feasible", "infeasible", "at_rest", "capped", "below_dv"};
}
std::span<const std::string_view> status_names() { return kStatusNames; }
std::string_view status_name(SpeedStatus s) {
  const int i = int(s);
  return i >= 0 && i < int(std::size(kStatusNames)) ? kStatusNames[i] : "infeasible";
}
std::optional<SpeedStatus> status_from_name(std::string_view name) {
  for (std::size_t i = 0; i < std::size(kStatusNames); ++i)
    if (kStatusNames[i] == name) return SpeedStatus(i);
  return std::nullopt;
}

// ---- workspace ------------------------------------------------------------------------------

SpeedWorkspace::SpeedWorkspace() : scratch_(std::make_unique<detail::SpeedScratch>()) {}
SpeedWorkspace::~SpeedWorkspace() = default;
SpeedWorkspace::SpeedWorkspace(const SpeedWorkspace&) : SpeedWorkspace() {}
SpeedWorkspace& SpeedWorkspace::operator=(const SpeedWorkspace&) { return *this; }
SpeedWorkspace::SpeedWorkspace(SpeedWorkspace&& o) noexcept : scratch_(std::move(o.scratch_)) {}
SpeedWorkspace& SpeedWorkspace::operator=(SpeedWorkspace&& o) noexcept {
  std::swap(scratch_, o.scratch_);
  return *this;
}

// ---- settings -------------------------------------------------------------------------------

int min_samples(const Design& d) {
  // One sample inside every safety interval tau1 T needs a spacing T/N <= tau1 T.
  const double t = d.tau_ratio;
  const double need = t > 0.0 ? std::ceil(1.0 / t - 1e-9) : 0.0;
  return int(std::max(20.0, std::min(need, 1e9)));
}

std::optional<SettingsProblem> check_solver_settings(const Design& d) {
  char b[256];
  const int need = min_samples(d);
  if (d.solver.samples < need) {
    std::snprintf(b, sizeof b,
                  "%d samples per step cannot resolve the gait: at least %d are needed (one sample inside "
                  "each safety interval tau1 T = %.6g T, and never fewer than 20)",
                  d.solver.samples, need, d.tau_ratio);
    return SettingsProblem{"solver.samples", b};
  }
  if (d.solver.mode == SpeedMode::Scan && !(d.solver.v_max / d.solver.dv <= kMaxScanSteps)) {
    std::snprintf(b, sizeof b, "scan mode would try v_max / dv = %.6g / %.6g = %.3g velocity steps per design, "
                  "more than the 1e6 allowed (raise solver.dv, lower solver.v_max, or use mode \"exact\")",
                  d.solver.v_max, d.solver.dv, d.solver.v_max / d.solver.dv);
    return SettingsProblem{"solver.v_max / solver.dv", b};
  }
  if (!(d.solver.v_max / d.s <= 1e150)) {
    std::snprintf(b, sizeof b, "v_max / s = %.3g / s is beyond the solver's range (1e150 / s)", d.solver.v_max / d.s);
    return SettingsProblem{"solver.v_max / gait.s", b};
  }
  return std::nullopt;
}

namespace {

using detail::Array;
using detail::Entry;
using detail::Interval;
using detail::Run;
using Mask = Eigen::Array<bool, Eigen::Dynamic, 1>;
using detail::JointTable;
using detail::LawTable;
using detail::SampleStatics;
using detail::SpeedScratch;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kq = 0.25;  // kappa1 = kappa2 = 1/4 (4.10), (4.12)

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

// sqrt(a^2 + b^2) without overflow for any finite a, b.
inline double hyp(double a, double b) {
  a = std::abs(a);
  b = std::abs(b);
  const double m = std::max(a, b);
  if (m < 1e150) return std::sqrt(a * a + b * b);
  const double x = a / m, y = b / m;
  return m * std::sqrt(x * x + y * y);
}

// Pair k reads its law at sample n + N/2 (mod N) when shifted: two contiguous pieces.
// f(law_begin, out_begin, length) for each piece.
template <class F>
void for_pieces(const detail::PairView& pv, int N, F&& f) {
  if (!pv.shift) {
    f(0, 0, N + 1);
    return;
  }
  const int h = N / 2;
  f(h, 0, N - h);   // n = 0 .. N-h-1  ->  n + h
  f(0, N - h, h + 1);  // n = N-h .. N  ->  n + h - N
}

// ---- stage 1: the kinematic pass, one law at a time ------------------------------------------

// Foot law (3.6), (3.10), (3.11) in phase, inverse kinematics (1.5), rates, (2.5). Returns the
// first sample out of reach, or -1.
int compute_law(const Model& mo, int N, LawTable& L, Array* tmp) {
  const Design& d = mo.design;
  const int S = N + 1;
  const double l1 = d.l1, l2 = d.l2;
  const double s = d.s, tau = mo.tau1, x2 = L.x2;
  const double x1 = x2 - 0.5 * s;
  const double quarter = 0.25 - tau;
  const double W = s / (quarter * quarter);  // w T^2 (3.9)
  Array& ph = tmp[0];
  ph = Array::LinSpaced(S, 0.0, double(N)) / double(N);
  if (L.pair >= 2) ph += 0.5;
  ph = (ph >= 1.0).select(ph - 1.0, ph);  // leg_phase: reduced into [0, 1)
  // Foot position and phase derivatives, piece by piece of (3.10).
  Array& x = L.x;
  Array& dx = tmp[1];
  Array& ddx = tmp[2];
  Array& r2_ = tmp[6];
  r2_ = ph - 0.5 - tau;
  Array& r3_ = tmp[7];
  r3_ = ph - 1.0 + tau;
  x = (ph < 0.5).select(x2 - s * ph,
      (ph <= 0.5 + tau).select(x1 - s * (ph - 0.5),
      (ph <= 0.75).select(x1 - s * (ph - 0.5) + 0.5 * W * r2_ * r2_,
      (ph <= 1.0 - tau).select(x1 - s * (ph - 1.5) - 0.5 * W * r3_ * r3_, x1 - s * (ph - 1.5)))));
  dx = (ph <= 0.5 + tau || ph > 1.0 - tau).select(Array::Constant(S, -s),
       (ph <= 0.75).select(-s + W * r2_, -s - W * r3_));
  ddx = (ph <= 0.5 + tau || ph > 1.0 - tau).select(Array::Zero(S), (ph <= 0.75).select(Array::Constant(S, W), Array::Constant(S, -W)));
  L.supporting = ph < 0.5;
  // (3.11): lift on [1/2 + tau, 1 - tau]
  Array& y = tmp[3];
  Array& dy = tmp[4];
  Array& ddy = tmp[5];
  y.setConstant(S, -mo.h);
  dy.setZero(S);
  ddy.setZero(S);
  {
    const double om = std::numbers::pi / quarter, half = 0.5 * mo.lift;
    for (int n = 0; n < S; ++n) {
      const double p = ph[n];
      if (p >= 0.5 + tau && p <= 1.0 - tau) {
        const double arg = om * (p - 0.5 - tau);
        const double c = std::cos(arg), sn = std::sin(arg);
        y[n] = -mo.h + half * (1.0 - c);
        dy[n] = half * om * sn;
        ddy[n] = half * om * om * c;
      }
    }
  }
  // (1.5)
  Array& r2 = tmp[8];
  r2 = x * x + y * y;
  Array& A2 = tmp[9];
  A2 = 2.0 * (l1 * l1 + l2 * l2) * r2 - r2 * r2 - (l1 * l1 - l2 * l2) * (l1 * l1 - l2 * l2);
  const double scale = (l1 + l2) * (l1 + l2) * (l1 + l2) * (l1 + l2);
  const Mask bad = (r2 <= 0.0 || A2 < -1e-12 * scale || !(r2 == r2) || !(A2 == A2));
  if (bad.any())
    for (int n = 0; n < S; ++n)
      if (bad[n]) return n;
  A2 = A2.max(0.0);
  Array& A = tmp[10];
  A = A2.sqrt();
  const double g = L.gamma >= 0 ? 1.0 : -1.0;
  Array& k = tmp[11];
  k = r2 + l1 * l1 - l2 * l2;
  L.s1 = (x * k - g * y * A) / (2.0 * l1 * r2);
  L.c1 = -(y * k + g * x * A) / (2.0 * l1 * r2);
  L.s2 = g * A / (2.0 * l1 * l2);
  L.c2 = (r2 - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
  L.sp = L.s1 * L.c2 - L.c1 * L.s2;
  L.cp = L.c1 * L.c2 + L.s1 * L.s2;
  // Rates through the Jacobian of (1.4).
  {
    Array& j11 = tmp[12];
    j11 = l1 * L.c1 + l2 * L.cp;
    Array& j12 = tmp[13];
    j12 = -l2 * L.cp;
    Array& j21 = tmp[14];
    j21 = l1 * L.s1 + l2 * L.sp;
    Array& j22 = tmp[15];
    j22 = -l2 * L.sp;
    Array& det = tmp[16];
    det = l1 * l2 * L.s2;
    L.dq1 = (j22 * dx - j12 * dy) / det;
    L.dq2 = (-j21 * dx + j11 * dy) / det;
    Array& dp = tmp[17];
    dp = L.dq1 - L.dq2;
    Array& hx = tmp[18];
    hx = -l1 * L.s1 * L.dq1 * L.dq1 - l2 * L.sp * dp * dp;
    Array& hy = tmp[19];
    hy = l1 * L.c1 * L.dq1 * L.dq1 + l2 * L.cp * dp * dp;
    Array& bx = tmp[20];
    bx = ddx - hx;
    Array& by = tmp[21];
    by = ddy - hy;
    L.ddq1 = (j22 * bx - j12 * by) / det;
    L.ddq2 = (-j21 * bx + j11 * by) / det;
  }
  // (2.5) times (m1 + m2), its derivatives, and d2(Mx)/dtheta2.
  {
    const double m1 = d.m1, m2 = d.m2, a1 = d.a1, b1 = d.b1, a2 = mo.a2, b2 = mo.b2;
    const double k1 = m1 * a1 + m2 * l1;
    Array& u1 = tmp[22];
    u1 = a2 * L.cp - b2 * L.sp;
    Array& u2 = tmp[23];
    u2 = a2 * L.sp + b2 * L.cp;
    L.Mx = k1 * L.s1 + m1 * b1 * L.c1 + m2 * u2;
    Array& My = tmp[24];
    My = -k1 * L.c1 + m1 * b1 * L.s1 - m2 * u1;
    L.dMx1 = -My;
    L.dMy1 = L.Mx;
    L.dMx2 = -m2 * u1;
    L.dMy2 = -m2 * u2;
    Array& R1d = tmp[25];
    R1d = k1 * L.c1 - m1 * b1 * L.s1;
    Array& R1dd = tmp[26];
    R1dd = -(k1 * L.s1 + m1 * b1 * L.c1);
    Array& dp = tmp[17];
    dp = L.dq1 - L.dq2;
    Array& ddp = tmp[27];
    ddp = L.ddq1 - L.ddq2;
    L.Mx_dd = R1d * L.ddq1 + R1dd * L.dq1 * L.dq1 + m2 * u1 * ddp + (-m2 * u2) * dp * dp;
  }
  return -1;
}

// Motion terms of (2.16) per law sample (gravity apart).
void compute_motion_terms(const Model& mo, LawTable& L, Array* tmp) {
  const Design& d = mo.design;
  const double l1 = d.l1, l2 = d.l2, m2 = d.m2, a2 = mo.a2, b2 = mo.b2, I1 = d.I1, I2 = mo.I2;
  Array& c = tmp[28];
  c = a2 * L.c2 + b2 * L.s2;
  Array& cd = tmp[29];
  cd = -a2 * L.s2 + b2 * L.c2;  // dc/dq2
  Array& J11 = tmp[30];
  J11 = (I1 + I2 + m2 * l1 * l1) + (2.0 * m2 * l1) * c;
  Array& J12 = tmp[31];
  J12 = I2 + (m2 * l1) * c;
  L.inertial[0] = J11 * L.ddq1 - J12 * L.ddq2 + (m2 * l1) * cd * (2.0 * L.dq1 * L.dq2 - L.dq2 * L.dq2);
  L.inertial[1] = I2 * L.ddq2 - J12 * L.ddq1 - (m2 * l1) * cd * L.dq1 * L.dq1;
  L.arm_F[0] = -(l1 * L.c1 + l2 * L.cp);
  L.arm_F[1] = l2 * L.cp;
  L.arm_N[0] = -(l1 * L.s1 + l2 * L.sp);
  L.arm_N[1] = l2 * L.sp;
}

// Runs of samples with the same supporting plane (typically three: [0, N/2), [N/2, N), {N}).
void plane_runs(SpeedScratch& sc) {
  sc.runs.clear();
  const Eigen::ArrayXi& pl = sc.statics.plane;
  int start = 0;
  for (int n = 1; n <= sc.samples + 1; ++n)
    if (n == sc.samples + 1 || pl[n] != pl[start]) {
      sc.runs.push_back({start, n - start, pl[start]});
      start = n;
    }
}

// ---- stage 2: per-sample statics (4.7)-(4.22) ------------------------------------------------

// Copies law array `a` of pair k into `out`, aligned to the samples n.
void aligned(const SpeedScratch& sc, int k, int N, const Array& a, Array& out) {
  out.resize(N + 1);
  for_pieces(sc.pairs[k], N, [&](int l0, int o0, int len) { std::copy_n(a.data() + l0, len, out.data() + o0); });
}

void build_statics(const Model& mo, SpeedScratch& sc) {
  const Design& d = mo.design;
  const int N = sc.samples, S = N + 1;
  SampleStatics& st = sc.statics;
  Array& sum_Mx = sc.tmp[0];
  Array& xf = sc.tmp[1];  // x of the front pair's foot in the supporting plane
  Array& xr = sc.tmp[2];
  Array& t = sc.tmp[3];
  sum_Mx.setZero(S);
  st.D2.setZero(S);
  for (int k = 0; k < kPairs; ++k) {
    const LawTable& L = sc.laws[sc.pairs[k].law];
    for_pieces(sc.pairs[k], N, [&](int l0, int o0, int len) {
      sum_Mx.segment(o0, len) += 2.0 * L.Mx.segment(l0, len);  // both legs of a pair: same x-moment (3.2)
      st.D2.segment(o0, len) += 2.0 * L.Mx_dd.segment(l0, len);
    });
  }
  // The supporting plane per sample (pair (1,2) is never shifted), its runs, and per run the
  // current foot x of the plane's front and rear pairs.
  {
    const LawTable& L0 = sc.laws[sc.pairs[0].law];
    st.plane.resize(S);
    for (int n = 0; n < S; ++n) st.plane[n] = L0.supporting[n] ? 0 : 1;
    plane_runs(sc);
  }
  const double a = d.a, b = d.b, P = mo.P, cdl = mo.cos_delta;
  Array& Sv = sc.tmp[4];
  Array& sa = sc.tmp[5];
  Array& ca = sc.tmp[6];
  Array& num_r = sc.tmp[7];  // S - P (x_rear + b)
  Array& num_f = sc.tmp[8];  // S - P (x_front + a)
  Array& gap = sc.tmp[9];    // x_front - x_rear + a - b
  xf.resize(S);
  xr.resize(S);
  sa.resize(S);
  ca.resize(S);
  for (int pl = 0; pl < 2; ++pl) {
    const bool used = std::any_of(sc.runs.begin(), sc.runs.end(), [&](const Run& r) { return r.plane == pl; });
    if (!used) continue;
    aligned(sc, front_pair(pl), N, sc.laws[sc.pairs[front_pair(pl)].law].x, t);
    for (const Run& r : sc.runs)
      if (r.plane == pl) xf.segment(r.start, r.len) = t.segment(r.start, r.len);
    aligned(sc, rear_pair(pl), N, sc.laws[sc.pairs[rear_pair(pl)].law].x, t);
    for (const Run& r : sc.runs)
      if (r.plane == pl) {
        xr.segment(r.start, r.len) = t.segment(r.start, r.len);
        sa.segment(r.start, r.len).setConstant(mo.sin_alpha_plane[pl]);
        ca.segment(r.start, r.len).setConstant(mo.cos_alpha_plane[pl]);
      }
  }
  Sv = d.g * (sum_Mx + 4.0 * (d.m1 + d.m2) * (a + b));  // (4.7)
  num_r = Sv - P * (xr + b);
  num_f = Sv - P * (xf + a);
  gap = xf - xr + a - b;
  // (4.9)
  st.Phi[0] = num_r * cdl * sa / (2.0 * (xr - xf + b - a));
  st.Phi[1] = -st.Phi[0];
  st.Phi[2] = num_f * cdl * sa / (2.0 * gap);
  st.Phi[3] = -st.Phi[2];
  // (4.13) and the nu-term of (4.22): |X|/2 (1 + (-1)^(i-1) sign X), X = nu P cos(delta) cos(alpha);
  // for legs 1, 3 (5, 7) it is max(X, 0), for legs 2, 4 (6, 8) max(-X, 0).
  for (int side = 0; side < 2; ++side) {
    Array& X = sc.tmp[10];
    if (side == 0) X = num_r / (P * gap) * P * cdl * ca;
    else X = num_f / (P * (xr - xf + b - a)) * P * cdl * ca;
    st.N_offset[2 * side] = X.max(0.0);
    st.N_offset[2 * side + 1] = (-X).max(0.0);
  }
  // kappa 1/4: F = (Q0 + D2 u^2)/4 per pair, N = E(u)/mu + offset, E = sqrt(Phi^2 + F^2).
  const double f0 = kq * mo.P * mo.sin_delta;
  for (int side = 0; side < 2; ++side) {
    const Array& phi = st.Phi[2 * side];
    st.E0[side] = (phi * phi + f0 * f0).sqrt();
    for (int n = 0; n < S; ++n)
      if (!std::isfinite(st.E0[side][n])) st.E0[side][n] = hyp(phi[n], f0);
  }
}

// ---- stage 3: the coefficient table per pair and joint --------------------------------------

// The terms of (2.16) per pair and joint, aligned to the samples n; then, for kappa 1/4, a
// vector screen at the current bound U: per sample, whether some joint of some pair could leave
// its envelope on [0, U]. With kappa1 = 1/4, |E(u) - E(0)| <= |D2| u^2 / 4 (E is 1-Lipschitz in
// F), so the torque stays within M(0) - Klo u^2 .. M(0) + Kup u^2, Kup = B + |C| |D2|/4,
// Klo = -B + |C| |D2|/4; both legs of a pair share B, C, dq and E, only A differs.
void build_joint_table(const Model& mo, SpeedScratch& sc) {
  const int N = sc.samples, S = N + 1;
  for (int k = 0; k < kPairs; ++k) {
    const LawTable& L = sc.laws[sc.pairs[k].law];
    // Gravity: the partner leg's frame mirrors y (G2 = diag(1, -1, -1), ...), (1.1).
    const double gx = mo.g_leg[leg_of(k, 0)][0], gy = mo.g_leg[leg_of(k, 0)][1];
    for (int j = 0; j < 2; ++j) {
      JointTable& J = sc.joints[k][j];
      const Array& dMx = j == 0 ? L.dMx1 : L.dMx2;
      const Array& dMy = j == 0 ? L.dMy1 : L.dMy2;
      const Array& dq = j == 0 ? L.dq1 : L.dq2;
      const Array* src[4] = {&dq, &L.inertial[j], &L.arm_F[j], &L.arm_N[j]};
      JointTable::View* dst[4] = {&J.dq, &J.inertial, &J.arm_F, &J.arm_N};
      for (int f = 0; f < 4; ++f) {
        const double* data = src[f]->data();
        if (sc.pairs[k].shift) {
          aligned(sc, k, N, *src[f], J.own[f]);
          data = J.own[f].data();
        }
        new (dst[f]) JointTable::View(data, S);  // re-seat the view (Eigen's documented idiom)
      }
      J.grav_x.resize(S);
      J.grav_y.resize(S);
      for_pieces(sc.pairs[k], N, [&](int l0, int o0, int len) {
        J.grav_x.segment(o0, len) = -gx * dMx.segment(l0, len);
        J.grav_y.segment(o0, len) = -gy * dMy.segment(l0, len);
      });
    }
  }
}

// Samples (flag 1) where some entry may break on [0, U], kappa 1/4: the smallest margin of
// the bounds above against min(Mc, Mb, motor line at U) over the sample's entries.
void screen_quarter(const Model& mo, SpeedScratch& sc, double U) {
  const SampleStatics& st = sc.statics;
  const int S = sc.samples + 1;
  const double W = U * U, c1 = kq * mo.P * mo.sin_delta, inv_mu = 1.0 / mo.design.mu;
  Array& margin = sc.tmp[0];
  Array& kD2 = sc.tmp[1];   // D2 / 4
  Array& gN = sc.tmp[2];    // |D2| / (4 mu)
  Array* cE = &sc.tmp[3];   // [2] E0 / mu per side
  Array* NS = &sc.tmp[5];   // [2] mean nu-term of the side's two legs
  Array* ND = &sc.tmp[7];   // [2] half their difference
  margin.setConstant(S, kInf);
  kD2 = kq * st.D2;
  gN = (inv_mu * kq) * st.D2.abs();
  for (int side = 0; side < 2; ++side) {
    cE[side] = inv_mu * st.E0[side];
    NS[side] = 0.5 * (st.N_offset[2 * side] + st.N_offset[2 * side + 1]);
    ND[side] = 0.5 * (st.N_offset[2 * side] - st.N_offset[2 * side + 1]);
  }
  for (int k = 0; k < kPairs; ++k) {
    const int side = int(side_of_pair(k));
    for (int j = 0; j < 2; ++j) {
      const JointTable& J = sc.joints[k][j];
      const DriveLimits& dl = drive_of(mo, j);
      const double Mcb = std::min(dl.current_torque, dl.braking_torque);
      const double slope = dl.stall_torque / dl.max_speed * U;
      for (const Run& r : sc.runs) {
        const int a = r.start, len = r.len;
        const auto bound = (dl.stall_torque - slope * J.dq.segment(a, len).abs()).min(Mcb);
        const auto arm_N = J.arm_N.segment(a, len);
        if (plane_of_pair(k) == r.plane) {
          const auto mid = J.grav_x.segment(a, len) + J.arm_F.segment(a, len) * c1 +
                           arm_N * (cE[side].segment(a, len) + NS[side].segment(a, len));
          const auto hd = (J.grav_y.segment(a, len) + arm_N * ND[side].segment(a, len)).abs();
          const auto B = J.inertial.segment(a, len) + J.arm_F.segment(a, len) * kD2.segment(a, len);
          const auto g = arm_N.abs() * gN.segment(a, len);
          margin.segment(a, len) = margin.segment(a, len)
                                       .min(bound - (mid + hd + (B + g).max(0.0) * W))
                                       .min(bound + (mid - hd - (g - B).max(0.0) * W));
        } else {
          const auto hd = J.grav_y.segment(a, len).abs();
          const auto B = J.inertial.segment(a, len);
          margin.segment(a, len) = margin.segment(a, len)
                                       .min(bound - (J.grav_x.segment(a, len) + hd + B.max(0.0) * W))
                                       .min(bound + (J.grav_x.segment(a, len) - hd + B.min(0.0) * W));
        }
      }
    }
  }
  sc.flag = (margin > 0.0).select(Array::Zero(S), Array::Ones(S));  // NaN: flagged
}

// E(u) = sqrt(phi^2 + (f0 + f1 u^2)^2): the kappa-1/4 reaction term of one side at sample n.
struct Reaction {
  double phi = 0.0, f0 = 0.0, f1 = 0.0;
  double at(double u) const { return hyp(phi, f0 + f1 * (u * u)); }
};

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

// First u in (0, U] at which g turns negative, or +inf. Requires g(0) >= 0.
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

// Conditions of (5.6) for one leg, torque M(u) = A + B u^2 + C E(u), q' = u dq.
int joint_conditions(const DriveLimits& dl, double A, double B, double C, double dq, const Reaction& e, Condition* out) {
  const double Mc = dl.current_torque, Mb = dl.braking_torque, M0 = dl.stall_torque;
  const double k = M0 * std::abs(dq) / dl.max_speed;  // slope of the motor line in u
  auto upper = [&](double b0, double b1, LimitCondition kind) {  // b0 - b1 u - M >= 0
    return Condition{b0 - A, -b1, -B, -C, e, kind};
  };
  auto lower = [&](double b0, double b1, LimitCondition kind) {  // M + b0 - b1 u >= 0
    return Condition{A + b0, -b1, B, C, e, kind};
  };
  int n = 0;
  if (dq > 0.0) {
    out[n++] = upper(Mc, 0.0, LimitCondition::CurrentLimit);
    out[n++] = upper(M0, k, LimitCondition::MotorLine);
    out[n++] = lower(Mb, 0.0, LimitCondition::BrakingLimit);
  } else if (dq < 0.0) {
    out[n++] = upper(Mb, 0.0, LimitCondition::BrakingLimit);
    out[n++] = lower(Mc, 0.0, LimitCondition::CurrentLimit);
    out[n++] = lower(M0, k, LimitCondition::MotorLine);
  } else {
    out[n++] = upper(Mc, 0.0, LimitCondition::CurrentLimit);
    out[n++] = lower(Mc, 0.0, LimitCondition::CurrentLimit);
  }
  return n;
}

// The best candidate so far: smallest u; among equal u the first in (sample, pair, joint, leg,
// condition) order, the speed limit (5.5) before all.
struct Candidate {
  double u = kInf;
  long key = std::numeric_limits<long>::max();
  BindingLimit binding;
};
inline long entry_key(int n, int k, int j, int l, int m) { return (((long(n) * kPairs + k) * 2 + j) * 2 + l) * 4 + m; }

void take(Candidate& best, double u, long key, int n, int leg, int j, LimitCondition cond, int N) {
  if (u < best.u || (u == best.u && key < best.key)) {
    best.u = u;
    best.key = key;
    best.binding = {leg, j, cond, n, double(n) / double(N)};
  }
}

// Lower bound on the first u at which M(0) + dM(u) leaves [-(b0l - b1l u), b0u - b1u u] given
// |dM| grows at most as K u^2 upwards (Kup) and downwards (Klo): the positive root of
// K u^2 + b1 u = slack, elementwise.

// Lower bound on the first u > 0 at which a torque starting at M0 (within the envelope at rest)
// and moving by at most Kup u^2 upwards, Klo u^2 downwards, leaves (5.6): the smallest positive
// root of K u^2 + b1 u = slack over the conditions that apply for the sign of dq.
double violation_bound(double slack, double K, double b1) {
  const double s = std::max(slack, 0.0);
  if (K > 0.0) {
    const double den = b1 + std::sqrt(b1 * b1 + 4.0 * K * s);
    return den > 0.0 ? 2.0 * s / den : 0.0;
  }
  return b1 > 0.0 ? s / b1 : kInf;  // K <= 0: only the motor line's slope can close the slack
}
double entry_bound(const DriveLimits& dl, double dq, double M0, double Kup, double Klo) {
  const double kM = dl.stall_torque / dl.max_speed * std::abs(dq);
  double lb = std::min(violation_bound((dq < 0.0 ? dl.braking_torque : dl.current_torque) - M0, Kup, 0.0),
                       violation_bound(M0 + (dq > 0.0 ? dl.braking_torque : dl.current_torque), Klo, 0.0));
  if (dq > 0.0) lb = std::min(lb, violation_bound(dl.stall_torque - M0, Kup, kM));
  if (dq < 0.0) lb = std::min(lb, violation_bound(M0 + dl.stall_torque, Klo, kM));
  lb *= 1.0 - 1e-9;  // round-off in the bound itself
  return lb == lb ? lb : 0.0;  // NaN: no bound
}

// ---- stage 4: rest and the speed limit -------------------------------------------------------

// The speed limit (5.5) in closed form, u <= w0 / |dq|: the first sample and pair where |dq| is
// largest, per joint. Both legs of a pair share dq (3.2).
void speed_limit_bound(const Model& mo, const SpeedScratch& sc, Candidate& best) {
  const int N = sc.samples;
  for (int j = 0; j < 2; ++j) {
    double dq_max = 0.0;
    int n_max = -1, k_max = -1;
    for (int k = 0; k < kPairs; ++k) {
      Eigen::Index i;
      const double m = sc.joints[k][j].dq.abs().maxCoeff(&i);
      if (m > dq_max || (m == dq_max && m > 0.0 && (i < n_max || (i == n_max && k < k_max)))) {
        dq_max = m;
        n_max = int(i);
        k_max = k;
      }
    }
    if (n_max >= 0)
      take(best, drive_of(mo, j).max_speed / dq_max, j - 2, n_max, leg_of(k_max, 0), j, LimitCondition::SpeedLimit, N);
  }
}

// Reactions at u for the minmax rule at sample n: F and N by support place.
struct PlaceForces {
  double F[4], N[4];
};
PlaceForces minmax_forces(const Model& mo, const SampleStatics& st, int n, double u) {
  SupportStatics s;
  s.plane = st.plane[n];
  for (int i = 0; i < 4; ++i) {
    s.Phi[i] = st.Phi[i][n];
    s.N_offset[i] = st.N_offset[i][n];
  }
  const double Q = mo.P * mo.sin_delta + st.D2[n] * u * u;  // (4.1)
  const double k1 = choose_kappa(mo, s, Q);
  const double inv_mu = 1.0 / mo.design.mu;
  PlaceForces f;
  for (int j = 0; j < 4; ++j) {
    f.F[j] = (j < 2 ? k1 : 0.5 - k1) * Q;                                          // (4.10)
    f.N[j] = std::sqrt(s.Phi[j] * s.Phi[j] + f.F[j] * f.F[j]) * inv_mu + s.N_offset[j];  // (4.22)
  }
  return f;
}

// E(u) of side `side` at sample n, kappa 1/4.
inline Reaction reaction_of(const Model& mo, const SampleStatics& st, int n, int side) {
  return {st.Phi[2 * side][n], kq * mo.P * mo.sin_delta, kq * st.D2[n]};
}

// Kappa 1/4 coefficients of leg l of pair k, joint j at sample n: M(u) = A + B u^2 + C E(u).
struct QuarterCoefficients {
  double A, B, C;
};
inline QuarterCoefficients quarter_coefficients(const Model& mo, const SpeedScratch& sc, int n, int k, int j, int l) {
  const JointTable& J = sc.joints[k][j];
  const double grav = J.grav_x[n] + (l == 0 ? J.grav_y[n] : -J.grav_y[n]);
  if (sc.statics.plane[n] != plane_of_pair(k)) return {grav, J.inertial[n], 0.0};
  const double Q0 = mo.P * mo.sin_delta;
  return {grav + J.arm_F[n] * kq * Q0 + J.arm_N[n] * sc.statics.N_offset[support_place(k, l)][n],
          J.inertial[n] + J.arm_F[n] * kq * sc.statics.D2[n], J.arm_N[n] / mo.design.mu};
}

inline double torque_quarter(const Model& mo, const SpeedScratch& sc, int n, int k, int j, int l, double u) {
  const QuarterCoefficients c = quarter_coefficients(mo, sc, n, k, j, l);
  double M = c.A + c.B * u * u;
  if (c.C != 0.0) M += c.C * reaction_of(mo, sc.statics, n, int(side_of_pair(k))).at(u);
  return M;
}

// Torque of leg l of pair k, joint j at sample n for given minmax forces.
inline double torque_minmax(const SpeedScratch& sc, int n, int k, int j, int l, double u, const PlaceForces& f) {
  const JointTable& J = sc.joints[k][j];
  double M = J.inertial[n] * u * u + (J.grav_x[n] + (l == 0 ? J.grav_y[n] : -J.grav_y[n]));
  if (sc.statics.plane[n] == plane_of_pair(k)) {
    const int p = support_place(k, l);
    M += J.arm_F[n] * f.F[p] + J.arm_N[n] * f.N[p];
  }
  return M;
}

// All 16 torques of sample n at u into M[leg][joint], either rule.
void torques_at(const Model& mo, const SpeedScratch& sc, int n, double u, bool quarter, double (*M)[2]) {
  PlaceForces f{};
  if (!quarter) f = minmax_forces(mo, sc.statics, n, u);
  for (int k = 0; k < kPairs; ++k)
    for (int j = 0; j < 2; ++j)
      for (int l = 0; l < 2; ++l)
        M[leg_of(k, l)][j] = quarter ? torque_quarter(mo, sc, n, k, j, l, u) : torque_minmax(sc, n, k, j, l, u, f);
}

// At rest (u = 0, q' = 0) the envelope is |M| <= Mc: the first violation, if any. `flagged`:
// only samples the screen flagged can break (kappa 1/4, screen at any U >= 0).
std::optional<BindingLimit> rest_violation(const Model& mo, const SpeedScratch& sc, bool quarter, bool flagged) {
  const int N = sc.samples;
  double M[kLegs][2];
  for (int n = 0; n <= N; ++n) {
    if (flagged && sc.flag[n] == 0.0) continue;
    torques_at(mo, sc, n, 0.0, quarter, M);
    for (int k = 0; k < kPairs; ++k)
      for (int j = 0; j < 2; ++j)
        for (int l = 0; l < 2; ++l)
          if (!(std::abs(M[leg_of(k, l)][j]) <= drive_of(mo, j).current_torque))
            return BindingLimit{leg_of(k, l), j, LimitCondition::CurrentLimit, n, double(n) / double(N)};
  }
  return std::nullopt;
}

// ---- stage 5: kappa 1/4 ----------------------------------------------------------------------

// The screen at the bound U from (5.5) and the cap leaves few samples; their entries get a
// closed-form lower bound on their first violation (violation_bound) and are visited by
// increasing bound; an entry is solved exactly (first_violation: quadratic or quartic roots,
// polished on the condition itself) only while its bound is below the best root so far.
Candidate solve_quarter(const Model& mo, SpeedScratch& sc, Candidate best) {
  const int N = sc.samples;
  const SampleStatics& st = sc.statics;
  sc.entries.clear();
  for (int n = 0; n <= N; ++n) {
    if (sc.flag[n] == 0.0) continue;
    const double kD = kq * std::abs(st.D2[n]);
    for (int k = 0; k < kPairs; ++k) {
      const double E0 = st.E0[int(side_of_pair(k))][n];
      for (int j = 0; j < 2; ++j)
        for (int l = 0; l < 2; ++l) {
          const QuarterCoefficients c = quarter_coefficients(mo, sc, n, k, j, l);
          const double growth = std::abs(c.C) * kD;
          const double lb = entry_bound(drive_of(mo, j), sc.joints[k][j].dq[n], c.A + c.C * E0, c.B + growth, growth - c.B);
          if (lb < best.u) sc.entries.push_back({lb, n, k, j, l});
        }
    }
  }
  std::sort(sc.entries.begin(), sc.entries.end(), [](const Entry& x, const Entry& y) { return x.lb < y.lb; });
  Condition conds[3];
  for (const Entry& e : sc.entries) {
    if (!(e.lb < best.u)) break;
    const QuarterCoefficients c = quarter_coefficients(mo, sc, e.n, e.k, e.j, e.l);
    const Reaction r = c.C != 0.0 ? reaction_of(mo, st, e.n, int(side_of_pair(e.k))) : Reaction{};
    const int nc = joint_conditions(drive_of(mo, e.j), c.A, c.B, c.C, sc.joints[e.k][e.j].dq[e.n], r, conds);
    for (int m = 0; m < nc; ++m)
      take(best, first_violation(conds[m], best.u), entry_key(e.n, e.k, e.j, e.l, m), e.n, leg_of(e.k, e.l), e.j,
           conds[m].kind, N);
  }
  return best;
}

// ---- stage 6: kappa "minmax" -----------------------------------------------------------------

// kappa1 in [0, 1/2] minimising max N (4.22), in closed form per instant (choose_kappa: at a
// bound, or the interior value equalising the pairs' largest normal forces). With Q = P sin(delta)
// + D2 u^2 and F1 + F3 = Q/2 the minimiser moves each pair's F with 0 <= dF/dQ <= 1/2, and N
// follows F with slope <= 1/mu, so |M(u) - M(0)| <= (|inertial| + (|arm_F| + |arm_N|/mu) |D2|/2) u^2:
// closed-form lower bounds on each entry's first violation prune samples and entries. A sample
// that may bind is searched for the first sign change of its smallest slack h_n(u) (over the
// entries that can break below the best root) by certified subdivision with an explicit
// interval stack: [a, b] holds no root when h(a) + h(b) > L (b - a), L the Lipschitz constant
// of h_n on [0, U]; otherwise it is split, left half first, down to a width kRootTol U.
constexpr double kRootTol = 1e-13;

Candidate solve_minmax(const Model& mo, SpeedScratch& sc, Candidate best) {
  const int N = sc.samples;
  const SampleStatics& st = sc.statics;
  const double inv_mu = 1.0 / mo.design.mu;
  // Per sample: entries with their growth constant and lower bound, smallest bound first.
  sc.entries.clear();
  sc.growth.resize(std::size_t(N + 1) * kPairs * 2);
  std::vector<std::pair<double, int>>& order = sc.order;
  order.clear();
  for (int n = 0; n <= N; ++n) {
    const PlaceForces f = minmax_forces(mo, st, n, 0.0);
    const double hD = 0.5 * std::abs(st.D2[n]);
    double lb_min = kInf;
    for (int k = 0; k < kPairs; ++k)
      for (int j = 0; j < 2; ++j) {
        const JointTable& J = sc.joints[k][j];
        const bool loaded = st.plane[n] == plane_of_pair(k);
        const double K = std::abs(J.inertial[n]) + (loaded ? (std::abs(J.arm_F[n]) + std::abs(J.arm_N[n]) * inv_mu) * hD : 0.0);
        sc.growth[(std::size_t(n) * kPairs + k) * 2 + j] = K;
        for (int l = 0; l < 2; ++l) {
          const double lb = entry_bound(drive_of(mo, j), J.dq[n], torque_minmax(sc, n, k, j, l, 0.0, f), K, K);
          lb_min = std::min(lb_min, lb);
          sc.entries.push_back({lb, n, k, j, l});
        }
      }
    if (lb_min < best.u) order.emplace_back(lb_min, n);
  }
  std::sort(order.begin(), order.end());
  std::vector<Interval>& stack = sc.stack;
  for (const auto& [bound, n] : order) {
    const double U = best.u;
    if (!(bound < U)) break;
    // Entries that can break below U, and the Lipschitz constant of their smallest slack.
    int active[kPairs * 4][3];
    int na = 0;
    double L = 0.0;
    for (int i = 0; i < kPairs * 4; ++i) {
      const Entry& e = sc.entries[std::size_t(n) * kPairs * 4 + i];
      if (!(e.lb < U)) continue;
      active[na][0] = e.k;
      active[na][1] = e.j;
      active[na][2] = e.l;
      ++na;
      const DriveLimits& dl = drive_of(mo, e.j);
      const double K = sc.growth[(std::size_t(n) * kPairs + e.k) * 2 + e.j];
      L = std::max(L, 2.0 * U * K + dl.stall_torque * std::abs(sc.joints[e.k][e.j].dq[n]) / dl.max_speed);
    }
    L *= 1.0 + 1e-12;  // round-off in the bound itself
    auto slack = [&](double u, int* which, LimitCondition* cond) {
      const PlaceForces f = minmax_forces(mo, st, n, u);
      double h = kInf;
      for (int i = 0; i < na; ++i) {
        const int k = active[i][0], j = active[i][1], l = active[i][2];
        const double M = torque_minmax(sc, n, k, j, l, u, f);
        const EnvelopeSlack s = envelope_slack(drive_of(mo, j), u * sc.joints[k][j].dq[n], M);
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
      const int k = active[which][0], j = active[which][1], l = active[which][2];
      take(best, root, entry_key(n, k, j, l, 0), n, leg_of(k, l), j, cond, N);
    }
  }
  return best;
}

// ---- margins ---------------------------------------------------------------------------------

// Margins at u for every joint: smallest slack over samples.
void fill_margins(const Model& mo, const SpeedScratch& sc, double u, SpeedResult& r) {
  const int N = sc.samples;
  const bool quarter = mo.design.solver.kappa == KappaRule::Quarter;
  for (auto& a : r.speed_margin) a = {kInf, kInf};
  for (auto& a : r.torque_margin) a = {kInf, kInf};
  double M[kLegs][2];
  for (int n = 0; n <= N; ++n) {
    torques_at(mo, sc, n, u, quarter, M);
    for (int k = 0; k < kPairs; ++k)
      for (int j = 0; j < 2; ++j)
        for (int l = 0; l < 2; ++l) {
          const int i = leg_of(k, l);
          const EnvelopeSlack s = envelope_slack(drive_of(mo, j), u * sc.joints[k][j].dq[n], M[i][j]);
          r.speed_margin[i][j] = std::min(r.speed_margin[i][j], s.speed);
          r.torque_margin[i][j] = std::min(r.torque_margin[i][j], s.torque);
        }
  }
}

// Gait constraints, the kinematic pass and the tables; an infeasible result, or nullopt.
std::optional<SpeedResult> prepare(const Model& mo, SpeedWorkspace& ws, bool explain) {
  const GaitCheck gc = check_gait(mo, explain);
  if (!gc.feasible) return infeasible(gc.condition);
  SpeedScratch& sc = ws.scratch();
  if (!kinematic_pass(mo, ws)) {
    if (!explain) return infeasible("");
    char b[128];
    std::snprintf(b, sizeof b, "(1.6) foot of pair %d out of reach at t/T = %.6g", sc.bad_pair + 1,
                  double(sc.bad_sample) / mo.design.solver.samples);
    return infeasible(b);
  }
  for (int l = 0; l < sc.n_laws; ++l) compute_motion_terms(mo, sc.laws[l], sc.tmp);
  build_statics(mo, sc);
  build_joint_table(mo, sc);
  return std::nullopt;
}

}  // namespace

// ---- public entry points ---------------------------------------------------------------------

bool kinematic_pass(const Model& mo, SpeedWorkspace& ws) {
  const Design& d = mo.design;
  SpeedScratch& sc = ws.scratch();
  const int N = d.solver.samples;
  sc.samples = N;
  // Distinct foot laws: pairs with the same x2 and gamma share one; pairs (5,6), (7,8) read it
  // half a period later when N is even (the phases n/N + 1/2 are then samples too).
  sc.n_laws = 0;
  for (int k = 0; k < kPairs; ++k) {
    const bool shifted = k >= 2 && N % 2 == 0;
    int found = -1;
    for (int l = 0; l < sc.n_laws; ++l)
      if (sc.laws[l].x2 == d.x2[k] && sc.laws[l].gamma == d.gamma[k] && (sc.laws[l].pair >= 2) == (k >= 2 && !shifted))
        found = l;
    if (found < 0) {
      found = sc.n_laws++;
      sc.laws[found].x2 = d.x2[k];
      sc.laws[found].gamma = d.gamma[k];
      sc.laws[found].pair = shifted ? 0 : k;
    }
    sc.pairs[k] = {found, shifted};
  }
  sc.bad_sample = sc.bad_pair = -1;
  for (int l = 0; l < sc.n_laws; ++l) {
    const int bad = compute_law(mo, N, sc.laws[l], sc.tmp);
    if (bad >= 0) {
      sc.bad_sample = bad;
      sc.bad_pair = sc.laws[l].pair;
      return false;
    }
  }
  return true;
}

SpeedResult max_speed_exact(const Model& mo, SpeedWorkspace& ws, const SpeedOptions& options) {
  const Design& d = mo.design;
  if (auto bad = prepare(mo, ws, options.explain)) return *bad;
  SpeedScratch& sc = ws.scratch();
  const bool quarter = d.solver.kappa == KappaRule::Quarter;
  SpeedResult r;
  r.feasible = true;
  r.trials = 1;
  Candidate best;
  best.u = d.solver.v_max / d.s;  // the cap, in u = v/s
  speed_limit_bound(mo, sc, best);  // (5.5)
  // Kappa 1/4: the screen at that bound also tells which samples can break at rest.
  if (quarter) screen_quarter(mo, sc, best.u);
  if (const auto rest = rest_violation(mo, sc, quarter, quarter)) {
    r.status = SpeedStatus::AtRest;
    r.V = r.V_exact = 0.0;
    r.binding = *rest;
    if (options.margins) fill_margins(mo, sc, 0.0, r);
    return r;
  }
  best = quarter ? solve_quarter(mo, sc, best) : solve_minmax(mo, sc, best);  // (5.6)
  if (best.binding.leg < 0) {
    r.status = SpeedStatus::Capped;
    r.V_exact = r.V = d.solver.v_max;
    best.u = d.solver.v_max / d.s;
  } else {
    r.V_exact = best.u * d.s;
    r.V = round_down_to_dv(r.V_exact, d.solver.dv);
    r.status = r.V > 0.0 || r.V_exact <= 0.0 ? SpeedStatus::Feasible : SpeedStatus::BelowDv;
    r.binding = best.binding;
  }
  if (options.margins) fill_margins(mo, sc, best.u, r);
  return r;
}

SpeedResult max_speed_scan(const Model& mo, const SpeedOptions& options) {
  SpeedWorkspace ws;
  if (auto bad = prepare(mo, ws, true)) return *bad;
  const SpeedScratch& sc = ws.scratch();
  const Design& d = mo.design;
  const bool quarter = d.solver.kappa == KappaRule::Quarter;
  SpeedResult r;
  r.feasible = true;
  r.V_exact = std::nan("");
  if (const auto rest = rest_violation(mo, sc, quarter, false)) {  // v_0 = 0
    r.status = SpeedStatus::AtRest;
    r.V = 0.0;
    r.binding = *rest;
    fill_margins(mo, sc, 0.0, r);
    return r;
  }
  // v_k = k dv until a limit breaks; V = v_(K-1) (section 5).
  StepTrajectory last;
  for (long k = 1;; ++k) {
    if (options.stop && options.stop->load(std::memory_order_relaxed)) {
      r.interrupted = true;
      r.V = std::nan("");
      return r;
    }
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
      r.V = double(k - 1) * d.solver.dv;
      r.status = k > 1 ? SpeedStatus::Feasible : SpeedStatus::BelowDv;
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
    fill_margins(mo, sc, 0.0, r);
  }
  return r;
}

SpeedResult max_speed(const Model& mo, SpeedWorkspace& ws, const SpeedOptions& options) {
  return mo.design.solver.mode == SpeedMode::Scan ? max_speed_scan(mo, options) : max_speed_exact(mo, ws, options);
}

SpeedResult max_speed(const Model& mo) {
  SpeedWorkspace ws;
  return max_speed(mo, ws);
}

}  // namespace pw
