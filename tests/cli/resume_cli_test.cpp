// `pipewalker sweep/merge/simulate` end to end on what they may delete and replace (issue 10,
// items 2, 3, 5, 8, 10, 11): directories pipewalker did not make, two writers of one output,
// partial files of dead runs, the resolved-job fingerprint and versions on resume and merge,
// damaged or missing MANIFEST.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/cli_support.hpp"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using pw_test::kExe;
using pw_test::slurp;
using pw_test::wait_code;

const std::string kSmall = R"(# a small study
[sweep]
axes = [ { key = "robot.l2", values = [0.13, 0.15, 0.17] }, { key = "gait.s", values = [0.2, 0.3] } ]
)";
// Trajectories of every design: a merge that takes a while (the window two writers race in).
const std::string kTraj = R"(
[sweep]
axes = [ { key = "gait.s", from = 0.02, to = 0.30, step = 0.012 }, { key = "gait.x2", from = -0.10, to = 0.12, step = 0.012 } ]
[output]
trajectories = "all"
)";
const std::string& kLong = pw_test::kLongSweep;  // ~290k cheap designs: several seconds at -j 2

class SafetyResume : public pw_test::ScratchTest {
 protected:
  SafetyResume() : ScratchTest("pw-safety-resume-") {}
  pw_test::CliResult run(const std::string& args) const { return pw_test::run_pipewalker(dir_, args, dir_); }
  // `pipewalker ARGS...` in the background in the scratch directory, stdout and stderr to
  // TAG.out, TAG.err; returns the pid.
  pid_t start(const std::vector<std::string>& args, const std::string& tag,
              const std::vector<std::string>& env = {}) const {
    return pw_test::start_pipewalker(args, path(tag + ".out"), path(tag + ".err"), dir_, env);
  }
  // An interrupted run of JOB into OUT: stopped by SIGINT after its first chunk (the test hook).
  void interrupted_run(const std::string& job, const std::string& out) const {
    const pid_t pid = start({"sweep", job, "-o", out, "-q", "-j", "2"}, "bg", pw_test::hook("signal-after-chunk=1"));
    ASSERT_EQ(wait_code(pid), 130) << slurp(path("bg.err"));
    ASSERT_TRUE(fs::exists(out + ".chunks/MANIFEST"));
  }
  std::vector<std::string> part_files() const {
    std::vector<std::string> v;
    for (const auto& e : fs::recursive_directory_iterator(dir_))
      if (e.path().filename().string().find(".part-") != std::string::npos) v.push_back(e.path().string());
    return v;
  }
};

// mkdir res.h5.chunks; echo x > res.h5.chunks/notes.txt; sweep -o res.h5 --resume (or --force):
// exit 2 naming the directory; notes.txt kept.
TEST_F(SafetyResume, ADirectoryPipewalkerDidNotMakeIsNeverEmptied) {
  write("j.toml", kSmall);
  fs::create_directories(path("res.h5.chunks"));
  write("res.h5.chunks/notes.txt", "x");
  for (const char* flag : {"--resume", "--force", "--resume --force", ""}) {
    const auto r = run(std::string("sweep j.toml -q -o res.h5 ") + flag);
    EXPECT_EQ(r.code, 2) << flag << "\n" << r.err;
    EXPECT_NE(r.err.find("res.h5.chunks"), std::string::npos) << r.err;
    EXPECT_EQ(slurp(path("res.h5.chunks/notes.txt")), "x") << flag;
    EXPECT_FALSE(fs::exists(path("res.h5"))) << flag;
  }
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(path("res.h5.chunks"))) left.push_back(e.path().filename().string());
  EXPECT_EQ(left, std::vector<std::string>{"notes.txt"}) << "nothing added to the user's directory either";
}

// OUT.chunks a symlink to the user's directory: --force leaves its target intact.
TEST_F(SafetyResume, ASymlinkedChunkDirectoryKeepsItsTarget) {
  write("j.toml", kSmall);
  fs::create_directories(path("mine"));
  write("mine/data.txt", "precious");
  fs::create_directory_symlink(path("mine"), path("res.h5.chunks"));
  const auto r = run("sweep j.toml -q -o res.h5 --force");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("symlink"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(path("mine/data.txt")), "precious");
  EXPECT_TRUE(fs::is_symlink(path("res.h5.chunks")));
}

// Pipewalker's own directory still works: made, marked, removed at the end.
TEST_F(SafetyResume, ItsOwnDirectoryIsMarkedAndRemoved) {
  write("long.toml", kLong);
  interrupted_run(path("long.toml"), path("r.h5"));
  EXPECT_TRUE(fs::exists(path("r.h5.chunks/.pipewalker-owned")));
  const auto r = run("sweep long.toml -q -j 2 -o r.h5 --resume");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::exists(path("r.h5.chunks")));
}

// Two writers of one output, started together: exactly one succeeds, the other exits 2 and
// replaces nothing; no partial file is left.
TEST_F(SafetyResume, OfTwoConcurrentWritersExactlyOneSucceeds) {
  write("traj.toml", kTraj);
  for (const char* k : {"1", "2"}) {
    const auto r = run(std::string("sweep traj.toml -q --shard ") + k + "/2 -o s" + k + ".h5");
    ASSERT_EQ(r.code, 0) << r.err;
  }
  struct Writer {
    const char* what;
    std::vector<std::string> args;
  };
  write("small.toml", kSmall);
  const std::vector<Writer> writers{
      {"merge", {"merge", "m.h5", "s1.h5", "s2.h5", "-q"}},
      {"simulate", {"simulate", "traj.toml", "--speed", "0.05", "-o", "m.h5"}},
      {"sweep", {"sweep", "small.toml", "-q", "-o", "m.h5"}},
  };
  for (const auto& w : writers) {
    for (int round = 0; round < (std::string(w.what) == "sweep" ? 1 : 2); ++round) {
      fs::remove(path("m.h5"));
      const pid_t a = start(w.args, "a"), b = start(w.args, "b");
      const int ca = wait_code(a), cb = wait_code(b);
      const std::string ea = slurp(path("a.err")), eb = slurp(path("b.err"));
      std::vector<int> codes{ca, cb};
      std::sort(codes.begin(), codes.end());
      EXPECT_EQ(codes, (std::vector<int>{0, 2})) << w.what << " round " << round << "\nA: " << ea << "\nB: " << eb;
      EXPECT_TRUE(fs::exists(path("m.h5"))) << w.what;
      EXPECT_EQ(part_files(), std::vector<std::string>{}) << w.what;
    }
  }
}

// Partial files of dead runs for the same output are removed by the next run; a live
// process's is not.
TEST_F(SafetyResume, LeftoverPartFilesOfDeadRunsAreRemoved) {
  write("j.toml", kSmall);
  const pid_t dead = fork();
  if (dead == 0) _exit(0);
  waitpid(dead, nullptr, 0);
  const pid_t alive = fork();
  if (alive == 0) {
    pause();
    _exit(0);
  }
  for (const std::string cmd : {"sweep j.toml -q -o out.h5", "simulate j.toml --speed 0.05 -o out.h5 --force"}) {
    write("out.h5.part-" + std::to_string(dead), std::string(1 << 16, 'x'));
    write("out.h5.part-" + std::to_string(alive), "being written");
    fs::remove(path("out.h5"));
    const auto r = run(cmd);
    EXPECT_EQ(r.code, 0) << cmd << "\n" << r.err;
    EXPECT_FALSE(fs::exists(path("out.h5.part-" + std::to_string(dead)))) << cmd;
    EXPECT_TRUE(fs::exists(path("out.h5.part-" + std::to_string(alive)))) << cmd;
  }
  kill(alive, SIGKILL);
  waitpid(alive, nullptr, 0);
}

// The fingerprint is the resolved job: a comment or another layout resumes and merges; a
// changed value does not; a default written out is the same job.
TEST_F(SafetyResume, CommentsDoNotBlockResumeOrMergeValuesDo) {
  write("long.toml", kLong);
  write("long-commented.toml", "# the same study, commented\n" + kLong + "\n# end\n");
  interrupted_run(path("long.toml"), path("r.h5"));
  const auto other = run("sweep long-commented.toml -q -j 2 -o r.h5 --resume --set solver.dv=0.002");
  EXPECT_EQ(other.code, 2) << other.err;
  EXPECT_NE(other.err.find("different job"), std::string::npos) << other.err;
  const auto r = run("sweep long-commented.toml -j 2 -o r.h5 --resume");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("reused from an earlier run"), std::string::npos) << r.err;

  write("a.toml", kSmall);
  write("b.toml", "[env]\nmu = 1.0  # the default, written out\n" + kSmall);
  ASSERT_EQ(run("sweep a.toml -q --shard 1/2 -o s1.h5").code, 0);
  ASSERT_EQ(run("sweep b.toml -q --shard 2/2 -o s2.h5").code, 0);
  const auto m = run("merge m.h5 s1.h5 s2.h5 -q");
  EXPECT_EQ(m.code, 0) << m.err;
  ASSERT_EQ(run("sweep a.toml -q --shard 2/2 -o s2x.h5 --set env.mu=0.9").code, 0);
  const auto mx = run("merge mx.h5 s1.h5 s2x.h5 -q");
  EXPECT_EQ(mx.code, 2) << mx.err;
  EXPECT_NE(mx.err.find("different job"), std::string::npos) << mx.err;
}

// Shards and interrupted runs of another pipewalker version are refused, naming both versions.
TEST_F(SafetyResume, AnotherVersionIsRefusedNamingBoth) {
  write("a.toml", kSmall);
  ASSERT_EQ(run("sweep a.toml -q --shard 1/2 -o s1.h5").code, 0);
  ASSERT_EQ(run("sweep a.toml -q --shard 2/2 -o s2.h5").code, 0);
  const int py = std::system(("/usr/bin/python3 -c \"import h5py; f = h5py.File('" + path("s2.h5") +
                              "', 'r+'); f.attrs['pipewalker_version'] = '0.0.1'\"")
                                 .c_str());
  ASSERT_EQ(py, 0);
  const auto m = run("merge m.h5 s1.h5 s2.h5 -q");
  EXPECT_EQ(m.code, 2) << m.err;
  EXPECT_NE(m.err.find("0.0.1"), std::string::npos) << m.err;
  EXPECT_NE(m.err.find("pipewalker " PIPEWALKER_VERSION), std::string::npos) << m.err;

  write("long.toml", kLong);
  interrupted_run(path("long.toml"), path("r.h5"));
  std::string text = slurp(path("r.h5.chunks/MANIFEST"));
  const auto at = text.find("pipewalker_version ");
  ASSERT_NE(at, std::string::npos) << text;
  text.replace(at, text.find('\n', at) - at, "pipewalker_version 0.0.1");
  write("r.h5.chunks/MANIFEST", text);
  const auto r = run("sweep long.toml -q -o r.h5 --resume");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("0.0.1"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("pipewalker " PIPEWALKER_VERSION), std::string::npos) << r.err;
}

// A damaged MANIFEST is named with its line (not "stoull"); a missing one is not "another job".
TEST_F(SafetyResume, DamagedOrMissingManifest) {
  write("long.toml", kLong);
  interrupted_run(path("long.toml"), path("r.h5"));
  const std::string good = slurp(path("r.h5.chunks/MANIFEST"));
  std::string bad = good;
  const auto at = bad.find("n_designs ");
  ASSERT_NE(at, std::string::npos);
  bad.replace(at, bad.find('\n', at) - at, "n_designs lots");
  write("r.h5.chunks/MANIFEST", bad);
  const auto r = run("sweep long.toml -q -o r.h5 --resume");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("MANIFEST:3"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("stoull"), std::string::npos) << r.err;
  fs::remove(path("r.h5.chunks/MANIFEST"));
  const auto m = run("sweep long.toml -q -o r.h5 --resume");
  EXPECT_EQ(m.code, 2) << m.err;
  EXPECT_EQ(m.err.find("different job"), std::string::npos) << m.err;
  EXPECT_NE(m.err.find("MANIFEST"), std::string::npos) << m.err;
  // --force starts over in the directory pipewalker made.
  const auto f = run("sweep long.toml -q -j 2 -o r.h5 --force");
  EXPECT_EQ(f.code, 0) << f.err;
  EXPECT_FALSE(fs::exists(path("r.h5.chunks")));
}

}  // namespace

// ---- merge: format versions and instruction sets of the shards ---------------------------------

namespace {

// 260 designs: two chunks, so shards 1/2 and 2/2 each hold one.
const std::string kTwoChunks = R"(
[sweep]
axes = [ { key = "robot.l2", from = 0.13, to = 0.25, step = 0.01 }, { key = "gait.s", from = 0.02, to = 0.40, step = 0.02 } ]
)";

// Runs Python (h5py) on the files in `dir`; its stdout, trimmed.
std::string h5py(const fs::path& dir, const std::string& code) {
  const std::string cmd = "cd '" + dir.string() + "' && /usr/bin/python3 -c \"import h5py, numpy as np\n" + code + "\"";
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return "(popen failed)";
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  if (pclose(p) != 0) return "(python failed: " + out + ")";
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  return out;
}

// A shard of another file format version is refused naming the file and both format versions,
// exit 2, nothing written; also when this version cannot read it as a shard at all.
TEST_F(SafetyResume, AShardOfAnotherFormatVersionIsRefusedNamingBoth) {
  write("a.toml", kSmall);
  ASSERT_EQ(run("sweep a.toml -q --shard 1/2 -o s1.h5").code, 0);
  ASSERT_EQ(run("sweep a.toml -q --shard 2/2 -o s2.h5").code, 0);
  const std::string mine = h5py(dir_, "print(int(h5py.File('s1.h5').attrs['format_version']))");
  ASSERT_EQ(mine.find_first_not_of("0123456789"), std::string::npos) << mine;
  const std::string other = std::to_string(std::stoi(mine) + 1);
  ASSERT_EQ(h5py(dir_, "h5py.File('s2.h5', 'r+').attrs['format_version'] = np.int32(" + other + ")"), "");
  auto m = run("merge m.h5 s1.h5 s2.h5 -q");
  EXPECT_EQ(m.code, 2) << m.err;
  EXPECT_NE(m.err.find("s2.h5' was written by pipewalker " PIPEWALKER_VERSION " (file format " + other + ")"),
            std::string::npos)
      << m.err;
  EXPECT_NE(m.err.find("this is pipewalker " PIPEWALKER_VERSION " (file format " + mine + ")"), std::string::npos) << m.err;
  EXPECT_EQ(m.err.find("s1.h5'"), std::string::npos) << "the good shard is not blamed\n" << m.err;
  EXPECT_FALSE(fs::exists(path("m.h5")));
  // Of a layout this version cannot read (here: no `design`): still the versions, not "damaged".
  ASSERT_EQ(h5py(dir_, "del h5py.File('s2.h5', 'r+')['design']"), "");
  m = run("merge m.h5 s1.h5 s2.h5 -q");
  EXPECT_EQ(m.code, 2) << m.err;
  EXPECT_NE(m.err.find("(file format " + other + ")"), std::string::npos) << m.err;
  EXPECT_FALSE(fs::exists(path("m.h5")));
}

// Shards of builds for different instruction sets merge (their results agree within 1e-12), and
// the merged file says so: its instruction_set lists the distinct values, and report shows it.
TEST_F(SafetyResume, ShardsOfBuildsForOtherInstructionSetsMergeAndSaySo) {
  write("b.toml", kTwoChunks);
  ASSERT_EQ(run("sweep b.toml -q --shard 1/2 -o s1.h5").code, 0);
  ASSERT_EQ(run("sweep b.toml -q --shard 2/2 -o s2.h5").code, 0);
  ASSERT_EQ(h5py(dir_, "print(len(h5py.File('s1.h5')['chunk']), len(h5py.File('s2.h5')['chunk']))"), "1 1");
  const std::string mine = h5py(dir_, "print(h5py.File('s1.h5').attrs['instruction_set'])");
  ASSERT_FALSE(mine.empty());
  // One build: the merged file names it alone, and report adds nothing to its table.
  ASSERT_EQ(run("merge same.h5 s1.h5 s2.h5 -q").code, 0);
  EXPECT_EQ(h5py(dir_, "print(h5py.File('same.h5').attrs['instruction_set'])"), mine);
  const auto plain = run("report same.h5");
  ASSERT_EQ(plain.code, 0) << plain.err;
  EXPECT_EQ(plain.out.find("instruction set"), std::string::npos) << plain.out;

  const std::string other = mine == "x86-64 avx2 fma" ? "x86-64 sse2" : "x86-64 avx2 fma";
  ASSERT_EQ(h5py(dir_, "h5py.File('s2.h5', 'r+').attrs['instruction_set'] = '" + other + "'"), "");
  const auto m = run("merge m.h5 s2.h5 s1.h5 -q");  // shards in any order: the list is in chunk order
  ASSERT_EQ(m.code, 0) << m.err;
  EXPECT_EQ(h5py(dir_, "print(h5py.File('m.h5').attrs['instruction_set'])"), mine + ", " + other);
  EXPECT_EQ(h5py(dir_, "a, b = h5py.File('m.h5')['V'][()], h5py.File('same.h5')['V'][()]\nprint((np.isnan(a) == np.isnan(b)).all() and (a[~np.isnan(a)] == b[~np.isnan(b)]).all())"),
            "True");
  const std::string said = "computed by builds for different instruction sets: " + mine + ", " + other;
  const auto r = run("report m.h5");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.substr(0, r.out.find('\n')).rfind(said, 0), 0u) << r.out.substr(0, 300);
  EXPECT_EQ(r.out.substr(r.out.find('\n') + 1), plain.out) << "the table itself is unchanged";
  const auto csv = run("report m.h5 --csv");
  ASSERT_EQ(csv.code, 0) << csv.err;
  EXPECT_EQ(csv.out, run("report same.h5 --csv").out) << "--csv stays the table alone";
  EXPECT_NE(csv.err.find(said), std::string::npos) << csv.err;
  // A shard that is itself of two builds (a resumed run): each value once.
  ASSERT_EQ(h5py(dir_, "h5py.File('s1.h5', 'r+').attrs['instruction_set'] = '" + other + ", " + mine + "'"), "");
  ASSERT_EQ(run("merge m2.h5 s1.h5 s2.h5 -q").code, 0);
  EXPECT_EQ(h5py(dir_, "print(h5py.File('m2.h5').attrs['instruction_set'])"), other + ", " + mine);
}

// The same for a run resumed by a build for another instruction set: the chunks the first build
// computed are reused, and the final file names both builds (first the reused chunks').
TEST_F(SafetyResume, AResumeByAnotherBuildNamesBothBuilds) {
  write("long.toml", kLong);
  interrupted_run(path("long.toml"), path("r.h5"));
  const std::string chunk = "r.h5.chunks/chunk-00000000.h5";
  ASSERT_TRUE(fs::exists(path(chunk)));
  const std::string mine = h5py(dir_, "print(h5py.File('" + chunk + "').attrs['instruction_set'])");
  const std::string other = mine == "x86-64 avx2 fma" ? "x86-64 sse2" : "x86-64 avx2 fma";
  ASSERT_EQ(h5py(dir_, "h5py.File('" + chunk + "', 'r+').attrs['instruction_set'] = '" + other + "'"), "");
  const auto r = run("sweep long.toml -q -j 2 -o r.h5 --resume");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(h5py(dir_, "print(h5py.File('r.h5').attrs['instruction_set'])"), other + ", " + mine);
}

}  // namespace
