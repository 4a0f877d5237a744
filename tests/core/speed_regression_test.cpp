// Regression of exact V against values stored before the vectorised passes (issue 13):
// tests/data/speed_reference.csv holds, per design, every parameter (by job-file key), the
// kappa rule, and V, V_exact and the status the scalar code of commit ad741a1 computed. V must
// be the stored multiple of dv, now given as its decimal (core/speed_steps.hpp: the stored k * dv
// was 0.051000000000000004 where V is now 0.051), V_exact within 1e-12 relative (kappa "minmax":
// within its certified tolerance).
// PIPEWALKER_WRITE_REFERENCE=1 rewrites the file from the current code (only ever on purpose).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/parameters.hpp"
#include "core/speed_limit.hpp"
#include "core/speed_steps.hpp"
#include "tests/core/random_design.hpp"

#include "tests/support/paper_robot.hpp"

namespace pw {
namespace {

using pw_test::with_gait;

const std::string kFile = std::string(PIPEWALKER_TEST_DATA) + "/speed_reference.csv";

// Element keys only (not the whole-array rows "gait.x2", "gait.gamma").
std::vector<const ParameterSpec*> element_keys() {
  std::vector<const ParameterSpec*> out;
  for (const ParameterSpec& p : parameter_table())
    if (p.key != "gait.x2" && p.key != "gait.gamma") out.push_back(&p);
  return out;
}

// The paper's tables (both kappa rules) and 300 random designs.
std::vector<Design> reference_designs() {
  std::vector<Design> out;
  for (double roll : {0.0, M_PI / 4})
    for (double inc : {-M_PI / 2, -M_PI / 4, 0.0, M_PI / 4, M_PI / 2}) {
      Design d = with_gait(0.15, 0.30, 0.08);
      d.roll = roll;
      d.inclination = inc;
      out.push_back(d);
    }
  for (KappaRule k : {KappaRule::Quarter, KappaRule::MinMax})
    for (int i = 0; i < 10; ++i)
      for (int j = 0; j < 10; ++j) {
        Design d = with_gait(0.15, 0.01 + 0.05 * i, 0.14 - 0.03 * j);
        d.solver.kappa = k;
        out.push_back(d);
      }
  for (int l = 0; l < 7; ++l)
    for (int i = 1; i <= 8; ++i)
      for (int j = -7; j <= 7; j += 2) out.push_back(with_gait(0.13 + 0.02 * l, 0.06 * i, 0.03 * j));
  std::mt19937 rng(20261215);
  for (int k = 0; k < 300; ++k) {
    Design d = testing::random_design(rng);
    if (k % 7 == 3) d.solver.samples = 60 + 17 * (k % 5);  // odd and even sample counts
    out.push_back(d);
  }
  return out;
}

struct Row {
  Design design;
  double V, V_exact;
  int status;
};

std::vector<Row> read_reference() {
  std::ifstream in(kFile);
  EXPECT_TRUE(in.good()) << kFile;
  const auto keys = element_keys();
  std::vector<Row> rows;
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) cells.push_back(c);
    if (header) {  // the columns must be today's keys, in order
      header = false;
      EXPECT_EQ(cells.size(), keys.size() + 4);
      for (std::size_t i = 0; i < keys.size() && i < cells.size(); ++i) EXPECT_EQ(cells[i], keys[i]->key);
      continue;
    }
    if (cells.size() != keys.size() + 4) {
      ADD_FAILURE() << "bad row: " << line;
      continue;
    }
    Row r;
    for (std::size_t i = 0; i < keys.size(); ++i) {
      const double v = std::strtod(cells[i].c_str(), nullptr);
      if (!std::isnan(v)) keys[i]->set(r.design, v);
    }
    r.design.solver.kappa = cells[keys.size()] == "1" ? KappaRule::MinMax : KappaRule::Quarter;
    r.V = std::strtod(cells[keys.size() + 1].c_str(), nullptr);
    r.V_exact = std::strtod(cells[keys.size() + 2].c_str(), nullptr);
    r.status = std::atoi(cells[keys.size() + 3].c_str());
    rows.push_back(r);
  }
  return rows;
}

void write_reference() {
  const auto keys = element_keys();
  std::FILE* f = std::fopen(kFile.c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fprintf(f, "# Exact V of the paper's tables and random designs, from the scalar code (ad741a1).\n");
  std::fprintf(f, "# Columns: parameters by job-file key (nan: derived default), kappa (1: minmax), V, V_exact, status.\n");
  for (const auto* k : keys) std::fprintf(f, "%s,", std::string(k->key).c_str());
  std::fprintf(f, "solver.kappa,V,V_exact,status\n");
  SpeedWorkspace ws;
  for (const Design& d : reference_designs()) {
    const SpeedResult r = max_speed_exact(make_model(d), ws, {.margins = false});
    for (const auto* k : keys) std::fprintf(f, "%.17g,", k->get(d));
    std::fprintf(f, "%d,%.17g,%.17g,%d\n", d.solver.kappa == KappaRule::MinMax ? 1 : 0, r.V, r.V_exact, int(r.status));
  }
  std::fclose(f);
}

TEST(SpeedRegression, ExactVMatchesTheStoredScalarResults) {
  if (std::getenv("PIPEWALKER_WRITE_REFERENCE")) write_reference();
  const auto rows = read_reference();
  ASSERT_GT(rows.size(), 500u);
  SpeedWorkspace ws;
  int compared = 0, minmax = 0, decimal = 0;  // decimal: stored V whose decimal is another double
  double worst_quarter = 0.0, worst_minmax = 0.0;  // largest relative change in V_exact
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& row = rows[i];
    const SpeedResult r = max_speed_exact(make_model(row.design), ws, {.margins = false});
    const bool mm = row.design.solver.kappa == KappaRule::MinMax;
    if (std::isnan(row.V_exact)) {
      EXPECT_TRUE(std::isnan(r.V_exact)) << "row " << i;
      continue;
    }
    ++compared;
    minmax += mm;
    EXPECT_EQ(int(r.status), row.status) << "row " << i;
    // The stored V is k * dv in binary; the same k, as the decimal k dv.
    const double dv = row.design.solver.dv;
    const double V_decimal = step_multiple(decimal_step(dv), std::nearbyint(row.V / dv));
    decimal += V_decimal != row.V;
    EXPECT_EQ(r.V, V_decimal) << "row " << i << " V_exact " << r.V_exact << " stored " << row.V_exact;
    EXPECT_LE(r.V, r.V_exact) << "row " << i;
    const double tol = (mm ? 2e-12 : 1e-12) * std::abs(row.V_exact);
    const double rel = row.V_exact != 0.0 ? std::abs(r.V_exact / row.V_exact - 1.0) : std::abs(r.V_exact);
    (mm ? worst_minmax : worst_quarter) = std::max(mm ? worst_minmax : worst_quarter, rel);
    EXPECT_NEAR(r.V_exact, row.V_exact, tol) << "row " << i << (mm ? " minmax" : " quarter");
  }
  std::printf("compared %d designs (%d minmax, %d stored V not the double of their decimal): largest relative "
              "change of V_exact %.3g (kappa 1/4), %.3g (minmax)\n",
              compared, minmax, decimal, worst_quarter, worst_minmax);
  EXPECT_GT(compared, 400);
  EXPECT_GT(minmax, 80);
}

}  // namespace
}  // namespace pw
