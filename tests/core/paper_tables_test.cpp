// Regression against the paper's Tables 1-3 (figures copied into tests/data/ from the paper).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/speed_limit.hpp"

#include "tests/support/paper_robot.hpp"

namespace pw {
namespace {

using pw_test::with_gait;

// Rows of a CSV with '#' comments and a header; an empty field is NaN (the tables' "-").
std::vector<std::vector<double>> read_table(const std::string& name) {
  std::ifstream in(std::string(PIPEWALKER_TEST_DATA) + "/" + name);
  EXPECT_TRUE(in.good()) << name;
  std::vector<std::vector<double>> rows;
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      header = false;
      continue;
    }
    std::vector<double> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) row.push_back(cell.empty() ? std::nan("") : std::stod(cell));
    if (line.back() == ',') row.push_back(std::nan(""));
    rows.push_back(row);
  }
  return rows;
}

// The paper prints V to 3 decimals; ours is a multiple of dv = 0.001.
long millis(double v) { return std::lround(v * 1000.0); }

TEST(PaperTables, Table1AllTenCellsExact) {
  const auto rows = read_table("table1.csv");
  ASSERT_EQ(rows.size(), 10u);
  for (const auto& r : rows) {
    Design d = with_gait(0.15, 0.30, 0.08);
    d.roll = r[0];
    d.inclination = r[1];
    const SpeedResult res = max_speed(make_model(d));
    ASSERT_EQ(res.status, SpeedStatus::Feasible);
    EXPECT_EQ(millis(res.V), millis(r[2])) << "alpha " << r[0] << " delta " << r[1];
  }
}

TEST(PaperTables, Table2All48ValuesExactAnd52CellsInfeasible) {
  const auto rows = read_table("table2.csv");
  ASSERT_EQ(rows.size(), 100u);
  int values = 0, dashes = 0;
  for (const auto& r : rows) {
    const SpeedResult res = max_speed(make_model(with_gait(0.15, r[0], r[1])));
    if (std::isnan(r[2])) {
      ++dashes;
      EXPECT_EQ(res.status, SpeedStatus::Infeasible) << "s " << r[0] << " x2 " << r[1];
      EXPECT_TRUE(std::isnan(res.V));
    } else {
      ++values;
      ASSERT_EQ(res.status, SpeedStatus::Feasible) << "s " << r[0] << " x2 " << r[1] << ": " << res.condition;
      EXPECT_EQ(millis(res.V), millis(r[2])) << "s " << r[0] << " x2 " << r[1];
    }
  }
  EXPECT_EQ(values, 48);
  EXPECT_EQ(dashes, 52);
}

TEST(PaperTables, Table3SameBestGaitPerL2AndVWithinOneThousandth) {
  const auto rows = read_table("table3.csv");
  ASSERT_EQ(rows.size(), 7u);
  for (const auto& r : rows) {
    const double l2 = r[0];
    double best = -1, best_s = 0, best_x2 = 0;
    // The paper's grid: s multiples of 0.06 m, x2 multiples of 0.03 m, within (5.7)-(5.8).
    for (int i = 1; i <= 10; ++i)
      for (int j = -10; j <= 10; ++j) {
        const double s = 0.06 * i, x2 = 0.03 * j;
        const SpeedResult res = max_speed(make_model(with_gait(l2, s, x2)));
        if (res.status == SpeedStatus::Feasible && millis(res.V) > millis(best)) {
          best = res.V;
          best_s = s;
          best_x2 = x2;
        }
      }
    EXPECT_NEAR(best_s, r[1], 1e-9) << "l2 " << l2;
    EXPECT_NEAR(best_x2, r[2], 1e-9) << "l2 " << l2;
    EXPECT_LE(std::abs(millis(best) - millis(r[3])), 1) << "l2 " << l2 << " V " << best;
  }
}

TEST(PaperTables, AsPrintedKneeSpeedLimitGivesExampleOneFarBelowThePaper) {
  // docs/MODEL.md#knee-speed-limit: with the printed knee w0 = 0.682 rad/s, Example 1 gives 0.034 m/s.
  Design d = with_gait(0.15, 0.30, 0.08);
  d.knee.max_speed = 0.682;
  d.lift_rule = LiftRule::HalfMaxClearance;
  const SpeedResult res = max_speed(make_model(d));
  ASSERT_EQ(res.status, SpeedStatus::Feasible);
  EXPECT_EQ(millis(res.V), 34);
  EXPECT_EQ(res.binding.joint, 1);
  EXPECT_EQ(res.binding.condition, LimitCondition::MotorLine);  // the knee line M0 (1 - w/w0) closes at w0
}

}  // namespace
}  // namespace pw
