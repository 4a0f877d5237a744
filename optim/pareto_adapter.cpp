// pipewalker/optim/pareto_adapter.cpp — see optim/pareto_adapter.hpp.
#include "optim/pareto_adapter.hpp"
#include "optim/pareto_module.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include <boost/archive/binary_iarchive.hpp>
#include <boost/archive/binary_oarchive.hpp>
#include <boost/serialization/vector.hpp>
#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/moead.hpp>
#include <pagmo/algorithms/nsga2.hpp>
#include <pagmo/algorithms/nspso.hpp>
#include <pagmo/batch_evaluators/member_bfe.hpp>
#include <pagmo/bfe.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/s11n.hpp>
#include <pagmo/utils/hypervolume.hpp>
#include <pagmo/utils/multi_objective.hpp>

namespace boost::serialization {
template <class A>
void serialize(A& a, pw::optim::ParetoState& s, unsigned) {  // not the evaluations: the caller logs them
  a& s.generation& s.hypervolume& s.reference;
}
}  // namespace boost::serialization

namespace pw::optim {
namespace {

constexpr double kInfeasible = 1e20;      // objectives of a design with violation v: kInfeasible (1 + v)
constexpr double kLargestFeasible = 1e18;  // feasible objectives are clamped into +-this
constexpr int kCheckpointVersion = 1;

using clock = std::chrono::steady_clock;

// What the problem records while pagmo evaluates (pagmo copies the problem: it holds pointers).
struct Recorder {
  MultiObjective* problem = nullptr;
  ParetoState* state = nullptr;
  double seconds = 0.0;
  std::size_t dim = 0, nobj = 0;
};

// pagmo's user-defined problem.
struct Udp {
  Recorder* rec = nullptr;
  std::vector<double> lb, ub;

  pagmo::vector_double fitness(const pagmo::vector_double& x) const { return batch_fitness(x); }
  pagmo::vector_double batch_fitness(const pagmo::vector_double& dvs) const {
    const std::size_t dim = rec->dim, nobj = rec->nobj, n = dvs.size() / dim;
    std::vector<double> f(n * nobj), v(n);
    const auto t0 = clock::now();
    rec->problem->evaluate(dvs, f, v);
    rec->seconds += std::chrono::duration<double>(clock::now() - t0).count();
    ParetoState& s = *rec->state;
    s.x.insert(s.x.end(), dvs.begin(), dvs.end());
    s.f.insert(s.f.end(), f.begin(), f.end());
    s.v.insert(s.v.end(), v.begin(), v.end());
    s.generation_of.insert(s.generation_of.end(), n, std::int32_t(s.generation + 1));
    pagmo::vector_double out(n * nobj);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t k = 0; k < nobj; ++k) {
        const double fk = f[i * nobj + k];
        out[i * nobj + k] = v[i] > 0.0 || !std::isfinite(fk) ? kInfeasible * (1.0 + (std::isfinite(v[i]) ? v[i] : 1e6))
                                                              : std::clamp(fk, -kLargestFeasible, kLargestFeasible);
      }
    return out;
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const { return {lb, ub}; }
  pagmo::vector_double::size_type get_nobj() const { return rec ? rec->nobj : 2; }
  bool has_batch_fitness() const { return true; }
  std::string get_name() const { return "pipewalker front"; }
};

pagmo::algorithm make_algorithm(const ParetoOptions& o, std::size_t dim, std::size_t nobj, unsigned seed) {
  switch (o.method) {
    case ParetoMethod::Nsga2: {
      pagmo::nsga2 a(1u, 0.95, 10.0, 1.0 / double(dim), 50.0, seed);
      a.set_bfe(pagmo::bfe{pagmo::member_bfe{}});
      return pagmo::algorithm{a};
    }
    case ParetoMethod::Moead: {
      const unsigned neighbours = unsigned(std::min(20, o.population - 1));
      return pagmo::algorithm{pagmo::moead(1u, nobj == 2 ? "grid" : "low discrepancy", "tchebycheff", neighbours, 1.0,
                                           0.5, 20.0, 0.9, 2u, true, seed)};
    }
    case ParetoMethod::Nspso: {
      // memory = false: velocities and personal bests drawn anew each generation. pagmo 2.18
      // does not serialise them (nspso::serialize leaves out m_velocity, m_best_fit, m_best_dvs),
      // so a resumed run with memory would not be the uninterrupted one.
      pagmo::nspso a(1u, 0.6, 2.0, 2.0, 0.5, 0.5, 2u, "crowding distance", false, seed);
      a.set_bfe(pagmo::bfe{pagmo::member_bfe{}});
      return pagmo::algorithm{a};
    }
  }
  throw std::invalid_argument("unknown pareto method");
}

// Feasible evaluations of `s` among `candidates` that no other one dominates (distinct points).
std::vector<std::size_t> front_of(const ParetoState& s, std::size_t nobj, const std::vector<std::size_t>& candidates) {
  std::vector<double> pts;
  pts.reserve(candidates.size() * nobj);
  for (std::size_t i : candidates) pts.insert(pts.end(), s.f.begin() + std::ptrdiff_t(i * nobj), s.f.begin() + std::ptrdiff_t((i + 1) * nobj));
  const std::vector<std::int32_t> r = nondomination_ranks(pts, nobj);
  std::vector<std::size_t> first;  // the non-dominated ones, in candidate order
  for (std::size_t j = 0; j < candidates.size(); ++j)
    if (r[j] == 0) first.push_back(candidates[j]);
  if (first.empty()) return first;
  // A design evaluated twice (the same x) counts once, at its first place: sorted by x (stable,
  // so equal ones keep their order), each one equal to the one before it goes. O(n log n): a
  // front of thousands (MOEA/D keeps many) is checked every generation.
  const std::size_t dim = s.x.size() / s.v.size();
  auto x_of = [&](std::size_t i) { return s.x.begin() + std::ptrdiff_t(i * dim); };
  std::vector<std::size_t> order(first.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return std::lexicographical_compare(x_of(first[a]), x_of(first[a]) + std::ptrdiff_t(dim), x_of(first[b]),
                                        x_of(first[b]) + std::ptrdiff_t(dim));
  });
  std::vector<char> repeat(first.size(), 0);
  for (std::size_t k = 1; k < order.size(); ++k)
    if (std::equal(x_of(first[order[k]]), x_of(first[order[k]]) + std::ptrdiff_t(dim), x_of(first[order[k - 1]])))
      repeat[order[k]] = 1;
  std::vector<std::size_t> out;
  for (std::size_t j = 0; j < first.size(); ++j)
    if (!repeat[j]) out.push_back(first[j]);
  return out;
}

std::vector<double> points_of(const ParetoState& s, std::size_t nobj, const std::vector<std::size_t>& idx) {
  std::vector<double> p;
  for (std::size_t i : idx) p.insert(p.end(), s.f.begin() + std::ptrdiff_t(i * nobj), s.f.begin() + std::ptrdiff_t((i + 1) * nobj));
  return p;
}

// Generation 0's worst feasible values, moved out by 10 % of their range.
std::vector<double> default_reference(const ParetoState& s, std::size_t nobj) {
  std::vector<double> lo(nobj, std::numeric_limits<double>::infinity()), hi(nobj, -std::numeric_limits<double>::infinity());
  bool any = false;
  for (std::size_t i = 0; i < s.v.size(); ++i) {
    if (s.v[i] > 0.0) continue;
    any = true;
    for (std::size_t k = 0; k < nobj; ++k) {
      lo[k] = std::min(lo[k], s.f[i * nobj + k]);
      hi[k] = std::max(hi[k], s.f[i * nobj + k]);
    }
  }
  std::vector<double> ref(nobj, 1.0);
  if (!any) return ref;  // no feasible design yet: (1, ..., 1); the hypervolume stays 0 until one dominates it
  for (std::size_t k = 0; k < nobj; ++k) {
    const double range = hi[k] - lo[k];
    ref[k] = hi[k] + (range > 0 ? 0.1 * range : hi[k] != 0 ? 0.1 * std::abs(hi[k]) : 1.0);
  }
  return ref;
}

}  // namespace

std::vector<std::int32_t> nondomination_ranks(std::span<const double> p, std::size_t m) {
  const std::size_t n = m ? p.size() / m : 0;
  std::vector<std::int32_t> rank(n, 0);
  if (n == 0) return rank;
  if (m == 2) {
    // Sorted by (f1, f2): a point belongs to the first front whose last point does not dominate
    // it; the fronts' last f2 grow with the front number, so a binary search finds it.
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return p[2 * a] != p[2 * b] ? p[2 * a] < p[2 * b] : p[2 * a + 1] < p[2 * b + 1];
    });
    std::vector<std::size_t> last;  // last point of each front
    auto dominates = [&](std::size_t a, std::size_t b) {
      return p[2 * a] <= p[2 * b] && p[2 * a + 1] <= p[2 * b + 1] && (p[2 * a] < p[2 * b] || p[2 * a + 1] < p[2 * b + 1]);
    };
    for (std::size_t i : order) {
      std::size_t lo = 0, hi = last.size();
      while (lo < hi) {
        const std::size_t mid = (lo + hi) / 2;
        if (dominates(last[mid], i)) lo = mid + 1;
        else hi = mid;
      }
      if (lo == last.size()) last.push_back(i);
      else last[lo] = i;
      rank[i] = std::int32_t(lo);
    }
    return rank;
  }
  std::vector<pagmo::vector_double> pts(n);
  for (std::size_t i = 0; i < n; ++i) pts[i].assign(p.begin() + std::ptrdiff_t(i * m), p.begin() + std::ptrdiff_t((i + 1) * m));
  const auto fnds = pagmo::fast_non_dominated_sorting(pts);
  const auto& fronts = std::get<0>(fnds);
  for (std::size_t k = 0; k < fronts.size(); ++k)
    for (auto i : fronts[k]) rank[i] = std::int32_t(k);
  return rank;
}

double hypervolume_of(std::span<const double> p, std::size_t m, std::span<const double> ref) {
  std::vector<pagmo::vector_double> pts;
  for (std::size_t i = 0; m && i < p.size() / m; ++i) {
    bool inside = true;
    for (std::size_t k = 0; k < m; ++k) inside = inside && p[i * m + k] < ref[k];
    if (inside) pts.emplace_back(p.begin() + std::ptrdiff_t(i * m), p.begin() + std::ptrdiff_t((i + 1) * m));
  }
  if (pts.empty()) return 0.0;
  return pagmo::hypervolume(pts, false).compute(pagmo::vector_double(ref.begin(), ref.end()));
}

ParetoResult evolve_front(MultiObjective& problem, const ParetoOptions& o, const ParetoHooks& hooks, const std::string& resume,
                          ParetoState history) {
  const auto t0 = clock::now();
  const std::size_t dim = problem.dimension(), nobj = problem.objective_count();
  if (dim == 0) throw std::invalid_argument("no pareto variables");
  if (nobj < 2 || nobj > 3) throw std::invalid_argument("a front needs 2 or 3 objectives");
  if (o.population < 8) throw std::invalid_argument("population must be at least 8");
  if (o.method == ParetoMethod::Nsga2 && o.population % 4) throw std::invalid_argument("nsga2 needs a population that is a multiple of 4");
  if (!o.reference.empty() && o.reference.size() != nobj) throw std::invalid_argument("reference: one value per objective");

  ParetoResult out;
  ParetoState& s = out.state;
  Recorder rec{&problem, &s, 0.0, dim, nobj};
  Udp udp{&rec, problem.lower_bounds(), problem.upper_bounds()};
  pagmo::problem prob{udp};
  const unsigned seed = static_cast<unsigned>(o.seed ^ (o.seed >> 32));
  pagmo::algorithm algo = make_algorithm(o, dim, nobj, seed);
  pagmo::population pop;
  std::vector<std::size_t> archive;  // the front so far

  auto save = [&] {
    std::ostringstream bytes;
    boost::archive::binary_oarchive a(bytes);
    int version = kCheckpointVersion, method = int(o.method), population = o.population;
    std::uint64_t sd = o.seed;
    std::size_t d = dim, m = nobj;
    a << version << method << population << sd << d << m;
    std::uint64_t evaluations = s.evaluations();
    a << evaluations << s << algo;
    std::vector<double> px, pf;
    for (std::size_t i = 0; i < pop.size(); ++i) {
      px.insert(px.end(), pop.get_x()[i].begin(), pop.get_x()[i].end());
      pf.insert(pf.end(), pop.get_f()[i].begin(), pop.get_f()[i].end());
    }
    a << px << pf;
    return bytes.str();
  };
  double checkpoint_seconds = 0.0;
  auto finish_generation = [&] {
    std::vector<std::size_t> candidates = archive;
    for (std::size_t i = 0; i < s.v.size(); ++i)
      if (s.generation_of[i] == s.generation && s.v[i] <= 0.0) candidates.push_back(i);
    archive = front_of(s, nobj, candidates);
    if (s.generation == 0) s.reference = o.reference.empty() ? default_reference(s, nobj) : o.reference;
    s.hypervolume.push_back(hypervolume_of(points_of(s, nobj, archive), nobj, s.reference));
    if (hooks.progress) hooks.progress(s.generation, s.hypervolume.back(), archive.size());
    const auto tc = clock::now();
    if (hooks.checkpoint && (!hooks.want_checkpoint || hooks.want_checkpoint(s.generation))) hooks.checkpoint(s.generation, save(), s);
    checkpoint_seconds += std::chrono::duration<double>(clock::now() - tc).count();
  };
  double algorithm_seconds = 0.0;

  if (!resume.empty()) {
    try {
      std::istringstream bytes(resume);
      boost::archive::binary_iarchive a(bytes);
      int version = 0, method = 0, population = 0;
      std::uint64_t sd = 0;
      std::size_t d = 0, m = 0;
      a >> version >> method >> population >> sd >> d >> m;
      if (version != kCheckpointVersion || method != int(o.method) || population != o.population || sd != o.seed || d != dim ||
          m != nobj)
        throw std::invalid_argument("the checkpoint is of another pareto run (method, population, seed or problem differ)");
      std::uint64_t evaluations = 0;
      a >> evaluations >> s >> algo;
      if (history.v.size() < evaluations || history.x.size() < evaluations * dim || history.f.size() < evaluations * nobj ||
          history.generation_of.size() < evaluations)
        throw std::invalid_argument("the checkpoint's log holds fewer evaluations (" + std::to_string(history.v.size()) +
                                    ") than the checkpoint (" + std::to_string(evaluations) + ")");
      history.x.resize(evaluations * dim);
      history.f.resize(evaluations * nobj);
      history.v.resize(evaluations);
      history.generation_of.resize(evaluations);
      s.x = std::move(history.x);
      s.f = std::move(history.f);
      s.v = std::move(history.v);
      s.generation_of = std::move(history.generation_of);
      std::vector<double> px, pf;
      a >> px >> pf;
      pop = pagmo::population(prob, 0u, seed);
      for (std::size_t i = 0; i < px.size() / dim; ++i)
        pop.push_back(pagmo::vector_double(px.begin() + std::ptrdiff_t(i * dim), px.begin() + std::ptrdiff_t((i + 1) * dim)),
                      pagmo::vector_double(pf.begin() + std::ptrdiff_t(i * nobj), pf.begin() + std::ptrdiff_t((i + 1) * nobj)));
    } catch (const std::invalid_argument&) {
      throw;
    } catch (const std::exception& e) {
      throw std::invalid_argument(std::string("not a pareto checkpoint: ") + e.what());
    }
    std::vector<std::size_t> all;
    for (std::size_t i = 0; i < s.v.size(); ++i)
      if (s.v[i] <= 0.0) all.push_back(i);
    archive = front_of(s, nobj, all);
  } else {
    pop = pagmo::population(prob, pagmo::bfe{pagmo::member_bfe{}}, pagmo::population::size_type(o.population), seed);
    s.generation = 0;
    finish_generation();
  }
  while (s.generation < o.generations && !(hooks.stop && hooks.stop(s.generation))) {
    // pagmo copies the problem into the population: its recorder pointer is ours.
    const auto te = clock::now();
    const double eval_before = rec.seconds;
    pop = algo.evolve(pop);
    algorithm_seconds += std::chrono::duration<double>(clock::now() - te).count() - (rec.seconds - eval_before);
    ++s.generation;
    finish_generation();
  }

  // Ranks among feasible designs, and the front by its first objective.
  std::vector<std::size_t> feasible;
  for (std::size_t i = 0; i < s.v.size(); ++i)
    if (s.v[i] <= 0.0) feasible.push_back(i);
  const std::vector<std::int32_t> r = nondomination_ranks(points_of(s, nobj, feasible), nobj);
  out.rank.assign(s.v.size(), -1);
  for (std::size_t j = 0; j < feasible.size(); ++j) out.rank[feasible[j]] = r[j];
  out.front = front_of(s, nobj, feasible);
  std::stable_sort(out.front.begin(), out.front.end(), [&](std::size_t a, std::size_t b) { return s.f[a * nobj] < s.f[b * nobj]; });
  out.evaluation_seconds = rec.seconds;
  out.algorithm_seconds = algorithm_seconds;
  out.checkpoint_seconds = checkpoint_seconds;
  out.seconds = std::chrono::duration<double>(clock::now() - t0).count();
  out.bookkeeping_seconds = out.seconds - out.evaluation_seconds - out.algorithm_seconds - out.checkpoint_seconds;
  return out;
}

}  // namespace pw::optim

// ---- the module's entry (optim/pareto_module.hpp) ----------------------------------------------

extern "C" __attribute__((visibility("default"))) const pw::optim::ParetoModule* pipewalker_pareto_module() {
  static const pw::optim::ParetoModule table{PIPEWALKER_VERSION, &pw::optim::evolve_front, &pw::optim::nondomination_ranks,
                                             &pw::optim::hypervolume_of};
  return &table;
}
