// pipewalker/job/scenario_spec.hpp — [scenarios]: the operating conditions every design must meet.
//
// A scenario sets some keys the study does not vary (pipe.inclination, pipe.roll, pipe.radius,
// env.mu, mass.m, ...) on top of each design. The scenarios are a grid (axes, last fastest, with
// optionally one group of zipped axes as one more dimension after them) or a list of points,
// written with the [sweep] table's own forms (job/sweep_spec.hpp). Each design is evaluated in
// every scenario; its V is its worst scenario's (sweep/scenarios.hpp says "worst" exactly).
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "job/sweep_spec.hpp"

namespace pw {

// The most scenarios a job may list (a grid's product, or the points).
inline constexpr std::uint64_t kMaxScenarios = 1'000'000;

struct ScenarioSpec {
  bool present = false;  // a [scenarios] table (or any of its keys) in the job
  // The scenarios in the [sweep] table's forms: axes (values or from/to/step; never sampled),
  // zip, or points (a CSV next to the job, or an inline list). The job parser checks they fit.
  SweepSpec set;
  // Where each scenario key was given, ("pipe.roll", "FILE:LINE:COL: scenarios.axes[1] (pipe.roll)"),
  // per form, in key order: for messages naming the key and its line.
  std::vector<std::pair<std::string, std::string>> axes_where, zip_where, points_where;
  // Every scenario key, in the order a scenario sets them: the axes', the zipped', or the points' columns.
  std::vector<std::string> keys() const {
    std::vector<std::string> k;
    for (const auto& a : set.axes) k.push_back(a.key);
    for (const auto& z : set.zip) k.push_back(z.key);
    if (set.points) k.insert(k.end(), set.points->keys.begin(), set.points->keys.end());
    return k;
  }
};

}  // namespace pw
