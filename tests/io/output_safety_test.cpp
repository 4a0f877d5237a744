// io/output_safety and io/fingerprint: what pipewalker may write, replace and delete, and what a
// result was computed from. Unit tests on real files in a scratch directory.
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/error_of.hpp"
#include "core/parameters.hpp"
#include "io/fingerprint.hpp"
#include "io/job.hpp"
#include "io/output_safety.hpp"

namespace pw {
namespace {

namespace fs = std::filesystem;

class Safety : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("pw-safety-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(path(name)) << text;
    return path(name);
  }
  static std::string read(const std::string& p) {
    std::ifstream f(p);
    return std::string(std::istreambuf_iterator<char>(f), {});
  }
  fs::path dir_;
};

// The message of any std::exception `f` throws: an InputError, or remove_owned_directory's
// runtime_error (pw_test::error_of catches InputError only).
template <class F>
std::string any_error_of(F&& f) {
  return pw_test::error_of<std::exception>(f);
}

// ---- a run's part files -----------------------------------------------------------------------

// The names and numbers of a whole "all" run's part files, and the one way they are removed: a
// regular file of such a name, never a link, its target, or another file.
TEST_F(Safety, PartFilesByNameAndNumberAndRemovedOnlyAsThemselves) {
  EXPECT_EQ(run_part_file_name(7), "part-00000007.h5");
  EXPECT_EQ(run_part_file_number(run_part_file_name(7)), 7u);
  EXPECT_EQ(run_part_file_number("part-123456789.h5"), 123456789u);
  for (const char* not_one : {"part-0000001.h5", "part-0000000a.h5", "part-00000001.h5.tmp", "chunk-00000001.h5", ""})
    EXPECT_EQ(run_part_file_number(not_one), 0u) << not_one;
  EXPECT_TRUE(is_run_part_file_name("part-99999999999999999999999.h5"));
  EXPECT_EQ(run_part_file_number("part-99999999999999999999999.h5"), 0u);  // beyond 2^64: no number (no throw)
  const std::string target = write("target.h5", "kept");
  write("part-00000001.h5", "ours");
  write("part-1.h5", "not a part file's name");
  fs::create_symlink(target, path("part-00000002.h5"));
  fs::create_directory(path("part-00000003.h5"));
  for (const char* name : {"part-00000001.h5", "part-1.h5", "part-00000002.h5", "part-00000003.h5", "missing.h5"})
    remove_run_part_file(dir_.string(), name);
  EXPECT_FALSE(fs::exists(path("part-00000001.h5")));
  EXPECT_TRUE(fs::exists(path("part-1.h5")));
  EXPECT_TRUE(fs::is_symlink(path("part-00000002.h5")));
  EXPECT_EQ(read(target), "kept");
  EXPECT_TRUE(fs::is_directory(path("part-00000003.h5")));
}

// ---- output paths -----------------------------------------------------------------------------

TEST_F(Safety, OutputPathRefusals) {
  const std::string job = write("job.toml", "robot.l2 = 0.2\n");
  EXPECT_NE(any_error_of([&] { check_output_path("", {{"job file", job}}); }).find("empty"), std::string::npos);
  EXPECT_NE(any_error_of([&] { check_output_path(path("sub/"), {{"job file", job}}); }).find("ends in '/'"), std::string::npos);
  EXPECT_NE(any_error_of([&] { check_output_path(dir_.string(), {{"job file", job}}); }).find("is a directory"), std::string::npos);
  // The job itself, by another spelling, through a symlink and through a hard link.
  EXPECT_NE(any_error_of([&] { check_output_path(job, {{"job file", job}}); }).find("is the job file"), std::string::npos);
  EXPECT_NE(any_error_of([&] { check_output_path((dir_ / "." / "job.toml").string(), {{"job file", job}}); }).find("is the job file"),
            std::string::npos);
  fs::create_symlink(job, path("link.toml"));
  fs::create_hard_link(job, path("hard.toml"));
  EXPECT_NE(any_error_of([&] { check_output_path(path("link.toml"), {{"job file", job}}); }).find("is the job file"), std::string::npos);
  EXPECT_NE(any_error_of([&] { check_output_path(path("hard.toml"), {{"shard", ""}, {"job file", job}}); }).find("is the job file"), std::string::npos);
  // Under a regular file: the OS's reason.
  EXPECT_NE(any_error_of([&] { check_output_path(path("job.toml/out.h5"), {}); }).find("Not a directory"), std::string::npos);
  // Allowed: a new file, a file in directories still to be made, an existing non-input file.
  EXPECT_EQ(any_error_of([&] { check_output_path(path("out.h5"), {{"job file", job}}); }), "");
  EXPECT_EQ(any_error_of([&] { check_output_path(path("a/b/out.h5"), {{"job file", job}}); }), "");
  EXPECT_EQ(any_error_of([&] { check_output_path(write("old.h5", "x"), {{"job file", job}}); }), "");
  EXPECT_EQ(read(job), "robot.l2 = 0.2\n");
}

// A read-only file system refuses even root: the reason is the OS's.
TEST_F(Safety, ReadOnlyDirectoryRefusedWithTheReason) {
  const std::string ro = path("ro");
  fs::create_directories(ro);
  if (::mount("tmpfs", ro.c_str(), "tmpfs", MS_RDONLY, "size=64k") != 0) {
    if (const char* ci = std::getenv("CI"); ci && std::string(ci) == "true") FAIL() << "cannot mount a tmpfs under CI";
    GTEST_SKIP() << "cannot mount a read-only tmpfs here (not root?)";
  }
  const std::string e1 = any_error_of([&] { check_output_path(ro + "/out.h5", {}); });
  const std::string e2 = any_error_of([&] { check_output_path(ro + "/new/dir/out.h5", {}); });
  ::umount(ro.c_str());
  EXPECT_NE(e1.find("Read-only file system"), std::string::npos) << e1;
  EXPECT_NE(e1.find(ro), std::string::npos) << e1;
  EXPECT_NE(e2.find("Read-only file system"), std::string::npos) << e2;
}

// ---- the final commit ---------------------------------------------------------------------------

TEST_F(Safety, CommitDoesNotReplaceAFileThatAppeared) {
  const std::string out = path("out.h5");
  const std::string tmp = write("out.h5.part-1", "mine");
  write("out.h5", "theirs");  // another writer finished first
  EXPECT_THROW(commit_file(tmp, out, false), OutputExistsError);
  EXPECT_EQ(read(out), "theirs");
  EXPECT_EQ(read(tmp), "mine");  // left for the caller to remove
  commit_file(tmp, out, true);   // --force
  EXPECT_EQ(read(out), "mine");
  EXPECT_FALSE(fs::exists(tmp));
  const std::string tmp2 = write("new.h5.part-1", "new");
  commit_file(tmp2, path("new.h5"), false);
  EXPECT_EQ(read(path("new.h5")), "new");
  EXPECT_FALSE(fs::exists(tmp2));
}

// ---- directories pipewalker owns ----------------------------------------------------------------

TEST_F(Safety, DirectoriesWithoutTheMarkerAreNeverEmptied) {
  const std::string mine = path("res.h5.chunks");
  create_owned_directory(mine);
  EXPECT_TRUE(is_owned_directory(mine));
  write("res.h5.chunks/chunk-00000000.h5", "x");
  write("res.h5.chunks/LOCK", "");
  empty_owned_directory(mine, {"LOCK"});
  EXPECT_TRUE(fs::exists(path("res.h5.chunks/LOCK")));
  EXPECT_FALSE(fs::exists(path("res.h5.chunks/chunk-00000000.h5")));
  EXPECT_TRUE(is_owned_directory(mine));
  remove_owned_directory(mine);
  EXPECT_FALSE(fs::exists(mine));

  // The user's directory: refused, named, untouched.
  const std::string theirs = path("other.h5.chunks");
  fs::create_directories(theirs);
  write("other.h5.chunks/notes.txt", "x");
  const std::string e = any_error_of([&] { empty_owned_directory(theirs); });
  EXPECT_NE(e.find(theirs), std::string::npos) << e;
  EXPECT_NE(e.find("not made by pipewalker"), std::string::npos) << e;
  EXPECT_NE(any_error_of([&] { remove_owned_directory(theirs); }), "");
  EXPECT_EQ(read(path("other.h5.chunks/notes.txt")), "x");

  // A symlink to the user's directory: its target is left intact.
  fs::create_directory_symlink(theirs, path("link.h5.chunks"));
  const std::string el = any_error_of([&] { remove_owned_directory(path("link.h5.chunks")); });
  EXPECT_NE(el.find("symlink"), std::string::npos) << el;
  EXPECT_NE(any_error_of([&] { empty_owned_directory(path("link.h5.chunks")); }), "");
  EXPECT_EQ(read(path("other.h5.chunks/notes.txt")), "x");
  EXPECT_TRUE(fs::is_symlink(path("link.h5.chunks")));
  // An existing path is not taken over.
  EXPECT_NE(any_error_of([&] { create_owned_directory(theirs); }), "");
}

// Issue 22, item 2: a marker copied into the user's directory does not make it pipewalker's; a
// symlink to a directory pipewalker made is refused (its target untouched); files a user adds to
// a real chunk directory are left in place (and so is the directory, named).
TEST_F(Safety, OnlyTheDirectoryAMarkerNamesAndOnlyPipewalkersFilesInIt) {
  const std::string mine = path("res.h5.chunks");
  create_owned_directory(mine);
  const std::string foreign = path("fo.h5.chunks");
  fs::create_directories(foreign);
  write("fo.h5.chunks/data.txt", "precious");
  fs::copy_file(mine + "/" + std::string(kOwnedMarker), foreign + "/" + std::string(kOwnedMarker));
  EXPECT_FALSE(is_owned_directory(foreign));
  const std::string e = any_error_of([&] { empty_owned_directory(foreign); });
  EXPECT_NE(e.find("does not name this directory"), std::string::npos) << e;
  EXPECT_NE(any_error_of([&] { remove_owned_directory(foreign); }), "");
  EXPECT_EQ(read(path("fo.h5.chunks/data.txt")), "precious");
  // a symlinked marker: no better
  const std::string linked = path("fl.h5.chunks");
  fs::create_directories(linked);
  fs::create_symlink(mine + "/" + std::string(kOwnedMarker), linked + "/" + std::string(kOwnedMarker));
  EXPECT_FALSE(is_owned_directory(linked));
  // a symlink to pipewalker's own directory: refused, the target's files kept
  write("res.h5.chunks/chunk-00000000.h5", "x");
  fs::create_directory_symlink(mine, path("sl.h5.chunks"));
  EXPECT_FALSE(is_owned_directory(path("sl.h5.chunks")));
  EXPECT_NE(any_error_of([&] { empty_owned_directory(path("sl.h5.chunks")); }).find("symlink"), std::string::npos);
  EXPECT_NE(any_error_of([&] { remove_owned_directory(path("sl.h5.chunks")); }), "");
  EXPECT_TRUE(fs::exists(path("res.h5.chunks/chunk-00000000.h5")));
  // the user's file in a real chunk directory: left, named; pipewalker's files removed
  write("res.h5.chunks/notes.txt", "mine");
  write("res.h5.chunks/chunk-00000001.h5.tmp", "x");
  write("res.h5.chunks/MANIFEST", "x");
  fs::create_directories(path("res.h5.chunks/chunk-00000002.h5"));  // not a regular file: not pipewalker's
  const std::vector<std::string> left = empty_owned_directory(mine);
  EXPECT_EQ(left, (std::vector<std::string>{"chunk-00000002.h5", "notes.txt"}));
  EXPECT_FALSE(fs::exists(path("res.h5.chunks/chunk-00000000.h5")));
  EXPECT_FALSE(fs::exists(path("res.h5.chunks/MANIFEST")));
  const std::string r = any_error_of([&] { remove_owned_directory(mine); });
  EXPECT_NE(r.find("notes.txt"), std::string::npos) << r;
  EXPECT_EQ(read(path("res.h5.chunks/notes.txt")), "mine");
  EXPECT_TRUE(is_owned_directory(mine));  // the marker stays with the files left
}

// ---- partial files --------------------------------------------------------------------------------

TEST_F(Safety, StalePartFilesOfDeadProcessesOnly) {
  const std::string out = path("out.h5");
  const pid_t dead = fork();
  if (dead == 0) _exit(0);
  ::waitpid(dead, nullptr, 0);  // gone: its pid names no process (until reused, which is rare)
  const pid_t alive = fork();
  if (alive == 0) {
    ::pause();
    _exit(0);
  }
  write("out.h5.part-" + std::to_string(dead), "dead");
  write("out.h5.part-" + std::to_string(alive), "alive");
  write("out.h5.part-" + std::to_string(::getpid()), "me");
  write("other.h5.part-" + std::to_string(dead), "another output");
  write("out.h5.part-x1", "not a pid");
  const auto removed = remove_stale_part_files(out);
  ::kill(alive, SIGKILL);
  ::waitpid(alive, nullptr, 0);
  ASSERT_EQ(removed.size(), 1u);
  EXPECT_EQ(removed[0], path("out.h5.part-" + std::to_string(dead)));
  EXPECT_FALSE(fs::exists(removed[0]));
  EXPECT_TRUE(fs::exists(path("out.h5.part-" + std::to_string(alive))));
  EXPECT_TRUE(fs::exists(path("out.h5.part-" + std::to_string(::getpid()))));
  EXPECT_TRUE(fs::exists(path("other.h5.part-" + std::to_string(dead))));
  EXPECT_TRUE(fs::exists(path("out.h5.part-x1")));
}

// On a shared file system (a cluster) a part file names its host: the cleanup removes only part
// files of this host whose PID is gone, never another host's (its PID means nothing here, and
// that run may be writing); part files of older versions (no host) are cleaned up as before.
TEST_F(Safety, PartFilesNameTheirHostAndOnlyThisHostsDeadOnesAreRemoved) {
  const std::string out = path("out.h5");
  char buf[256] = {};
  ASSERT_EQ(::gethostname(buf, sizeof buf - 1), 0);
  const std::string host = this_host();
  if (std::string(buf).find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789.-_") ==
      std::string::npos) {
    EXPECT_EQ(host, buf);
  }
  EXPECT_EQ(part_file_path(out), out + ".part-" + host + "-" + std::to_string(::getpid()));
  const pid_t dead = fork();
  if (dead == 0) _exit(0);
  ::waitpid(dead, nullptr, 0);
  const pid_t alive = fork();
  if (alive == 0) {
    ::pause();
    _exit(0);
  }
  const std::string d = std::to_string(dead), a = std::to_string(alive);
  const std::string other = host == "node-b.cluster" ? "node-a.cluster" : "node-b.cluster";
  const std::vector<std::string> kept = {
      "out.h5.part-" + host + "-" + a,             // this host, alive
      "out.h5.part-" + host + "-" + std::to_string(::getpid()),  // this process
      "out.h5.part-" + other + "-" + d,            // another host: its PID cannot be asked here
      "out.h5.part-" + other + "-" + a,
      "out.h5.part-" + host + "x-" + d,            // a host whose name only starts like this one's
      "out.h5.part-x" + host + "-" + d,
      "out.h5.part--" + d,                         // no host named
      "out.h5.part-" + host + "-",                 // no PID
      "out.h5.part-" + host + "-" + d + "x",
      "out.h5.part-" + a,                          // old format (no host), alive
  };
  const std::vector<std::string> gone = {"out.h5.part-" + host + "-" + d, "out.h5.part-" + d /* old format, dead */};
  for (const auto& n : kept) write(n, "kept");
  for (const auto& n : gone) write(n, "gone");
  auto removed = remove_stale_part_files(out);
  ::kill(alive, SIGKILL);
  ::waitpid(alive, nullptr, 0);
  std::sort(removed.begin(), removed.end());
  std::vector<std::string> want;
  for (const auto& n : gone) want.push_back(path(n));
  std::sort(want.begin(), want.end());
  EXPECT_EQ(removed, want);
  for (const auto& n : gone) EXPECT_FALSE(fs::exists(path(n))) << n;
  for (const auto& n : kept) EXPECT_TRUE(fs::exists(path(n))) << n;
}

// ---- the fingerprint -----------------------------------------------------------------------------

const char* kJob = R"(# a study
[robot]
l2 = 0.2
[sweep]
axes = [ { key = "gait.s", values = [0.2, 0.3] } ]
)";

TEST(Fingerprint, TheResolvedJobNotItsText) {
  const Job a = parse_job(kJob, "a.toml");
  // Comments, layout, key order and the path do not count.
  const Job b = parse_job("sweep.axes = [{key=\"gait.s\",values=[0.2,0.30]}] # moved\nrobot.l2=0.20\n", "b.toml");
  EXPECT_EQ(resolved_fingerprint(a).hash, resolved_fingerprint(b).hash) << resolved_fingerprint(a).text << "\n"
                                                                          << resolved_fingerprint(b).text;
  EXPECT_EQ(resolved_fingerprint(a).text, resolved_fingerprint(b).text);
  EXPECT_EQ(job_fingerprint(a), resolved_fingerprint(a).hash);
  // A value given in the file or by --set is the same job; a default written out is too.
  const Job c = parse_job("[sweep]\naxes = [ { key = \"gait.s\", values = [0.2, 0.3] } ]\n", "c.toml", {"robot.l2=0.2"});
  EXPECT_EQ(resolved_fingerprint(a).hash, resolved_fingerprint(c).hash);
  const Job d = parse_job(std::string(kJob) + "[env]\nmu = 1.0\n", "d.toml");
  EXPECT_EQ(resolved_fingerprint(a).hash, resolved_fingerprint(d).hash);
  // Any value that changes a result does.
  for (const char* set : {"robot.l2=0.21", "solver.dv=0.002", "solver.mode=\"scan\"", "solver.kappa=\"minmax\"",
                          "gait.x2[3]=0.09", "gait.lift=\"max\"", "output.trajectories=\"all\"", "output.best=3",
                          "sweep.axes=[{key=\"gait.s\",values=[0.2,0.31]}]", "robot.a2=0.1"}) {
    const Job e = parse_job(kJob, "a.toml", {set});
    EXPECT_NE(resolved_fingerprint(a).hash, resolved_fingerprint(e).hash) << set;
  }
  // So do the format and pipewalker versions.
  EXPECT_NE(resolved_fingerprint(a).hash, resolved_fingerprint(a, kFileFormatVersion + 1).hash);
  EXPECT_NE(resolved_fingerprint(a).hash, resolved_fingerprint(a, kFileFormatVersion, "0.0.1").hash);
}

TEST(Fingerprint, CanonicalTextNamesEverySetting) {
  const JobFingerprint f = resolved_fingerprint(parse_job(kJob, "a.toml"));
  // Every numeric parameter with a value (whole arrays as arrays; a2, b2, I2 follow l2 unless set).
  for (const auto& p : parameter_table()) {
    const std::string key(p.key);
    if (key.find('[') != std::string::npos || key == "robot.a2" || key == "robot.b2" || key == "mass.I2") continue;
    EXPECT_NE(f.text.find("\n" + key + " = "), std::string::npos) << key;
  }
  for (const char* k : {"format_version = ", "pipewalker_version = \"" PIPEWALKER_VERSION "\"", "solver.kappa = ",
                        "solver.mode = ", "sweep.axes = [ { key = \"gait.s\", values = [0.2, 0.3] } ]",
                        "output.trajectories = ", "robot.l2 = 0.2\n", "gait.x2 = [0.08, 0.08, 0.08, 0.08]",
                        "gait.lift = \"min\""})
    EXPECT_NE(f.text.find(k), std::string::npos) << k << "\n" << f.text;
  EXPECT_EQ(f.text.find("robot.a2"), std::string::npos) << f.text;  // unset: follows l2
  EXPECT_EQ(f.hash, fingerprint_hash(f.text));
  EXPECT_EQ(fingerprint_hash(""), 0xcbf29ce484222325ULL);  // FNV-1a 64 offset basis
}

TEST(Fingerprint, AnotherVersionIsRefusedNamingBoth) {
  EXPECT_NO_THROW(require_same_version("s.h5", PIPEWALKER_VERSION, kFileFormatVersion, "merge"));
  const std::string e = any_error_of([] { require_same_version("s.h5", "0.0.1", kFileFormatVersion, "merge"); });
  EXPECT_NE(e.find("'s.h5'"), std::string::npos) << e;
  EXPECT_NE(e.find("pipewalker 0.0.1"), std::string::npos) << e;
  EXPECT_NE(e.find("pipewalker " PIPEWALKER_VERSION), std::string::npos) << e;
  EXPECT_NE(e.find("merge"), std::string::npos) << e;
  EXPECT_NE(any_error_of([] { require_same_version("s.h5", PIPEWALKER_VERSION, kFileFormatVersion - 1, "resume"); }), "");
}

// ---- job-file messages (issue 10 item 11) ----------------------------------------------------------

TEST(JobMessages, DuplicateAxisValueNamesFileAndLine) {
  const std::string e = any_error_of([] {
    parse_job("[sweep]\naxes = [\n  { key = \"robot.l2\", values = [0.13, 0.15, 0.13] },\n]\n", "dup.toml");
  });
  EXPECT_NE(e.find("dup.toml:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("0.13 appears twice"), std::string::npos) << e;
}

// No key a job knows is ever "did you mean" itself, wherever it is misused.
TEST(JobMessages, NeverSuggestsTheKeyTyped) {
  for (const char* key : {"solver.mode", "solver.kappa", "output.best", "optimize.method", "title"}) {
    for (const std::string& text :
         {"[sweep]\naxes = [ { key = \"" + std::string(key) + "\", values = [1] } ]\n",
          "[optimize]\nvariables = [ { key = \"" + std::string(key) + "\", lower = 0, upper = 1 } ]\n"}) {
      const std::string e = any_error_of([&] { parse_job(text, "j.toml"); });
      EXPECT_NE(e, "") << text;
      EXPECT_EQ(e.find("did you mean '" + std::string(key) + "'"), std::string::npos) << e;
      EXPECT_NE(e.find("not a numeric parameter"), std::string::npos) << e;
    }
  }
  // A typo still gets its suggestion.
  const std::string e = any_error_of([] { parse_job("[sweep]\naxes = [ { key = \"robot.l22\", values = [1] } ]\n", "j"); });
  EXPECT_NE(e.find("did you mean 'robot.l2'"), std::string::npos) << e;
}

TEST(JobMessages, SetOfASweptKeyIsRefused) {
  const Job ok = parse_job(kJob, "a.toml", {"robot.l2=0.21"});
  EXPECT_NO_THROW(refuse_overrides_of_axes(ok));
  for (const char* set : {"gait.s=0.25", " gait.s = 0.25"}) {
    const Job j = parse_job(kJob, "a.toml", {set});
    const std::string e = any_error_of([&] { refuse_overrides_of_axes(j); });
    EXPECT_NE(e.find("--set gait.s"), std::string::npos) << e;
    EXPECT_NE(e.find("[sweep] axis"), std::string::npos) << e;
  }
  const Job arr = parse_job("[sweep]\naxes = [ { key = \"gait.x2[1]\", values = [0.05, 0.1] } ]\n", "b.toml",
                            {"gait.x2=0.07"});
  EXPECT_NE(any_error_of([&] { refuse_overrides_of_axes(arr); }), "");
}

}  // namespace
}  // namespace pw
