// pipewalker/core/speed_tables.hpp — the exact speed limit's tables (private to the core).
//
// Structure of arrays over the samples n = 0..N of one step (S = N + 1 entries per array), so
// that the kinematic pass, the statics, the screens and the margins are plain loops over samples
// (core/simd.hpp).
//  - LawTable: one foot law (a distinct (x2, gamma)) sampled at its leg phases, in the phase
//    theta = t/T: trig, rates, mass moments, and the motion terms of (2.16).
//  - PairView: where pair k reads its law: law index and a shift of N/2 samples (pairs (5,6),
//    (7,8) run the law half a period later; with N odd they get laws of their own).
//  - SampleStatics: the per-sample support problem (4.7)-(4.22), speed-free parts.
//  - Segment: sample ranges over which every pair reads its law at a fixed offset, so the
//    screens read the law arrays in place (no per-pair copies).
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "core/design.hpp"
#include "core/leg_dynamics.hpp"

namespace pw {

// Typed indices (instead of arithmetic on leg numbers).
// The side of a pair within its plane: front (pairs (1,2), (5,6)) or rear ((3,4), (7,8)).
enum class Side : int { Front = 0, Rear = 1 };
constexpr Side side_of_pair(int pair) { return pair % 2 == 0 ? Side::Front : Side::Rear; }
constexpr int plane_of_pair(int pair) { return pair < 2 ? 0 : 1; }
constexpr int leg_of(int pair, int l) { return 2 * pair + l; }  // l = 0, 1: the pair's two legs
// A leg's place among the four supporting legs of its plane, (4.9)-(4.22) order (1,2,3,4).
constexpr int support_place(int pair, int l) { return 2 * int(side_of_pair(pair)) + l; }

namespace detail {

using Array = Eigen::ArrayXd;  // [S]

struct LawTable {
  double x2 = 0.0;
  int gamma = 1, pair = 0;  // pair: whose leg_phase the law is evaluated with
  Array x, dx, ddx, y, dy, ddy;                // foot (x_i, y_i) [m] and its d/dtheta, d2/dtheta2
  Array s1, c1, s2, c2, sp, cp;                // (1.5)
  Array dq1, dq2, ddq1, ddq2;                  // d/dtheta, d2/dtheta2 [rad]
  Array Mx, dMx1, dMx2, dMy1, dMy2, Mx_dd;     // (2.5) and derivatives; d2(Mx)/dtheta2 [kg m]
  Array inertial[2], arm_F[2], arm_N[2];       // (2.16) per joint, gravity apart
  Array q1, q2;                                // (1.5)'s angles [rad]: only the step from the tables fills them
  Eigen::Array<bool, Eigen::Dynamic, 1> supporting;
};

struct PairView {
  int law = 0;
  bool shift = false;
};

struct SampleStatics {
  Eigen::ArrayXi plane;         // [S] 0: legs 1-4 support
  Array Phi[4], N_offset[4];    // (4.9), nu-term of (4.22), by support place
  Array D2;                     // d2(sum of Mx)/dtheta2 [kg m]
  // kappa 1/4 reactions per side: E(u) = sqrt(Phi^2 + (Q(u)/4)^2), E0 = E(0).
  Array E0[2];
  // The kappa 1/4 screen's terms: per side cEN = E0/mu + the mean nu-term of its two legs, ND
  // half their difference; kD2 = D2/4, gN = |D2|/(4 mu).
  Array cEN[2], ND[2], kD2, gN;
};

// Where pair k reads its law at sample n: law index n + offset, constant over a Segment.
// Gravity per pair: dPi/dq = grav_x + grav_y (first leg), grav_x - grav_y (second), with
// grav_x = -gx dMx, grav_y = -gy dMy (the partner leg's frame mirrors y, (1.1)).
struct PairConstants {
  double gx = 0.0, gy = 0.0;  // gravity in the pair's first leg frame [m/s^2]
};

// Samples [start, start + len): one supporting plane, and every pair reads its law at n +
// offset[k] (shifted pairs wrap once, at N - N/2; runs end at each change of plane).
struct Segment {
  int start, len, plane;
  std::array<int, kPairs> offset;
};

struct Run {
  int start, len, plane;  // samples [start, start + len) with supporting plane `plane`
};
struct Entry {
  double lb;        // lower bound on the first violation in u
  int n, k, j, l;   // sample, pair, joint, leg of the pair
};

struct SampleEntries {
  double lb;              // smallest lower bound of the sample's entries
  int n, begin, end;      // sample; its entries [begin, end)
};

struct Interval {
  double a, ha, b, hb;  // [a, b] with h(a), h(b)
};

struct SpeedScratch {
  int samples = -1;             // N of the tables below
  int n_laws = 0;
  std::array<LawTable, kPairs> laws;
  std::array<PairView, kPairs> pairs;
  int bad_sample = -1, bad_pair = -1;
  SampleStatics statics;
  std::array<PairConstants, kPairs> gravity;
  std::vector<Run> runs;
  std::vector<Segment> segments;
  Array fail_mask;              // [S] kappa 1/4 screen: bit 2k + j set if column (k, j) may break
  std::vector<int> flagged;     // samples with a nonzero fail_mask, ascending
  std::vector<Entry> entries;
  std::vector<double> growth;   // minmax: growth constant of each entry
  std::vector<SampleEntries> order;  // minmax: flagged samples by lower bound
  Array rest_F[4], rest_N[4];   // [S] minmax: reactions at u = 0 by support place [N]
  std::vector<Interval> stack;  // minmax subdivision
  Array tmp[12];                // [S] scratch: [0] the minmax screen's |D2|/2, [1..11] fill_margins
};

// ---- reading the tables -------------------------------------------------------------------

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

// The terms of (2.16) of pair k, joint j at sample n (the scalar stages' view of the laws):
// dq/dtheta, the inertial term and the arms of F and N, and the gradient of the mass moment the
// gravity torque (2.14) acts on, with the pair's gravity (gx, gy) of its first leg.
struct JointAt {
  double dq, inertial, arm_F, arm_N, dMx, dMy, gx, gy;
  // dPi/dq of leg l of the pair (2.14): the partner leg's frame mirrors y (1.1).
  double gravity(int l) const { return gravity_torque(gx, l == 0 ? gy : -gy, dMx, dMy); }
};
// ... at law sample i (a segment's n + offset[k]).
inline JointAt joint_at_law(const SpeedScratch& sc, int k, int j, int i) {
  const LawTable& L = sc.laws[sc.pairs[k].law];
  const PairConstants& g = sc.gravity[k];
  return {dq_of(L, j)[i], L.inertial[j][i], L.arm_F[j][i], L.arm_N[j][i], dMx_of(L, j)[i], dMy_of(L, j)[i], g.gx, g.gy};
}
inline JointAt joint_at(const SpeedScratch& sc, int k, int j, int n) { return joint_at_law(sc, k, j, law_index(sc, k, n)); }

}  // namespace detail
}  // namespace pw
