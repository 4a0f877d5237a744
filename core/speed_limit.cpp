// pipewalker/core/speed_limit.cpp — exact V in named stages, and the paper's scan.
//
//   kinematic_pass      foot laws (3.6), (3.10), (3.11) -> (1.5) -> rates -> (2.5), per law  [SoA]
//   build_statics       per sample: S (4.7), Phi (4.9), nu (4.13), the nu-term of (4.22)    [SoA]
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
#include <cstring>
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
using detail::LawTable;
using detail::PairConstants;
using detail::Segment;
using detail::SampleStatics;
using detail::SpeedScratch;

constexpr double kInf = std::numeric_limits<double>::infinity();

// Plain loops over samples that the compiler vectorises: on x86-64 an AVX2 copy besides the
// baseline one, picked at load time by the CPU (glibc ifunc). AVX2 without FMA rounds every
// operation as SSE2 does, so results are bit for bit the same. Builds for the native
// instruction set (PIPEWALKER_NATIVE) already have the wider vectors.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__AVX2__) && !defined(__clang__)
#define PW_SIMD_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define PW_SIMD_CLONES
#endif
// The loop's iterations are independent (its pointers never overlap): vectorise without checks.
#if defined(__clang__)
#define PW_IVDEP _Pragma("clang loop vectorize(assume_safety)")
#elif defined(__GNUC__)
#define PW_IVDEP _Pragma("GCC ivdep")
#else
#define PW_IVDEP
#endif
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
struct MotionConstants {
  double l1, l2, m2, a2, b2, I2;
  double J11_0, m2l1, two_m2l1;  // I1 + I2 + m2 l1^2, m2 l1, 2 m2 l1
};
struct MotionIn {
  const double *s1, *c1, *s2, *c2, *sp, *cp, *dq1, *dq2, *ddq1, *ddq2;
};
struct MotionOut {
  double *inertial0, *inertial1, *arm_F0, *arm_F1, *arm_N0, *arm_N1;
};
// (2.16) per sample in one loop (the former array expressions' operation order).
PW_SIMD_CLONES void motion_terms(const MotionConstants& k, const MotionIn& in, int S, const MotionOut& out) {
  const double *__restrict s1 = in.s1, *__restrict c1 = in.c1, *__restrict s2 = in.s2, *__restrict c2 = in.c2;
  const double *__restrict sp = in.sp, *__restrict cp = in.cp, *__restrict dq1 = in.dq1, *__restrict dq2 = in.dq2;
  const double *__restrict ddq1 = in.ddq1, *__restrict ddq2 = in.ddq2;
  double *__restrict in0 = out.inertial0, *__restrict in1 = out.inertial1, *__restrict aF0 = out.arm_F0;
  double *__restrict aF1 = out.arm_F1, *__restrict aN0 = out.arm_N0, *__restrict aN1 = out.arm_N1;
  const double l1 = k.l1, l2 = k.l2, a2 = k.a2, b2 = k.b2, I2 = k.I2, J11_0 = k.J11_0, m2l1 = k.m2l1, two_m2l1 = k.two_m2l1;
  PW_IVDEP
  for (int i = 0; i < S; ++i) {
    const double c = a2 * c2[i] + b2 * s2[i];
    const double cd = -a2 * s2[i] + b2 * c2[i];  // dc/dq2
    const double J11 = J11_0 + two_m2l1 * c, J12 = I2 + m2l1 * c;
    in0[i] = J11 * ddq1[i] - J12 * ddq2[i] + m2l1 * cd * (2.0 * dq1[i] * dq2[i] - dq2[i] * dq2[i]);
    in1[i] = I2 * ddq2[i] - J12 * ddq1[i] - m2l1 * cd * dq1[i] * dq1[i];
    aF0[i] = -(l1 * c1[i] + l2 * cp[i]);
    aF1[i] = l2 * cp[i];
    aN0[i] = -(l1 * s1[i] + l2 * sp[i]);
    aN1[i] = l2 * sp[i];
  }
}

// Motion terms of (2.16) per law sample (gravity apart): J q'' + Coriolis in theta, and the
// arms of F and N, per joint.
void compute_motion_terms(const Model& mo, LawTable& L) {
  const Design& d = mo.design;
  const int S = int(L.s1.size());
  const MotionConstants k{d.l1, d.l2, d.m2, mo.a2, mo.b2, mo.I2,
                          (d.I1 + mo.I2 + d.m2 * d.l1 * d.l1), d.m2 * d.l1, 2.0 * d.m2 * d.l1};
  for (int j = 0; j < 2; ++j) {
    L.inertial[j].resize(S);
    L.arm_F[j].resize(S);
    L.arm_N[j].resize(S);
  }
  motion_terms(k, {L.s1.data(), L.c1.data(), L.s2.data(), L.c2.data(), L.sp.data(), L.cp.data(), L.dq1.data(),
                   L.dq2.data(), L.ddq1.data(), L.ddq2.data()},
               S,
               {L.inertial[0].data(), L.inertial[1].data(), L.arm_F[0].data(), L.arm_F[1].data(), L.arm_N[0].data(),
                L.arm_N[1].data()});
}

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
  for (const detail::PairView& pv : sc.pairs) shifted = shifted || pv.shift;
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

// Law arrays by joint.
inline const Array& dq_of(const LawTable& L, int j) { return j == 0 ? L.dq1 : L.dq2; }
inline const Array& dMx_of(const LawTable& L, int j) { return j == 0 ? L.dMx1 : L.dMx2; }
inline const Array& dMy_of(const LawTable& L, int j) { return j == 0 ? L.dMy1 : L.dMy2; }

// Law sample that pair k reads at sample n.
inline int law_index(const SpeedScratch& sc, int k, int n) {
  if (!sc.pairs[k].shift) return n;
  const int N = sc.samples, h = N / 2;
  return n < N - h ? n + h : n + h - N;
}

// The kappa 1/4 screen's columns: bit 2k + j of fail_mask[n].
constexpr int column_bit(int k, int j) { return 2 * k + j; }
inline int failed_columns(const SpeedScratch& sc, int n) { return int(sc.fail_mask[n]); }

inline double dq_at(const SpeedScratch& sc, int k, int j, int n) {
  return dq_of(sc.laws[sc.pairs[k].law], j)[law_index(sc, k, n)];
}

// The terms of (2.16) of pair k, joint j at sample n (the scalar stages' view of the laws).
struct JointAt {
  double dq, inertial, arm_F, arm_N, grav_x, grav_y;
};
// ... at law sample i (a segment's n + offset[k]).
inline JointAt joint_at_law(const SpeedScratch& sc, int k, int j, int i) {
  const LawTable& L = sc.laws[sc.pairs[k].law];
  const PairConstants& g = sc.gravity[k];
  return {dq_of(L, j)[i], L.inertial[j][i], L.arm_F[j][i], L.arm_N[j][i], -g.gx * dMx_of(L, j)[i],
          -g.gy * dMy_of(L, j)[i]};
}
inline JointAt joint_at(const SpeedScratch& sc, int k, int j, int n) { return joint_at_law(sc, k, j, law_index(sc, k, n)); }

// ---- stage 2: per-sample statics (4.7)-(4.22) ------------------------------------------------

// One segment of the statics, sample by sample: the law arrays each pair reads there [len each]
// and the segment's plane. The scalar formulas' operation order, so the values are those of
// core/reactions.
struct StaticsSegment {
  const double* Mx[kPairs];     // (2.5) of each pair's foot law
  const double* Mx_dd[kPairs];  // its d2/dtheta2
  const double *x_front, *x_rear;  // foot x of the plane's front and rear pairs [m]
  double sin_alpha, cos_alpha;     // the plane's inclination
};
struct StaticsConstants {
  double g, mass_term, a, b, P, cos_delta, f0, inv_mu;  // mass_term = 4 (m1 + m2) (a + b) of (4.7)
};
struct StaticsOut {
  double *D2, *Phi[4], *N_offset[4], *E0[2];
  double *cEN[2], *ND[2], *kD2, *gN;  // the kappa 1/4 screen's terms (SampleStatics)
};

// Returns the number of samples whose E0 is not finite (the caller recomputes them).
PW_SIMD_CLONES double statics_segment(const StaticsSegment& in, const StaticsConstants& c, int len, const StaticsOut& out) {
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
  const double inv_mu = c.inv_mu, gN_scale = c.inv_mu * kq;
  const double sa = in.sin_alpha, ca = in.cos_alpha, a = c.a, b = c.b, P = c.P, cdl = c.cos_delta, f0f0 = c.f0 * c.f0;
  const double grav = c.g, mass_term = c.mass_term;
  double nonfinite = 0.0;
  PW_IVDEP
  for (int i = 0; i < len; ++i) {
    const double sum_Mx = 2.0 * Mx0[i] + 2.0 * Mx1[i] + 2.0 * Mx2[i] + 2.0 * Mx3[i];
    const double d2 = 2.0 * Md0[i] + 2.0 * Md1[i] + 2.0 * Md2[i] + 2.0 * Md3[i];
    D2[i] = d2;
    const double Sv = grav * (sum_Mx + mass_term);  // (4.7)
    const double num_r = Sv - P * (xr[i] + b);       // S - P (x_rear + b)
    const double num_f = Sv - P * (xf[i] + a);       // S - P (x_front + a)
    const double gap = xf[i] - xr[i] + a - b;
    const double rgap = xr[i] - xf[i] + b - a;
    // (4.9)
    const double phi_f = num_r * cdl * sa / (2.0 * rgap), phi_r = num_f * cdl * sa / (2.0 * gap);
    Phi0[i] = phi_f;
    Phi1[i] = -phi_f;
    Phi2[i] = phi_r;
    Phi3[i] = -phi_r;
    // (4.13) and the nu-term of (4.22): |X|/2 (1 + (-1)^(i-1) sign X), X = nu P cos(delta)
    // cos(alpha); for legs 1, 3 (5, 7) it is max(X, 0), for legs 2, 4 (6, 8) max(-X, 0).
    const double Xf = num_r / (P * gap) * P * cdl * ca, Xr = num_f / (P * rgap) * P * cdl * ca;
    N0[i] = Xf > 0.0 ? Xf : 0.0;
    N1[i] = -Xf > 0.0 ? -Xf : 0.0;
    N2[i] = Xr > 0.0 ? Xr : 0.0;
    N3[i] = -Xr > 0.0 ? -Xr : 0.0;
    const double n0 = N0[i], n1 = N1[i], n2 = N2[i], n3 = N3[i];  // (as stored: GCC if-converts these)
    // kappa 1/4: F = (Q0 + D2 u^2)/4 per pair, N = E(u)/mu + offset, E = sqrt(Phi^2 + F^2).
    const double ef = std::sqrt(phi_f * phi_f + f0f0), er = std::sqrt(phi_r * phi_r + f0f0);
    E0f[i] = ef;
    E0r[i] = er;
    cENf[i] = inv_mu * ef + 0.5 * (n0 + n1);
    cENr[i] = inv_mu * er + 0.5 * (n2 + n3);
    NDf[i] = 0.5 * (n0 - n1);
    NDr[i] = 0.5 * (n2 - n3);
    kD2[i] = kq * d2;
    gN[i] = gN_scale * std::abs(d2);
    nonfinite += (std::abs(ef) <= std::numeric_limits<double>::max() ? 0.0 : 1.0) +
                 (std::abs(er) <= std::numeric_limits<double>::max() ? 0.0 : 1.0);
  }
  return nonfinite;
}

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
  const double f0 = kq * mo.P * mo.sin_delta;
  const StaticsConstants c{d.g, 4.0 * (d.m1 + d.m2) * (d.a + d.b), d.a, d.b, mo.P, mo.cos_delta, f0, 1.0 / d.mu};
  double nonfinite = 0.0;
  for (const Segment& g : sc.segments) {
    const int a = g.start;
    StaticsSegment in{};
    for (int k = 0; k < kPairs; ++k) {
      const LawTable& L = sc.laws[sc.pairs[k].law];
      in.Mx[k] = L.Mx.data() + a + g.offset[k];
      in.Mx_dd[k] = L.Mx_dd.data() + a + g.offset[k];
    }
    const int kf = front_pair(g.plane), kr = rear_pair(g.plane);
    in.x_front = sc.laws[sc.pairs[kf].law].x.data() + a + g.offset[kf];
    in.x_rear = sc.laws[sc.pairs[kr].law].x.data() + a + g.offset[kr];
    in.sin_alpha = mo.sin_alpha_plane[g.plane];
    in.cos_alpha = mo.cos_alpha_plane[g.plane];
    const StaticsOut out{st.D2.data() + a,
                         {st.Phi[0].data() + a, st.Phi[1].data() + a, st.Phi[2].data() + a, st.Phi[3].data() + a},
                         {st.N_offset[0].data() + a, st.N_offset[1].data() + a, st.N_offset[2].data() + a,
                          st.N_offset[3].data() + a},
                         {st.E0[0].data() + a, st.E0[1].data() + a},
                         {st.cEN[0].data() + a, st.cEN[1].data() + a},
                         {st.ND[0].data() + a, st.ND[1].data() + a},
                         st.kD2.data() + a,
                         st.gN.data() + a};
    nonfinite += statics_segment(in, c, g.len, out);
  }
  if (nonfinite > 0.0)  // overflow in Phi^2: the scaled hypotenuse
    for (int side = 0; side < 2; ++side)
      for (int n = 0; n < S; ++n)
        if (!std::isfinite(st.E0[side][n])) {
          st.E0[side][n] = hyp(st.Phi[2 * side][n], f0);
          st.cEN[side][n] = c.inv_mu * st.E0[side][n] + 0.5 * (st.N_offset[2 * side][n] + st.N_offset[2 * side + 1][n]);
        }
}

// ---- stage 3: the kappa 1/4 screen -----------------------------------------------------------

// The terms of (2.16) per pair and joint are read from the laws in place, segment by segment;
// for kappa 1/4, a vector screen at the current bound U tells per sample whether some joint of
// some pair could leave its envelope on [0, U]. With kappa1 = 1/4, |E(u) - E(0)| <= |D2| u^2 / 4
// (E is 1-Lipschitz in F), so the torque stays within M(0) - Klo u^2 .. M(0) + Kup u^2,
// Kup = B + |C| |D2|/4, Klo = -B + |C| |D2|/4; both legs of a pair share B, C, dq and E, only A
// differs.
// The samples with a nonzero fail mask, ascending.
void list_flagged(SpeedScratch& sc) {
  sc.flagged.clear();
  const int S = sc.samples + 1;
  for (int n = 0; n < S; ++n)
    if (sc.fail_mask[n] != 0.0) sc.flagged.push_back(n);
}

// One (pair, joint) column of the screen over a segment: the law's arrays at the pair's offset
// [len each], its gravity, and its drive's envelope at U.
struct ScreenColumn {
  const double *dq, *dMx, *dMy, *inertial, *arm_F, *arm_N;
  double gx, gy;
  double M0, slope, Mcb;  // stall torque, motor line slope at U (per |dq|), min(Mc, Mb)
};

// Calls f(k, j, column, loaded) for every (pair, joint) column of segment sg, its envelope at U;
// `loaded`: the pair is in the supporting plane there.
template <class F>
void for_each_column(const Model& mo, const SpeedScratch& sc, const Segment& sg, double U, F&& f) {
  for (int k = 0; k < kPairs; ++k) {
    const LawTable& L = sc.laws[sc.pairs[k].law];
    const int o = sg.start + sg.offset[k];
    for (int j = 0; j < 2; ++j) {
      const DriveLimits& dl = drive_of(mo, j);
      const ScreenColumn col{dq_of(L, j).data() + o, dMx_of(L, j).data() + o, dMy_of(L, j).data() + o,
                             L.inertial[j].data() + o, L.arm_F[j].data() + o, L.arm_N[j].data() + o,
                             sc.gravity[k].gx, sc.gravity[k].gy,
                             dl.stall_torque, dl.stall_torque / dl.max_speed * U,
                             std::min(dl.current_torque, dl.braking_torque)};
      f(k, j, col, plane_of_pair(k) == sg.plane);
    }
  }
}

// The kappa 1/4 reaction terms of one side of the supporting plane, per sample [len each]:
// cEN = E0/mu + the mean nu-term of the side's two legs, ND = half their difference; and
// kD2 = D2/4, gN = |D2|/(4 mu) for both sides.
struct ScreenSide {
  const double *cEN, *ND, *kD2, *gN;
};

// Adds `bit` to fail[i] where column c may leave its envelope on [0, U] (W = U^2): its torque
// bounds M(0) + Kup u^2 above and M(0) - Klo u^2 below against min(Mc, Mb, motor line at U);
// a NaN fails. Compiled twice (AVX2 and the build's baseline, chosen when
// the program loads): without FMA both give the same bits, so the flags never depend on the CPU.
template <bool kLoaded>
PW_SIMD_CLONES void screen_column(const ScreenColumn& c, const ScreenSide& s, int len, double W, double c1, double bit,
                                  double* __restrict fail) {
  const double *__restrict dq = c.dq, *__restrict dMx = c.dMx, *__restrict dMy = c.dMy;
  const double *__restrict inertial = c.inertial, *__restrict arm_F = c.arm_F, *__restrict arm_N = c.arm_N;
  const double *__restrict cEN = s.cEN, *__restrict ND = s.ND, *__restrict kD2 = s.kD2, *__restrict gN = s.gN;
  const double gx = c.gx, gy = c.gy, M0 = c.M0, slope = c.slope, Mcb = c.Mcb;
  for (int i = 0; i < len; ++i) {
    const double bound = std::min(M0 - slope * std::abs(dq[i]), Mcb);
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

// Which columns (pair, joint) may break on [0, U] at which samples, kappa 1/4: per sample the
// bits 2k + j of fail_mask, and the list of samples with any. Per segment, the side terms once,
// then each column over the segment's samples.
void screen_quarter(const Model& mo, SpeedScratch& sc, double U) {
  const SampleStatics& st = sc.statics;
  const int S = sc.samples + 1;
  const double W = U * U, c1 = kq * mo.P * mo.sin_delta;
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

// The minmax rule's screen: a column (k, j) of a loaded pair has, per leg l, M(u) within
// M_l(0) +- K u^2 with K = |inertial| + (|arm_F| + |arm_N| / mu) |D2| / 2 (see solve_minmax);
// a swinging one K = |inertial|. Reactions at u = 0 from build_rest_forces, by support place.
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
  const double gx = c.gx, gy = c.gy, M0 = c.M0, slope = c.slope, Mcb = c.Mcb;
  for (int i = 0; i < len; ++i) {
    const double bound = std::min(M0 - slope * std::abs(dq[i]), Mcb);
    const double grav_x = -gx * dMx[i], grav_y = -gy * dMy[i];
    double m0 = grav_x + grav_y, m1 = grav_x - grav_y, K = std::abs(inertial[i]);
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

void screen_minmax(const Model& mo, SpeedScratch& sc, double U) {
  const int S = sc.samples + 1;
  const double W = U * U, inv_mu = 1.0 / mo.design.mu;
  Array& fail = sc.fail_mask;
  Array& hD = sc.tmp[1];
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

// Minmax reactions at u = 0 for every sample (the rest check and the minmax screen share them).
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
inline PlaceForces rest_forces(const SpeedScratch& sc, int n) {
  PlaceForces f;
  for (int p = 0; p < 4; ++p) {
    f.F[p] = sc.rest_F[p][n];
    f.N[p] = sc.rest_N[p][n];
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
inline QuarterCoefficients quarter_coefficients(const Model& mo, const SpeedScratch& sc, int n, int k, int l,
                                                const JointAt& J) {
  const double grav = J.grav_x + (l == 0 ? J.grav_y : -J.grav_y);
  if (sc.statics.plane[n] != plane_of_pair(k)) return {grav, J.inertial, 0.0};
  const double Q0 = mo.P * mo.sin_delta;
  return {grav + J.arm_F * kq * Q0 + J.arm_N * sc.statics.N_offset[support_place(k, l)][n],
          J.inertial + J.arm_F * kq * sc.statics.D2[n], J.arm_N / mo.design.mu};
}
inline QuarterCoefficients quarter_coefficients(const Model& mo, const SpeedScratch& sc, int n, int k, int j, int l) {
  return quarter_coefficients(mo, sc, n, k, l, joint_at(sc, k, j, n));
}

inline double torque_quarter(const Model& mo, const SpeedScratch& sc, int n, int k, int l, const JointAt& J, double u) {
  const QuarterCoefficients c = quarter_coefficients(mo, sc, n, k, l, J);
  double M = c.A + c.B * u * u;
  if (c.C != 0.0) M += c.C * reaction_of(mo, sc.statics, n, int(side_of_pair(k))).at(u);
  return M;
}
inline double torque_quarter(const Model& mo, const SpeedScratch& sc, int n, int k, int j, int l, double u) {
  return torque_quarter(mo, sc, n, k, l, joint_at(sc, k, j, n), u);
}

// Torque of leg l of pair k, joint j at sample n for given minmax forces.
inline double torque_minmax(const SpeedScratch& sc, int n, int k, int l, const JointAt& J, double u, const PlaceForces& f) {
  double M = J.inertial * u * u + (J.grav_x + (l == 0 ? J.grav_y : -J.grav_y));
  if (sc.statics.plane[n] == plane_of_pair(k)) {
    const int p = support_place(k, l);
    M += J.arm_F * f.F[p] + J.arm_N * f.N[p];
  }
  return M;
}
inline double torque_minmax(const SpeedScratch& sc, int n, int k, int j, int l, double u, const PlaceForces& f) {
  return torque_minmax(sc, n, k, l, joint_at(sc, k, j, n), u, f);
}

// At rest (u = 0, q' = 0) the envelope is |M| <= Mc: the first violation, if any. `flagged`:
// only the columns the screen failed can break (its bounds hold at u = 0 too).
std::optional<BindingLimit> rest_violation(const Model& mo, const SpeedScratch& sc, bool quarter, bool flagged) {
  const int N = sc.samples;
  auto at = [&](int n, int columns) -> std::optional<BindingLimit> {
    PlaceForces f{};
    if (!quarter) f = flagged ? rest_forces(sc, n) : minmax_forces(mo, sc.statics, n, 0.0);
    for (int k = 0; k < kPairs; ++k)
      for (int j = 0; j < 2; ++j) {
        if (!(columns >> column_bit(k, j) & 1)) continue;
        for (int l = 0; l < 2; ++l) {
          const double M = quarter ? torque_quarter(mo, sc, n, k, j, l, 0.0) : torque_minmax(sc, n, k, j, l, 0.0, f);
          if (!(std::abs(M) <= drive_of(mo, j).current_torque))
            return BindingLimit{leg_of(k, l), j, LimitCondition::CurrentLimit, n, double(n) / double(N)};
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

// ---- stage 5: kappa 1/4 ----------------------------------------------------------------------

// The screen at the bound U from (5.5) and the cap leaves few samples; their entries get a
// closed-form lower bound on their first violation (violation_bound) and are visited by
// increasing bound; an entry is solved exactly (first_violation: quadratic or quartic roots,
// polished on the condition itself) only while its bound is below the best root so far.
Candidate solve_quarter(const Model& mo, SpeedScratch& sc, Candidate best) {
  const int N = sc.samples;
  const SampleStatics& st = sc.statics;
  sc.entries.clear();
  for (const int n : sc.flagged) {
    const double kD = kq * std::abs(st.D2[n]);
    const int columns = failed_columns(sc, n);
    for (int k = 0; k < kPairs; ++k) {
      const double E0 = st.E0[int(side_of_pair(k))][n];
      for (int j = 0; j < 2; ++j)
        for (int l = 0; l < 2 && (columns >> column_bit(k, j) & 1); ++l) {
          const QuarterCoefficients c = quarter_coefficients(mo, sc, n, k, j, l);
          const double growth = std::abs(c.C) * kD;
          const double lb = entry_bound(drive_of(mo, j), dq_at(sc, k, j, n), c.A + c.C * E0, c.B + growth, growth - c.B);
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
    const int nc = joint_conditions(drive_of(mo, e.j), c.A, c.B, c.C, dq_at(sc, e.k, e.j, e.n), r, conds);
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
  // Per flagged sample: the entries of its failed columns with their growth constant and lower
  // bound (contiguous, [begin, end)), samples by smallest bound.
  sc.entries.clear();
  sc.growth.clear();
  std::vector<detail::SampleEntries>& order = sc.order;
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
          const double lb = entry_bound(drive_of(mo, j), J.dq, torque_minmax(sc, n, k, j, l, 0.0, f), K, K);
          lb_min = std::min(lb_min, lb);
          sc.entries.push_back({lb, n, k, j, l});
          sc.growth.push_back(K);
        }
      }
    if (lb_min < best.u) order.push_back({lb_min, n, begin, int(sc.entries.size())});
  }
  std::sort(order.begin(), order.end(), [](const detail::SampleEntries& x, const detail::SampleEntries& y) {
    return x.lb < y.lb || (x.lb == y.lb && x.n < y.n);
  });
  std::vector<Interval>& stack = sc.stack;
  for (const detail::SampleEntries& se : order) {
    const double bound = se.lb, U = best.u;
    const int n = se.n;
    if (!(bound < U)) break;
    // Entries that can break below U, and the Lipschitz constant of their smallest slack.
    int active[kPairs * 4][3];
    int na = 0;
    double L = 0.0;
    for (int i = se.begin; i < se.end; ++i) {
      const Entry& e = sc.entries[std::size_t(i)];
      if (!(e.lb < U)) continue;
      active[na][0] = e.k;
      active[na][1] = e.j;
      active[na][2] = e.l;
      ++na;
      const DriveLimits& dl = drive_of(mo, e.j);
      const double K = sc.growth[std::size_t(i)];
      L = std::max(L, 2.0 * U * K + dl.stall_torque * std::abs(dq_at(sc, e.k, e.j, n)) / dl.max_speed);
    }
    L *= 1.0 + 1e-12;  // round-off in the bound itself
    auto slack = [&](double u, int* which, LimitCondition* cond) {
      const PlaceForces f = minmax_forces(mo, st, n, u);
      double h = kInf;
      for (int i = 0; i < na; ++i) {
        const int k = active[i][0], j = active[i][1], l = active[i][2];
        const double M = torque_minmax(sc, n, k, j, l, u, f);
        const EnvelopeSlack s = envelope_slack(drive_of(mo, j), u * dq_at(sc, k, j, n), M);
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
// One column's slacks at u over a segment, both legs: the envelope (5.5), (5.6) as
// envelope_slack computes it, sample by sample [len each]. kRule: 0 a swinging pair, 1 a loaded
// pair under kappa 1/4 (M = A + B u^2 + C E(u)), 2 a loaded pair under minmax (reactions given).
struct MarginIn {
  const double *off0, *off1;  // kappa 1/4: nu-terms of the two legs' places; minmax: their F
  const double *N0, *N1;      // minmax: their N
  const double *phi, *D2;     // kappa 1/4: the side's Phi, and D2
};
struct MarginConstants {
  double u, c1, f0, mu;              // u; P sin(delta); kq P sin(delta) (kappa 1/4); mu
  double w0, Mc, Mb, M0;             // the drive
};
struct MarginOut {
  double *speed, *torque0, *torque1;
};
inline double slack_torque(double qd, double M, double w0, double Mc, double Mb, double M0) {
  const double wu = qd, wl = -qd;
  const double lu = M0 * (1.0 - wu / w0), ll = M0 * (1.0 - wl / w0);
  const double cu = lu < Mc ? lu : Mc, cl = ll < Mc ? ll : Mc;
  const double up = wu < 0.0 ? Mb : cu, lo = wl < 0.0 ? Mb : cl;
  const double su = up - M, sl = M + lo;
  return su <= sl ? su : sl;
}
// Returns the number of samples where E's operands reach 1e150 (kappa 1/4): there hyp() scales
// them, and the caller recomputes the column on the scalar path.
template <int kRule>
PW_SIMD_CLONES double margin_column(const ScreenColumn& c, const MarginIn& in, const MarginConstants& k, int len,
                                    const MarginOut& out) {
  const double *__restrict dq = c.dq, *__restrict dMx = c.dMx, *__restrict dMy = c.dMy;
  const double *__restrict inertial = c.inertial, *__restrict arm_F = c.arm_F, *__restrict arm_N = c.arm_N;
  const double *__restrict off0 = in.off0, *__restrict off1 = in.off1, *__restrict N0 = in.N0, *__restrict N1 = in.N1;
  const double *__restrict phi = in.phi, *__restrict D2 = in.D2;
  double *__restrict speed = out.speed, *__restrict torque0 = out.torque0, *__restrict torque1 = out.torque1;
  const double gx = c.gx, gy = c.gy, u = k.u, c1 = k.c1, f0 = k.f0, mu = k.mu;
  const double w0 = k.w0, Mc = k.Mc, Mb = k.Mb, Ms = k.M0;
  double big = 0.0;
  PW_IVDEP
  for (int i = 0; i < len; ++i) {
    const double grav_x = -gx * dMx[i], grav_y = -gy * dMy[i];
    const double g0 = grav_x + grav_y, g1 = grav_x + (-grav_y);
    double M0, M1;
    if constexpr (kRule == 1) {  // quarter_coefficients, torque_quarter
      const double A0 = g0 + arm_F[i] * kq * c1 + arm_N[i] * off0[i];
      const double A1 = g1 + arm_F[i] * kq * c1 + arm_N[i] * off1[i];
      const double B = inertial[i] + arm_F[i] * kq * D2[i], C = arm_N[i] / mu;
      // E(u) = hyp(Phi, f0 + f1 u^2), f1 = D2/4
      const double a = std::abs(phi[i]), b = std::abs(f0 + (kq * D2[i]) * (u * u));
      const double m = a < b ? b : a;
      const double E = std::sqrt(a * a + b * b);  // hyp() below 1e150
      big += m < 1e150 ? 0.0 : 1.0;
      const double CE = C * E;  // C = 0: M + 0, the same slacks as torque_quarter's skipped term
      M0 = A0 + B * u * u + CE;
      M1 = A1 + B * u * u + CE;
    } else if constexpr (kRule == 2) {  // torque_minmax
      M0 = inertial[i] * u * u + g0 + (arm_F[i] * off0[i] + arm_N[i] * N0[i]);
      M1 = inertial[i] * u * u + g1 + (arm_F[i] * off1[i] + arm_N[i] * N1[i]);
    } else {
      M0 = inertial[i] * u * u + g0;
      M1 = inertial[i] * u * u + g1;
    }
    const double qd = u * dq[i];
    speed[i] = w0 - std::abs(qd);
    torque0[i] = slack_torque(qd, M0, w0, Mc, Mb, Ms);
    torque1[i] = slack_torque(qd, M1, w0, Mc, Mb, Ms);
  }
  return big;
}

// Margins at u for every joint: smallest slack over samples (the values envelope_slack gives).
void fill_margins(const Model& mo, SpeedScratch& sc, double u, SpeedResult& r) {
  const bool quarter = mo.design.solver.kappa == KappaRule::Quarter;
  const SampleStatics& st = sc.statics;
  const int S = sc.samples + 1;
  for (auto& a : r.speed_margin) a = {kInf, kInf};
  for (auto& a : r.torque_margin) a = {kInf, kInf};
  // minmax: the reactions at u, per sample and support place.
  Array* F = &sc.tmp[8];   // [4]
  Array* Nf = &sc.tmp[12];  // [4]
  if (!quarter) {
    for (int p = 0; p < 4; ++p) {
      F[p].resize(S);
      Nf[p].resize(S);
    }
    for (int n = 0; n < S; ++n) {
      const PlaceForces f = minmax_forces(mo, st, n, u);
      for (int p = 0; p < 4; ++p) {
        F[p][n] = f.F[p];
        Nf[p][n] = f.N[p];
      }
    }
  }
  Array& speed = sc.tmp[16];
  Array& t0 = sc.tmp[17];
  Array& t1 = sc.tmp[18];
  speed.resize(S);
  t0.resize(S);
  t1.resize(S);
  for (const Segment& sg : sc.segments) {
    const int a = sg.start, len = sg.len;
    for_each_column(mo, sc, sg, 0.0, [&](int k, int j, const ScreenColumn& col, bool loaded) {
      const DriveLimits& dl = drive_of(mo, j);
      const MarginConstants kc{u, mo.P * mo.sin_delta, kq * mo.P * mo.sin_delta, mo.design.mu,
                               dl.max_speed, dl.current_torque, dl.braking_torque, dl.stall_torque};
      const int p0 = support_place(k, 0), p1 = support_place(k, 1), side = int(side_of_pair(k));
      const MarginOut out{speed.data() + a, t0.data() + a, t1.data() + a};
      if (!loaded) {
        margin_column<0>(col, {}, kc, len, out);
      } else if (quarter) {
        const double big = margin_column<1>(col, {st.N_offset[p0].data() + a, st.N_offset[p1].data() + a, nullptr,
                                                  nullptr, st.Phi[2 * side].data() + a, st.D2.data() + a},
                                            kc, len, out);
        if (big > 0.0)  // the scalar path (hyp() scales what would overflow)
          for (int n = a; n < a + len; ++n) {
            const JointAt J = joint_at_law(sc, k, j, n + sg.offset[k]);
            const EnvelopeSlack s0 = envelope_slack(dl, u * J.dq, torque_quarter(mo, sc, n, k, 0, J, u));
            const EnvelopeSlack s1 = envelope_slack(dl, u * J.dq, torque_quarter(mo, sc, n, k, 1, J, u));
            speed[n] = s0.speed;
            t0[n] = s0.torque;
            t1[n] = s1.torque;
          }
      } else {
        margin_column<2>(col, {F[p0].data() + a, F[p1].data() + a, Nf[p0].data() + a, Nf[p1].data() + a, nullptr, nullptr},
                         kc, len, out);
      }
      // The smallest over samples, in sample order as before.
      for (int l = 0; l < 2; ++l) {
        const int i = leg_of(k, l);
        const double* t = (l == 0 ? t0 : t1).data() + a;
        for (int n = 0; n < len; ++n) {
          r.speed_margin[i][j] = std::min(r.speed_margin[i][j], speed[a + n]);
          r.torque_margin[i][j] = std::min(r.torque_margin[i][j], t[n]);
        }
      }
    });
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
  for (int l = 0; l < sc.n_laws; ++l) compute_motion_terms(mo, sc.laws[l]);
  build_statics(mo, sc);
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
  // The screen at that bound: which columns can break on [0, U], at rest included.
  if (quarter) {
    screen_quarter(mo, sc, best.u);
  } else {
    build_rest_forces(mo, sc);
    screen_minmax(mo, sc, best.u);
  }
  if (const auto rest = rest_violation(mo, sc, quarter, true)) {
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
  SpeedScratch& sc = ws.scratch();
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
