// `pipewalker` end to end on what it refuses (issue 10, "safety"): outputs that are inputs,
// directories or unwritable; empty option values; directories it did not make; two writers of
// one output; partial files of dead runs; signals and the "continue with:" hint.
#include <fcntl.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/cli_support.hpp"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using pw_test::kExe;
using pw_test::slurp;
using pw_test::wait_code;

const std::string kExample1 = PIPEWALKER_SOURCE_DIR "/configs/paper/example1.toml";

// A small sweep (fast) and one of ~290k cheap designs (several seconds at -j 2).
const std::string kSmall = R"(
[sweep]
axes = [ { key = "robot.l2", values = [0.13, 0.15, 0.17] }, { key = "gait.s", values = [0.2, 0.3] } ]
)";
const std::string& kLong = pw_test::kLongSweep;
// A small sensitivity study (24 designs).
const std::string kStudy = R"([sensitivity]
method = "sobol"
n = 8
seed = 3
bootstrap = 10
parameters = [ { key = "gait.s", lower = 0.06, upper = 0.48 } ]
)";
// A study of 65,536 x 5 = 327,680 cheap designs (many chunks; a second or more at -j 2).
const std::string kLongStudy = R"([gait]
tau_ratio = 0.05
[solver]
samples = 20
[sensitivity]
method = "sobol"
n = 65536
seed = 3
bootstrap = 10
parameters = [ { key = "robot.l2", lower = 0.13, upper = 0.25 }, { key = "gait.s", lower = 0.06, upper = 0.48 },
               { key = "gait.x2", lower = -0.21, upper = 0.21 } ]
)";

const auto& q = pw_test::shell_quote;

class SafetyCli : public pw_test::ScratchTest {
 protected:
  SafetyCli() : ScratchTest("pw-safety-cli-") {}
  void TearDown() override {
    for (const auto& m : mounts_) ::umount(m.c_str());
    ScratchTest::TearDown();
  }

  // `pipewalker ARGS` (shell-quoted words) in the scratch directory.
  pw_test::CliResult run(const std::string& args) const { return pw_test::run_pipewalker(dir_, args, dir_); }

  // `pipewalker ARGS...` in the background in the scratch directory, stdout and stderr to
  // TAG.out, TAG.err; returns the pid.
  pid_t start(const std::vector<std::string>& args, const std::string& tag,
              const std::vector<std::string>& env = {}) const {
    return pw_test::start_pipewalker(args, path(tag + ".out"), path(tag + ".err"), dir_, env);
  }

  // A read-only tmpfs at NAME; false where mounting is impossible (never under CI=true).
  bool mount_read_only(const std::string& name) {
    fs::create_directories(path(name));
    if (::mount("tmpfs", path(name).c_str(), "tmpfs", MS_RDONLY, "size=64k") == 0) {
      mounts_.push_back(path(name));
      return true;
    }
    const char* ci = std::getenv("CI");
    EXPECT_FALSE(ci && std::string(ci) == "true") << "cannot mount a tmpfs under CI";
    return false;
  }

  void sigterm_then_hint(const std::string& command, const std::string& job_text);

  std::vector<std::string> mounts_;
};

// -o "" and --shard "" are refused, not taken for "not given".
TEST_F(SafetyCli, EmptyOptionValuesAreRefused) {
  const std::string j = write("j.toml", kSmall);
  for (const std::string args : {"sweep j.toml -o ''", "sweep j.toml --shard ''", "sweep j.toml --shard '' -o x.h5",
                                 "simulate j.toml --speed 0.05 -o ''", "merge '' a.h5", "optimize j.toml -o ''",
                                 "optimize j.toml --from '' -o x.h5", "speed ''", "sensitivity j.toml -o ''",
                                 "sensitivity j.toml --shard ''", "sensitivity ''"}) {
    const auto r = run(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find("empty"), std::string::npos) << args << "\n" << r.err;
  }
  EXPECT_FALSE(fs::exists(path("results"))) << "a default output was written";
}

// An output that is an input is refused with exit 2, with or without --force; the input is intact.
TEST_F(SafetyCli, OutputEqualToAnInputIsRefused) {
  const std::string j = write("j.toml", kSmall);
  const std::string opt = write("opt.toml", slurp(PIPEWALKER_SOURCE_DIR "/configs/paper/optimum.toml"));
  fs::create_symlink("j.toml", path("alias.toml"));
  for (const std::string args : {"sweep j.toml -o j.toml --force", "sweep j.toml -o ./j.toml", "sweep j.toml -o alias.toml --force",
                                 "simulate j.toml --speed 0.05 -o j.toml --force"}) {
    const auto r = run(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find("job file"), std::string::npos) << args << "\n" << r.err;
    EXPECT_EQ(slurp(j), kSmall) << args;
  }
  // sensitivity: the same check as sweep (it used to overwrite its job file with --force).
  const std::string study = write("study.toml", kStudy);
  for (const std::string args : {"sensitivity study.toml -q -o study.toml --force", "sensitivity study.toml -q -o study.toml",
                                 "sensitivity study.toml -q -o sub/ --force"}) {
    const auto r = run(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(args.find("sub/") != std::string::npos ? "'sub/'" : "job file"), std::string::npos) << args << "\n" << r.err;
    EXPECT_EQ(slurp(study), kStudy) << args;
  }
  const std::string opt_text = slurp(opt);
  const auto ro = run("optimize opt.toml -o opt.toml --force");
  EXPECT_EQ(ro.code, 2) << ro.err;
  EXPECT_NE(ro.err.find("job file"), std::string::npos) << ro.err;
  EXPECT_EQ(slurp(opt), opt_text);
  // merge sh1 sh1 sh2 --force: never replaces a shard.
  for (const char* k : {"1", "2"}) {
    const auto r = run(std::string("sweep j.toml -q --shard ") + k + "/2 -o s" + k + ".h5");
    ASSERT_EQ(r.code, 0) << r.err;
  }
  const std::string before = slurp(path("s1.h5"));
  const auto m = run("merge s1.h5 s1.h5 s2.h5 --force");
  EXPECT_EQ(m.code, 2) << m.err;
  EXPECT_NE(m.err.find("shard"), std::string::npos) << m.err;
  EXPECT_EQ(slurp(path("s1.h5")), before);
  // --from given as output: refused before any refining.
  const auto o = run("optimize opt.toml --from s1.h5 -o s1.h5 --force");
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_NE(o.err.find("--from"), std::string::npos) << o.err;
}

// -o sub/ and -o . are refused before any computing, naming the path.
TEST_F(SafetyCli, DirectoryOutputsAreRefusedBeforeComputing) {
  write("long.toml", kLong);
  fs::create_directories(path("sub"));
  for (const std::string o : {"sub/", ".", "sub", "new/"}) {
    const auto t0 = Clock::now();
    const auto r = run("sweep long.toml -q -o " + q(o));
    const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    EXPECT_EQ(r.code, 2) << o << "\n" << r.err;
    EXPECT_NE(r.err.find("'" + o + "'"), std::string::npos) << r.err;
    EXPECT_LT(seconds, 1.0) << o << ": computed before refusing";
  }
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().string().find(".chunks"), std::string::npos) << e.path();
  const auto s = run("simulate " + q(kExample1) + " --speed 0.05 -o sub/");
  EXPECT_EQ(s.code, 2) << s.err;
}

// Read-only directories: refused before computing with the OS's reason (root too).
TEST_F(SafetyCli, ReadOnlyDirectoryIsRefusedWithTheReason) {
  write("long.toml", kLong);
  if (!mount_read_only("ro")) GTEST_SKIP() << "cannot mount a read-only tmpfs here";
  for (const std::string& args : std::vector<std::string>{"sweep long.toml -q -o ro/x.h5", "sweep long.toml -q -o ro/new/x.h5",
                                 "simulate long.toml --speed 0.05 -o ro/x.h5", "merge ro/x.h5 a.h5 b.h5",
                                 "optimize " + q(PIPEWALKER_SOURCE_DIR "/configs/paper/optimum.toml") + " -o ro/x.h5"}) {
    const auto t0 = Clock::now();
    const auto r = run(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find("Read-only file system"), std::string::npos) << args << "\n" << r.err;
    EXPECT_LT(std::chrono::duration<double>(Clock::now() - t0).count(), 1.0) << args;
  }
}

// SIGTERM stops a run with 143 (SIGINT: 130); the hint's command, quoted, resumes it as is
// (its -o, --set and the rest: run by a shell, it finishes that run's output).
void SafetyCli::sigterm_then_hint(const std::string& command, const std::string& job_text) {
  const std::string j = write("my jobs/it's long.toml", job_text);
  const std::string out = path("out dir/res $1.h5");
  const pid_t pid = start({command, j, "-o", out, "-j", "2", "--set", "solver.dv = 0.001"}, "run",
                          pw_test::hook("signal-after-chunk=1:TERM"));
  const int code = wait_code(pid);
  const std::string err = slurp(path("run.err"));
  ASSERT_EQ(code, 143) << err;
  const auto at = err.find("continue with: ");
  ASSERT_NE(at, std::string::npos) << err;
  const std::string hint = err.substr(at + 15, err.find('\n', at) - at - 15);
  EXPECT_NE(hint.find(q(j)), std::string::npos) << hint;
  EXPECT_NE(hint.find("-o " + q(out)), std::string::npos) << hint;
  // The printed command, run by a shell with this pipewalker first on PATH, finishes the run.
  const std::string bin = fs::path(kExe).parent_path().string();
  const int rc = std::system(("cd " + q(dir_.string()) + " && PATH=" + q(bin) + ":\"$PATH\" " + hint +
                              " -q -j 2 >/dev/null 2>" + q(path("resume.err")))
                                 .c_str());
  EXPECT_EQ(WEXITSTATUS(rc), 0) << hint << "\n" << slurp(path("resume.err"));
  EXPECT_TRUE(fs::exists(out)) << hint;
  EXPECT_FALSE(fs::exists(path("results"))) << hint << ": resumed into the default output instead";
}

TEST_F(SafetyCli, SigtermExits143AndTheHintRunsAsPrinted) { sigterm_then_hint("sweep", kLong); }

TEST_F(SafetyCli, SensitivityHintResumesItsOwnOutput) { sigterm_then_hint("sensitivity", kLongStudy); }

}  // namespace
