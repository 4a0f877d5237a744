// pipewalker/io/pareto_file.hpp — `pipewalker pareto`'s file (io/HDF5_LAYOUT.md, "A front"):
// /pareto holds every evaluated design (its variables, objectives, outputs, violation,
// generation, front rank), the front and the hypervolume per generation.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "io/hdf5.hpp"
#include "io/job.hpp"

namespace pw {

struct ParetoRecord {
  std::string method;
  std::vector<std::string> variables, units;     // (dim) keys and units
  std::vector<std::string> objectives, senses;   // (nobj) expressions and "maximize" / "minimize"
  std::vector<std::string> outputs;              // (nout) output names
  std::vector<double> reference;                 // (nobj) hypervolume reference, in the objectives' own sense
  std::int64_t population = 0, generations = 0, seed = 0;
  double seconds = 0.0, evaluation_seconds = 0.0;
  // Every evaluation (E of them):
  std::vector<double> points;                    // (E, dim)
  std::vector<double> objective_values;          // (E, nobj) as the expressions give them
  std::vector<double> output_values;             // (E, nout)
  std::vector<double> violation;                 // (E) 0 where every constraint holds
  std::vector<std::int32_t> generation;          // (E)
  std::vector<std::int32_t> rank;                // (E) non-domination rank among feasible designs, -1 infeasible
  std::vector<std::int64_t> front;               // (F) evaluations on the front, by the first objective
  std::vector<double> hypervolume;               // (G + 1) of the front so far, minimisation form
};

// /pareto into an open file.
void write_pareto(hid_t file, const ParetoRecord& record);
// A whole pareto file, atomically (refuses an existing `path` unless force).
void write_pareto_file(const std::string& path, bool force, const Job& job, const ParetoRecord& record);

}  // namespace pw
