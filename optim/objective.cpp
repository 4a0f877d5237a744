#include "optim/objective.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace pw::optim {
namespace {

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

// ---- Objective defaults -----------------------------------------------------------------------

std::string Objective::variable_name(std::size_t i) const { return "x[" + std::to_string(i) + "]"; }
std::string Objective::constraint_name(std::size_t j) const { return "c[" + std::to_string(j) + "]"; }

std::optional<std::vector<double>> Objective::move_inside(std::span<const double> x,
                                                          std::string* /*why*/) const {
  const auto lo = lower_bounds(), hi = upper_bounds();
  std::vector<double> y(x.begin(), x.end());
  for (std::size_t i = 0; i < y.size(); ++i) y[i] = std::clamp(y[i], lo[i], hi[i]);
  return y;
}

bool satisfies_constraints(Objective& objective, std::span<const double> x) {
  const auto lo = objective.lower_bounds(), hi = objective.upper_bounds();
  if (x.size() != objective.dimension()) return false;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!(x[i] >= lo[i] && x[i] <= hi[i])) return false;
  std::vector<double> c(objective.constraint_count());
  objective.constraints(x, c);
  return std::all_of(c.begin(), c.end(), [](double v) { return v <= 0.0; });
}

std::string describe_violations(Objective& objective, std::span<const double> x) {
  std::string out;
  auto add = [&](const std::string& s) { out += (out.empty() ? "" : "; ") + s; };
  const auto lo = objective.lower_bounds(), hi = objective.upper_bounds();
  for (std::size_t i = 0; i < x.size() && i < lo.size(); ++i)
    if (!(x[i] >= lo[i] && x[i] <= hi[i]))
      add(objective.variable_name(i) + " = " + fmt(x[i]) + " outside [" + fmt(lo[i]) + ", " +
          fmt(hi[i]) + "]");
  if (x.size() != objective.dimension()) return out;
  std::vector<double> c(objective.constraint_count());
  objective.constraints(x, c);
  for (std::size_t j = 0; j < c.size(); ++j)
    if (!(c[j] <= 0.0)) add(objective.constraint_name(j) + " violated by " + fmt(c[j]));
  return out;
}

}  // namespace pw::optim
