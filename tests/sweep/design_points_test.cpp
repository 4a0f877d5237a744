// sweep/design_points: designs given point by point. Unit points land on the parameters' bounds
// (lower + u (upper - lower)) or distributions (normal quantiles known by hand); a point list is
// taken as written; a design is the base with the point's keys set; Saltelli's and Morris's
// designs keep their structure (A_B^i = A with column i from B; one coordinate per Morris step).
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/parameters.hpp"
#include "sweep/design_points.hpp"

namespace pw {
namespace {

#define EXPECT_HAS(haystack, needle) EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << (haystack)

constexpr double kInf = std::numeric_limits<double>::infinity();

BoundedParameter normal(std::string key, double mean, double sd) {
  BoundedParameter p{std::move(key), -kInf, kInf, {}};
  p.distribution.kind = DistributionKind::Normal;
  p.distribution.mean = mean;
  p.distribution.sd = sd;
  return p;
}

TEST(DesignPoints, UnitPointsOntoBoundsAndDistributions) {
  const std::vector<BoundedParameter> ps{{"gait.s", 0.1, 0.3, {}}, normal("mass.m", 5.0, 0.2)};
  // u: rows (3, 2); Phi(1) = 0.8413447460685429, Phi^-1(0.5) = 0.
  const PointSet p = points_in_bounds(ps, {0.0, 0.5, 0.25, 0.8413447460685429, 0.75, 1.0 - 0.8413447460685429});
  EXPECT_EQ(p.size(), 3u);
  EXPECT_EQ(p.rank(), 2u);
  EXPECT_EQ(p.keys, (std::vector<std::string>{"gait.s", "mass.m"}));
  EXPECT_EQ(p.specs[1], find_parameter("mass.m"));
  EXPECT_DOUBLE_EQ(p.value(0, 0), 0.1);
  EXPECT_DOUBLE_EQ(p.value(1, 0), 0.15);
  EXPECT_DOUBLE_EQ(p.value(2, 0), 0.25);
  EXPECT_NEAR(p.value(0, 1), 5.0, 1e-12);
  EXPECT_NEAR(p.value(1, 1), 5.2, 1e-9);
  EXPECT_NEAR(p.value(2, 1), 4.8, 1e-9);
  EXPECT_EQ(p.unit[3], 0.8413447460685429);  // the unit points behind the set are kept
  EXPECT_THROW(points_in_bounds(std::vector<BoundedParameter>{{"robot.nope", 0, 1, {}}}, {0.5}), InputError);
}

TEST(DesignPoints, MorrisLevelsUniformKeepGridNormalTakesStratumCentres) {
  const std::vector<BoundedParameter> ps{{"gait.s", 0.1, 0.4, {}}, normal("mass.m", 5.0, 0.2)};
  // p = 4 levels 0, 1/3, 2/3, 1; the normal's are the quantiles of 1/8, 3/8, 5/8, 7/8.
  const PointSet p = points_in_bounds(ps, {0.0, 0.0, 1.0 / 3.0, 1.0, 1.0, 2.0 / 3.0}, 4);
  EXPECT_DOUBLE_EQ(p.value(0, 0), 0.1);
  EXPECT_DOUBLE_EQ(p.value(1, 0), 0.2);
  EXPECT_DOUBLE_EQ(p.value(2, 0), 0.4);
  const double z18 = -1.1503493803760079, z38 = -0.3186393639643752;  // Phi^-1(1/8), Phi^-1(3/8)
  EXPECT_NEAR(p.value(0, 1), 5.0 + 0.2 * z18, 1e-9);
  EXPECT_NEAR(p.value(1, 1), 5.0 - 0.2 * z18, 1e-9);
  EXPECT_NEAR(p.value(2, 1), 5.0 - 0.2 * z38, 1e-9);
}

TEST(DesignPoints, PointListAndDesignAt) {
  SweepSpec sw;
  sw.points = PointList{"inline", "", {"robot.l1", "gait.x2[1]"}, {0.11, -0.02, 0.13, 0.04}};
  const PointSet p = sweep_points(sw, "job.toml");
  ASSERT_EQ(p.size(), 2u);
  EXPECT_TRUE(p.unit.empty());
  const Design base{};
  const Design d = design_at(base, p, 1);
  EXPECT_EQ(d.l1, 0.13);
  EXPECT_EQ(d.x2[1], 0.04);
  EXPECT_EQ(d.x2[0], base.x2[0]);  // the other elements and keys stay the base's
  EXPECT_EQ(d.l2, base.l2);
  EXPECT_TRUE(p.varies("robot.l1"));
  EXPECT_TRUE(p.varies("gait.x2"));  // the whole array overlaps its element
  EXPECT_FALSE(p.varies("gait.x2[2]"));
  EXPECT_FALSE(p.varies("robot.l2"));
  SweepSpec grid;
  grid.axes.push_back(SweepAxis{});
  try {
    sweep_points(grid, "jobs/a.toml");
    ADD_FAILURE() << "a grid gave points";
  } catch (const InputError& e) {
    EXPECT_HAS(e.what(), "jobs/a.toml: [sweep] is a grid");
  }
}

TEST(DesignPoints, SampledLhsFillsEveryStratumWithinBounds) {
  SweepSpec sw;
  sw.bounded = {{"gait.s", 0.1, 0.3, {}}, {"robot.l2", 0.12, 0.2, {}}};
  sw.sampling = SamplingSpec{SamplingMethod::Lhs, 50, 7, SobolScramble::Shift};
  const PointSet p = sweep_points(sw, "job.toml");
  ASSERT_EQ(p.size(), 50u);
  for (std::size_t k = 0; k < 2; ++k) {
    std::vector<int> hits(50, 0);
    const double lo = sw.bounded[k].lower, hi = sw.bounded[k].upper;
    for (std::uint64_t i = 0; i < 50; ++i) {
      const double x = p.value(i, k);
      EXPECT_NEAR(x, lo + p.unit[i * 2 + k] * (hi - lo), 1e-15);
      ++hits[std::size_t((x - lo) / (hi - lo) * 50)];
    }
    for (int h : hits) EXPECT_EQ(h, 1);  // one point in each of the 50 strata
  }
}

TEST(DesignPoints, SaltelliAndMorrisStructure) {
  SensitivitySpec s;
  s.n = 16;
  s.seed = 3;
  s.parameters = {{"gait.s", 0.1, 0.3, {}}, {"robot.l1", 0.1, 0.2, {}}, {"mass.m", 4.0, 6.0, {}}};
  const std::size_t d = 3;
  const PointSet sob = sensitivity_points(s);
  ASSERT_EQ(sob.size(), 16u * (d + 2));
  for (std::uint64_t j = 0; j < 16; ++j) {
    const std::uint64_t a = j * (d + 2), b = a + d + 1;
    for (std::size_t i = 0; i < d; ++i)
      for (std::size_t k = 0; k < d; ++k) EXPECT_EQ(sob.value(a + 1 + i, k), sob.value(k == i ? b : a, k));
  }
  s.method = SensitivityMethod::Morris;
  s.n = 10;
  s.levels = 4;
  const PointSet mor = sensitivity_points(s);
  ASSERT_EQ(mor.size(), 10u * (d + 1));
  for (std::uint64_t t = 0; t < 10; ++t) {
    std::vector<int> moved(d, 0);
    for (std::uint64_t r = t * (d + 1); r < t * (d + 1) + d; ++r)
      for (std::size_t k = 0; k < d; ++k) {
        const double step = mor.value(r + 1, k) - mor.value(r, k);
        if (step == 0) continue;
        ++moved[k];
        const auto& pk = s.parameters[k];  // Delta = p / (2 (p - 1)) = 2/3 of the range
        EXPECT_NEAR(std::abs(step), 2.0 / 3.0 * (pk.upper - pk.lower), 1e-12);
      }
    for (int m : moved) EXPECT_EQ(m, 1);  // each coordinate moves once per trajectory
  }
}

TEST(DesignPoints, UncertaintyPointsFollowTheDistribution) {
  UncertaintySpec u;
  u.method = SamplingMethod::Lhs;
  u.n = 2000;
  u.seed = 11;
  u.parameters = {normal("mass.m", 5.0, 0.2)};
  const PointSet p = uncertainty_points(u);
  ASSERT_EQ(p.size(), 2000u);
  double m = 0, v = 0;
  for (double x : p.values) m += x / 2000;
  for (double x : p.values) v += (x - m) * (x - m) / 1999;
  EXPECT_NEAR(m, 5.0, 0.005);  // LHS: the mean's error is far below sd / sqrt(n) = 0.0045
  EXPECT_NEAR(std::sqrt(v), 0.2, 0.01);
}

}  // namespace
}  // namespace pw
