// The parameter table: unique keys, get/set round trips, value rules.
#include "core/parameters.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace pw {
namespace {

TEST(Parameters, KeysAreUniqueAndRoundTrip) {
  std::set<std::string_view> keys;
  for (const auto& p : parameter_table()) {
    EXPECT_TRUE(keys.insert(p.key).second) << p.key;
    EXPECT_FALSE(p.unit.empty()) << p.key;
    Design d;
    const double v = p.rule == ValueRule::Sign ? -1.0
                     : p.rule == ValueRule::PositiveInteger ? 37.0
                     : p.rule == ValueRule::OpenUnitQuarter ? 0.1
                                                           : 0.123;
    p.set(d, v);
    EXPECT_EQ(p.get(d), v) << p.key;
  }
  EXPECT_GE(keys.size(), 40u);
}

TEST(Parameters, ArrayKeysSetOnePairOrAll) {
  Design d;
  find_parameter("gait.x2[2]")->set(d, 0.05);
  EXPECT_EQ(d.x2[2], 0.05);
  EXPECT_EQ(d.x2[1], 0.08);
  find_parameter("gait.x2")->set(d, -0.01);
  for (double x : d.x2) EXPECT_EQ(x, -0.01);
  find_parameter("gait.gamma[3]")->set(d, -1);
  EXPECT_EQ(d.gamma[3], -1);
  EXPECT_EQ(d.gamma[0], 1);
  EXPECT_EQ(find_parameter("gait.x2[4]"), nullptr);
  EXPECT_EQ(find_parameter("robot.l3"), nullptr);
}

TEST(Parameters, DerivedKeysAreUnsetUntilSet) {
  Design d;
  EXPECT_TRUE(std::isnan(find_parameter("robot.a2")->get(d)));
  EXPECT_TRUE(std::isnan(find_parameter("gait.lift")->get(d)));
  find_parameter("gait.lift")->set(d, 0.03);
  EXPECT_EQ(d.lift_rule, LiftRule::Fixed);
  EXPECT_EQ(d.lift_value, 0.03);
}

TEST(Parameters, ValueRules) {
  const ParameterSpec& l2 = *find_parameter("robot.l2");
  EXPECT_TRUE(check_value(l2, 0.2) == std::nullopt);
  EXPECT_TRUE(check_value(l2, 0.0).has_value());
  EXPECT_TRUE(check_value(l2, -1.0).has_value());
  EXPECT_TRUE(check_value(l2, std::nan("")).has_value());
  EXPECT_TRUE(check_value(*find_parameter("gait.gamma"), 0.5).has_value());
  EXPECT_TRUE(check_value(*find_parameter("solver.samples"), 10.5).has_value());
  EXPECT_TRUE(check_value(*find_parameter("gait.tau_ratio"), 0.25).has_value());
  EXPECT_TRUE(check_value(*find_parameter("pipe.roll"), -3.0) == std::nullopt);
  EXPECT_TRUE(check_value(*find_parameter("env.mu"), 0.0).has_value());
}

}  // namespace
}  // namespace pw
