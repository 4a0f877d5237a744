// trajectories = "all" end to end (the built executable): every stored design's arrays equal,
// bit for bit, `pipewalker simulate` of that design at its V; a run killed with SIGKILL and
// resumed, and a merge of shards, give the one-machine file dataset for dataset; the float32
// and LZ4 options store what they say and read back through HDF5 (and Python's hdf5plugin).
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <hdf5.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "io/hdf5.hpp"

#include "tests/support/cli_support.hpp"
#include "tests/support/h5_damage.hpp"
#include "tests/support/h5_dump.hpp"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

using pw_test::expect_same_datasets;
using pw_test::g17;
using pw_test::slurp;
using pw_test::start_pipewalker;
using pw_test::wait_code;
using Result = pw_test::CliResult;

// ---- HDF5 --------------------------------------------------------------------------------------

struct H5 {
  hid_t id;
  herr_t (*close)(hid_t);
  ~H5() {
    if (id >= 0) close(id);
  }
  operator hid_t() const { return id; }
};

std::vector<hsize_t> dims_of(hid_t file, const std::string& name) {
  H5 ds{H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose};
  if (ds.id < 0) return {};
  H5 sp{H5Dget_space(ds), H5Sclose};
  std::vector<hsize_t> d(std::size_t(H5Sget_simple_extent_ndims(sp)));
  H5Sget_simple_extent_dims(sp, d.data(), nullptr);
  return d;
}

// Rows [row, row + 1) of a dataset (or all of it for row < 0) as raw bytes of its file type's
// size, read through HDF5 (checksums verified); empty if unreadable.
std::string read_raw(hid_t file, const std::string& name, long row = -1, hid_t mem = -1) {
  H5 ds{H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose};
  if (ds.id < 0) return {};
  H5 type{H5Dget_type(ds), H5Tclose};
  H5 fs_{H5Dget_space(ds), H5Sclose};
  std::vector<hsize_t> d = dims_of(file, name), start(d.size(), 0), count = d;
  if (row >= 0) {
    start[0] = hsize_t(row);
    count[0] = 1;
  }
  hsize_t n = 1;
  for (auto c : count) n *= c;
  H5Sselect_hyperslab(fs_, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
  H5 ms{H5Screate_simple(1, &n, nullptr), H5Sclose};
  const hid_t mt = mem >= 0 ? mem : hid_t(type);
  std::string bytes(std::size_t(n) * H5Tget_size(mt), '\0');
  if (n > 0 && H5Dread(ds, mt, ms, fs_, H5P_DEFAULT, bytes.data()) < 0) return {};
  return bytes;
}

template <class T>
std::vector<T> as(const std::string& bytes) {
  std::vector<T> v(bytes.size() / sizeof(T));
  std::memcpy(v.data(), bytes.data(), v.size() * sizeof(T));
  return v;
}

const char* kStepArrays[] = {"t", "q", "qdot", "qddot", "torque", "foot", "reaction", "supporting"};

class TrajectoryCli : public pw_test::ScratchTest {
 protected:
  TrajectoryCli() : ScratchTest("pw_traj_cli_", true) {}
  void SetUp() override {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    ScratchTest::SetUp();
  }
  Result run(const std::vector<std::string>& args) const { return pw_test::run_argv(dir_, args); }
};

// The design of these sweeps (simulate's job) and the grid over it: 41 x 41 = 1681 designs in
// 7 chunks of 256; of the 21-sample steps (reaction: 4032 bytes a design) 256 fill an HDF5 chunk,
// so the stored designs (about half) fill HDF5 chunks across chunks of the grid, with an edge.
const std::string kDesign = "[gait]\ntau_ratio = 0.05\n[solver]\nsamples = 20\n";  // tau 0.05: 20 samples resolve it
const std::string kAll = kDesign + R"(
[sweep]
axes = [
  { key = "gait.s", from = 0.10, to = 0.40, step = 0.0075 },
  { key = "gait.x2", from = -0.15, to = 0.15, step = 0.0075 },
]
[output]
trajectories = "all"
)";

TEST_F(TrajectoryCli, StoredDesignsEqualSimulateAtTheirSpeedBitForBit) {
  const std::string job = write("all.toml", kAll), design = write("design.toml", kDesign);
  const std::string out = path("all.h5");
  Result r = run({"sweep", job, "-o", out, "-q"});
  ASSERT_EQ(r.code, 0) << r.err;
  H5 f{H5Fopen(out.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
  ASSERT_GE(f.id, 0);
  const auto stored = as<std::int64_t>(read_raw(f, "trajectories/design", -1, H5T_NATIVE_INT64));
  const auto speed = as<double>(read_raw(f, "trajectories/speed", -1, H5T_NATIVE_DOUBLE));
  const auto s_axis = as<double>(read_raw(f, "gait.s", -1, H5T_NATIVE_DOUBLE));
  const auto x_axis = as<double>(read_raw(f, "gait.x2", -1, H5T_NATIVE_DOUBLE));
  ASSERT_GT(stored.size(), 300u);
  ASSERT_EQ(speed.size(), stored.size());
  // every design with V > 0 is stored, in ascending index
  const auto V = as<double>(read_raw(f, "V", -1, H5T_NATIVE_DOUBLE));
  std::vector<std::int64_t> expect;
  for (std::size_t i = 0; i < V.size(); ++i)
    if (V[i] > 0) expect.push_back(std::int64_t(i));
  EXPECT_EQ(stored, expect);
  // several designs: the first, the last, both sides of HDF5 chunk boundaries, the middle
  const std::size_t K = stored.size();
  for (std::size_t row : {std::size_t(0), std::size_t(255), std::size_t(256), K / 2, K - 2, K - 1}) {
    SCOPED_TRACE("stored row " + std::to_string(row) + ", design " + std::to_string(stored[row]));
    const std::size_t i = std::size_t(stored[row]), nx = x_axis.size();
    EXPECT_EQ(speed[row], V[i]);
    const std::string step = path("step" + std::to_string(row) + ".h5");
    Result s = run({"simulate", design, "--speed", g17(speed[row]), "-o", step, "--set", "gait.s=" + g17(s_axis[i / nx]),
                    "--set", "gait.x2=" + g17(x_axis[i % nx])});
    ASSERT_EQ(s.code, 0) << s.err;
    H5 sf{H5Fopen(step.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
    for (const char* name : kStepArrays) {
      const std::string a = read_raw(sf, name), b = read_raw(f, std::string("trajectories/") + name, long(row));
      ASSERT_FALSE(a.empty()) << name;
      EXPECT_TRUE(a == b) << name << " differs from simulate";
    }
  }
  // chunks of many designs, gzip (shuffle, deflate) with Fletcher32: what any HDF5 reader opens
  H5 q{H5Dopen2(f, "trajectories/q", H5P_DEFAULT), H5Dclose};
  H5 dcpl{H5Dget_create_plist(q), H5Pclose};
  hsize_t chunk[4] = {};
  ASSERT_EQ(H5Pget_chunk(dcpl, 4, chunk), 4);
  EXPECT_EQ(chunk[0], 256u);
  EXPECT_EQ(chunk[1], 21u);
  std::vector<H5Z_filter_t> filters;
  for (int k = 0; k < H5Pget_nfilters(dcpl); ++k) {
    unsigned flags = 0, cd[8];
    std::size_t n = 8;
    filters.push_back(H5Pget_filter2(dcpl, unsigned(k), &flags, &n, cd, 0, nullptr, nullptr));
  }
  EXPECT_EQ(filters, (std::vector<H5Z_filter_t>{H5Z_FILTER_SHUFFLE, H5Z_FILTER_DEFLATE, H5Z_FILTER_FLETCHER32}));
}

TEST_F(TrajectoryCli, FourShardsOfAnAllSweepMergeIntoTheOneMachineFile) {
  const std::string job = write("all.toml", kAll);
  ASSERT_EQ(run({"sweep", job, "-o", path("one.h5"), "-q"}).code, 0);
  std::vector<std::string> args{"merge", path("merged.h5")};
  for (const char* k : {"2", "4", "1", "3"}) {
    const std::string s = path(std::string("s") + k + ".h5");
    Result r = run({"sweep", job, "--shard", std::string(k) + "/4", "-o", s, "-q"});
    ASSERT_EQ(r.code, 0) << r.err;
    args.push_back(s);
  }
  Result m = run(args);
  ASSERT_EQ(m.code, 0) << m.err;
  expect_same_datasets(path("one.h5"), path("merged.h5"));
}

// LZ4 through the program's own filter (CLI: HDF5 linked in statically): shards written, read
// back and merged (H5Dread and H5Dwrite of LZ4 chunks) give the deflate run's numbers, and no
// HDF5 plugin or shared libhdf5 (a second HDF5 library) is ever loaded.
TEST_F(TrajectoryCli, Lz4ShardsMergeWithoutAnyHdf5PluginLoaded) {
  const std::string job = write("all.toml", kAll);
  ASSERT_EQ(run({"sweep", job, "-o", path("gz.h5"), "-q"}).code, 0);
  const std::vector<std::string> lz4{"--set", "output.compression=\"lz4\""};
  std::vector<std::string> merge{"merge", path("merged.h5")};
  std::vector<pw_test::CliResult> runs;
  for (const char* k : {"1", "2"}) {
    const std::string s = path(std::string("s") + k + ".h5");
    std::vector<std::string> args{"sweep", job, "--shard", std::string(k) + "/2", "-o", s, "-q"};
    args.insert(args.end(), lz4.begin(), lz4.end());
    runs.push_back(pw_test::run_argv(dir_, args, {}, {"LD_DEBUG=files"}));
    ASSERT_EQ(runs.back().code, 0) << runs.back().err.substr(0, 2000);
    merge.push_back(s);
  }
  runs.push_back(pw_test::run_argv(dir_, merge, {}, {"LD_DEBUG=files"}));
  ASSERT_EQ(runs.back().code, 0) << runs.back().err.substr(0, 2000);
  expect_same_datasets(path("gz.h5"), path("merged.h5"));
  for (const auto& r : runs) {
    EXPECT_NE(r.err.find("libtbb"), std::string::npos) << "LD_DEBUG=files lists no libraries";
    EXPECT_EQ(r.err.find("libhdf5"), std::string::npos) << r.err.substr(0, 4000);
    EXPECT_EQ(r.err.find("plugin"), std::string::npos) << r.err.substr(0, 4000);
  }
}

// ~20,000 designs of 21-sample steps: a few seconds at -j 2, most of it trajectories.
const std::string kLongAll = kDesign + R"(
[sweep]
axes = [
  { key = "robot.l2", values = [0.13, 0.15, 0.17, 0.19, 0.21, 0.23, 0.25, 0.27] },
  { key = "gait.s", from = 0.10, to = 0.40, step = 0.006 },
  { key = "gait.x2", from = -0.15, to = 0.15, step = 0.006 },
]
[output]
trajectories = "all"
)";

TEST_F(TrajectoryCli, KilledAllSweepResumesToTheUninterruptedFile) {
  const std::string job = write("long.toml", kLongAll), ref = path("ref.h5"), out = path("k.h5");
  Result r0 = run({"sweep", job, "-o", ref, "-q", "-j", "2"});
  ASSERT_EQ(r0.code, 0) << r0.err;
  std::mt19937 rng(pw_test::test_seed());
  const int n_chunks = int(pw::h5::get_attr<std::uint64_t>(pw::h5::open_file(ref), "n_chunks").value_or(0));
  ASSERT_GE(n_chunks, 3);
  const int killed = pw_test::sigkill_at_hooked_points({"sweep", job, "-o", out, "-q", "-j", "2"}, out, dir_, n_chunks, 3,
                                                       rng, [&](const std::string& f) { pw_test::flip_bytes(f, rng); });
  ASSERT_EQ(killed, 3);
  Result r = run({"sweep", job, "-o", out, "-j", "2", "--resume"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::exists(out + ".chunks"));
  expect_same_datasets(ref, out);
}

// A resume continues the open HDF5 chunks from their rows computed again: the per-design arrays
// (speed, design_values, ...: chunks of 4096 designs) hold up to 4095 rows open, the per-sample
// arrays (q, torque, ...: 32 designs of 101-sample steps) at most 31, and only those rows' steps
// are computed. 61 x 61 designs in chunks of 256, killed after 10: about 1,300 stored rows open,
// 74 kB of steps each, computed again would be 96 MB more than the uninterrupted run's peak
// memory. The resumed file is the uninterrupted one.
TEST_F(TrajectoryCli, AResumeComputesAgainOnlyTheStepsItsOpenChunksHold) {
  std::string axes;
  for (const char* key : {"gait.s", "gait.x2"}) {
    const double lo = key[5] == 's' ? 0.10 : -0.15;
    axes += std::string("  { key = \"") + key + "\", values = [";
    for (int i = 0; i < 61; ++i) axes += (i ? ", " : "") + std::to_string(lo + 0.30 * i / 60);
    axes += "] },\n";
  }
  const std::string job = write("open.toml", "[sweep]\naxes = [\n" + axes + "]\n[output]\ntrajectories = \"all\"\n");
  const std::string ref = path("ref.h5"), out = path("r.h5");
  const pw_test::CliResult whole = run({"sweep", job, "-o", ref, "-q"});
  ASSERT_EQ(whole.code, 0) << whole.err;
  const pw_test::CliResult killed = pw_test::run_argv(dir_, {"sweep", job, "-o", out, "-q"}, {}, pw_test::hook("kill-after-chunk=10"));
  ASSERT_EQ(killed.code, 128 + SIGKILL) << killed.err;
  const pw_test::CliResult resumed = run({"sweep", job, "-o", out, "-q", "--resume"});
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  expect_same_datasets(ref, out);
  EXPECT_GT(whole.peak_rss_kb, 0);
  EXPECT_LT(resumed.peak_rss_kb, whole.peak_rss_kb + 40 * 1024)
      << "resumed " << resumed.peak_rss_kb << " kB, uninterrupted " << whole.peak_rss_kb << " kB";
}

// A chunk file whose encoded trajectory bytes were damaged on disk is named and computed again
// by --resume, and the file is the uninterrupted one's.
TEST_F(TrajectoryCli, ADamagedEncodedChunkIsComputedAgainOnResume) {
  const std::string job = write("all.toml", kAll), ref = path("ref.h5"), out = path("d.h5");
  ASSERT_EQ(run({"sweep", job, "-o", ref, "-q"}).code, 0);
  // an interrupted run's chunk files: SIGKILL once chunk 1's file is there
  pid_t pid = start_pipewalker({"sweep", job, "-o", out, "-q", "-j", "1"}, dir_ / "o.txt", dir_ / "e.txt", {},
                               pw_test::hook("kill-after-chunk=2"));
  const std::string first = out + ".chunks/chunk-00000001.h5";
  ASSERT_EQ(wait_code(pid), 128 + SIGKILL) << slurp(dir_ / "e.txt");
  ASSERT_TRUE(fs::exists(first));
  // flip one byte in the middle of encoded_steps/chunks as stored (its one HDF5 chunk, which
  // carries its Fletcher32): where chunk 1's trajectory chunks lie in the part file
  const std::string script = write("damage.py", R"(
import sys, h5py
with h5py.File(sys.argv[1], "r") as f:
    info = f["encoded_steps/chunks"].id.get_chunk_info(0)
    at = info.byte_offset + info.size // 2
with open(sys.argv[1], "r+b") as f:
    f.seek(at)
    b = f.read(1)
    f.seek(at)
    f.write(bytes([b[0] ^ 0x20]))
print("damaged")
)");
  const auto damaged = pw_test::run_shell("/usr/bin/python3 " + pw_test::shell_quote(script) + " " + pw_test::shell_quote(first));
  ASSERT_EQ(damaged.code, 0) << damaged.out;
  Result r = run({"sweep", job, "-o", out, "--resume"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("chunk-00000001.h5"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("computing chunk 1 again"), std::string::npos) << r.err;
  expect_same_datasets(ref, out);
}

// The part files (part-NNNNNNNN.h5: the output being written) in OUT.chunks, sorted.
std::vector<std::string> part_files_in(const std::string& out) {
  std::vector<std::string> v;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(out + ".chunks", ec))
    if (e.path().filename().string().rfind("part-", 0) == 0) v.push_back(e.path().filename().string());
  std::sort(v.begin(), v.end());
  return v;
}

// Each trajectory byte is written once: the chunk files of an interrupted run hold their rows and
// where their trajectory chunks lie in the output being written (part-00000001.h5 in the chunk
// directory), not the bytes; --resume reads them back from there and ends in the uninterrupted
// file, the directory gone.
TEST_F(TrajectoryCli, ChunkFilesReferToTheOutputsOwnTrajectoryChunks) {
  const std::string job = write("long.toml", kLongAll), ref = path("ref.h5"), out = path("o.h5");
  ASSERT_EQ(run({"sweep", job, "-o", ref, "-q", "-j", "2"}).code, 0);
  pid_t pid = start_pipewalker({"sweep", job, "-o", out, "-q", "-j", "2"}, dir_ / "o.txt", dir_ / "e.txt", {},
                               pw_test::hook("kill-after-chunk=3"));
  ASSERT_EQ(wait_code(pid), 128 + SIGKILL) << slurp(dir_ / "e.txt");
  ASSERT_EQ(part_files_in(out), std::vector<std::string>{"part-00000001.h5"});
  std::uintmax_t chunk_bytes = 0, referred = 0;
  int files = 0;
  for (const auto& e : fs::directory_iterator(out + ".chunks")) {
    const std::string name = e.path().filename().string();
    if (name.rfind("chunk-", 0) != 0) continue;
    ++files;
    chunk_bytes += fs::file_size(e.path());
    H5 f{H5Fopen(e.path().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
    ASSERT_GE(f.id, 0) << name;
    EXPECT_EQ(pw::h5::get_attr_string(pw::h5::open_group(f, "encoded_steps"), "part_file").value_or(""), "part-00000001.h5");
    // completed chunks: in the part file (the table's size column), no bytes here
    for (const auto& row : pw_test::read_u64_table(e.path().string(), "encoded_steps/chunks")) referred += row.at(3);
    for (const char* a : kStepArrays)
      EXPECT_TRUE(dims_of(f, std::string("encoded_steps/") + a + ".bytes").empty()) << name << " " << a;
  }
  ASSERT_EQ(files, 3);
  const std::uintmax_t part = fs::file_size(out + ".chunks/part-00000001.h5");
  EXPECT_GT(referred, 0u);
  EXPECT_GE(part, referred);
  // their rows only: a tenth of the trajectory bytes they refer to (files that held those bytes
  // would be larger than them)
  EXPECT_LT(chunk_bytes, referred / 10) << "the chunk files hold " << chunk_bytes << " bytes against " << referred
                                        << " of trajectory chunks in the part file";
  Result r = run({"sweep", job, "-o", out, "-j", "2", "--resume"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::exists(out + ".chunks"));
  expect_same_datasets(ref, out);
}

// The part file an interrupted run's chunk files refer to, missing, damaged, replaced by another
// run's, or a link: --resume names it, computes the chunks it cannot verify again (the others'
// bytes read back from it), and ends in the uninterrupted file.
TEST_F(TrajectoryCli, AMissingDamagedForeignOrLinkedPartFileIsComputedAgain) {
  const std::string job = write("all.toml", kAll), ref = path("ref.h5");
  ASSERT_EQ(run({"sweep", job, "-o", ref, "-q"}).code, 0);
  const std::string other = write("other.toml", kAll + "[robot]\nl1 = 0.27\n");
  std::mt19937 rng(pw_test::test_seed());
  for (const std::string fault : {"missing", "damaged", "foreign", "link", "truncated"}) {
    SCOPED_TRACE(fault);
    const std::string out = path(fault + ".h5"), part = out + ".chunks/part-00000001.h5";
    pid_t pid = start_pipewalker({"sweep", job, "-o", out, "-q", "-j", "1"}, dir_ / "o.txt", dir_ / "e.txt", {},
                                 pw_test::hook("kill-after-chunk=5"));
    ASSERT_EQ(wait_code(pid), 128 + SIGKILL) << slurp(dir_ / "e.txt");
    ASSERT_TRUE(fs::exists(part));
    if (fault == "missing") {
      fs::remove(part);
    } else if (fault == "damaged") {
      pw_test::flip_bytes(part, rng);
    } else if (fault == "foreign") {  // the same place in another job's interrupted run
      const std::string o = path("other-" + fault + ".h5");
      pid_t p2 = start_pipewalker({"sweep", other, "-o", o, "-q", "-j", "1"}, dir_ / "o.txt", dir_ / "e.txt", {},
                                  pw_test::hook("kill-after-chunk=5"));
      ASSERT_EQ(wait_code(p2), 128 + SIGKILL) << slurp(dir_ / "e.txt");
      fs::copy_file(o + ".chunks/part-00000001.h5", part, fs::copy_options::overwrite_existing);
    } else if (fault == "link") {  // to a copy of itself elsewhere: not read through the link
      fs::copy_file(part, path("copy.h5"), fs::copy_options::overwrite_existing);
      fs::remove(part);
      fs::create_symlink(path("copy.h5"), part);
    } else {
      fs::resize_file(part, fs::file_size(part) / 2);
    }
    Result r = run({"sweep", job, "-o", out, "-j", "1", "--resume"});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("part-00000001.h5"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("again"), std::string::npos) << r.err;
    expect_same_datasets(ref, out);
    if (fault == "link") {  // the link is not pipewalker's to remove, nor what it points to
      EXPECT_TRUE(fs::exists(path("copy.h5")));
      EXPECT_TRUE(fs::is_symlink(part));
      EXPECT_NE(r.err.find("pipewalker did not write (part-00000001.h5)"), std::string::npos) << r.err;
    } else {
      EXPECT_FALSE(fs::exists(out + ".chunks"));
    }
  }
}

// Killed again and again: each run records the chunks it took from the earlier run's part file
// again, in its own, and the earlier file goes once no chunk file refers to it, so the chunk
// directory holds one part file (two only while one run copies from the other); a kill between
// the copy and its record leaves both, and --resume still ends in the uninterrupted file.
TEST_F(TrajectoryCli, RepeatedKillsLeaveOnePartFileAndTheUninterruptedResult) {
  const std::string job = write("all.toml", kAll), ref = path("ref.h5"), out = path("r.h5");
  ASSERT_EQ(run({"sweep", job, "-o", ref, "-q"}).code, 0);
  auto killed_at = [&](const std::string& hook_text, bool resume) {
    std::vector<std::string> args{"sweep", job, "-o", out, "-q", "-j", "2"};
    if (resume) args.push_back("--resume");
    pid_t pid = start_pipewalker(args, dir_ / "o.txt", dir_ / "e.txt", {}, pw_test::hook(hook_text));
    EXPECT_EQ(wait_code(pid), 128 + SIGKILL) << hook_text << "\n" << slurp(dir_ / "e.txt");
  };
  killed_at("kill-after-chunk=2", false);
  EXPECT_EQ(part_files_in(out), std::vector<std::string>{"part-00000001.h5"});
  killed_at("kill-after-chunk=2", true);  // chunks 0, 1 taken from part 1, 2 and 3 computed
  EXPECT_EQ(pw_test::chunk_files_in(out), 4);
  EXPECT_EQ(part_files_in(out), std::vector<std::string>{"part-00000002.h5"});
  killed_at("kill-in-assembly=1", true);  // chunk 0 copied into part 3, not yet recorded there
  EXPECT_EQ(part_files_in(out), (std::vector<std::string>{"part-00000002.h5", "part-00000003.h5"}));
  // part 3, which no chunk file refers to, goes (and its number is free again); 0..3 are copied
  // into the new part 3 and recorded there, and part 2 goes
  killed_at("kill-after-chunk=1", true);
  EXPECT_EQ(part_files_in(out), std::vector<std::string>{"part-00000003.h5"});
  EXPECT_EQ(pw_test::chunk_files_in(out), 5);
  Result r = run({"sweep", job, "-o", out, "-j", "2", "--resume"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("again"), std::string::npos) << r.err;  // nothing computed twice
  EXPECT_FALSE(fs::exists(out + ".chunks"));
  expect_same_datasets(ref, out);
}

// Stopped after its last chunk, before the output was finished: --resume takes every chunk from
// its file and the output's edge chunks (the open rows, which chunk files do not keep) from those
// rows' steps computed again; the file is the uninterrupted one's, at -j 1 and -j 2.
TEST_F(TrajectoryCli, ResumedWithEveryChunkDoneComputesOnlyTheOpenRowsAgain) {
  const std::string job = write("all.toml", kAll), ref = path("ref.h5");
  ASSERT_EQ(run({"sweep", job, "-o", ref, "-q"}).code, 0);
  const int n_chunks = int(pw::h5::get_attr<std::uint64_t>(pw::h5::open_file(ref), "n_chunks").value_or(0));
  for (const char* j : {"1", "2"}) {
    const std::string out = path(std::string("e") + j + ".h5");
    Result stopped = pw_test::run_argv(dir_, {"sweep", job, "-o", out, "-q", "-j", j}, {},
                                       pw_test::hook("stop-after-chunk=" + std::to_string(n_chunks)));
    ASSERT_EQ(stopped.code, 130) << stopped.err;
    ASSERT_EQ(pw_test::chunk_files_in(out), n_chunks);
    Result r = run({"sweep", job, "-o", out, "-j", j, "--resume"});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err.find("again"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out + ".chunks"));
    expect_same_datasets(ref, out);
  }
}

TEST_F(TrajectoryCli, Float32IsAnExplicitOptionAndStoresRoundedValues) {
  const std::string job = write("all.toml", kAll);
  ASSERT_EQ(run({"sweep", job, "-o", path("f64.h5"), "-q"}).code, 0);
  Result r = run({"sweep", job, "-o", path("f32.h5"), "-q", "--set", "output.precision=\"float32\""});
  ASSERT_EQ(r.code, 0) << r.err;
  H5 a{H5Fopen(path("f64.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
  H5 b{H5Fopen(path("f32.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
  for (const char* name : {"t", "q", "torque", "reaction"}) {
    const std::string n = std::string("trajectories/") + name;
    H5 ds{H5Dopen2(b, n.c_str(), H5P_DEFAULT), H5Dclose};
    H5 type{H5Dget_type(ds), H5Tclose};
    EXPECT_EQ(H5Tget_class(type), H5T_FLOAT) << name;
    EXPECT_EQ(H5Tget_size(type), 4u) << name;
    const auto wide = as<double>(read_raw(a, n, -1, H5T_NATIVE_DOUBLE));
    const auto narrow = as<float>(read_raw(b, n, -1, H5T_NATIVE_FLOAT));
    ASSERT_EQ(wide.size(), narrow.size()) << name;
    std::size_t bad = 0;
    for (std::size_t i = 0; i < wide.size(); ++i) bad += !(narrow[i] == static_cast<float>(wide[i]) || (std::isnan(wide[i]) && std::isnan(narrow[i])));
    EXPECT_EQ(bad, 0u) << name;
  }
  // the default stays float64; a bad precision is refused naming the key
  H5 q{H5Dopen2(a, "trajectories/q", H5P_DEFAULT), H5Dclose};
  H5 qt{H5Dget_type(q), H5Tclose};
  EXPECT_EQ(H5Tget_size(qt), 8u);
  Result bad = run({"sweep", job, "-o", path("bad.h5"), "-q", "--set", "output.precision=\"float16\""});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("output.precision"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(path("bad.h5")));
}

TEST_F(TrajectoryCli, Lz4OptionReadsBackThroughHdf5AndPythonsHdf5plugin) {
  const std::string job = write("all.toml", kAll);
  ASSERT_EQ(run({"sweep", job, "-o", path("gz.h5"), "-q"}).code, 0);
  Result r = run({"sweep", job, "-o", path("lz4.h5"), "-q", "--set", "output.compression=\"lz4\""});
  ASSERT_EQ(r.code, 0) << r.err;
  expect_same_datasets(path("gz.h5"), path("lz4.h5"));  // HDF5 (its plugin path) decodes the LZ4 chunks
  H5 f{H5Fopen(path("lz4.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
  H5 q{H5Dopen2(f, "trajectories/q", H5P_DEFAULT), H5Dclose};
  H5 dcpl{H5Dget_create_plist(q), H5Pclose};
  unsigned flags = 0, cd[8];
  std::size_t n = 8;
  EXPECT_EQ(H5Pget_filter2(dcpl, 1, &flags, &n, cd, 0, nullptr, nullptr), 32004);
  // Python: h5py with hdf5plugin reads the same numbers
  const std::string script = write("read.py", R"(
import sys, h5py, numpy as np, hdf5plugin
with h5py.File(sys.argv[1]) as a, h5py.File(sys.argv[2]) as b:
    for name in ("q", "torque", "reaction", "supporting"):
        x, y = a["trajectories/" + name][()], b["trajectories/" + name][()]
        assert x.dtype == y.dtype and np.array_equal(x.view(np.uint8), y.view(np.uint8)), name
print("same")
)");
  const auto py = pw_test::run_shell("/usr/bin/python3 " + pw_test::shell_quote(script) + " " + pw_test::shell_quote(path("gz.h5")) +
                                     " " + pw_test::shell_quote(path("lz4.h5")));
  EXPECT_EQ(py.code, 0) << py.out;
  EXPECT_NE(py.out.find("same"), std::string::npos) << py.out;
}

}  // namespace
