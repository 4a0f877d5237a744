// Refinement of V_exact on the model: constraints against core's check_gait, starts moved in or
// refused, and refined designs admissible by the paper's scan and by check_limits.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/design.hpp"
#include "core/gait.hpp"
#include "core/model.hpp"
#include "core/speed_limit.hpp"
#include "core/step.hpp"
#include "optim/nlopt_adapter.hpp"
#include "optim/objective.hpp"
#include "optim/refine.hpp"

using namespace pw;
using namespace pw::optim;

namespace {

// The paper's problem (Table 3): l2, s and one x2 for all pairs.
std::vector<Variable> paper_variables() {
  return {{"robot.l2", 0.13, 0.25}, {"gait.s", 0.02, 0.6}, {"gait.x2", -0.3, 0.3}};
}

Options cobyla() {
  Options o;
  o.method = Method::Cobyla;
  return o;
}

// Admissible at the reported V: the scan reaches it (up to dv) and a step just below V_exact
// meets every limit.
void expect_admissible(const Design& design, double V_exact, double V) {
  const Model model = make_model(design);
  ASSERT_TRUE(check_gait(model).feasible) << check_gait(model).condition;
  const SpeedResult scan = max_speed_scan(model);
  ASSERT_TRUE(scan.feasible);
  EXPECT_GE(scan.V, V - design.solver.dv - 1e-12) << "scan V " << scan.V << " vs reported V " << V;
  const StepTrajectory step = simulate_step(model, 0.999 * V_exact);
  ASSERT_TRUE(step.ok) << step.problem;
  const LimitsCheck lim = check_limits(model, step);
  EXPECT_TRUE(lim.ok) << "leg " << lim.leg << " joint " << lim.joint << " sample " << lim.sample;
}

TEST(SpeedObjective, RejectsBadVariables) {
  const Design d = paper_design();
  EXPECT_THROW(make_speed_objective(d, {}), std::invalid_argument);
  EXPECT_THROW(make_speed_objective(d, {{"robot.nope", 0, 1}}), std::invalid_argument);
  EXPECT_THROW(make_speed_objective(d, {{"gait.gamma", -1, 1}}), std::invalid_argument);
  EXPECT_THROW(make_speed_objective(d, {{"solver.dv", 0.001, 0.01}}), std::invalid_argument);
  EXPECT_THROW(make_speed_objective(d, {{"gait.s", 0.3, 0.2}}), std::invalid_argument);
  EXPECT_THROW(make_speed_objective(d, {{"gait.s", 0.0, 0.2}}), std::invalid_argument);  // s > 0
  EXPECT_THROW(make_speed_objective(d, {{"gait.x2", 0, 0.2}, {"gait.x2[1]", 0, 0.2}}), std::invalid_argument);
  EXPECT_THROW(make_speed_objective(d, {{"gait.s", 0.1, 0.2}, {"gait.s", 0.1, 0.3}}), std::invalid_argument);
  EXPECT_NO_THROW(make_speed_objective(d, {{"gait.x2[0]", 0, 0.2}, {"gait.x2[1]", 0, 0.2}}));
}

TEST(SpeedObjective, DesignAndPoint) {
  SpeedObjective o = make_speed_objective(paper_design(), paper_variables());
  const std::vector<double> x{0.25, 0.12, 0.15};
  const Design d = design_at(o, x);
  EXPECT_EQ(d.l2, 0.25);
  EXPECT_EQ(d.s, 0.12);
  for (double x2 : d.x2) EXPECT_EQ(x2, 0.15);
  EXPECT_EQ(point_of(o, d), x);
}

// c(x) <= 0 agrees with core's check_gait over a grid covering feasible and infeasible designs.
TEST(SpeedObjective, ConstraintsMatchCheckGait) {
  SpeedObjective o = make_speed_objective(paper_design(), paper_variables());
  int feasible_count = 0, infeasible_count = 0;
  for (int i = 0; i <= 6; ++i)
    for (int j = 1; j <= 20; ++j)
      for (int k = 0; k <= 40; ++k) {
        const double l2 = 0.13 + 0.02 * i, s = 0.03 * j, x2 = std::clamp(-0.3 + 0.015 * k, -0.3, 0.3);
        const std::vector<double> x{std::min(l2, 0.25), std::min(s, 0.6), x2};
        const auto c = constraints(o, x);
        double worst = -1e300;
        for (double v : c) {
          ASSERT_TRUE(std::isfinite(v));
          worst = std::max(worst, v);
        }
        const bool gait = check_gait(make_model(design_at(o, x))).feasible;
        if (worst <= 0.0) {
          EXPECT_TRUE(gait) << l2 << " " << s << " " << x2;
          EXPECT_TRUE(feasible(o, x));
          ++feasible_count;
        } else if (worst > 1e-6) {
          EXPECT_FALSE(gait) << l2 << " " << s << " " << x2;
          EXPECT_FALSE(feasible(o, x));
          ++infeasible_count;
        }
      }
  EXPECT_GT(feasible_count, 100);
  EXPECT_GT(infeasible_count, 100);
}

TEST(SpeedObjective, ConstraintsFiniteBelowReach) {
  // l1 + l2 < h breaks (3.12); the (5.7), (5.8) terms stay finite (L taken as 0).
  SpeedObjective o = make_speed_objective(paper_design(), {{"robot.l2", 0.05, 0.25}});
  const auto c = constraints(o, std::vector<double>{0.06});
  for (double v : c) EXPECT_TRUE(std::isfinite(v));
  EXPECT_GT(c[9], 0.0);  // (3.12)
  EXPECT_FALSE(feasible(o, std::vector<double>{0.06}));
}

TEST(SpeedObjective, MovesStartIntoGaitBounds) {
  SpeedObjective o = make_speed_objective(paper_design(), paper_variables());
  // At l2 = 0.13: s_max = 32 L / (3 + 4 tau1)^2 ~ 0.32 m; s = 0.5 and x2 = 0.3 break (5.8), (5.7).
  std::string why;
  const auto y = move_inside(o, std::vector<double>{0.13, 0.5, 0.3}, &why);
  ASSERT_TRUE(y.has_value()) << why;
  EXPECT_TRUE(feasible(o, *y));
  EXPECT_EQ((*y)[0], 0.13);
  EXPECT_LT((*y)[1], 0.5);
  EXPECT_LT((*y)[2], 0.3);
}

TEST(SpeedObjective, RaisesLinkToReachTheWall) {
  Design d = paper_design();
  d.l1 = 0.10;  // l1 + l2 = 0.23 < h = 0.2625 at l2 = 0.13: (3.12)
  SpeedObjective o = make_speed_objective(d, paper_variables());
  std::string why;
  const auto y = move_inside(o, std::vector<double>{0.13, 0.12, 0.15}, &why);
  ASSERT_TRUE(y.has_value()) << why;
  EXPECT_TRUE(feasible(o, *y));
  EXPECT_GT((*y)[0], 0.1625);  // l2 > h - l1
  EXPECT_NEAR((*y)[1], 0.12, 1e-12);  // s and x2 kept (to round-off): (5.7) met by the longer leg
  EXPECT_NEAR((*y)[2], 0.15, 1e-12);
}

TEST(SpeedObjective, RefusesWhatCannotBeMoved) {
  Design d = paper_design();
  d.l2 = 0.10;  // l1 + l2 = 0.25 < h = 0.2625: (3.12), not a variable here
  SpeedObjective o = make_speed_objective(d, {{"gait.s", 0.02, 0.6}, {"gait.x2", -0.3, 0.3}});
  std::string why;
  EXPECT_FALSE(move_inside(o, std::vector<double>{0.12, 0.0}, &why).has_value());
  EXPECT_NE(why.find("(3.12)"), std::string::npos) << why;

  SpeedProblem p(o);
  const Summary s = maximize(p, {0.12, 0.0}, cobyla());
  EXPECT_FALSE(s.ok);
  EXPECT_EQ(s.exit_reason, "start_refused");
  EXPECT_NE(s.message.find("(3.12)"), std::string::npos) << s.message;
}

// The Table 3 optimum (0.245 m/s at l2 = 0.25, s = 0.12, x2 = 0.15, on a 0.06 x 0.03 m grid),
// refined by each method: never below the start, and admissible.
class RefinePaper : public ::testing::TestWithParam<Method> {};

TEST_P(RefinePaper, ImprovesTable3OptimumAndIsAdmissible) {
  SpeedObjective o = make_speed_objective(paper_design(), paper_variables());
  SpeedProblem p(o);
  Options opt;
  opt.method = GetParam();
  const std::vector<double> start{0.25, 0.12, 0.15};
  const Summary s = maximize(p, start, opt);
  ASSERT_TRUE(s.ok) << s.message;
  EXPECT_FALSE(s.start_moved);
  EXPECT_GE(s.value, s.start_value);
  EXPECT_GT(s.start_value, 0.24);  // the grid cell itself (paper 0.245; docs/MODEL.md#the-evidence: 0.244)
  EXPECT_TRUE(feasible(o, s.x));
  const SpeedResult r = evaluate(o, s.x);
  EXPECT_EQ(r.V_exact, s.value);
  expect_admissible(design_at(o, s.x), r.V_exact, r.V);
  std::printf("[ %s ] V_exact %.6f -> %.6f m/s at l2 = %.5f, s = %.5f, x2 = %.5f; %d evaluations, %d runs, %.3f s (%s)\n",
              std::string(word(GetParam())).c_str(), s.start_value, s.value, s.x[0], s.x[1], s.x[2],
              s.evaluations, s.runs, s.seconds, s.exit_reason.c_str());
}

// Starts off the feasible set or on its edge: moved in, and every report feasible.
TEST_P(RefinePaper, EdgeAndOutsideStartsReportFeasiblePoints) {
  SpeedObjective probe = make_speed_objective(paper_design(), paper_variables());
  const GaitBounds b = gait_bounds(make_model(design_at(probe, std::vector<double>{0.13, 0.24, 0.0})));
  const std::vector<std::vector<double>> starts{
      {0.13, 0.5, 0.3},         // (5.8) and (5.7) broken
      {0.13, 0.24, b.x2_max},   // on the (5.7) edge
      {0.13, 0.24, b.x2_min},
      {0.25, 0.6, -0.3},        // (5.7) broken below
  };
  for (const auto& x : starts) {
    SpeedObjective o = make_speed_objective(paper_design(), paper_variables());
    SpeedProblem p(o);
    Options opt;
    opt.method = GetParam();
    opt.max_evaluations = 400;
    const Summary s = maximize(p, x, opt);
    ASSERT_TRUE(s.ok) << s.message;
    EXPECT_TRUE(feasible(o, s.x));
    EXPECT_TRUE(feasible(o, s.x0));
    EXPECT_GE(s.value, s.start_value);
    EXPECT_EQ(evaluate(o, s.x).V_exact, s.value);
  }
}

INSTANTIATE_TEST_SUITE_P(AllMethods, RefinePaper,
                         ::testing::Values(Method::Cobyla, Method::NelderMead, Method::Bobyqa, Method::Sbplx),
                         [](const ::testing::TestParamInfo<Method>& i) { return std::string(word(i.param)); });

// Several Table 3 rows as starts, refined in parallel; results by index, deterministic.
TEST(Refine, ParallelStartsAreDeterministic) {
  std::vector<Start> starts;
  for (auto x : {std::vector<double>{0.25, 0.12, 0.15}, std::vector<double>{0.23, 0.24, 0.18},
                 std::vector<double>{0.21, 0.24, 0.18}, std::vector<double>{0.13, 0.5, 0.3}})
    starts.push_back({paper_design(), x, "test"});
  const Refinement a = refine(paper_variables(), starts, cobyla());
  const Refinement b = refine(paper_variables(), starts, cobyla());
  ASSERT_EQ(a.starts.size(), 4u);
  ASSERT_GE(a.best, 0);
  EXPECT_EQ(a.best, b.best);
  for (std::size_t i = 0; i < a.starts.size(); ++i) {
    const auto& sa = a.starts[i].summary;
    const auto& sb = b.starts[i].summary;
    ASSERT_TRUE(sa.ok) << sa.message;
    EXPECT_EQ(sa.x, sb.x);
    EXPECT_EQ(sa.value, sb.value);
    EXPECT_EQ(sa.evaluations, sb.evaluations);
    EXPECT_GE(sa.value, sa.start_value);
    EXPECT_EQ(a.starts[i].end_result.V_exact, sa.value);
    EXPECT_GE(sa.value, a.starts[i].start_result.V_exact);
  }
  EXPECT_TRUE(a.starts[3].summary.start_moved);  // (5.8), (5.7) broken at l2 = 0.13
  const auto& best = a.starts[a.best];
  expect_admissible(best.end_design, best.end_result.V_exact, best.end_result.V);
  std::printf("[ refine ] best V_exact %.6f m/s from start %d; %ld evaluations, %.3f s\n", best.summary.value, a.best,
              a.evaluations(), a.seconds);
}

TEST(Refine, RejectsBadInput) {
  std::vector<Start> starts{{paper_design(), {0.25, 0.12}, "short"}};
  EXPECT_THROW(refine(paper_variables(), starts, cobyla()), std::invalid_argument);
  EXPECT_THROW(refine(paper_variables(), {}, cobyla()), std::invalid_argument);
  Options bad;
  bad.max_evaluations = 0;
  starts[0].x = {0.25, 0.12, 0.15};
  EXPECT_THROW(refine(paper_variables(), starts, bad), std::invalid_argument);
}

}  // namespace
