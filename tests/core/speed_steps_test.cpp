// The speeds k dv as decimals (core/speed_steps.hpp): V and the scan's v_k are the doubles of the
// decimals k dv, never above V_exact (issue 22 item 13: 51 * 0.001 printed 0.051000000000000004).
#include "core/speed_steps.hpp"

#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "core/speed_limit.hpp"

namespace pw {
namespace {

// Decimals of the shortest text that reads back as x (std::to_chars: what a JSON or CSV writer prints).
int shortest_decimals(double x) {
  char b[64];
  const auto r = std::to_chars(b, b + sizeof b, x);
  const std::string s(b, r.ptr);
  const auto e = s.find('e');
  const std::string mant = s.substr(0, e);
  const auto dot = mant.find('.');
  int dec = dot == std::string::npos ? 0 : int(mant.size() - dot - 1);
  if (e != std::string::npos) dec -= std::stoi(s.substr(e + 1));
  return std::max(dec, 0);
}

// The decimal "k e-decimals" read by the library (correctly rounded): the independent answer.
double decimal_of(long long m, int decimals) {
  const std::string s = std::to_string(m) + "e-" + std::to_string(decimals);
  double x = 0.0;
  std::from_chars(s.data(), s.data() + s.size(), x);
  return x;
}

TEST(SpeedSteps, DvIsReadBackAsItsShortestDecimal) {
  struct Case {
    double dv, m, scale;
  };
  for (const Case& c : {Case{0.001, 1, 1e3}, Case{0.0005, 5, 1e4}, Case{0.003, 3, 1e3}, Case{2.5, 25, 10},
                        Case{1.0, 1, 1}, Case{1e-9, 1, 1e9}, Case{0.123456789, 123456789, 1e9}}) {
    const DecimalStep s = decimal_step(c.dv);
    EXPECT_EQ(s.m, c.m) << c.dv;
    EXPECT_EQ(s.scale, c.scale) << c.dv;
  }
  // No decimal form within 22 decimals and 2^53: k dv stays the binary product.
  for (double dv : {0.1 + 0.2, 1e-30, 0.0, -0.001, std::nan("")}) {
    EXPECT_EQ(decimal_step(dv).m, 0.0) << dv;
    if (dv == dv) {
      EXPECT_EQ(step_multiple(decimal_step(dv), 7.0), 7.0 * dv) << dv;
    }
  }
}

TEST(SpeedSteps, EveryMultipleIsTheDoubleOfItsDecimal) {
  const DecimalStep s1 = decimal_step(0.001), s5 = decimal_step(0.0005), s3 = decimal_step(0.003);
  int binary_differs = 0;  // k * dv is another double: the old V
  for (long long k = 0; k <= 200000; ++k) {
    ASSERT_EQ(step_multiple(s1, double(k)), decimal_of(k, 3)) << k;
    ASSERT_EQ(step_multiple(s5, double(k)), decimal_of(5 * k, 4)) << k;
    ASSERT_EQ(step_multiple(s3, double(k)), decimal_of(3 * k, 3)) << k;
    binary_differs += double(k) * 0.001 != decimal_of(k, 3);
  }
  EXPECT_GT(binary_differs, 10000);  // what the fix is for
  EXPECT_EQ(step_multiple(s1, 51.0), 0.051);
  EXPECT_NE(51.0 * 0.001, 0.051);
}

TEST(SpeedSteps, FloorIsTheLargestMultipleNotAbove) {
  std::mt19937_64 rng(20261218);  // the seed, for a failure's report
  std::uniform_real_distribution<double> U(0.0, 3.0);
  for (double dv : {0.001, 0.0005, 0.003, 0.25, 1e-5}) {
    const DecimalStep s = decimal_step(dv);
    for (int i = 0; i < 20000; ++i) {
      double v = U(rng);
      if (i % 3 == 0) v = step_multiple(s, std::floor(v / dv));                  // on a multiple
      if (i % 3 == 1) v = std::nextafter(step_multiple(s, std::floor(v / dv)), 0.0);  // just below one
      const double V = floor_to_step(v, dv);
      ASSERT_LE(V, v) << "dv " << dv << " v " << v;
      const double k = std::nearbyint(V / dv);
      ASSERT_EQ(V, step_multiple(s, k)) << "dv " << dv << " v " << v;
      ASSERT_GT(step_multiple(s, k + 1.0), v) << "dv " << dv << " v " << v;
    }
  }
  EXPECT_EQ(floor_to_step(0.0009, 0.001), 0.0);
  EXPECT_EQ(floor_to_step(std::nan(""), 0.001), 0.0);
  EXPECT_EQ(floor_to_step(0.051, 0.001), 0.051);
  EXPECT_EQ(floor_to_step(std::nextafter(0.051, 0.0), 0.001), 0.05);
}

// A 41 x 31 grid over gait.s x gait.x2: every V prints with at most the decimals of dv, is not
// above V_exact, and is the largest such multiple (before: 0.051000000000000004 and the like).
TEST(SpeedSteps, VOfAGridPrintsAsShortDecimals) {
  SpeedWorkspace ws;
  for (double dv : {0.001, 0.0005, 0.003}) {
    const int decimals = dv == 0.0005 ? 4 : 3;
    int rows = 0, binary_long = 0;
    for (int i = 0; i <= 40; ++i)
      for (int j = 0; j <= 30; ++j) {
        Design d;
        d.s = 0.01 + 0.01 * i;
        const double x2 = -0.15 + 0.01 * j;
        d.x2 = {x2, x2, x2, x2};
        d.solver.dv = dv;
        const SpeedResult r = max_speed_exact(make_model(d), ws, {.margins = false});
        if (!r.feasible || r.status == SpeedStatus::Capped) continue;
        ++rows;
        EXPECT_LE(shortest_decimals(r.V), decimals) << "s " << d.s << " x2 " << x2 << " V " << r.V;
        EXPECT_LE(r.V, r.V_exact);
        EXPECT_GT(step_multiple(decimal_step(dv), std::nearbyint(r.V / dv) + 1.0), r.V_exact);
        binary_long += shortest_decimals(std::nearbyint(r.V / dv) * dv) > decimals;
      }
    EXPECT_GT(rows, 300) << dv;
    EXPECT_GT(binary_long, 10) << dv;  // k * dv would have printed long on these rows
    std::printf("dv %g: %d rows, %d with k * dv long\n", dv, rows, binary_long);
  }
}

// The scan tries the decimals v_k = k dv and reports V = v_(K-1) as one.
TEST(SpeedSteps, ScanVIsADecimalAndAgreesWithExact) {
  for (double dv : {0.001, 0.003}) {
    for (double s : {0.12, 0.3}) {
      Design d;
      d.s = s;
      d.solver.dv = dv;
      d.solver.mode = SpeedMode::Scan;
      const SpeedResult scan = max_speed(make_model(d));
      d.solver.mode = SpeedMode::Exact;
      const SpeedResult exact = max_speed(make_model(d));
      EXPECT_EQ(scan.V, exact.V) << "dv " << dv << " s " << s;
      EXPECT_LE(shortest_decimals(scan.V), 3);
    }
  }
}

}  // namespace
}  // namespace pw
