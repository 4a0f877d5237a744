// [define]: user variables and derived keys read (io/question_readers.cpp), checked (exit 2's
// messages name the key and the line), evaluated per design (expr/definitions.hpp) wherever
// designs are built, and written back into the resolved job and its fingerprint.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/error_of.hpp"
#include "tests/support/job_text.hpp"
#include "core/parameters.hpp"
#include "io/fingerprint.hpp"
#include "io/job.hpp"
#include "job/keys.hpp"
#include "sweep/design_set.hpp"
#include "sweep/evaluate.hpp"

namespace pw {
namespace {

using pw_test::error_of;  // tests/support/error_of.hpp
using pw_test::parse_error;  // tests/support/job_text.hpp
bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }
double key(const Job& j, const std::string& k) { return find_parameter(k)->get(j.design); }

const std::string kMotor = R"([define]
motor = 0.5
"drives.hip.current_torque" = "43 * define.motor"
)";

TEST(Define, VariablesAndDerivedKeys) {
  const Job j = parse_job(kMotor, "job.toml");
  EXPECT_EQ(key(j, "define.motor"), 0.5);
  EXPECT_EQ(j.design.hip.current_torque, 43 * 0.5);
  const Job k = parse_job(kMotor, "job.toml", {"define.motor=2.0"});  // --set, then the derivation
  EXPECT_EQ(k.design.hip.current_torque, 86.0);
}

TEST(Define, AStringAtTheKeysOwnPlaceIsTheSame) {
  const Job a = parse_job("[define]\nmotor = 0.5\n[drives.hip]\ncurrent_torque = \"43 * define.motor\"\n", "job.toml");
  EXPECT_EQ(a.design.hip.current_torque, 21.5);
  // Dotted keys inside [define] are keys too.
  const Job b = parse_job("[define]\nrobot.a1 = \"robot.l1 / 2\"\n[robot]\nl1 = 0.2\n", "job.toml");
  EXPECT_EQ(b.design.a1, 0.1);
}

TEST(Define, EvaluatedInDependencyOrder) {
  const Job j = parse_job(R"([define]
"mass.I1" = "mass.m1 * robot.l1^2 / 3"
"robot.l1" = "2 * define.half"
half = "define.base / 2"
base = 0.3
)", "job.toml");
  EXPECT_EQ(key(j, "define.half"), 0.15);
  EXPECT_EQ(j.design.l1, 0.3);
  EXPECT_EQ(j.design.I1, 1.0 * 0.3 * 0.3 / 3);
}

TEST(Define, BadDefinitionsNameTheKeyAndLine) {
  std::string e = parse_error("[define]\nmotor = 1\n\"drives.hip.current_torque\" = \"43 * define.mtor\"\n");
  EXPECT_TRUE(contains(e, "job.toml:3:")) << e;
  EXPECT_TRUE(contains(e, "unknown name 'define.mtor'")) << e;
  EXPECT_TRUE(contains(e, "did you mean 'define.motor'")) << e;
  e = parse_error("[define]\n\"robot.l1\" = \"robot.l2 / 2\"\n\"robot.l2\" = \"robot.l1 * 2\"\n");
  EXPECT_TRUE(contains(e, "cycle: robot.l1 -> robot.l2 -> robot.l1")) << e;
  EXPECT_TRUE(contains(e, "job.toml:2:")) << e;
  e = parse_error("[define]\n\"robot.l1\" = \"robot.l1 * 2\"\n");
  EXPECT_TRUE(contains(e, "cycle: robot.l1 -> robot.l1")) << e;
  e = parse_error("[define]\n\"robot.a1\" = \"robot.l1 / \"\n");
  EXPECT_TRUE(contains(e, "job.toml:2:")) << e;
  EXPECT_TRUE(contains(e, "syntax error")) << e;
  e = parse_error("[define]\n\"robot.l3\" = \"1\"\n");
  EXPECT_TRUE(contains(e, "'robot.l3' is not a numeric key")) << e;
  e = parse_error("[define]\n\"robot.a1\" = \"-1 * robot.l1\"\n[robot]\nd = 0.1\n");  // fine: a1 is any number
  EXPECT_EQ(e, "");
  e = parse_error("[define]\n\"robot.l1\" = \"-1 * robot.l2\"\n");
  EXPECT_TRUE(contains(e, "robot.l1")) << e;
  EXPECT_TRUE(contains(e, "must be > 0")) << e;
}

TEST(Define, ADerivedKeyIsNeitherVariedNorSet) {
  const std::string d = "[define]\n\"robot.l2\" = \"robot.l1\"\n";
  std::string e = parse_error(d + "[sweep]\naxes = [ { key = \"robot.l2\", values = [0.1, 0.2] } ]\n");
  EXPECT_TRUE(contains(e, "job.toml:2:")) << e;
  EXPECT_TRUE(contains(e, "derived by [define] and also varied")) << e;
  e = parse_error(d + "[sweep]\npoints = [ { robot.l2 = 0.2 } ]\n");
  EXPECT_TRUE(contains(e, "also varied")) << e;
  e = parse_error(d + "[optimize]\nvariables = [ { key = \"robot.l2\", lower = 0.1, upper = 0.2 } ]\n");
  EXPECT_TRUE(contains(e, "also varied")) << e;
  e = parse_error(d + "[sensitivity]\nparameters = [ { key = \"robot.l2\", lower = 0.1, upper = 0.2 } ]\n");
  EXPECT_TRUE(contains(e, "also varied")) << e;
  e = parse_error(d, {"robot.l2=0.2"});
  EXPECT_TRUE(contains(e, "--set robot.l2")) << e;
  EXPECT_TRUE(contains(e, "derived by [define]")) << e;
  e = parse_error(d + "[robot]\nl2 = 0.2\n");
  EXPECT_TRUE(contains(e, "derived by [define]")) << e;
  // --set with an expression redefines it.
  const Job j = parse_job(d, "job.toml", {"robot.l2=\"robot.l1 * 1.5\""});
  EXPECT_DOUBLE_EQ(j.design.l2, 0.225);
}

TEST(Define, UndeclaredVariablesRefused) {
  std::string e = parse_error("[sweep]\naxes = [ { key = \"define.nothere\", values = [1, 2] } ]\n");
  EXPECT_NE(e, "");
  e = parse_error(kMotor, {"define.motr=1"});
  EXPECT_TRUE(contains(e, "define.motr")) << e;
  // Another job's variable is not this job's.
  (void)parse_job("[define]\nelsewhere = 1\n", "other.toml");
  e = parse_error("[sweep]\naxes = [ { key = \"define.elsewhere\", values = [1, 2] } ]\n");
  EXPECT_TRUE(contains(e, "declare it in [define]")) << e;
}

TEST(Define, SweepAxesSetVariablesAndDerivedKeysFollow) {
  const Job j = parse_job(kMotor + "[sweep]\naxes = [ { key = \"define.motor\", values = [0.8, 1.0, 1.2] } ]\n", "job.toml");
  const auto set = make_design_set(j);
  ASSERT_EQ(set->count(), 3u);
  const double motor[] = {0.8, 1.0, 1.2};
  for (std::uint64_t i = 0; i < 3; ++i) EXPECT_EQ(set->design_at(i).hip.current_torque, 43 * motor[i]);
  // Points and sampled sets too.
  const Job p = parse_job(kMotor + "[sweep]\npoints = [ { define.motor = 0.7 }, { define.motor = 0.9 } ]\n", "job.toml");
  EXPECT_EQ(make_design_set(p)->design_at(1).hip.current_torque, 43 * 0.9);
}

TEST(Define, EveryDesignCheckedBeforeARun) {
  const Job j = parse_job(kMotor + "[sweep]\naxes = [ { key = \"define.motor\", values = [1.0, -1.0] } ]\n", "job.toml");
  const std::string e = error_of([&] { make_design_set(j); });
  EXPECT_TRUE(contains(e, "design 1")) << e;
  EXPECT_TRUE(contains(e, "drives.hip.current_torque")) << e;
  EXPECT_TRUE(contains(e, "must be > 0")) << e;
}

TEST(Define, DesignListsFollowToo) {
  const Job j = parse_job(kMotor, "job.toml");
  SweepColumns c;
  evaluate_design_list(j.design, points_from_columns({"define.motor"}, {{1.0, 0.5}}), 1, c, nullptr, nullptr, j.define);
  SweepColumns by_hand;
  const Job one = parse_job("[drives.hip]\ncurrent_torque = 43.0\n", "job.toml");
  evaluate_design_list(one.design, points_from_columns({}, {}), 1, by_hand);  // empty list: no rows
  EXPECT_EQ(by_hand.V_exact.size(), 0u);
  evaluate_design_list(Design{}, points_from_columns({"drives.hip.current_torque"}, {{43.0, 21.5}}), 1, by_hand);
  EXPECT_EQ(c.V_exact[0], by_hand.V_exact[0]);
  EXPECT_EQ(c.status[1], by_hand.status[1]);
  const PointSet derived = points_from_columns({"drives.hip.current_torque"}, {{40.0}});
  EXPECT_TRUE(contains(error_of([&] { evaluate_design_list(j.design, derived, 1, c, nullptr, nullptr, j.define); }),
                       "derived by [define]"));
}

TEST(Define, ResolvedJobKeepsTheExpressionsAndParsesBack) {
  const Job j = parse_job(kMotor + "[robot]\nl1 = 0.2\n", "job.toml", {"define.motor=0.75"});
  const std::string text = resolved_job_text(j);
  EXPECT_TRUE(contains(text, "define = { motor = 0.75, \"drives.hip.current_torque\" = \"43 * define.motor\" }")) << text;
  EXPECT_FALSE(contains(text, "drives.hip.current_torque = ")) << text;  // its value follows the expression
  const Job back = parse_job(text, "resolved.toml");
  EXPECT_EQ(job_fingerprint(back), job_fingerprint(j));
  EXPECT_EQ(back.design.hip.current_torque, j.design.hip.current_torque);
  // The expression is part of the fingerprint.
  const Job other = parse_job("[define]\nmotor = 0.75\n\"drives.hip.current_torque\" = \"43.0 * define.motor\"\n[robot]\nl1 = 0.2\n", "job.toml");
  EXPECT_EQ(other.design.hip.current_torque, j.design.hip.current_torque);
  EXPECT_NE(job_fingerprint(other), job_fingerprint(j));
}

TEST(Define, AnArrayElementDerivedAlone) {
  const Job j = parse_job("[define]\n\"gait.x2[1]\" = \"gait.x2[0] + 0.01\"\n[gait]\n\"x2[0]\" = 0.1\n", "job.toml");
  EXPECT_DOUBLE_EQ(j.design.x2[1], 0.11);
  EXPECT_TRUE(contains(parse_error("[define]\n\"gait.x2[1]\" = \"0.1\"\n[gait]\nx2 = 0.1\n"), "derived by [define]"));
  const Job back = parse_job(resolved_job_text(j), "resolved.toml");
  EXPECT_EQ(back.design.x2, j.design.x2);
}

}  // namespace
}  // namespace pw
