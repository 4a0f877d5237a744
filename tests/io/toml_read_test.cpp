// io/toml_read: the typed readers of one TOML value shared by the job and study parsers. Each
// reader returns the value it was given, or throws InputError naming the place (from the parser's
// Where) and the key, then what was expected and what was got.
#include <array>
#include <cstdlib>
#include <string>
#include <string_view>

#include <gtest/gtest.h>

#include "tests/support/error_of.hpp"
#include "io/toml_read.hpp"
#include "job/input_error.hpp"

namespace pw {
namespace {

using namespace toml_read;

// A Where that prints "f.toml:LINE:COL: KEY", as the job parser's does.
const Fail fail([](const toml::source_region& at, std::string_view key) {
  return "f.toml:" + std::to_string(at.begin.line) + ":" + std::to_string(at.begin.column) + ": " + std::string(key);
});

toml::table doc(std::string_view text) { return toml::parse(text, std::string_view("f.toml")); }

using pw_test::error_of;  // tests/support/error_of.hpp

TEST(TomlRead, NumberTextAndShortestTomlText) {
  EXPECT_EQ(number_text(0.1), "0.1");
  EXPECT_EQ(number_text(1.0 / 3.0), "0.3333333333");  // %.10g: ten significant digits
  EXPECT_EQ(toml_text(0.95), "0.95");
  EXPECT_EQ(toml_text(2.0), "2.0");  // a float stays a float in TOML
  EXPECT_EQ(toml_text(1e-6), "1e-06");
  EXPECT_EQ(toml_text(-3.0), "-3.0");
  // The shortest text reads back exactly, also where %.10g would not.
  for (double v : {0.1 + 0.2, 1.0 / 3.0, 123456.789e-12, 6.02214076e23}) {
    const std::string s = toml_text(v);
    EXPECT_EQ(std::strtod(s.c_str(), nullptr), v) << s;
    EXPECT_EQ(doc("x = " + s)["x"].value_exact<double>(), v) << s;  // and TOML reads it as a float
  }
  EXPECT_EQ(toml_text(0.1 + 0.2), "0.30000000000000004");
}

TEST(TomlRead, GotNamesTypeAndShortValues) {
  const toml::table t = doc("s = \"x\"\ni = 3\nf = 2.5\nb = false\na = [1]\n[tab]\n");
  EXPECT_EQ(got(*t.get("s")), "got a string \"x\"");
  EXPECT_EQ(got(*t.get("i")), "got an integer 3");
  EXPECT_EQ(got(*t.get("f")), "got a float 2.5");
  EXPECT_EQ(got(*t.get("b")), "got a boolean false");
  EXPECT_EQ(got(*t.get("a")), "got an array");
  EXPECT_EQ(got(*t.get("tab")), "got a table");
  EXPECT_EQ(quoted("lhs"), "\"lhs\"");
  constexpr std::array<std::string_view, 3> w{"a", "b", "c"};
  EXPECT_EQ(quoted_list(w), "\"a\", \"b\", \"c\"");
}

TEST(TomlRead, InFileOrderIsTheFilesNotAlphabetical) {
  const toml::table t = doc("zeta = 1\nalpha = 2\nmid = 3\n");
  const auto e = in_file_order(t);
  ASSERT_EQ(e.size(), 3u);
  EXPECT_EQ(e[0].first->str(), "zeta");
  EXPECT_EQ(e[1].first->str(), "alpha");
  EXPECT_EQ(e[2].first->str(), "mid");
  EXPECT_EQ(e[1].second->value_exact<std::int64_t>(), 2);
}

TEST(TomlRead, ScalarReadersReturnValuesAndRefuseWithPlace) {
  const toml::table t = doc("i = 7\nf = -0.5\ns = \"lhs\"\nbig = inf\nneg = -2\n");
  EXPECT_EQ(number(fail, *t.get("i"), "k"), 7.0);
  EXPECT_EQ(number(fail, *t.get("f"), "k"), -0.5);
  EXPECT_EQ(integer(fail, *t.get("i"), "k", 1), 7);
  EXPECT_EQ(string(fail, *t.get("s"), "k"), "lhs");
  constexpr std::array<std::string_view, 3> methods{"random", "lhs", "sobol"};
  EXPECT_EQ(choice(fail, *t.get("s"), "k", methods), 1u);

  EXPECT_EQ(error_of([&] { number(fail, *t.get("s"), "sweep.n"); }),
            "f.toml:3:5: sweep.n: expected a number, got a string \"lhs\"");
  EXPECT_EQ(error_of([&] { number(fail, *t.get("big"), "k"); }), "f.toml:4:7: k: expected a finite number, got inf");
  EXPECT_EQ(error_of([&] { integer(fail, *t.get("f"), "n", 1); }), "f.toml:2:5: n: expected an integer >= 1, got a float -0.5");
  EXPECT_EQ(error_of([&] { integer(fail, *t.get("neg"), "n", 0); }), "f.toml:5:7: n: expected an integer >= 0, got -2");
  EXPECT_EQ(error_of([&] { string(fail, *t.get("i"), "k"); }), "f.toml:1:5: k: expected a string, got an integer 7");
  constexpr std::array<std::string_view, 2> two{"grid", "zip"};
  EXPECT_EQ(error_of([&] { choice(fail, *t.get("s"), "mode", two); }),
            "f.toml:3:5: mode: expected one of \"grid\", \"zip\", got \"lhs\"");
}

TEST(TomlRead, TablesArraysAndFields) {
  const toml::table t = doc("a = [1, 2]\nx = 1\np = { key = \"robot.l1\", lowr = 0.1 }\n");
  EXPECT_EQ(array(fail, *t.get("a"), "a", "an array").size(), 2u);
  EXPECT_EQ(table(fail, *t.get("p"), "p", "a table").size(), 2u);
  EXPECT_EQ(error_of([&] { table(fail, *t.get("x"), "x", "a table of axes"); }),
            "f.toml:2:5: x: expected a table of axes, got an integer 1");
  EXPECT_EQ(error_of([&] { array(fail, *t.get("p"), "p", "a list"); }), "f.toml:3:5: p: expected a list, got a table");
  const toml::table& p = *t.get("p")->as_table();
  EXPECT_EQ(error_of([&] { fields(fail, p, "p", {"key", "lower", "upper"}); }),
            "f.toml:3:25: p: unknown field 'lowr' (expected key, lower, upper)");
  EXPECT_EQ(error_of([&] { fields(fail, p, "p", {"key", "lowr"}); }), "");
}

TEST(TomlRead, ParameterValueChecksTheRule) {
  const ParameterSpec positive{"robot.l1", "m", "", ValueRule::Positive, nullptr, nullptr};
  const ParameterSpec sign{"robot.gamma", "1", "", ValueRule::Sign, nullptr, nullptr};
  const ParameterSpec count{"gait.n", "1", "", ValueRule::PositiveInteger, nullptr, nullptr};
  const toml::table t = doc("one = 1\nminus = -1\nhalf = 0.5\nzero = 0\ntwo_f = 2.0\n");
  EXPECT_TRUE(integer_rule(ValueRule::Sign));
  EXPECT_TRUE(integer_rule(ValueRule::PositiveInteger));
  EXPECT_FALSE(integer_rule(ValueRule::Positive));
  EXPECT_EQ(parameter_value(fail, positive, *t.get("half"), "robot.l1"), 0.5);
  EXPECT_EQ(parameter_value(fail, positive, *t.get("one"), "robot.l1"), 1.0);  // an integer is a number
  EXPECT_EQ(parameter_value(fail, sign, *t.get("minus"), "robot.gamma"), -1.0);
  EXPECT_EQ(error_of([&] { parameter_value(fail, positive, *t.get("zero"), "robot.l1"); }),
            "f.toml:4:8: robot.l1: must be > 0, got 0");
  EXPECT_EQ(error_of([&] { parameter_value(fail, count, *t.get("two_f"), "gait.n"); }),
            "f.toml:5:9: gait.n: expected a whole number in [1, 10^7] (an integer), got a float 2");
  EXPECT_EQ(error_of([&] { parameter_value(fail, sign, *t.get("one"), "g"); }), "");
  EXPECT_NE(error_of([&] { parameter_value(fail, sign, *t.get("zero"), "g"); }).find("must be +1 or -1, got 0"), std::string::npos);
}

}  // namespace
}  // namespace pw
