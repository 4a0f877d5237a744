// io/points_csv: the points CSV of [sweep] points = "designs.csv": header keys, one design per
// row; bad input names the file, the line and the key.
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>

#include "tests/support/temp_dir.hpp"
#include "io/job.hpp"
#include "io/points_csv.hpp"

namespace pw {
namespace {

#define EXPECT_HAS(haystack, needle) EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << (haystack)

using pw_test::TempDir;  // tests/support/temp_dir.hpp

std::string csv_error(const std::string& text) {
  try {
    parse_points_csv(text, "d.csv");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(PointsCsv, ErrorsNameTheLineAndKey) {
  TempDir dir("pw_csv_");
  dir.write("a.csv", "robot.l2,gait.ss\n0.2,0.1\n");
  std::string job = dir.write("job.toml", "[sweep]\npoints = \"a.csv\"\n");
  auto err = [&] {
    try {
      load_job(job);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  auto e = err();
  EXPECT_HAS(e, "a.csv:1: column 2: unknown key 'gait.ss'");
  EXPECT_HAS(e, "did you mean 'gait.s'");
  dir.write("a.csv", "robot.l2,gait.s\n0.2,0.1\n0.2,abc\n");
  e = err();
  EXPECT_HAS(e, "a.csv:3: gait.s: expected a number, got 'abc'");
  dir.write("a.csv", "robot.l2,gait.s\n0.2\n");
  EXPECT_HAS(err(), "a.csv:2: expected 2 values");
  dir.write("a.csv", "robot.l2,gait.s\n-0.2,0.1\n");
  EXPECT_HAS(err(), "a.csv:2: robot.l2: must be");
  dir.write("a.csv", "robot.l2,robot.l2\n0.2,0.1\n");
  EXPECT_HAS(err(), "overlaps");
  dir.write("a.csv", "robot.l2\n");
  EXPECT_HAS(err(), "no designs");
  std::filesystem::remove(dir.path / "a.csv");
  EXPECT_HAS(err(), "cannot open points file");
}

// Issue 22 item 14: the smallest double is a number; what double cannot hold is named as such.
TEST(PointsCsv, TinyAndHugeNumbersSayWhatIsWrong) {
  const PointList p = parse_points_csv("robot.b1\n4.9e-324\n-4.9e-324\n+0.5\n", "d.csv");
  EXPECT_EQ(p.values, (std::vector<double>{4.9e-324, -4.9e-324, 0.5}));
  const std::string under = csv_error("robot.b1\n1e-400\n");
  EXPECT_HAS(under, "d.csv:2: robot.b1: '1e-400' underflows");
  EXPECT_EQ(under.find("finite"), std::string::npos) << under;
  EXPECT_HAS(csv_error("robot.b1\n1e400\n"), "d.csv:2: robot.b1: '1e400' overflows");
  EXPECT_HAS(csv_error("robot.b1\ninf\n"), "expected a finite number, got 'inf'");
  EXPECT_HAS(csv_error("robot.b1\n0x10\n"), "expected a number, got '0x10'");
}

// Issue 22 item 14: a UTF-8 byte order mark (Excel's "CSV UTF-8") is not part of the first key.
TEST(PointsCsv, AByteOrderMarkIsDropped) {
  const PointList p = parse_points_csv("\xEF\xBB\xBFgait.s,robot.l2\n0.1,0.2\n", "d.csv");
  EXPECT_EQ(p.keys, (std::vector<std::string>{"gait.s", "robot.l2"}));
  EXPECT_EQ(p.values, (std::vector<double>{0.1, 0.2}));
}

// Issue 22 item 8: a file that never ends (or is absurdly large) is refused, not read forever.
TEST(PointsCsv, ADeviceThatNeverEndsIsRefused) {
  if (!std::filesystem::exists("/dev/zero")) GTEST_FAIL() << "no /dev/zero on this machine";
  TempDir dir("pw_csv_");
  const std::string job = dir.write("job.toml", "[sweep]\npoints = \"/dev/zero\"\n");
  std::string e;
  try {
    load_job(job);
  } catch (const InputError& x) {
    e = x.what();
  }
  EXPECT_HAS(e, "points file '/dev/zero': line 1 is longer than 1 MiB");
}

}  // namespace
}  // namespace pw
