#include "sweep/design_set.hpp"

#include <algorithm>

namespace pw {

std::vector<AxisColumn> GridDesignSet::coordinates() const {
  std::vector<AxisColumn> c;
  for (const auto& a : grid_.axes()) c.push_back({a.key, a.values});
  return c;
}

double GridDesignSet::v_max() const {
  double v = base_.solver.v_max;
  for (const auto& a : grid_.axes())
    if (a.key == "solver.v_max")
      for (double x : a.values) v = std::max(v, x);
  return v;
}

}  // namespace pw
