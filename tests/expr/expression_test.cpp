// The expression unit (expr/expression.hpp) and expressions over a design's outputs and keys
// (expr/design_expressions.hpp).
#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "core/design.hpp"
#include "core/parameters.hpp"
#include "expr/design_expressions.hpp"
#include "expr/expression.hpp"

namespace pw::expr {
namespace {

TEST(Expression, NamesAreKeysWithDotsAndBrackets) {
  EXPECT_EQ(names_in("mass.m1 * robot.l1^2 / 3"), (std::vector<std::string>{"mass.m1", "robot.l1"}));
  EXPECT_EQ(names_in("gait.x2[1] + 43 * define.motor + gait.x2[1]"),
            (std::vector<std::string>{"gait.x2[1]", "define.motor"}));
  EXPECT_TRUE(names_in("2 + sqrt(9)").empty());
}

TEST(Expression, SyntaxErrorsSayWhere) {
  try {
    names_in("robot.l1 / ");
    FAIL() << "no error";
  } catch (const ExprError& e) {
    EXPECT_NE(std::string(e.what()).find("robot.l1 / "), std::string::npos) << e.what();
    EXPECT_GE(e.position, 0);
  }
  EXPECT_THROW(names_in("(1 + 2"), ExprError);
}

TEST(Expression, BindsByPointerAndEvaluatesManyTimes) {
  Scope scope;
  double* l1 = scope.add("robot.l1");
  double* m1 = scope.add("mass.m1");
  const Expression e("mass.m1 * robot.l1^2 / 3", scope.binder());
  for (double x : {0.1, 0.15, 0.2}) {
    *l1 = x;
    *m1 = 2.0;
    EXPECT_EQ(e.eval(), 2.0 * x * x / 3);
  }
}

TEST(Expression, UnknownNameRefused) {
  Scope scope;
  scope.add("robot.l1");
  try {
    Expression("robot.l1 + robot.l3", scope.binder());
    FAIL() << "no error";
  } catch (const ExprError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown name 'robot.l3'"), std::string::npos) << e.what();
  }
}

TEST(Expression, OnePerThreadGivesTheSameValues) {
  // muParser is not thread-safe: each thread compiles its own copy (rebind) against its values.
  const std::string text = "V_exact >= 0.2 ? 43 * define.motor : -1";
  std::vector<double> results(4);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      Scope s;
      *s.add("V_exact") = 0.1 * t;
      *s.add("define.motor") = 2.0;
      const Expression e(text, s.binder());
      double v = 0;
      for (int k = 0; k < 1000; ++k) v = e.eval();
      results[std::size_t(t)] = v;
    });
  for (auto& th : threads) th.join();
  EXPECT_EQ(results, (std::vector<double>{-1, -1, 86, 86}));
}

TEST(DesignExpressions, ReadOutputsAndKeys) {
  DesignExpressions x({"V_exact", "robot.l1 + robot.l2", "V_exact * 1000 / mass.m"}, {"V", "V_exact", "feasible"});
  Design d;
  d.l1 = 0.15;
  d.l2 = 0.2;
  x.set(d, std::vector<double>{0.079, 0.0791, 1.0});
  EXPECT_EQ(x.value(0), 0.0791);
  EXPECT_EQ(x.value(1), 0.15 + 0.2);
  EXPECT_EQ(x.value(2), 0.0791 * 1000 / 5.0);
  EXPECT_TRUE(x.uses_outputs(0));
  EXPECT_FALSE(x.uses_outputs(1));
  // A clone is its own: binding it leaves the original as it was.
  DesignExpressions y = x.clone();
  d.l2 = 0.25;
  y.set(d, std::vector<double>{0, 0.5, 1});
  EXPECT_EQ(y.value(1), 0.15 + 0.25);
  EXPECT_EQ(x.value(1), 0.15 + 0.2);
}

TEST(DesignExpressions, UnknownOutputRefused) {
  EXPECT_THROW(DesignExpressions({"V_exact_max"}, {"V", "V_exact"}), ExprError);
}

}  // namespace
}  // namespace pw::expr
