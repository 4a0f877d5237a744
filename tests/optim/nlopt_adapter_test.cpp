// The NLopt adapter on synthetic problems with known constrained optima (no physics).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "optim/nlopt_adapter.hpp"
#include "optim/objective.hpp"

using namespace pw::optim;

namespace {

// A synthetic problem: f, c and an optional projection. f is undefined (nullopt) off the
// feasible set, as V_exact is, so the adapter cannot lean on infeasible values.
struct Synthetic final : Objective {
  std::vector<double> lo, hi;
  std::function<double(std::span<const double>)> f;
  std::vector<std::function<double(std::span<const double>)>> c;
  std::function<std::vector<double>(std::span<const double>)> project;  // empty: default (clamp)
  double floor = -100.0;
  int value_calls = 0;
  int infeasible_value_calls = 0;

  std::size_t dimension() const override { return lo.size(); }
  std::size_t constraint_count() const override { return c.size(); }
  std::vector<double> lower_bounds() const override { return lo; }
  std::vector<double> upper_bounds() const override { return hi; }
  void constraints(std::span<const double> x, std::span<double> out) override {
    for (std::size_t j = 0; j < c.size(); ++j) out[j] = c[j](x);
  }
  std::optional<double> value(std::span<const double> x, std::string* why) override {
    ++value_calls;
    for (std::size_t i = 0; i < x.size(); ++i)
      if (!(x[i] >= lo[i] && x[i] <= hi[i])) return undefined(why);
    for (const auto& cj : c)
      if (!(cj(x) <= 0.0)) return undefined(why);
    return f(x);
  }
  double value_floor() const override { return floor; }
  std::optional<std::vector<double>> move_inside(std::span<const double> x, std::string* why) const override {
    if (!project) return Objective::move_inside(x, why);
    return project(x);
  }

 private:
  std::optional<double> undefined(std::string* why) {
    ++infeasible_value_calls;
    if (why) *why = "outside the feasible set";
    return std::nullopt;
  }
};

// Maximise -(x-2)^2 - (y-1)^2 on the disc x^2 + y^2 <= 2: optimum (2, 1) sqrt(2/5).
Synthetic disc(bool with_projection) {
  Synthetic p;
  p.lo = {-3, -3};
  p.hi = {3, 3};
  p.f = [](std::span<const double> x) { return -std::pow(x[0] - 2, 2) - std::pow(x[1] - 1, 2); };
  p.c = {[](std::span<const double> x) { return x[0] * x[0] + x[1] * x[1] - 2.0; }};
  p.floor = -41.0;  // min of f over the box
  if (with_projection)
    p.project = [](std::span<const double> x) {
      const double r = std::hypot(x[0], x[1]);
      const double k = r > std::sqrt(2.0) ? std::sqrt(2.0) / r * (1 - 1e-15) : 1.0;
      return std::vector<double>{x[0] * k, x[1] * k};
    };
  return p;
}
const double kDiscX = 2 * std::sqrt(0.4), kDiscY = std::sqrt(0.4);
const double kDiscF = -std::pow(std::sqrt(5.0) - std::sqrt(2.0), 2);

// Maximise x + y below the parabola y <= 1 - x^2 (a curved active constraint, linear objective),
// box [-1, 2] x [-1, 2]: optimum (1/2, 3/4), value 5/4.
Synthetic parabola(bool with_projection) {
  Synthetic p;
  p.lo = {-1, -1};
  p.hi = {2, 2};
  p.f = [](std::span<const double> x) { return x[0] + x[1]; };
  p.c = {[](std::span<const double> x) { return x[1] - (1 - x[0] * x[0]); }};
  p.floor = -2.0;
  if (with_projection)  // vertical drop onto the parabola: continuous, like clamping x2 into (5.7)
    p.project = [](std::span<const double> x) {
      return std::vector<double>{x[0], std::min(x[1], 1 - x[0] * x[0])};
    };
  return p;
}

// Interior optimum (constraint inactive), three variables of different scales.
Synthetic interior() {
  Synthetic p;
  p.lo = {0, -1, 0.01};
  p.hi = {1, 1, 0.5};
  p.f = [](std::span<const double> x) {
    return 1 - std::pow(x[0] - 0.3, 2) - 2 * std::pow(x[1] + 0.2, 2) - 50 * std::pow(x[2] - 0.12, 2);
  };
  p.c = {[](std::span<const double> x) { return x[0] + x[1] + x[2] - 1.5; }};
  p.floor = -20.0;
  return p;
}

Options options_for(Method m) {
  Options o;
  o.method = m;
  o.xtol_rel = 1e-10;
  o.ftol_rel = 1e-14;
  o.max_evaluations = 20000;
  return o;
}

void expect_feasible(Synthetic& p, const Summary& s) {
  ASSERT_TRUE(s.ok) << s.message;
  ASSERT_EQ(s.x.size(), p.dimension());
  EXPECT_TRUE(satisfies_constraints(p, s.x)) << describe_violations(p, s.x);
  const auto v = p.value(s.x, nullptr);
  ASSERT_TRUE(v.has_value());
  EXPECT_EQ(*v, s.value);
}

class NloptAdapterMethod : public ::testing::TestWithParam<Method> {};

TEST_P(NloptAdapterMethod, ReachesDiscOptimum) {
  for (auto start : {std::vector<double>{0, 0}, std::vector<double>{-1, 0.5}, std::vector<double>{0.9, -0.9}}) {
    Synthetic p = disc(true);
    const Summary s = maximize(p, start, options_for(GetParam()));
    expect_feasible(p, s);
    EXPECT_NEAR(s.x[0], kDiscX, 2e-3) << word(GetParam()) << " " << s.exit_reason;
    EXPECT_NEAR(s.x[1], kDiscY, 2e-3);
    EXPECT_NEAR(s.value, kDiscF, 1e-4);
    EXPECT_GE(s.value, s.start_value);
  }
}

TEST_P(NloptAdapterMethod, ReachesParabolaOptimum) {
  Synthetic p = parabola(true);
  const Summary s = maximize(p, {-0.5, -0.5}, options_for(GetParam()));
  expect_feasible(p, s);
  EXPECT_NEAR(s.x[0], 0.5, 2e-3) << word(GetParam()) << " " << s.exit_reason;
  EXPECT_NEAR(s.x[1], 0.75, 2e-3);
  EXPECT_NEAR(s.value, 1.25, 1e-5);
}

TEST_P(NloptAdapterMethod, ReachesInteriorOptimum) {
  Synthetic p = interior();
  const Summary s = maximize(p, {0.9, 0.3, 0.2}, options_for(GetParam()));
  expect_feasible(p, s);
  EXPECT_NEAR(s.x[0], 0.3, 1e-3) << word(GetParam()) << " " << s.exit_reason;
  EXPECT_NEAR(s.x[1], -0.2, 1e-3);
  EXPECT_NEAR(s.x[2], 0.12, 1e-3);
  EXPECT_NEAR(s.value, 1.0, 1e-6);
}

// Without a projection only the floor penalty remains: still never an infeasible report, and
// never worse than the start.
TEST_P(NloptAdapterMethod, NeverReportsInfeasibleWithFloorPenalty) {
  for (auto make : {disc, parabola}) {
    for (auto start : {std::vector<double>{0, 0}, std::vector<double>{-0.5, -0.5}, std::vector<double>{0.4, 0.7}}) {
      Synthetic p = make(false);
      const Summary s = maximize(p, start, options_for(GetParam()));
      expect_feasible(p, s);
      EXPECT_GE(s.value, s.start_value);
    }
  }
}

// Starts spread over the box (feasible or not): every report is feasible or a refusal.
TEST_P(NloptAdapterMethod, NoInfeasibleReportFromAnyStart) {
  for (auto make : {disc, parabola})
    for (bool projection : {false, true})
      for (int i = 0; i < 5; ++i)
        for (int j = 0; j < 5; ++j) {
          Synthetic p = make(projection);
          const std::vector<double> start{p.lo[0] + (p.hi[0] - p.lo[0]) * (i + 0.5) / 5,
                                          p.lo[1] + (p.hi[1] - p.lo[1]) * (j + 0.5) / 5};
          Options o = options_for(GetParam());
          o.max_evaluations = 300;
          const Summary s = maximize(p, start, o);
          if (!s.ok) {
            EXPECT_EQ(s.exit_reason, "start_refused") << s.message;
            continue;
          }
          expect_feasible(p, s);
          EXPECT_GE(s.value, s.start_value);
        }
}

TEST_P(NloptAdapterMethod, HistoryAndBudget) {
  Synthetic p = disc(true);
  Options o = options_for(GetParam());
  o.max_evaluations = 40;
  const Summary s = maximize(p, {0, 0}, o);
  expect_feasible(p, s);
  EXPECT_LE(s.evaluations, 40);
  ASSERT_EQ(s.history.size(), std::size_t(s.evaluations));
  int nan = 0;
  double best = -std::numeric_limits<double>::infinity();
  for (double h : s.history) {
    if (std::isnan(h)) ++nan;
    else best = std::max(best, h);
  }
  EXPECT_EQ(nan, s.infeasible_evaluations);
  EXPECT_GE(s.value, best);  // mapped points can only add to the best
  EXPECT_GE(s.seconds, 0.0);
  EXPECT_FALSE(s.exit_reason.empty());
}

TEST_P(NloptAdapterMethod, StartOutsideIsMovedIn) {
  Synthetic p = disc(true);
  const Summary s = maximize(p, {-3, 3}, options_for(GetParam()));
  expect_feasible(p, s);
  EXPECT_TRUE(s.start_moved);
  EXPECT_NE(s.message.find("moved into the feasible set"), std::string::npos) << s.message;
  EXPECT_TRUE(satisfies_constraints(p, s.x0));
  EXPECT_NEAR(s.value, kDiscF, 1e-4);
}

TEST_P(NloptAdapterMethod, StartOutsideWithoutProjectionIsRefused) {
  Synthetic p = disc(false);  // clamping into the box does not reach the disc
  const Summary s = maximize(p, {2.5, 2.5}, options_for(GetParam()));
  EXPECT_FALSE(s.ok);
  EXPECT_EQ(s.exit_reason, "start_refused");
  EXPECT_EQ(s.evaluations, 0);
  EXPECT_NE(s.message.find("not feasible"), std::string::npos) << s.message;
  EXPECT_NE(s.message.find("c[0] violated"), std::string::npos) << s.message;
}

TEST_P(NloptAdapterMethod, StartOutsideBoundsIsClamped) {
  Synthetic p = parabola(false);
  const Summary s = maximize(p, {-5, -5}, options_for(GetParam()));  // clamps to (-1, -1): feasible
  expect_feasible(p, s);
  EXPECT_TRUE(s.start_moved);
  EXPECT_EQ(s.x0, (std::vector<double>{-1, -1}));
  EXPECT_NE(s.message.find("outside [-1, 2]"), std::string::npos) << s.message;
}

INSTANTIATE_TEST_SUITE_P(AllMethods, NloptAdapterMethod,
                         ::testing::Values(Method::Cobyla, Method::NelderMead, Method::Bobyqa, Method::Sbplx),
                         [](const ::testing::TestParamInfo<Method>& i) { return std::string(word(i.param)); });

TEST(NloptAdapter, OptionsAreValidated) {
  Options o;
  EXPECT_FALSE(o.invalid().has_value());
  o.max_evaluations = 0;
  EXPECT_TRUE(o.invalid().has_value());
  Synthetic p = disc(true);
  EXPECT_THROW(maximize(p, {0, 0}, o), std::invalid_argument);
  o = Options{};
  o.xtol_rel = -1;
  EXPECT_TRUE(o.invalid().has_value());
  o = Options{};
  o.initial_step = 0;
  EXPECT_TRUE(o.invalid().has_value());
  o = Options{};
  o.penalty = 0;
  EXPECT_TRUE(o.invalid().has_value());
}

TEST(NloptAdapter, WrongStartSizeThrows) {
  Synthetic p = disc(true);
  EXPECT_THROW(maximize(p, {0, 0, 0}, Options{}), std::invalid_argument);
}

TEST(NloptAdapter, NonFiniteStartIsRefused) {
  Synthetic p = disc(false);
  const Summary s = maximize(p, {std::nan(""), 0}, Options{});
  EXPECT_FALSE(s.ok);
  EXPECT_EQ(s.exit_reason, "start_refused");
}

TEST(NloptAdapter, MethodNames) {
  for (Method m : {Method::Cobyla, Method::NelderMead, Method::Bobyqa, Method::Sbplx})
    EXPECT_EQ(pw::from_word<Method>(word(m)), m);
  EXPECT_FALSE(pw::from_word<Method>("lbfgs").has_value());
}

// An exception in the objective stops the solver; the best feasible point so far is reported.
TEST(NloptAdapter, ObjectiveErrorStopsCleanly) {
  Synthetic p = interior();
  int calls = 0;
  auto f = p.f;
  p.f = [&calls, f](std::span<const double> x) {
    if (++calls > 10) throw std::runtime_error("boom");
    return f(x);
  };
  const Summary s = maximize(p, {0.9, 0.3, 0.2}, options_for(Method::NelderMead));
  EXPECT_EQ(s.exit_reason, "error");
  EXPECT_NE(s.message.find("boom"), std::string::npos) << s.message;
}

}  // namespace
