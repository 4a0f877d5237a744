// pipewalker/optim/pareto_adapter.hpp — trade-off fronts with pagmo2's multi-objective algorithms
// (NSGA-II, MOEA/D, NSPSO) over a MultiObjective: the adapter knows nothing of the robot, and the
// problem nothing of pagmo (app/pareto.cpp binds the sweep's evaluation).
//
//  - Objectives are minimised here (the caller negates what it maximises).
//  - Constraints enter as a violation v >= 0 per design (0: feasible). pagmo's NSGA-II, MOEA/D and
//    NSPSO take no constraints, so the adapter hands them a feasibility-first transformation: a
//    design with v > 0 gets every objective 1e20 (1 + v). Every feasible design (objectives within
//    +-1e18) then dominates every infeasible one, and among infeasible designs the smaller v
//    dominates: selection drives the population into the feasible set, then along the front.
//  - NSPSO runs without memory (velocities drawn anew each generation): pagmo 2.18 does not
//    serialise NSPSO's velocities, and a checkpoint must hold the whole state.
//  - A generation is one evolve() of the algorithm (a copy kept between generations, its random
//    engine with it). The population is evaluated a batch at a time (pagmo's batch fitness) by
//    MultiObjective::evaluate, which may use threads: a front is the same for any thread count.
//  - After every generation the state (algorithm with its random engine, population, hypervolumes,
//    reference point, number of evaluations: a few kB) is handed to a checkpoint callback as bytes
//    (Boost.Serialization), with the evaluations made since the last one (to append to a log);
//    evolve_front continues from such bytes and the evaluations before them to the same front as
//    an uninterrupted run. (Writing the whole history every generation would cost O(G^2).)
//  - The front: the non-dominated set of every feasible design evaluated (an archive), and each
//    feasible design's non-domination rank among them (0 on the front; -1 infeasible). The
//    hypervolume per generation is that archive's, against a fixed reference point: the one given,
//    else the first generation's worst feasible values moved out by 10 % of their range (10 % of
//    the value, or 1, where the range is 0).
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "job/pareto_spec.hpp"

namespace pw::optim {

class MultiObjective {
 public:
  virtual ~MultiObjective() = default;
  virtual std::size_t dimension() const = 0;
  virtual std::size_t objective_count() const = 0;
  virtual std::vector<double> lower_bounds() const = 0;
  virtual std::vector<double> upper_bounds() const = 0;
  // Designs x (n, dimension) row-major into objectives f (n, objective_count), to minimise, and
  // violations v (n), >= 0. The same x must give the same bits whatever else is evaluated.
  virtual void evaluate(std::span<const double> x, std::span<double> f, std::span<double> v) = 0;
};

struct ParetoOptions {
  ParetoMethod method = ParetoMethod::Nsga2;
  int population = 64;
  int generations = 100;
  std::uint64_t seed = 0;
  std::vector<double> reference;  // minimisation form, one per objective; empty: from generation 0
};

// Every design evaluated, in order, and what became of them.
struct ParetoState {
  int generation = -1;                      // the last generation completed (0: the first population)
  std::vector<double> x, f, v;              // (E, dim), (E, nobj), (E): every evaluation
  std::vector<std::int32_t> generation_of;  // (E)
  std::vector<double> hypervolume;          // (generation + 1)
  std::vector<double> reference;            // (nobj), minimisation form
  std::size_t evaluations() const { return v.size(); }
};

struct ParetoResult {
  ParetoState state;
  std::vector<std::int32_t> rank;           // (E) non-domination rank among feasible designs; -1 infeasible
  std::vector<std::size_t> front;           // evaluations on the front (rank 0, distinct points), by f[0]
  double evaluation_seconds = 0.0;          // inside MultiObjective::evaluate
  double algorithm_seconds = 0.0;           // inside pagmo (sorting, selection, variation), evaluation excluded
  double bookkeeping_seconds = 0.0;         // the front so far, hypervolumes, ranks (checkpoints excluded)
  double checkpoint_seconds = 0.0;          // inside ParetoHooks::checkpoint (serialising included)
  double seconds = 0.0;                     // the whole call
};

struct ParetoHooks {
  // After each generation g (0 = the first population): the state as bytes, to write, and every
  // evaluation so far (state.evaluations() of them; those since the last call are new).
  std::function<void(int generation, const std::string& bytes, const ParetoState& state)> checkpoint;
  // Whether to checkpoint after generation g (unset: after every one).
  std::function<bool(int generation)> want_checkpoint;
  // After each generation: progress (hypervolume of the front so far).
  std::function<void(int generation, double hypervolume, std::size_t front_size)> progress;
  // Returns true to stop after generation g (a stop signal): the result then holds what was done.
  std::function<bool(int generation)> stop;
};

// Evolves the front; `resume` (checkpoint bytes of the same problem and options) continues, with
// `history` holding at least the evaluations made before those bytes (x, f, v, generation_of; more
// are dropped). Throws std::invalid_argument for bad options or bytes that are not such a checkpoint.
ParetoResult evolve_front(MultiObjective& problem, const ParetoOptions& options, const ParetoHooks& hooks = {},
                          const std::string& resume = {}, ParetoState history = {});

// Non-domination ranks (minimisation) of points (n, m) row-major: 0 for the non-dominated ones.
// Two objectives: O(n log n); three: pagmo's fast non-dominated sorting.
std::vector<std::int32_t> nondomination_ranks(std::span<const double> points, std::size_t m);

// The hypervolume dominated by `points` (n, m; minimisation) up to `reference` (points not
// strictly better than it in every objective are left out).
double hypervolume_of(std::span<const double> points, std::size_t m, std::span<const double> reference);

}  // namespace pw::optim
