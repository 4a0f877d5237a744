// pipewalker/io/sensitivity_file.hpp — the /sensitivity group of a `pipewalker sensitivity`
// file (layout in io/HDF5_LAYOUT.md): one row per parameter, the indices as columns.
// Writers only write: the caller hands over every value (sweep/sensitivity_study.cpp).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "io/hdf5.hpp"
#include "io/study_header.hpp"

namespace pw {

// The index columns, written once: NAME, description. Sobol indices are dimensionless; Morris
// effects carry the output's unit per unit-scaled parameter range.
#define PW_SOBOL_COLUMNS(X)                                                                       \
  X(S1, "first-order Sobol index V(E(Y|X_i)) / V(Y), Saltelli et al. 2010 estimator")          \
  X(S1_conf, "half-width of the confidence interval of S1 (bootstrap over base samples)")       \
  X(ST, "total Sobol index E(V(Y|X_~i)) / V(Y), Jansen 1999 estimator")                        \
  X(ST_conf, "half-width of the confidence interval of ST (bootstrap over base samples)")
#define PW_MORRIS_COLUMNS(X)                                                                      \
  X(mu, "mean elementary effect (output per unit-scaled parameter range), Morris 1991")         \
  X(mu_star, "mean absolute elementary effect mu*, Campolongo et al. 2007")                     \
  X(mu_star_conf, "half-width of the confidence interval of mu* (bootstrap over effects)")      \
  X(sigma, "standard deviation of the elementary effects (interactions, non-linearity)")

struct SensitivityColumn {
  std::string name, units, description;
  std::vector<double> values;  // (parameter)
};

struct SensitivityTable : StudyHeader {  // method, output, sample, distributions, notes (io/study_header.hpp)
  std::vector<std::string> keys;         // (parameter) in job order
  std::vector<double> lower, upper;      // (parameter)
  std::vector<std::string> units;        // (parameter) the keys' units, for lower/upper
  std::vector<SensitivityColumn> columns;  // S1, S1_conf, ST, ST_conf | mu, mu_star, mu_star_conf, sigma
  int bootstrap = 0, levels = 0;
  double feasible_fraction = 0, output_mean = 0, output_variance = 0;
  const SensitivityColumn* column(const std::string& name) const;
};

// Creates group "sensitivity" in `loc` and writes the table. Throws std::runtime_error.
void write_sensitivity_group(hid_t loc, const SensitivityTable& table);

// Reads it back from a file; throws InputError if `path` has no complete /sensitivity group.
SensitivityTable read_sensitivity_group(const std::string& path);

}  // namespace pw
