// `pipewalker` end to end on issue 22, "nothing lost, nothing unverified, at any size": each
// reproduction of the red team (gn.toml: a 41 x 31 grid over gait.s x gait.x2; g.toml the same
// with every trajectory) and variations of it. Faults land where the test says (the test hook,
// sweep/test_hook.hpp), damage where the test puts it (tests/support/h5_damage.hpp).
#include <signal.h>
#include <sys/mount.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "io/hdf5.hpp"
#include "tests/support/cli_support.hpp"
#include "tests/support/h5_damage.hpp"
#include "tests/support/h5_dump.hpp"

namespace {

namespace fs = std::filesystem;
using pw_test::hook;
using pw_test::slurp;

#define EXPECT_HAS(text, part) EXPECT_NE(std::string(text).find(part), std::string::npos) << (text)

const std::string kDesign = "[gait]\ntau_ratio = 0.05\n[solver]\nsamples = 20\n";
const std::string kGrid = R"(
[sweep]
axes = [ { key = "gait.s", from = 0.02, to = 0.42, step = 0.01 }, { key = "gait.x2", from = -0.15, to = 0.15, step = 0.01 } ]
)";
const std::string kGn = kDesign + kGrid;                                               // 41 x 31
const std::string kG = kDesign + kGrid + "[output]\ntrajectories = \"all\"\n";        // every step
const std::string kStudy = kDesign + R"([sensitivity]
method = "sobol"
n = 512
seed = 3
bootstrap = 10
parameters = [ { key = "gait.s", lower = 0.06, upper = 0.48 }, { key = "gait.x2", lower = -0.21, upper = 0.21 } ]
)";
const std::string kUncertainty = kDesign + R"([uncertainty]
n = 2048
seed = 9
thresholds = [0.05, 0.079]
parameters = [
  { key = "robot.l2", distribution = "triangular", lower = 0.13, mode = 0.2, upper = 0.26 },
  { key = "gait.x2", distribution = "normal", mean = 0.08, sd = 0.02, lower = -0.05, upper = 0.2 },
]
)";
const std::string kOptimize = R"(
[optimize]
method = "neldermead"
variables = [ { key = "gait.s", lower = 0.02, upper = 0.45 }, { key = "gait.x2", lower = -0.2, upper = 0.2 } ]
best = 2
max_evaluations = 60
)";

class FaultsCli : public pw_test::ScratchTest {
 protected:
  FaultsCli() : ScratchTest("pw-faults-cli-", true) {}
  pw_test::CliResult run(const std::vector<std::string>& args, const std::vector<std::string>& env = {}) const {
    return pw_test::run_argv(dir_, args, dir_, env);
  }
  // A finished sweep of `text` (job NAME.toml) into OUT.
  std::string sweep(const std::string& name, const std::string& text, const std::string& out,
                    std::vector<std::string> extra = {}) const {
    const std::string job = write(name + ".toml", text);
    std::vector<std::string> args{"sweep", job, "-o", path(out), "-q", "-j", "2"};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = run(args);
    EXPECT_EQ(r.code, 0) << r.err;
    return job;
  }
  std::string read(const std::string& name) const { return slurp(dir_ / name); }
};

// ---- data loss -----------------------------------------------------------------------------

// Item 1: [sweep] points = "d.csv"; sweep pj.toml -o d.csv --force must not replace the CSV.
TEST_F(FaultsCli, OutputIsNeverThePointsCsv) {
  write("d.csv", "gait.s,gait.x2\n0.1,0.05\n0.2,0.1\n");
  const std::string job = write("pj.toml", "[sweep]\npoints = \"d.csv\"\n");
  for (const std::string& out : {std::string("d.csv"), std::string("./d.csv"), path("d.csv")}) {
    const auto r = run({"sweep", job, "-o", out, "--force", "-q"});
    EXPECT_EQ(r.code, 2) << out << "\n" << r.err;
    EXPECT_HAS(r.err, "points file");
    EXPECT_EQ(read("d.csv"), "gait.s,gait.x2\n0.1,0.05\n0.2,0.1\n");
  }
  fs::create_hard_link(path("d.csv"), path("hard.csv"));
  EXPECT_EQ(run({"sweep", job, "-o", "hard.csv", "--force", "-q"}).code, 2);
  EXPECT_EQ(read("d.csv"), "gait.s,gait.x2\n0.1,0.05\n0.2,0.1\n");
  EXPECT_FALSE(fs::exists(path("d.csv.chunks")));
}

// Item 2: a marker copied (or symlinked) into a foreign directory does not make it deletable; a
// symlinked chunk directory is refused and its target kept; files a user adds to a real chunk
// directory stay.
TEST_F(FaultsCli, ForeignFilesInAChunkDirectoryAreNeverDeleted) {
  const std::string job = write("gn.toml", kGn);
  // OTHER.h5.chunks: a real chunk directory (a run stopped after its first chunk)
  auto stopped = run({"sweep", job, "-o", "other.h5", "-q", "-j", "1"}, hook("stop-after-chunk=1"));
  ASSERT_EQ(stopped.code, 130) << stopped.err;
  const std::string marker = path("other.h5.chunks/.pipewalker-owned");
  ASSERT_TRUE(fs::exists(marker));
  for (const bool link : {false, true}) {
    const std::string dir = link ? "fl.h5.chunks" : "fo.h5.chunks", out = link ? "fl.h5" : "fo.h5";
    fs::create_directories(path(dir));
    write(dir + "/data.txt", "precious");
    if (link)
      fs::create_symlink(marker, path(dir + "/.pipewalker-owned"));
    else
      fs::copy_file(marker, path(dir + "/.pipewalker-owned"));
    for (const char* mode : {"--force", "--resume"}) {
      const auto r = run({"sweep", job, "-o", out, mode, "-q"});
      EXPECT_EQ(r.code, 2) << dir << " " << mode << "\n" << r.err;
      EXPECT_HAS(r.err, "not made by pipewalker");
      EXPECT_EQ(read(dir + "/data.txt"), "precious");
      EXPECT_FALSE(fs::exists(path(out)));
    }
  }
  // a symlink to pipewalker's own directory of another run: refused, the target kept whole
  fs::create_directory_symlink(path("other.h5.chunks"), path("sl.h5.chunks"));
  const auto before = pw_test::chunk_files_in(path("other.h5"));
  for (const char* mode : {"--force", "--resume"}) {
    const auto r = run({"sweep", job, "-o", "sl.h5", mode, "-q"});
    EXPECT_EQ(r.code, 2) << mode << "\n" << r.err;
    EXPECT_HAS(r.err, "symlink");
  }
  EXPECT_EQ(pw_test::chunk_files_in(path("other.h5")), before);
  EXPECT_TRUE(fs::exists(marker));
  // the user's file in the real directory: the run finishes, the file and the directory stay
  write("other.h5.chunks/notes.txt", "mine");
  const auto done = run({"sweep", job, "-o", "other.h5", "--resume", "-q"});
  ASSERT_EQ(done.code, 0) << done.err;
  EXPECT_HAS(done.err, "notes.txt");
  EXPECT_EQ(read("other.h5.chunks/notes.txt"), "mine");
  EXPECT_EQ(pw_test::chunk_files_in(path("other.h5")), 0);  // pipewalker's own files are gone
  // --force over it: the user's file still stays
  const auto again = run({"sweep", job, "-o", "other.h5", "--force", "-q"}, hook("stop-after-chunk=1"));
  EXPECT_EQ(again.code, 130) << again.err;
  EXPECT_EQ(read("other.h5.chunks/notes.txt"), "mine");
}

// Item 10: a symlink output (dangling or not) is refused before anything is computed.
TEST_F(FaultsCli, SymlinkOutputsAreDecidedBeforeComputing) {
  const std::string job = write("gn.toml", kGn);
  fs::create_symlink("tgt.h5", path("dl.h5"));
  write("real.h5", "not a sweep");
  fs::create_symlink("real.h5", path("rl.h5"));
  for (const std::string out : {"dl.h5", "rl.h5"})
    for (const bool force : {false, true}) {
      std::vector<std::string> a{"sweep", job, "-o", out, "-q"};
      if (force) a.push_back("--force");
      const auto r = run(a, hook("kill-after-chunk=1"));  // had it computed anything, it would die
      EXPECT_EQ(r.code, 2) << out << "\n" << r.err;
      EXPECT_HAS(r.err, "symlink");
      EXPECT_TRUE(fs::is_symlink(path(out)));
      EXPECT_FALSE(fs::exists(path(out + ".chunks")));
    }
  EXPECT_FALSE(fs::exists(path("tgt.h5")));
  EXPECT_EQ(read("real.h5"), "not a sweep");
}

// Item 11: a newline (or backslash) in the job's path: the MANIFEST still reads back on resume and
// the finished chunks are reused.
TEST_F(FaultsCli, AJobPathWithANewlineResumes) {
  const std::string job = write("odd\nname\\x.toml", kGn);
  const auto stopped = run({"sweep", job, "-o", "o.h5", "-q", "-j", "1"}, hook("stop-after-chunk=2"));
  ASSERT_EQ(stopped.code, 130) << stopped.err;
  ASSERT_GE(pw_test::chunk_files_in(path("o.h5")), 2);
  const auto r = run({"sweep", job, "-o", "o.h5", "--resume"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_HAS(r.err, "reused from an earlier run");
}

// ---- unverified data -----------------------------------------------------------------------

// Item 3: report, report --csv and optimize --from refuse a file damaged in any dataset of
// /trajectories, in /sensitivity, or in a coordinate.
TEST_F(FaultsCli, ReadersRefuseDamageAnywhereInTheFile) {
  sweep("g", kG, "g.h5");
  const std::string opt = write("opt.toml", kG + kOptimize);
  const std::vector<std::string> where{"trajectories/q",      "trajectories/torque",        "trajectories/supporting",
                                       "trajectories/t",      "trajectories/design_values", "trajectories/speed",
                                       "trajectories/design", "trajectories/grid_index",    "gait.x2"};
  for (const auto& ds : where) {
    SCOPED_TRACE(ds);
    fs::copy_file(path("g.h5"), path("d.h5"), fs::copy_options::overwrite_existing);
    ASSERT_TRUE(pw_test::flip_chunk_bytes(path("d.h5"), ds, 0)) << ds;
    for (const std::vector<std::string>& a : std::vector<std::vector<std::string>>{
             {"report", "d.h5"}, {"report", "d.h5", "--csv"}, {"optimize", opt, "--from", "d.h5", "-o", "opt.h5", "--force"}}) {
      const auto r = run(a);
      EXPECT_EQ(r.code, 2) << a[0] << " " << r.err;
      EXPECT_HAS(r.err, "damaged");
      EXPECT_HAS(r.err, ds);
    }
    EXPECT_FALSE(fs::exists(path("opt.h5")));
  }
  // /sensitivity of a study
  const std::string study = write("study.toml", kStudy);
  ASSERT_EQ(run({"sensitivity", study, "-o", "s.h5", "-q"}).code, 0);
  ASSERT_TRUE(pw_test::flip_chunk_bytes(path("s.h5"), "sensitivity/ST", 0));
  const auto r = run({"report", "s.h5"});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_HAS(r.err, "sensitivity/ST");
}

// Item 3: merge refuses shards whose small trajectory datasets (or any other) fail their checksum.
TEST_F(FaultsCli, MergeRefusesShardsDamagedAnywhere) {
  const std::string job = write("g.toml", kG);
  for (const char* k : {"1/2", "2/2"}) ASSERT_EQ(run({"sweep", job, "--shard", k, "-o", std::string("s") + k[0] + ".h5", "-q"}).code, 0);
  for (const std::string ds : {"trajectories/parameter", "trajectories/sample", "trajectories/joint", "trajectories/derived",
                               "trajectories/design", "trajectories/speed", "trajectories/design_values",
                               "trajectories/derived_values", "trajectories/q", "chunk_compute_seconds", "chunk"}) {
    SCOPED_TRACE(ds);
    fs::copy_file(path("s2.h5"), path("d2.h5"), fs::copy_options::overwrite_existing);
    ASSERT_TRUE(pw_test::flip_chunk_bytes(path("d2.h5"), ds, 0)) << ds;
    const auto r = run({"merge", "m.h5", "s1.h5", "d2.h5", "-q"});
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_HAS(r.err, "d2.h5");
    EXPECT_FALSE(fs::exists(path("m.h5")));
  }
  ASSERT_EQ(run({"merge", "m.h5", "s1.h5", "s2.h5", "-q"}).code, 0);
}

// Item 4: --resume takes a finished output as done only after verifying it (sweep, shard,
// sensitivity).
TEST_F(FaultsCli, ResumeVerifiesAFinishedOutput) {
  const std::string job = sweep("g", kG, "g.h5");
  ASSERT_EQ(run({"sweep", job, "--shard", "1/2", "-o", "s1.h5", "-q"}).code, 0);
  const std::string study = write("study.toml", kStudy);
  ASSERT_EQ(run({"sensitivity", study, "-o", "st.h5", "-q"}).code, 0);
  struct Case {
    std::vector<std::string> args;
    std::string file, dataset;
  };
  const std::vector<Case> cases{{{"sweep", job, "-o", "g.h5", "--resume", "-q"}, "g.h5", "trajectories/q"},
                                {{"sweep", job, "-o", "g.h5", "--resume", "-q"}, "g.h5", "V"},
                                {{"sweep", job, "--shard", "1/2", "-o", "s1.h5", "--resume", "-q"}, "s1.h5", "trajectories/q"},
                                {{"sweep", job, "--shard", "1/2", "-o", "s1.h5", "--resume", "-q"}, "s1.h5", "chunk"},
                                {{"sensitivity", study, "-o", "st.h5", "--resume", "-q"}, "st.h5", "sensitivity/S1"}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.file + " " + c.dataset);
    EXPECT_EQ(run(c.args).code, 0);  // whole: done
    fs::copy_file(path(c.file), path("keep.h5"), fs::copy_options::overwrite_existing);
    ASSERT_TRUE(pw_test::flip_chunk_bytes(path(c.file), c.dataset, 0));
    const auto r = run(c.args);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_HAS(r.err, "damaged");
    EXPECT_HAS(r.err, "--force");
    fs::rename(path("keep.h5"), path(c.file));
  }
}

// Item 5: a chunk file of another pipewalker version in a current chunk directory is named and
// computed again; a shard without its pipewalker_version is refused by merge.
TEST_F(FaultsCli, OtherVersionsAreNeverReusedSilently) {
  const std::string job = write("gn.toml", kGn);
  ASSERT_EQ(run({"sweep", job, "-o", "ref.h5", "-q"}).code, 0);
  ASSERT_EQ(run({"sweep", job, "-o", "o.h5", "-q", "-j", "1"}, hook("stop-after-chunk=2")).code, 130);
  const std::string chunk = path("o.h5.chunks/chunk-00000000.h5");
  ASSERT_TRUE(fs::exists(chunk));
  ASSERT_TRUE(pw_test::set_root_string(chunk, "pipewalker_version", "0.0.1"));
  const auto r = run({"sweep", job, "-o", "o.h5", "--resume"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_HAS(r.err, "0.0.1");
  EXPECT_HAS(r.err, "computing chunk 0 again");
  pw_test::expect_same_datasets(path("ref.h5"), path("o.h5"));
  // shards: one without the attribute
  for (const char* k : {"1/2", "2/2"}) ASSERT_EQ(run({"sweep", job, "--shard", k, "-o", std::string("s") + k[0] + ".h5", "-q"}).code, 0);
  ASSERT_TRUE(pw_test::delete_root_attribute(path("s2.h5"), "pipewalker_version"));
  const auto m = run({"merge", "m.h5", "s1.h5", "s2.h5", "-q"});
  EXPECT_EQ(m.code, 2) << m.err;
  EXPECT_HAS(m.err, "unknown version");
  EXPECT_FALSE(fs::exists(path("m.h5")));
}

// Item 6 for the rows: a chunk file whose stored chunk says its checksum was skipped (the values
// changed, HDF5 reading them without a complaint) is named and computed again, for every
// per-design dataset and the rows' index; the file equals the uninterrupted run's.
TEST_F(FaultsCli, AChunkStoredWithoutItsChecksumIsComputedAgain) {
  const std::string job = write("gn.toml", kGn);
  ASSERT_EQ(run({"sweep", job, "-o", "ref.h5", "-q"}).code, 0);
  ASSERT_EQ(run({"sweep", job, "-o", "o.h5", "-q", "-j", "1"}, hook("stop-after-chunk=1")).code, 130);
  const std::string chunk = path("o.h5.chunks/chunk-00000000.h5");
  for (const std::string name : {"V_exact", "V", "status", "binding_phase", "worst_scenario", "design"}) {
    SCOPED_TRACE(name);
    ASSERT_TRUE(pw_test::store_chunk_skipping_its_checksum(chunk, name));
    const auto r = run({"sweep", job, "-o", "o.h5", "--resume", "-q", "-j", "1"}, hook("stop-after-chunk=1"));
    EXPECT_EQ(r.code, 130) << r.err;
    EXPECT_HAS(r.err, "skips a filter");
    EXPECT_HAS(r.err, "computing chunk 0 again");
  }
  const auto r = run({"sweep", job, "-o", "o.h5", "--resume", "-q"});
  ASSERT_EQ(r.code, 0) << r.err;
  pw_test::expect_same_datasets(path("ref.h5"), path("o.h5"));
}

// Item 6: a chunk file's rewritten filter mask (checksums valid) is outside its domain: named and
// computed again, and the file equals the uninterrupted run's.
TEST_F(FaultsCli, ARewrittenFilterMaskIsComputedAgain) {
  const std::string job = write("g.toml", kG);
  ASSERT_EQ(run({"sweep", job, "-o", "ref.h5", "-q"}).code, 0);
  ASSERT_EQ(run({"sweep", job, "-o", "o.h5", "-q", "-j", "1"}, hook("stop-after-chunk=5")).code, 130);
  // a chunk whose rows complete HDF5 chunks of the step arrays (their masks recorded in its
  // file's table encoded_steps/chunks: array, chunk, address, size, mask, Fletcher32)
  constexpr std::uint64_t kQ = 2, kSupporting = 8;  // the arrays' indices (io/HDF5_LAYOUT.md)
  constexpr std::size_t kMaskColumn = 4;
  int c = -1;
  for (int k = 0; k < 5 && c < 0; ++k)
    for (const auto& row : pw_test::read_u64_table(path("o.h5.chunks/chunk-0000000" + std::to_string(k) + ".h5"), "encoded_steps/chunks"))
      if (row.at(0) == kQ) c = k;
  ASSERT_GE(c, 0);
  const std::string chunk = path("o.h5.chunks/chunk-0000000" + std::to_string(c) + ".h5");
  for (const std::uint64_t arr : {kQ, kSupporting}) {
    SCOPED_TRACE(arr);
    ASSERT_TRUE(pw_test::rewrite_u64_table_column(chunk, "encoded_steps/chunks", arr, kMaskColumn, 2));
    const auto r = run({"sweep", job, "-o", "o.h5", "--resume", "-q"}, hook("stop-after-chunk=1"));
    EXPECT_EQ(r.code, 130) << r.err;
    EXPECT_HAS(r.err, "filter mask");
    EXPECT_HAS(r.err, "computing chunk " + std::to_string(c) + " again");
  }
  // where the chunks are, and their rows' designs, stored again with masks that skip their
  // checksums (H5Dread would return the changed values without a word): refused all the same
  for (const std::string ds : {"design", "chunks"}) {
    SCOPED_TRACE(ds);
    ASSERT_TRUE(pw_test::store_chunk_skipping_its_checksum(chunk, "encoded_steps/" + ds));
    const auto r = run({"sweep", job, "-o", "o.h5", "--resume", "-q"}, hook("stop-after-chunk=1"));
    EXPECT_EQ(r.code, 130) << r.err;
    EXPECT_HAS(r.err, "chunk-0000000" + std::to_string(c) + ".h5' is damaged");
    EXPECT_HAS(r.err, "computing chunk " + std::to_string(c) + " again");
  }
  const auto r = run({"sweep", job, "-o", "o.h5", "--resume", "-q"});
  ASSERT_EQ(r.code, 0) << r.err;
  pw_test::expect_same_datasets(path("ref.h5"), path("o.h5"));
  ASSERT_EQ(run({"report", "o.h5"}).code, 0);
}

// ---- crashes and resources -------------------------------------------------------------------

// Item 9: a disk that fills while a sweep of trajectories "all" writes (its chunk files and its
// output grow together, the output filled as the chunks come) or under a merge is one line naming
// the file written and the OS's reason, exit 1, no part file; the chunks committed stay, and
// --resume once there is room ends in the uninterrupted results.
TEST_F(FaultsCli, AFullDiskNamesThePathAndTheReason) {
  const std::string job = sweep("g", kG, "ref.h5");
  for (const char* k : {"1/2", "2/2"}) ASSERT_EQ(run({"sweep", job, "--shard", k, "-o", std::string("s") + k[0] + ".h5", "-q"}).code, 0);
  // the chunk files' size when every chunk is done (stopped before the output is finished; the
  // output being written, part-NNNNNNNN.h5 in the directory, not counted)
  ASSERT_EQ(run({"sweep", job, "-o", "m.h5", "-q"}, hook("stop-after-chunk=5")).code, 130);
  std::uintmax_t chunks = 0;
  for (const auto& e : fs::directory_iterator(path("m.h5.chunks")))
    if (e.path().filename().string().rfind("part-", 0) != 0) chunks += fs::file_size(e.path());
  fs::remove_all(path("m.h5.chunks"));
  const std::uintmax_t final_size = fs::file_size(path("ref.h5"));
  const int n_chunks = int(pw::h5::get_attr<std::uint64_t>(pw::h5::open_file(path("ref.h5")), "n_chunks").value_or(0));
  ASSERT_EQ(n_chunks, 5);
  auto mount_tmpfs = [&](const std::string& name, std::uintmax_t bytes, unsigned long flags = 0) {
    fs::create_directories(path(name));
    const std::string opt = "size=" + std::to_string(bytes / 1024 + 1) + "k";
    if (::mount("tmpfs", path(name).c_str(), "tmpfs", flags, opt.c_str()) == 0) return true;
    const char* ci = std::getenv("CI");
    EXPECT_FALSE(ci && std::string(ci) == "true") << "cannot mount a tmpfs under CI";
    return false;
  };
  if (!mount_tmpfs("full", chunks / 2)) GTEST_SKIP() << "cannot mount a tmpfs here (not root)";
  struct Unmount {
    std::string dir;
    ~Unmount() { ::umount(dir.c_str()); }
  } unmount{path("full")};
  // Room for half the chunks, for the chunks and half the output, for all but the output's last
  // tenth: the disk fills under a chunk file or under the output.
  bool first = true;
  for (const std::uintmax_t bytes : {chunks / 2, chunks + final_size / 2, chunks + final_size - final_size / 10}) {
    if (!first) {
      ::umount(path("full").c_str());
      ASSERT_TRUE(mount_tmpfs("full", bytes));
    }
    first = false;
    const auto r = run({"sweep", job, "-o", "full/out.h5", "-q", "-j", "2"});
    EXPECT_EQ(r.code, 1) << bytes << "\n" << r.err;
    EXPECT_HAS(r.err, "'" + std::string("full/out.h5"));  // the output or one of its chunk files
    EXPECT_HAS(r.err, "No space left on device");
    EXPECT_FALSE(fs::exists(path("full/out.h5")));
    for (const auto& e : fs::directory_iterator(path("full"))) EXPECT_EQ(e.path().string().find(".part-"), std::string::npos);
    const int kept = pw_test::chunk_files_in(path("full/out.h5"));
    EXPECT_LE(kept, n_chunks) << bytes;
    if (kept == n_chunks) {  // the disk filled under the output itself
      EXPECT_HAS(r.err, "full/out.h5'");
    }
    // room again (the same tmpfs, larger: the chunks stay): --resume finishes the same file
    ASSERT_TRUE(mount_tmpfs("full", 2 * (chunks + final_size), MS_REMOUNT));
    const auto resumed = run({"sweep", job, "-o", "full/out.h5", "-q", "--resume"});
    ASSERT_EQ(resumed.code, 0) << resumed.err;
    pw_test::expect_same_datasets(path("ref.h5"), path("full/out.h5"));
    fs::remove(path("full/out.h5"));
  }
  // merge onto a disk too small for the sweep file (half of it; 64 KiB)
  for (const std::uintmax_t bytes : {final_size / 2, std::uintmax_t(64 * 1024)}) {
    ::umount(path("full").c_str());
    ASSERT_TRUE(mount_tmpfs("full", bytes));
    const auto mm = run({"merge", "full/m.h5", "s1.h5", "s2.h5", "-q"});
    EXPECT_EQ(mm.code, 1) << bytes << "\n" << mm.err;
    EXPECT_HAS(mm.err, "full/m.h5");
    EXPECT_HAS(mm.err, "No space left on device");
    for (const auto& e : fs::directory_iterator(path("full"))) EXPECT_EQ(e.path().string().find(".part-"), std::string::npos) << e.path();
  }
}

// ---- answers that mislead ------------------------------------------------------------------

// Item 12: optimize --from a sampled set, a point list, a zipped grid or a sensitivity study
// starts from the varied keys' values of the best designs.
TEST_F(FaultsCli, OptimizeStartsFromAnyDesignSet) {
  write("d.csv", "gait.s,gait.x2\n0.10,0.05\n0.15,0.10\n0.12,0.15\n0.30,-0.10\n");
  const std::vector<std::pair<std::string, std::string>> sets{
      {"sampled", "[sweep]\nsampling = { method = \"sobol\", n = 64, seed = 7 }\n"
                  "axes = [ { key = \"gait.s\", lower = 0.05, upper = 0.40 }, { key = \"gait.x2\", lower = -0.15, upper = 0.15 } ]\n"},
      {"points", "[sweep]\npoints = \"d.csv\"\n"},
      {"zip", "[sweep]\nzip = [ { key = \"gait.s\", values = [0.10, 0.12, 0.15] }, { key = \"gait.x2\", values = [0.05, 0.15, 0.10] } ]\n"},
  };
  for (const auto& [name, table] : sets) {
    SCOPED_TRACE(name);
    sweep(name, kDesign + table, name + ".h5");
    const std::string opt = write(name + "-opt.toml", kDesign + kOptimize);
    const auto r = run({"optimize", opt, "--from", name + ".h5", "-o", name + "-opt.h5", "--json"});
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_HAS(j["starts"][0]["origin"].get<std::string>(), "sweep design");
  }
  const std::string study = write("study.toml", kStudy);
  ASSERT_EQ(run({"sensitivity", study, "-o", "st.h5", "-q"}).code, 0);
  const std::string opt = write("st-opt.toml", kDesign + kOptimize);
  const auto r = run({"optimize", opt, "--from", "st.h5", "-o", "st-opt.h5"});
  EXPECT_EQ(r.code, 0) << r.err;
}

// Item 14: sensitivity --shard --json prints JSON on stdout; a study whose analysis fails writes
// no output (exit 2) and keeps its computed designs for --resume.
TEST_F(FaultsCli, SensitivityShardJsonAndFailedAnalysis) {
  const std::string study = write("study.toml", kStudy);
  const auto r = run({"sensitivity", study, "--shard", "1/2", "--json", "-o", "s1.h5", "-q"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);  // throws (fails the test) on a text line
  EXPECT_EQ(j["shard"], "1/2");
  EXPECT_TRUE(j["indices"].is_null());
  // every design infeasible: V has no variance (x2 far outside reach)
  std::string dead = kStudy;
  dead.replace(dead.find("lower = -0.21, upper = 0.21"), 27, "lower = 0.50, upper = 0.60");
  const std::string bad = write("dead.toml", dead);
  const auto f = run({"sensitivity", bad, "-o", "dead.h5", "-q"});
  EXPECT_EQ(f.code, 2) << f.err;
  EXPECT_FALSE(fs::exists(path("dead.h5")));
  EXPECT_TRUE(fs::exists(path("dead.h5.chunks/MANIFEST"))) << f.err;
  for (const auto& e : fs::directory_iterator(dir_)) EXPECT_EQ(e.path().string().find(".part-"), std::string::npos);
  const auto again = run({"sensitivity", bad, "-o", "dead.h5", "--resume"});
  EXPECT_EQ(again.code, 2) << again.err;
  EXPECT_HAS(again.err, "8 done by an earlier run");  // read again, not computed
  EXPECT_FALSE(fs::exists(path("dead.h5")));
}

// ---- the fault pass ------------------------------------------------------------------------

// kill -9 at random chunk boundaries and in assembly (seed logged; PIPEWALKER_TEST_SEED repeats a
// run), a random finished chunk file damaged after some kills: sweeps (with and without every
// trajectory) and a sensitivity study end in the uninterrupted results.
TEST_F(FaultsCli, KilledAndDamagedRunsEndInTheUninterruptedResults) {
  std::mt19937 rng(pw_test::test_seed());
  struct Case {
    std::string command, name, text;
  };
  for (const Case& c : {Case{"sweep", "gn", kGn}, Case{"sweep", "g", kG}, Case{"sensitivity", "st", kStudy},
                        Case{"uncertainty", "un", kUncertainty}}) {
    SCOPED_TRACE(c.name);
    const std::string job = write(c.name + ".toml", c.text), ref = path(c.name + "-ref.h5"), out = path(c.name + ".h5");
    const auto r0 = run({c.command, job, "-o", ref, "-q", "-j", "1"});
    ASSERT_EQ(r0.code, 0) << r0.err;
    const int n_chunks = int(pw::h5::get_attr<std::uint64_t>(pw::h5::open_file(ref), "n_chunks").value_or(0));
    ASSERT_GE(n_chunks, 3);
    const int killed = pw_test::sigkill_at_hooked_points({c.command, job, "-o", out, "-q", "-j", "2"}, out, dir_, n_chunks,
                                                         4, rng, [&](const std::string& f) { pw_test::flip_bytes(f, rng); });
    ASSERT_EQ(killed, 4);
    const auto r = run({c.command, job, "-o", out, "-q", "-j", "2", "--resume"});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_FALSE(fs::exists(out + ".chunks"));
    pw_test::expect_same_datasets(ref, out);
  }
}

}  // namespace
