// pipewalker/io/points_csv.hpp — the points CSV of a [sweep] points = "designs.csv".
#pragma once

#include <string>

#include "job/sweep_spec.hpp"

namespace pw {

// Reads a points CSV: first non-comment line the header (keys), then one row of numbers per
// design; blank lines and lines starting with '#' are skipped; fields are separated by commas
// (spaces around them ignored); a UTF-8 byte order mark is dropped. Checks each key is a numeric
// parameter appearing once and each value a number the key allows. `path` is opened as given and
// read line by line (at most 10^8 designs, lines of at most 1 MiB); messages name `path:LINE` and
// the key. Throws InputError.
PointList read_points_csv(const std::string& path);
// The same from text (`path` for messages only).
PointList parse_points_csv(std::string_view text, const std::string& path);

}  // namespace pw
