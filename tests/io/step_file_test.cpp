// HDF5 step files (io/HDF5_LAYOUT.md) and the atomic file writer.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <hdf5_hl.h>

#include "core/model.hpp"
#include "core/parameters.hpp"
#include "core/step.hpp"
#include "io/job.hpp"
#include "io/step_file.hpp"
#include "tests/support/h5_read.hpp"

namespace pw {
namespace {

namespace fs = std::filesystem;

class StepFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("pw_step_file_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::vector<std::string> files() const {
    std::vector<std::string> out;
    for (const auto& e : fs::recursive_directory_iterator(dir_))
      if (e.is_regular_file()) out.push_back(e.path().filename().string());
    return out;
  }
  fs::path dir_;
};

std::string read_string_attribute(hid_t obj, const std::string& name) { return pw_test::attr_string(obj, name); }
double read_double_attribute(hid_t obj, const std::string& name) { return pw_test::attr_double(obj, name); }
std::vector<hsize_t> shape_of(hid_t ds) { return h5::shape(ds); }

TEST_F(StepFileTest, WritesTheStepLayout) {
  const Job job = parse_job("robot.l2 = 0.15\n", "job.toml", {"gait.x2=[0.08,0.07,0.08,0.07]"});
  const Model model = make_model(job.design);
  const StepTrajectory step = simulate_step(model, 0.05);
  ASSERT_TRUE(step.ok) << step.problem;
  const std::string path = (dir_ / "step.h5").string();
  write_file_atomically(path, false, [&](hid_t f) {
    write_common_attributes(f, "step", job);
    write_step(f, model, step);
  });
  ASSERT_TRUE(fs::exists(path));
  EXPECT_EQ(files(), std::vector<std::string>{"step.h5"});  // no partial file left

  h5::Handle f = h5::open_file(path);
  const hsize_t n = static_cast<hsize_t>(job.design.solver.samples + 1);
  struct Expect {
    const char* name;
    std::vector<hsize_t> shape;
    const char* units;
    std::vector<const char*> dims;
  };
  const std::vector<Expect> expected = {
      {"sample", {n}, "1", {"sample"}},
      {"leg", {8}, "1", {"leg"}},
      {"joint", {2}, "1", {"joint"}},
      {"axis", {2}, "1", {"axis"}},
      {"component", {3}, "1", {"component"}},
      {"t", {n}, "s", {"sample"}},
      {"q", {n, 8, 2}, "rad", {"sample", "leg", "joint"}},
      {"qdot", {n, 8, 2}, "rad/s", {"sample", "leg", "joint"}},
      {"qddot", {n, 8, 2}, "rad/s^2", {"sample", "leg", "joint"}},
      {"torque", {n, 8, 2}, "N m", {"sample", "leg", "joint"}},
      {"foot", {n, 8, 2}, "m", {"sample", "leg", "axis"}},
      {"reaction", {n, 8, 3}, "N", {"sample", "leg", "component"}},
      {"supporting", {n, 8}, "1", {"sample", "leg"}},
  };
  for (const auto& e : expected) {
    SCOPED_TRACE(e.name);
    h5::Handle ds = h5::open_dataset(f, e.name);
    EXPECT_EQ(shape_of(ds), e.shape);
    EXPECT_EQ(read_string_attribute(ds, "units"), e.units);
    EXPECT_FALSE(read_string_attribute(ds, "long_name").empty());
    if (std::string(e.name) != "t" && e.dims.size() > 1) {
      EXPECT_EQ(read_string_attribute(ds, "coordinates"), "t");
    }
    for (unsigned k = 0; k < e.dims.size(); ++k) {
      h5::Handle scale = h5::open_dataset(f, e.dims[k]);
      EXPECT_GT(H5DSis_scale(scale), 0);
      if (std::string(e.name) != e.dims[k]) {
        EXPECT_GT(H5DSis_attached(ds, scale, k), 0) << e.dims[k];
      }
      char label[64] = {};
      H5DSget_scale_name(scale, label, sizeof label);
      EXPECT_STREQ(label, e.dims[k]);
    }
  }
  // String label coordinates, so ds.torque.sel(joint="hip") works in xarray.
  EXPECT_EQ(h5::read_strings(f, "joint"), (std::vector<std::string>{"hip", "knee"}));
  EXPECT_EQ(h5::read_strings(f, "axis"), (std::vector<std::string>{"x", "y"}));
  EXPECT_EQ(h5::read_strings(f, "component"), (std::vector<std::string>{"F", "N", "Phi"}));
  EXPECT_EQ(read_string_attribute(f, "Conventions"), "CF-1.10");
  std::vector<std::string> unchecked;
  EXPECT_TRUE(h5::all_checksummed(f, &unchecked)) << unchecked.size();
  EXPECT_EQ(read_string_attribute(h5::open_dataset(f, "supporting"), "flag_meanings"), "swing support");
  EXPECT_EQ(H5Tget_size(h5::Handle(H5Dget_type(h5::open_dataset(f, "supporting")), "type")), 1u);

  // Data round trip.
  const std::vector<double> q = h5::read_all<double>(f, "q"), t = h5::read_all<double>(f, "t");
  EXPECT_EQ(q, step.q);
  EXPECT_EQ(t, step.t);
  EXPECT_EQ(h5::read_all<std::int32_t>(f, "leg"), (std::vector<std::int32_t>{1, 2, 3, 4, 5, 6, 7, 8}));

  // Root attributes.
  EXPECT_EQ(read_string_attribute(f, "kind"), "step");
  EXPECT_EQ(read_string_attribute(f, "pipewalker_version"), PIPEWALKER_VERSION);
  EXPECT_EQ(read_string_attribute(f, "job_text"), job.text);
  EXPECT_EQ(read_string_attribute(f, "job_path"), "job.toml");
  EXPECT_EQ(read_string_attribute(f, "job_overrides"), "gait.x2=[0.08,0.07,0.08,0.07]");
  const std::string fp = read_string_attribute(f, "job_fingerprint");
  EXPECT_EQ(fp.size(), 16u);
  EXPECT_EQ(std::stoull(fp, nullptr, 16), job_fingerprint(job));
  const std::string utc = read_string_attribute(f, "created_utc");
  EXPECT_EQ(utc.size(), 20u);
  EXPECT_EQ(utc.back(), 'Z');
  EXPECT_EQ(read_double_attribute(f, "speed"), 0.05);
  EXPECT_EQ(read_double_attribute(f, "period"), step.period);
  EXPECT_EQ(read_double_attribute(f, "step_length"), job.design.s);

  // design.<key> for every scalar key of the table; whole-array keys as arrays of 4.
  for (const auto& p : parameter_table()) {
    SCOPED_TRACE(p.key);
    const std::string name = "design." + std::string(p.key);
    ASSERT_TRUE(h5::has_attr(f, name));
    const std::size_t count = h5::get_attr_array<double>(f, name).size();
    if (count == 1) {
      const double v = read_double_attribute(f, name);
      const double want = p.get(job.design);
      EXPECT_TRUE(v == want || (std::isnan(v) && std::isnan(want)));
    } else {
      EXPECT_EQ(count, std::size_t(kPairs));
    }
  }
  const std::vector<double> x2 = h5::get_attr_array<double>(f, "design.gait.x2");
  EXPECT_EQ(x2, (std::vector<double>{0.08, 0.07, 0.08, 0.07}));
  EXPECT_EQ(read_double_attribute(f, "design.robot.l2"), 0.15);
  EXPECT_EQ(read_double_attribute(f, "design.h"), model.h);
  EXPECT_EQ(read_double_attribute(f, "design.lift"), model.lift);
  EXPECT_EQ(read_double_attribute(f, "design.a2"), model.a2);
  EXPECT_EQ(read_double_attribute(f, "design.b2"), model.b2);
  EXPECT_EQ(read_double_attribute(f, "design.I2"), model.I2);
  EXPECT_EQ(read_string_attribute(f, "design.solver.kappa"), "quarter");
}

TEST_F(StepFileTest, WritesIntoAGroup) {
  const Model model = make_model(Design{});
  const StepTrajectory step = simulate_step(model, 0.02);
  const std::string path = (dir_ / "g.h5").string();
  write_file_atomically(path, false, [&](hid_t f) {
    h5::Handle g = h5::create_group(f, "optimum");
    h5::Handle s = h5::create_group(g, "step");
    write_step(s, model, step);
  });
  h5::Handle f = h5::open_file(path);
  EXPECT_EQ(shape_of(h5::open_dataset(f, "optimum/step/q")), (std::vector<hsize_t>{101, 8, 2}));
  EXPECT_EQ(read_double_attribute(h5::open_group(f, "optimum/step"), "speed"), 0.02);
}

TEST_F(StepFileTest, RefusesToOverwriteWithoutForce) {
  const std::string path = (dir_ / "out.h5").string();
  auto fill = [](double v) { return [v](hid_t f) { h5::set_attr<double>(f, "v", v); }; };
  write_file_atomically(path, false, fill(1.0));
  try {
    write_file_atomically(path, false, fill(2.0));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "output '" + path + "' exists; use --force to overwrite");
  }
  EXPECT_EQ(read_double_attribute(h5::open_file(path), "v"), 1.0);
  write_file_atomically(path, true, fill(3.0));
  EXPECT_EQ(read_double_attribute(h5::open_file(path), "v"), 3.0);
  EXPECT_EQ(files(), std::vector<std::string>{"out.h5"});
}

TEST_F(StepFileTest, RemovesThePartialFileOnError) {
  const std::string path = (dir_ / "bad.h5").string();
  EXPECT_THROW(write_file_atomically(path, false,
                                     [](hid_t f) {
                                       h5::set_attr<double>(f, "v", 1.0);
                                       throw std::runtime_error("fill failed");
                                     }),
               std::runtime_error);
  EXPECT_TRUE(files().empty());
  // An HDF5 error inside fill comes out as std::runtime_error, also without a partial file.
  EXPECT_THROW(write_file_atomically(path, false, [](hid_t f) { h5::open_dataset(f, "missing"); }),
               std::runtime_error);
  EXPECT_TRUE(files().empty());
  // And a failed overwrite keeps the old file.
  write_file_atomically(path, false, [](hid_t f) { h5::set_attr<double>(f, "v", 1.0); });
  EXPECT_THROW(write_file_atomically(path, true, [](hid_t) { throw std::runtime_error("x"); }),
               std::runtime_error);
  EXPECT_EQ(files(), std::vector<std::string>{"bad.h5"});
}

TEST_F(StepFileTest, CreatesTheParentDirectory) {
  const std::string path = (dir_ / "a" / "b" / "c.h5").string();
  write_file_atomically(path, false, [](hid_t f) { h5::set_attr<std::int64_t>(f, "n", 7); });
  EXPECT_TRUE(fs::exists(path));
}

TEST_F(StepFileTest, RejectsInconsistentTrajectories) {
  const Model model = make_model(Design{});
  StepTrajectory step = simulate_step(model, 0.02);
  step.q.pop_back();
  EXPECT_THROW(write_file_atomically((dir_ / "x.h5").string(), false,
                                     [&](hid_t f) { write_step(f, model, step); }),
               std::logic_error);
  EXPECT_TRUE(files().empty());
}

}  // namespace
}  // namespace pw
