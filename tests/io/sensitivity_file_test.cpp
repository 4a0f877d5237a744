// io/sensitivity_file: the /sensitivity group written by write_sensitivity_group and read back by
// read_sensitivity_group: every column and attribute as written (Sobol and Morris tables); a
// group that is missing, damaged, short of a column or names a parameter that is not a key is
// refused with InputError naming the file.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io/sensitivity_file.hpp"
#include "job/input_error.hpp"
#include "tests/support/h5_damage.hpp"

namespace pw {
namespace {

namespace fs = std::filesystem;

#define EXPECT_HAS(haystack, needle) EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << (haystack)

const double kNaN = std::nan("");

SensitivityTable sobol_table(std::vector<std::string> keys = {"robot.l1", "robot.l2", "gait.x2[1]"}) {
  SensitivityTable t;
  t.method = "sobol";
  t.output = "V";
  t.scramble = "owen";
  t.keys = std::move(keys);
  t.lower = {0.10, 0.12, -0.05};
  t.upper = {0.20, 0.22, 0.05};
  t.units = {"m", "m", "m"};
  t.distributions = {"{ lower = 0.1, upper = 0.2 }", "{ lower = 0.12, upper = 0.22 }", "{ lower = -0.05, upper = 0.05 }"};
  t.notes = {"S1 of gait.x2[1] below its confidence half-width", "second note"};
  t.columns = {{"S1", "1", "first order", {0.61, 0.25, kNaN}},
               {"S1_conf", "1", "S1 half-width", {0.02, 0.03, kNaN}},
               {"ST", "1", "total", {0.70, 0.31, 0.004}},
               {"ST_conf", "1", "ST half-width", {0.01, 0.02, 0.001}}};
  t.n = 1024, t.seed = 42, t.evaluations = 5120, t.used = 5000, t.bootstrap = 200, t.levels = 0;
  t.confidence = 0.95, t.feasible_fraction = 0.9765625, t.output_mean = 0.081, t.output_variance = 1.5e-5;
  return t;
}

// Same values bit for bit (NaN included: an index that could not be estimated).
void expect_same(const std::vector<double>& a, const std::vector<double>& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i)
    EXPECT_TRUE(a[i] == b[i] || (std::isnan(a[i]) && std::isnan(b[i]))) << what << "[" << i << "]: " << a[i] << " vs " << b[i];
}

class SensitivityFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    path_ = (fs::temp_directory_path() / ("pw_sensitivity_" + std::to_string(::getpid()) + "_" +
                                          ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".h5"))
                .string();
  }
  void TearDown() override { fs::remove(path_); }
  void write(const SensitivityTable& t) {
    h5::Handle f = h5::create_file(path_);
    write_sensitivity_group(f, t);
    h5::close_file(f, path_);
  }
  std::string read_error() {
    try {
      read_sensitivity_group(path_);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  std::string path_;
};

TEST_F(SensitivityFileTest, SobolTableReadsBackAsWritten) {
  const SensitivityTable w = sobol_table();
  write(w);
  const SensitivityTable r = read_sensitivity_group(path_);
  EXPECT_EQ(r.method, "sobol");
  EXPECT_EQ(r.output, "V");
  EXPECT_EQ(r.scramble, "owen");
  EXPECT_EQ(r.keys, w.keys);
  expect_same(r.lower, w.lower, "lower");
  expect_same(r.upper, w.upper, "upper");
  EXPECT_EQ(r.distributions, w.distributions);
  EXPECT_EQ(r.notes, w.notes);
  ASSERT_EQ(r.columns.size(), 4u);
  for (const char* name : {"S1", "S1_conf", "ST", "ST_conf"}) {
    ASSERT_NE(r.column(name), nullptr) << name;
    expect_same(r.column(name)->values, w.column(name)->values, name);
  }
  EXPECT_EQ(r.column("mu"), nullptr);
  EXPECT_EQ(r.n, 1024u);
  EXPECT_EQ(r.seed, 42u);
  EXPECT_EQ(r.evaluations, 5120u);
  EXPECT_EQ(r.used, 5000u);
  EXPECT_EQ(r.bootstrap, 200);
  EXPECT_EQ(r.confidence, 0.95);
  EXPECT_EQ(r.feasible_fraction, 0.9765625);
  EXPECT_EQ(r.output_mean, 0.081);
  EXPECT_EQ(r.output_variance, 1.5e-5);
  // The units of the bounds: one unit for all (m), the list line by line in units_of_bounds.
  h5::Handle f = h5::open_file(path_);
  h5::Handle ds = h5::open_dataset(f, "sensitivity/lower");
  EXPECT_EQ(h5::get_attr_string(ds, "units"), "m");
  EXPECT_EQ(h5::get_attr_string(h5::open_group(f, "sensitivity"), "units_of_bounds"), "m\nm\nm");
  EXPECT_EQ(h5::get_attr_string(h5::open_dataset(f, "sensitivity/ST"), "units"), "1");
}

TEST_F(SensitivityFileTest, MorrisTableReadsItsOwnColumns) {
  SensitivityTable w = sobol_table({"robot.l1", "mass.m"});
  w.method = "morris";
  w.scramble = "none";
  w.lower = {0.1, 4.0}, w.upper = {0.2, 6.0}, w.units = {"m", "kg"};
  w.distributions.clear(), w.notes.clear();
  w.levels = 4;
  w.columns = {{"mu", "m/s", "", {-0.012, 0.003}},
               {"mu_star", "m/s", "", {0.012, 0.004}},
               {"mu_star_conf", "m/s", "", {0.001, 0.0005}},
               {"sigma", "m/s", "", {0.002, 0.006}}};
  write(w);
  const SensitivityTable r = read_sensitivity_group(path_);
  EXPECT_EQ(r.levels, 4);
  EXPECT_TRUE(r.distributions.empty());
  EXPECT_TRUE(r.notes.empty());
  ASSERT_EQ(r.columns.size(), 4u);
  for (std::size_t c = 0; c < 4; ++c) {
    EXPECT_EQ(r.columns[c].name, w.columns[c].name);
    expect_same(r.columns[c].values, w.columns[c].values, w.columns[c].name);
  }
  h5::Handle f = h5::open_file(path_);
  // Mixed units: the bounds say "1" and units_of_bounds gives each.
  EXPECT_EQ(h5::get_attr_string(h5::open_dataset(f, "sensitivity/upper"), "units"), "1");
  EXPECT_EQ(h5::get_attr_string(h5::open_group(f, "sensitivity"), "units_of_bounds"), "m\nkg");
}

TEST_F(SensitivityFileTest, RefusesMissingDamagedAndUnknown) {
  EXPECT_HAS(read_error(), "is not a readable HDF5 file");  // no file at all
  {
    h5::Handle f = h5::create_file(path_);
    h5::close_file(f, path_);
  }
  EXPECT_HAS(read_error(), "has no /sensitivity group");
  write(sobol_table());
  ASSERT_TRUE(pw_test::flip_chunk_bytes(path_, "sensitivity/ST"));  // Fletcher32 fails
  EXPECT_HAS(read_error(), "damaged /sensitivity group");
  write(sobol_table());
  {
    h5::Handle f{H5Fopen(path_.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), "file"};
    ASSERT_GE(H5Ldelete(f, "sensitivity/S1_conf", H5P_DEFAULT), 0);
  }
  EXPECT_HAS(read_error(), path_);
  EXPECT_HAS(read_error(), "damaged /sensitivity group");
  write(sobol_table({"robot.l1", "robot.lengthy", "gait.x2[1]"}));
  EXPECT_HAS(read_error(), "'robot.lengthy' is not a parameter key");
  write(sobol_table());
  EXPECT_EQ(read_error(), "");  // the same file undamaged reads
}

}  // namespace
}  // namespace pw
