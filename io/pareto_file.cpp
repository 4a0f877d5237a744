// pipewalker/io/pareto_file.cpp — see io/pareto_file.hpp.
#include "io/pareto_file.hpp"

#include <numeric>
#include <stdexcept>

#include "io/step_file.hpp"

namespace pw {
namespace {
std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? "\n" : "") + v[i];
  return s;
}
}  // namespace

void write_pareto(hid_t file, const ParetoRecord& r) {
  const hsize_t E = r.violation.size(), D = r.variables.size(), M = r.objectives.size(), O = r.outputs.size(),
                F = r.front.size(), G = r.hypervolume.size();
  if (r.points.size() != E * D || r.objective_values.size() != E * M || r.output_values.size() != E * O ||
      r.generation.size() != E || r.rank.size() != E || r.units.size() != D || r.senses.size() != M || r.reference.size() != M)
    throw std::logic_error("write_pareto: inconsistent record");
  h5::Handle g = h5::create_group(file, "pareto");
  h5::set_attr(g, "method", r.method);
  h5::set_attr(g, "variables", join(r.variables));
  h5::set_attr(g, "objectives", join(r.objectives));
  h5::set_attr(g, "senses", join(r.senses));
  h5::set_attr<std::int64_t>(g, "population", r.population);
  h5::set_attr<std::int64_t>(g, "generations", r.generations);
  h5::set_attr<std::int64_t>(g, "seed", r.seed);
  h5::set_attr<std::int64_t>(g, "evaluations", std::int64_t(E));
  h5::set_attr<double>(g, "seconds", r.seconds);
  h5::set_attr<double>(g, "evaluation_seconds", r.evaluation_seconds);
  h5::set_attr_array<double>(g, "reference", r.reference);

  std::vector<std::int64_t> evals(E), fronts(F), gens(G);
  std::iota(evals.begin(), evals.end(), std::int64_t{0});
  std::iota(fronts.begin(), fronts.end(), std::int64_t{0});
  std::iota(gens.begin(), gens.end(), std::int64_t{0});
  h5::Handle c_eval = h5::write_coordinate<std::int64_t>(g, "evaluation", evals, "1", "evaluated design, in order (0-based)");
  h5::Handle c_var = h5::write_string_coordinate(g, "variable", r.variables, "variable (job key)");
  h5::set_attr(c_var, "variable_units", join(r.units));
  h5::Handle c_obj = h5::write_string_coordinate(g, "objective", r.objectives, "objective (its expression)");
  h5::set_attr(c_obj, "senses", join(r.senses));
  h5::Handle c_out = h5::write_string_coordinate(g, "output", r.outputs, "output of a design's evaluation");
  h5::Handle c_front = h5::write_coordinate<std::int64_t>(g, "front", fronts, "1", "design on the front (0-based), by the first objective");
  h5::Handle c_gen = h5::write_coordinate<std::int64_t>(g, "generation", gens, "1", "generation (0: the first population)");

  auto two = [&](const char* name, const std::vector<double>& v, hsize_t cols, hid_t col, const char* units, const char* what) {
    h5::Handle d = h5::write_dataset<double>(g, name, {E, cols}, v.data(), units, what);
    h5::attach(d, c_eval, 0);
    h5::attach(d, col, 1);
  };
  two("points", r.points, D, c_var, "1", "the variables of each evaluated design (units: the variable coordinate's variable_units)");
  two("objective_values", r.objective_values, M, c_obj, "1", "the objectives of each evaluated design, as their expressions give them");
  two("output_values", r.output_values, O, c_out, "1",
      "the outputs of each evaluated design (V, V_exact in m/s, 0 where the design cannot walk; codes as in a sweep)");
  h5::Handle d = h5::write_dataset<double>(g, "violation", {E}, r.violation.data(), "1",
                                           "how much each design breaks the constraints (0: it keeps them all)");
  h5::attach(d, c_eval, 0);
  d = h5::write_dataset<std::int32_t>(g, "generation_of", {E}, r.generation.data(), "1", "the generation that evaluated each design");
  h5::attach(d, c_eval, 0);
  d = h5::write_dataset<std::int32_t>(g, "rank", {E}, r.rank.data(), "1",
                                      "non-domination rank among every feasible design evaluated (0: on the front; -1: breaks a constraint)");
  h5::attach(d, c_eval, 0);
  d = h5::write_dataset<std::int64_t>(g, "front_evaluation", {F}, r.front.data(), "1", "the evaluation each front design is");
  h5::attach(d, c_front, 0);
  std::vector<double> fp, fo;
  for (auto i : r.front) {
    fp.insert(fp.end(), r.points.begin() + std::ptrdiff_t(i * D), r.points.begin() + std::ptrdiff_t((i + 1) * D));
    fo.insert(fo.end(), r.objective_values.begin() + std::ptrdiff_t(i * M), r.objective_values.begin() + std::ptrdiff_t((i + 1) * M));
  }
  d = h5::write_dataset<double>(g, "front_points", {F, D}, fp.data(), "1", "the variables of each design on the front");
  h5::attach(d, c_front, 0);
  h5::attach(d, c_var, 1);
  d = h5::write_dataset<double>(g, "front_objectives", {F, M}, fo.data(), "1", "the objectives of each design on the front");
  h5::attach(d, c_front, 0);
  h5::attach(d, c_obj, 1);
  d = h5::write_dataset<double>(g, "hypervolume", {G}, r.hypervolume.data(), "1",
                                "hypervolume of the front so far after each generation, against the reference point "
                                "(objectives as minimised: maximised ones negated)");
  h5::attach(d, c_gen, 0);
}

void write_pareto_file(const std::string& path, bool force, const Job& job, const ParetoRecord& record) {
  write_file_atomically(path, force, [&](hid_t file) {
    write_common_attributes(file, "pareto", job);
    write_pareto(file, record);
  });
}

}  // namespace pw
