// pipewalker/core/speed_stages.hpp — the exact speed limit's stages, as max_speed_exact
// (core/speed_limit.cpp) calls them in order (private to the core). Each works on the tables of
// core/speed_tables.hpp in the per-thread SpeedScratch.
//
//   compute_law, compute_motion_terms   kinematic_pass.cpp   foot laws, (1.5), rates, (2.5), (2.16)
//   build_statics                       sample_statics.cpp   (4.7)-(4.22) per sample, segments
//   speed_limit_bound                   speed_solve.cpp      (5.5) in closed form: the first bound U
//   screen_quarter, screen_minmax       speed_screen.cpp     which samples can leave the envelope on [0, U]
//   rest_violation                      speed_solve.cpp      |M| within the envelope at u = 0
//   solve_quarter                       speed_solve.cpp      kappa 1/4: bounds order, roots decide
//   solve_minmax                        minmax_solve.cpp     kappa "minmax": certified subdivision
//   fill_margins                        speed_margins.cpp    every joint's smallest slack at u
// The envelope's conditions in u and their first roots: core/envelope_roots.hpp.
#pragma once

#include <limits>
#include <optional>

#include "core/leg_setup.hpp"
#include "core/reactions.hpp"
#include "core/speed_limit.hpp"
#include "core/speed_tables.hpp"
#include "core/speed_torque.hpp"

namespace pw::detail {

// ---- preparation -----------------------------------------------------------------------------

// Gait constraints, the kinematic pass and the tables (speed_limit.cpp); an infeasible result
// (explain: with the broken condition in words), or nullopt.
std::optional<SpeedResult> prepare(const Model& model, SpeedWorkspace& ws, bool explain);
// The tables alone, gait constraints unchecked (prepare, and the step from the tables,
// core/scaled_step.cpp): the kinematic pass, the motion terms, the statics; false if a foot is out
// of reach (sc.bad_sample, sc.bad_pair say where).
bool build_tables(const Model& model, SpeedWorkspace& ws);

// ---- kinematic pass, statics ------------------------------------------------------------------

// One foot law's table (L.x2, L.gamma, L.pair set): the first sample out of reach, or -1.
int compute_law(const Model& model, int N, LawTable& L);
// The motion terms of (2.16) of one law's table (after compute_law).
void compute_motion_terms(const Model& model, LawTable& L);
// The statics of every sample, the plane runs and the segments (after the laws).
void build_statics(const Model& model, SpeedScratch& sc);

// ---- the best root so far ---------------------------------------------------------------------

// The best candidate so far: smallest u; among equal u the first in (sample, pair, joint, leg,
// condition) order, the speed limit (5.5) before all.
struct Candidate {
  double u = std::numeric_limits<double>::infinity();
  long key = std::numeric_limits<long>::max();
  BindingLimit binding;
};
inline long entry_key(int n, int k, int j, int l, int m) { return (((long(n) * kPairs + k) * 2 + j) * 2 + l) * 4 + m; }
inline void take(Candidate& best, double u, long key, int n, int leg, int j, LimitCondition cond, int N) {
  if (u < best.u || (u == best.u && key < best.key)) {
    best.u = u;
    best.key = key;
    best.binding = {leg, j, cond, n, double(n) / double(N)};
  }
}

// ---- the columns the screens and the margins loop over ---------------------------------------

// One (pair, joint) column over a segment: the law's arrays at the pair's offset [len each], its
// gravity, and its drive's envelope floor at U.
struct ScreenColumn {
  const double *dq, *dMx, *dMy, *inertial, *arm_F, *arm_N;
  double gx, gy;        // gravity in the pair's first leg frame (the second mirrors y)
  EnvelopeFloor floor;  // Psi's floor over [0, U]
};

// Calls f(k, j, column, loaded) for every (pair, joint) column of segment sg, its envelope at U;
// `loaded`: the pair is in the supporting plane there.
template <class F>
void for_each_column(const Model& mo, const SpeedScratch& sc, const Segment& sg, double U, F&& f) {
  for (int k = 0; k < kPairs; ++k) {
    const LawTable& L = sc.laws[sc.pairs[k].law];
    const int o = sg.start + sg.offset[k];
    for (int j = 0; j < 2; ++j) {
      const ScreenColumn col{dq_of(L, j).data() + o, dMx_of(L, j).data() + o, dMy_of(L, j).data() + o,
                             L.inertial[j].data() + o, L.arm_F[j].data() + o, L.arm_N[j].data() + o,
                             sc.gravity[k].gx, sc.gravity[k].gy, envelope_floor(drive_of(mo, j), U)};
      f(k, j, col, plane_of_pair(k) == sg.plane);
    }
  }
}

// ---- screens, rest, solvers, margins ---------------------------------------------------------

// Which (pair, joint) columns may break on [0, U] at which samples: fail_mask and flagged.
void screen_quarter(const Model& model, SpeedScratch& sc, double U);
void screen_minmax(const Model& model, SpeedScratch& sc, double U);  // after build_rest_forces

// The speed limit (5.5) in closed form, u <= w0 / |dq| at the sample and pair where |dq| is
// largest, per joint: taken into best.
void speed_limit_bound(const Model& model, const SpeedScratch& sc, Candidate& best);

// Sample n's support problem as support_reactions and choose_kappa (core/reactions.hpp) take it,
// from the statics tables (nu, which they do not read, left 0).
inline SupportStatics support_statics_at(const SampleStatics& st, int n) {
  return {st.plane[n],
          {st.Phi[0][n], st.Phi[1][n], st.Phi[2][n], st.Phi[3][n]},
          {st.N_offset[0][n], st.N_offset[1][n], st.N_offset[2][n], st.N_offset[3][n]},
          {0.0, 0.0}};
}

// Reactions at u for the minmax rule at sample n: F and N by support place.
struct PlaceForces {
  double F[4], N[4];
};
PlaceForces minmax_forces(const Model& model, const SampleStatics& st, int n, double u);
// Minmax reactions at u = 0 for every sample (the rest check and the minmax screen share them).
void build_rest_forces(const Model& model, SpeedScratch& sc);
inline PlaceForces rest_forces(const SpeedScratch& sc, int n) {
  PlaceForces f;
  for (int p = 0; p < 4; ++p) {
    f.F[p] = sc.rest_F[p][n];
    f.N[p] = sc.rest_N[p][n];
  }
  return f;
}

// At rest (u = 0, q' = 0) the envelope is |M| <= Psi(0): the first violation, if any. `flagged`:
// only the columns the screen failed can break (its bounds hold at u = 0 too).
std::optional<BindingLimit> rest_violation(const Model& model, const SpeedScratch& sc, bool quarter, bool flagged);

// The first violation of (5.6) below best.u among the screened samples.
Candidate solve_quarter(const Model& model, SpeedScratch& sc, Candidate best);
Candidate solve_minmax(const Model& model, SpeedScratch& sc, Candidate best);

// Margins at u for every joint: smallest slack over samples.
void fill_margins(const Model& model, SpeedScratch& sc, double u, SpeedResult& r);

// ---- the torque of one leg at one sample, by rule (core/speed_torque.hpp on the tables) ------

// E(u) of side `side` at sample n, kappa 1/4.
inline Reaction reaction_of(const Model& mo, const SampleStatics& st, int n, int side) {
  return {st.Phi[2 * side][n], kQuarter * mo.P * mo.sin_delta, kQuarter * st.D2[n]};
}
// Kappa 1/4 coefficients of leg l of pair k at sample n, its joint's terms J.
inline QuarterCoefficients quarter_coefficients(const Model& mo, const SpeedScratch& sc, int n, int k, int l,
                                                const JointAt& J) {
  const SampleStatics& st = sc.statics;
  return quarter_coefficients(J.gravity(l), J.inertial, J.arm_F, J.arm_N, st.plane[n] == plane_of_pair(k),
                              st.N_offset[support_place(k, l)][n], mo.P * mo.sin_delta, st.D2[n], mo.design.mu);
}
inline double torque_quarter(const Model& mo, const SpeedScratch& sc, int n, int k, int l, const JointAt& J, double u) {
  return quarter_torque(quarter_coefficients(mo, sc, n, k, l, J), u,
                        reaction_of(mo, sc.statics, n, int(side_of_pair(k))).at(u));
}
// Torque of leg l of pair k at sample n for given minmax forces.
inline double torque_minmax(const SpeedScratch& sc, int n, int k, int l, const JointAt& J, double u, const PlaceForces& f) {
  if (sc.statics.plane[n] != plane_of_pair(k)) return swing_torque(J.inertial, J.gravity(l), u);
  const int p = support_place(k, l);
  return loaded_torque(J.inertial, J.gravity(l), J.arm_F, J.arm_N, u, f.F[p], f.N[p]);
}

}  // namespace pw::detail
