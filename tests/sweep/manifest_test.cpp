// sweep/manifest: OUT.chunks/MANIFEST written and read back; a damaged one is named by file and
// line (never "stoull"), a missing one is "no manifest", not another job.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "io/job.hpp"
#include "sweep/manifest.hpp"

namespace {

namespace fs = std::filesystem;

class ManifestTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = (fs::temp_directory_path() / ("pw-manifest-" + std::to_string(::getpid()))).string();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string error_reading() const {
    try {
      pw::read_manifest(dir_);
    } catch (const pw::InputError& e) {
      return e.what();
    }
    return "";
  }
  std::string dir_;
};

TEST_F(ManifestTest, RoundTripAndDamage) {
  EXPECT_FALSE(pw::read_manifest(dir_).has_value());  // none: not "a different job"
  pw::Manifest m{"0123456789abcdef", "jobs/a b.toml", "2/4", 1234, 56, "9.8.7", 3};
  pw::write_manifest(dir_, m);
  const auto r = pw::read_manifest(dir_);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->fingerprint, m.fingerprint);
  EXPECT_EQ(r->job_path, m.job_path);
  EXPECT_EQ(r->shard, m.shard);
  EXPECT_EQ(r->n_designs, 1234u);
  EXPECT_EQ(r->chunk_size, 56u);
  EXPECT_EQ(r->pipewalker_version, "9.8.7");
  EXPECT_EQ(r->format_version, 3);
  EXPECT_FALSE(fs::exists(pw::manifest_path(dir_) + ".tmp"));

  // A bad number: the file and its line, what was expected.
  std::string text;
  {
    std::ifstream in(pw::manifest_path(dir_));
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  auto write = [&](const std::string& t) { std::ofstream(pw::manifest_path(dir_)) << t; };
  std::string broken = text;
  broken.replace(broken.find("n_designs 1234"), 14, "n_designs 12x4");
  write(broken);
  std::string e = error_reading();
  EXPECT_NE(e.find(pw::manifest_path(dir_) + ":3:"), std::string::npos) << e;
  EXPECT_NE(e.find("expected a whole number, got '12x4'"), std::string::npos) << e;
  EXPECT_EQ(e.find("stoull"), std::string::npos) << e;
  write(text + "colour blue\n");
  EXPECT_NE(error_reading().find("unknown key 'colour'"), std::string::npos) << error_reading();
  write("not a manifest\n");
  EXPECT_NE(error_reading().find(":1:"), std::string::npos) << error_reading();
  write("pipewalker sweep chunks\nn_designs 5\n");
  EXPECT_NE(error_reading().find("missing 'job_fingerprint'"), std::string::npos) << error_reading();
}

}  // namespace
