// sweep/sensitivity_study: a [sensitivity] study's outputs turned into indices. On a linear output
// y = 3 u0 - u1 + 0 u2 of the unit-scaled parameters the answers are known by hand: Sobol
// S1 = ST = a_i^2 / sum a_j^2 = 0.9, 0.1, 0; Morris mu = 3, -1, 0, mu* = 3, 1, 0, sigma = 0.
// The ranking, the table's rows, the feasible fraction, NaN left out, the rounding note, and the
// refusal of an output without variance.
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sweep/sensitivity_study.hpp"

namespace pw {
namespace {

#define EXPECT_HAS(haystack, needle) EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << (haystack)

SensitivitySpec spec(SensitivityMethod m, std::uint64_t n) {
  SensitivitySpec s;
  s.present = true;
  s.method = m;
  s.n = n;
  s.seed = 4;
  s.bootstrap = 100;
  s.parameters = {{"gait.s", 0.1, 0.3, {}}, {"robot.l1", 0.1, 0.2, {}}, {"mass.m", 4.0, 6.0, {}}};
  return s;
}

// y = 3 u0 - u1 from the designs' values (not the unit points), rounded to `step` when > 0.
std::vector<double> linear(const SensitivitySpec& s, const PointSet& p, double step = 0) {
  std::vector<double> y(p.size());
  for (std::uint64_t i = 0; i < p.size(); ++i) {
    auto u = [&](std::size_t k) { return (p.value(i, k) - s.parameters[k].lower) / (s.parameters[k].upper - s.parameters[k].lower); };
    y[i] = 3 * u(0) - u(1);
    if (step > 0) y[i] = step * std::round(y[i] / step);
  }
  return y;
}

std::vector<std::string> table_keys(const std::string& table) {
  std::istringstream in(table);
  std::vector<std::string> keys;
  for (std::string line; std::getline(in, line);) keys.push_back(line.substr(0, line.find(' ')));
  return keys;
}

TEST(SensitivityStudy, SobolOfALinearOutput) {
  const SensitivitySpec s = spec(SensitivityMethod::Sobol, 4096);
  const PointSet p = sensitivity_points(s);
  const SensitivityResult r = analyse_sensitivity(s, p, linear(s, p), p.size() * 3 / 4, 0.0);
  EXPECT_EQ(r.evaluations, 4096u * 5);
  EXPECT_DOUBLE_EQ(r.feasible_fraction, 0.75);
  EXPECT_EQ(r.output, "V");
  ASSERT_EQ(r.sobol.ST.size(), 3u);
  const double expected[] = {0.9, 0.1, 0.0};
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(r.sobol.S1[i], expected[i], 0.03) << i;
    EXPECT_NEAR(r.sobol.ST[i], expected[i], 0.03) << i;
  }
  EXPECT_NEAR(r.sobol.ST[2], 0.0, 1e-12);  // mass.m does not enter: A and A_B^3 give the same y
  EXPECT_NEAR(r.sobol.variance, 10.0 / 12.0, 0.05);  // Var(3 u0 - u1) = (9 + 1) / 12
  EXPECT_TRUE(r.notes.empty());
  EXPECT_EQ(r.ranking(), (std::vector<std::size_t>{0, 1, 2}));
  const auto keys = table_keys(sensitivity_table(r));
  EXPECT_EQ(keys, (std::vector<std::string>{"parameter", "gait.s", "robot.l1", "mass.m"}));
}

TEST(SensitivityStudy, MorrisOfALinearOutputIsExact) {
  SensitivitySpec s = spec(SensitivityMethod::Morris, 20);
  // Put the strongest parameter last, so the ranking has to reorder.
  std::swap(s.parameters[0], s.parameters[2]);
  const PointSet p = sensitivity_points(s);
  std::vector<double> y(p.size());
  for (std::uint64_t i = 0; i < p.size(); ++i)  // y = 3 u(gait.s) - u(robot.l1), now columns 2 and 1
    y[i] = 3 * (p.value(i, 2) - 0.1) / 0.2 - (p.value(i, 1) - 0.1) / 0.1;
  const SensitivityResult r = analyse_sensitivity(s, p, y, p.size(), 0.0);
  EXPECT_EQ(r.evaluations, 20u * 4);
  EXPECT_DOUBLE_EQ(r.feasible_fraction, 1.0);
  const double mu[] = {0, -1, 3}, mu_star[] = {0, 1, 3};
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(r.morris.mu[i], mu[i], 1e-9) << i;
    EXPECT_NEAR(r.morris.mu_star[i], mu_star[i], 1e-9) << i;
    EXPECT_NEAR(r.morris.sigma[i], 0.0, 1e-9) << i;
  }
  EXPECT_EQ(r.ranking(), (std::vector<std::size_t>{2, 1, 0}));
  const std::string table = sensitivity_table(r);
  EXPECT_EQ(table_keys(table), (std::vector<std::string>{"parameter", "gait.s", "robot.l1", "mass.m"}));
  EXPECT_HAS(table, "mu*");
  // The gait.s row: mu* 3, mu 3 (%.4g).
  const std::string row = table.substr(table.find("\ngait.s") + 1);
  char key[32];
  double ms = 0, conf = 0, m = 0;
  ASSERT_EQ(std::sscanf(row.c_str(), "%31s %lf %lf %lf", key, &ms, &conf, &m), 4);
  EXPECT_EQ(ms, 3.0);
  EXPECT_EQ(m, 3.0);
}

TEST(SensitivityStudy, NanBlocksLeftOutAndRankedLast) {
  const SensitivitySpec s = spec(SensitivityMethod::Sobol, 256);
  const PointSet p = sensitivity_points(s);
  std::vector<double> y = linear(s, p);
  y[5 * 10 + 2] = std::nan("");  // a design of base sample 10's block
  y[5 * 77] = std::nan("");      // A of base sample 77
  const SensitivityResult r = analyse_sensitivity(s, p, y, p.size() - 2, 0.0);
  EXPECT_EQ(r.sobol.used, 254u);
  SensitivityResult q = r;
  q.sobol.ST = {0.2, std::nan(""), 0.5};
  EXPECT_EQ(q.ranking(), (std::vector<std::size_t>{2, 0, 1}));
}

TEST(SensitivityStudy, RoundedOutputGetsANote) {
  const SensitivitySpec s = spec(SensitivityMethod::Sobol, 256);
  const PointSet p = sensitivity_points(s);
  // Steps of 1 against sd ~0.91: rounding's variance 1/12 is over 5 % of the output's.
  const SensitivityResult r = analyse_sensitivity(s, p, linear(s, p, 1.0), p.size(), 1.0);
  ASSERT_EQ(r.notes.size(), 1u);
  EXPECT_HAS(r.notes[0], "V_exact");
  EXPECT_HAS(r.notes[0], "distinct values");
  // A fine step (variance 0.01 / 12, 0.1 % of the output's) says nothing.
  EXPECT_TRUE(analyse_sensitivity(s, p, linear(s, p, 0.1), p.size(), 0.1).notes.empty());
  SensitivitySpec e = s;
  e.output = "V_exact";  // not a rounded output: no note whatever the step
  EXPECT_TRUE(analyse_sensitivity(e, p, linear(s, p, 1.0), p.size(), 1.0).notes.empty());
}

TEST(SensitivityStudy, RefusesAnOutputWithoutVariance) {
  const SensitivitySpec s = spec(SensitivityMethod::Sobol, 64);
  const PointSet p = sensitivity_points(s);
  try {
    analyse_sensitivity(s, p, std::vector<double>(p.size(), 0.0), 0, 0.0);
    ADD_FAILURE() << "a constant output gave indices";
  } catch (const InputError& e) {
    EXPECT_HAS(e.what(), "sensitivity of V: ");
    EXPECT_HAS(e.what(), "constant");
    EXPECT_HAS(e.what(), "(0 % of the 320 designs walk)");
  }
  EXPECT_THROW(analyse_sensitivity(s, p, std::vector<double>(3, 1.0), 3, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace pw
