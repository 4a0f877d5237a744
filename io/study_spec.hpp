// pipewalker/io/study_spec.hpp — the points CSV of a [sweep] points = "designs.csv".
#pragma once

#include <string>

#include "job/sweep_spec.hpp"

namespace pw {

// Reads a points CSV: first non-comment line the header (keys), then one row of numbers per
// design; blank lines and lines starting with '#' are skipped; fields are separated by commas
// (spaces around them ignored). Checks each key is a numeric parameter appearing once and
// each value a finite number the key allows. `path` is opened as given; messages name
// `path:LINE` and the key. Throws InputError.
PointList read_points_csv(const std::string& path);
// The same from text (`path` for messages only).
PointList parse_points_csv(const std::string& text, const std::string& path);

}  // namespace pw
