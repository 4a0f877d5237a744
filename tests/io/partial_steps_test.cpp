// io/sweep_file's partial files (shards) with trajectories "all": a shard whose step arrays'
// chunks (one design each, Fletcher32) are copied as stored from its chunk files (H5Dread_chunk,
// checksums verified on worker threads, H5Dwrite_chunk) is the file HDF5's own pipeline writes —
// the same datasets, creation properties, values and stored chunk bytes; damaged chunks are
// refused.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>
#include <hdf5.h>

#include "tests/support/cli_support.hpp"  // pw_test::ScratchTest
#include "tests/support/h5_dump.hpp"
#include "io/fingerprint.hpp"
#include "io/hdf5_chunk_codec.hpp"
#include "io/job.hpp"
#include "io/step_file.hpp"
#include "io/sweep_file.hpp"

namespace pw {
namespace {

namespace fs = std::filesystem;

constexpr int kSamples = 21;                  // rows of a step
constexpr std::uint64_t kDesigns = 6 * 50;    // axes 6 x 50
const char* kStepArrays[] = {"t", "q", "qdot", "qddot", "torque", "foot", "reaction", "supporting"};

SweepMeta meta_of(const Job& job) {
  SweepMeta m;
  m.fingerprint = job_fingerprint(job);
  m.n_designs = kDesigns;
  m.chunk_size = 128;
  m.n_chunks = 3;
  std::vector<double> a(6), b(50);
  for (std::size_t i = 0; i < a.size(); ++i) a[i] = 0.13 + 0.02 * double(i);
  for (std::size_t i = 0; i < b.size(); ++i) b[i] = 0.02 + 0.005 * double(i);
  m.axes = {{"robot.l2", a}, {"gait.s", b}};
  m.mode = "exact";
  m.trajectories = "all";
  m.n_samples = kSamples;
  m.v_max = 10;
  return m;
}

// Chunk c (designs [128 c, 128 c + 128) of 300) with a step for every third design.
ChunkResult chunk_of(std::uint64_t c) {
  ChunkResult r;
  r.chunk = c;
  r.begin = 128 * c;
  const std::size_t n = std::size_t(std::min<std::uint64_t>(128, kDesigns - r.begin));
  SweepColumns& col = r.columns;
  col.resize(n);
  StackedSteps& s = r.steps;
  s.n_samples = kSamples;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint64_t d = r.begin + i;
    const bool step = d % 3 == 0;
    col.V[i] = step ? 0.01 * double(d % 17 + 1) : std::nan("");
    col.V_exact[i] = std::nan("");
    col.feasible[i] = step ? 1 : 0;
    col.status[i] = step ? 0 : 1;
    col.binding_leg[i] = 0;
    col.binding_joint[i] = -1;
    col.binding_condition[i] = 0;
    col.binding_phase[i] = std::nan("");
    if (!step) continue;
    s.design.push_back(d);
    s.speed.push_back(col.V[i]);
    auto fill = [&](auto& v, std::size_t per_design) {
      for (std::size_t k = 0; k < per_design; ++k) v.push_back(std::sin(1e-3 * double(d * per_design + k)) * double(k % 7 + 1));
    };
    for (std::size_t k = 0; k < std::size_t(kSamples); ++k) s.t.push_back(double(k) / kSamples);
    fill(s.q, kSamples * 16);
    fill(s.qdot, kSamples * 16);
    fill(s.qddot, kSamples * 16);
    fill(s.torque, kSamples * 16);
    fill(s.foot, kSamples * 16);
    fill(s.reaction, kSamples * 24);
    for (std::size_t k = 0; k < std::size_t(kSamples) * 8; ++k) s.supporting.push_back(std::uint8_t((d + k / 5) % 2));
    fill(s.design_values, parameter_count());
    fill(s.derived_values, kDerivedCount);
  }
  return r;
}

// Tasks on two threads (the workers' stand-in).
EncodeRunner two_threads() {
  return [](std::size_t tasks, const std::function<void(std::size_t, ChunkScratch&)>& task) {
    auto half = [&](std::size_t from) {
      ChunkScratch scratch;
      for (std::size_t t = from; t < tasks; t += 2) task(t, scratch);
    };
    std::thread other(half, 1);
    half(0);
    other.join();
  };
}

// The chunk files of a shard 1/1 run: chunk-c.h5 in `dir` for c = 0, 1, 2.
std::vector<std::string> write_chunk_files(const std::string& dir, const Job& job, const SweepMeta& meta) {
  std::vector<std::string> paths;
  for (std::uint64_t c = 0; c < 3; ++c) {
    paths.push_back(dir + "/chunk-" + std::to_string(c) + ".h5");
    ChunkResult r = chunk_of(c);
    r.compute_seconds = 0.5;
    write_chunk_file(paths.back(), job, meta, SweepPart{1, 1}, r);
  }
  return paths;
}

// The shard file assembled from the chunk files: steps decoded (HDF5's pipeline both ways), or
// copied as stored (`runner` verifying the chunks).
void write_shard(const std::string& path, const Job& job, const SweepMeta& meta, const std::vector<std::string>& chunk_files,
                 EncodeRunner runner) {
  std::uint64_t rows = 0, steps = 0;
  for (std::uint64_t c = 0; c < 3; ++c) {
    const ChunkResult r = chunk_of(c);
    rows += r.columns.size();
    steps += r.steps.count();
  }
  write_file_atomically(path, true, [&](hid_t f) {
    PartialWriter w(f, job, meta, SweepPart{1, 1}, false, {0, 1, 2}, rows, steps);
    for (std::uint64_t c = 0; c < 3; ++c) {
      PartialReader reader(chunk_files[c]);
      ChunkResult r;
      r.chunk = c;
      r.begin = 128 * c;
      const std::uint64_t end = std::min<std::uint64_t>(kDesigns, r.begin + 128);
      reader.read_rows(0, end - r.begin, r.begin, r.columns);
      if (runner) {
        r.stored.emplace();
        reader.read_stored_steps(r.begin, end, *r.stored, runner);
      } else {
        reader.read_steps(r.begin, end, r.steps);
      }
      r.compute_seconds = 0.5;
      w.write_chunk(r);
    }
    SweepTiming timing;
    timing.threads = 2;
    timing.compute_seconds = 1.5;
    w.finish(timing);
  });
}

// A dataset's chunk dimensions and filters, as text.
std::string layout_of(hid_t file, const std::string& name) {
  const hid_t ds = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
  const hid_t dcpl = H5Dget_create_plist(ds);
  std::string out;
  hsize_t chunk[8] = {};
  const int rank = H5Pget_chunk(dcpl, 8, chunk);
  for (int k = 0; k < rank; ++k) out += std::to_string(chunk[k]) + " ";
  for (int k = 0; k < H5Pget_nfilters(dcpl); ++k) {
    unsigned flags = 0, cd[8];
    std::size_t n = 8;
    out += "filter " + std::to_string(H5Pget_filter2(dcpl, unsigned(k), &flags, &n, cd, 0, nullptr, nullptr)) + " ";
  }
  H5D_fill_time_t fill;
  H5Pget_fill_time(dcpl, &fill);
  out += "fill " + std::to_string(int(fill));
  H5Pclose(dcpl);
  H5Dclose(ds);
  return out;
}

class PartialSteps : public pw_test::ScratchTest {
 protected:
  PartialSteps() : ScratchTest("pw_partial_steps_") {}
};

TEST_F(PartialSteps, StepChunksCopiedAsStoredAreTheFileHdf5Writes) {
  const Job job = parse_job("", "fake.toml");
  const SweepMeta meta = meta_of(job);
  const auto chunk_files = write_chunk_files(dir_.string(), job, meta);
  write_shard(path("hdf5.h5"), job, meta, chunk_files, nullptr);
  write_shard(path("workers.h5"), job, meta, chunk_files, two_threads());
  // The same datasets, shapes, types and values (read through HDF5, checksums verified).
  pw_test::expect_same_datasets(path("hdf5.h5"), path("workers.h5"));
  EXPECT_EQ(pw_test::root_attributes(path("hdf5.h5")).size(), pw_test::root_attributes(path("workers.h5")).size());

  const hid_t a = H5Fopen(path("hdf5.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t b = H5Fopen(path("workers.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(a, 0);
  ASSERT_GE(b, 0);
  for (const char* name : kStepArrays) {
    SCOPED_TRACE(name);
    const std::string n = std::string("trajectories/") + name;
    // As created: one design per chunk, Fletcher32 only, never filled.
    EXPECT_EQ(layout_of(a, n), layout_of(b, n));
    EXPECT_EQ(layout_of(b, n).rfind("1 21 ", 0), 0u) << layout_of(b, n);
    EXPECT_NE(layout_of(b, n).find("filter " + std::to_string(H5Z_FILTER_FLETCHER32) + " fill"), std::string::npos);
    // Every stored chunk, byte for byte (data and checksum).
    const hid_t da = H5Dopen2(a, n.c_str(), H5P_DEFAULT), db = H5Dopen2(b, n.c_str(), H5P_DEFAULT);
    const std::vector<hsize_t> dims = h5::shape(da);
    ASSERT_EQ(dims[0], 100u);  // designs 0, 3, ..., 297
    std::vector<hsize_t> offset(dims.size(), 0);
    for (hsize_t row = 0; row < dims[0]; ++row) {
      offset[0] = row;
      const EncodedChunk ca = read_encoded_chunk(da, offset), cb = read_encoded_chunk(db, offset);
      ASSERT_FALSE(ca.bytes.empty()) << row;
      EXPECT_TRUE(ca.bytes == cb.bytes && ca.filter_mask == cb.filter_mask) << "chunk of row " << row;
    }
    H5Dclose(da);
    H5Dclose(db);
  }
  H5Fclose(a);
  H5Fclose(b);

  // Read back as a shard is read (verified): the steps given.
  PartialReader r(path("workers.h5"));
  EXPECT_EQ(r.info().n_steps, 100u);
  r.verify(meta.chunk_size, meta);
  StackedSteps got;
  r.read_steps(128, 256, got);
  const ChunkResult want = chunk_of(1);
  EXPECT_EQ(got.design, want.steps.design);
  EXPECT_EQ(got.q, want.steps.q);
  EXPECT_EQ(got.supporting, want.steps.supporting);
  EXPECT_EQ(got.reaction, want.steps.reaction);
}

// A step that fails its checks is not handed over: out of its domain, a chunk failing its
// Fletcher32, a supporting value that is not 0/1 under a valid checksum.
TEST_F(PartialSteps, DamagedStepsAreRefusedAndNothingHandedOver) {
  const Job job = parse_job("", "fake.toml");
  SweepMeta meta = meta_of(job);
  const auto good = write_chunk_files(dir_.string(), job, meta);
  StoredSteps stored;
  PartialReader(good[1]).read_stored_steps(128, 256, stored, two_threads());
  ASSERT_EQ(stored.count(), chunk_of(1).steps.count());
  ASSERT_EQ(stored.chunks.size(), 8u);

  meta.v_max = 0.05;  // below some stored speeds: those steps are out of their domain
  fs::create_directories(path("slow"));
  const auto slow = write_chunk_files(path("slow"), job, meta);
  {
    PartialReader r(slow[0]);
    StackedSteps got;
    EXPECT_THROW(r.read_steps(0, 128, got), DamagedFile);
    EXPECT_EQ(got.count(), 0u);
    EXPECT_TRUE(got.q.empty());
    EXPECT_THROW(r.read_stored_steps(0, 128, stored, two_threads()), DamagedFile);
    EXPECT_EQ(stored.count(), 0u);
  }

  // One byte of a q chunk flipped (its checksum left), one supporting value 2 (checksum redone).
  auto rewrite = [&](const std::string& file, const char* name, std::size_t byte, bool keep_checksum) {
    const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    const hid_t ds = H5Dopen2(f, (std::string("trajectories/") + name).c_str(), H5P_DEFAULT);
    std::vector<hsize_t> offset(h5::shape(ds).size(), 0);
    offset[0] = 3;
    EncodedChunk c = read_encoded_chunk(ds, offset);
    if (keep_checksum) {
      c.bytes[byte] ^= 0x10;
    } else {
      std::vector<std::uint8_t> raw(c.bytes.begin(), c.bytes.end() - 4);
      raw[byte] = 2;
      ChunkCodec codec;
      codec.element_size = 1;
      codec.shuffle = false;
      codec.compression = ChunkCompression::None;
      c = encode_chunk(codec, raw);
    }
    write_encoded_chunk(ds, offset, c);
    H5Dclose(ds);
    H5Fclose(f);
  };
  rewrite(good[1], "q", 100, true);
  rewrite(good[2], "supporting", 17, false);
  for (const auto& [file, lo, words] : std::vector<std::tuple<std::string, std::uint64_t, std::string>>{
           {good[1], 128, "Fletcher32"}, {good[2], 256, "not 0/1"}}) {
    SCOPED_TRACE(file);
    PartialReader r(file);
    try {
      r.read_stored_steps(lo, lo + 128, stored, two_threads());
      ADD_FAILURE() << "not refused";
    } catch (const DamagedFile& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
    }
    EXPECT_EQ(stored.count(), 0u);
    StackedSteps got;
    EXPECT_THROW(r.read_steps(lo, lo + 128, got), DamagedFile);  // HDF5's read refuses them too
  }
}

}  // namespace
}  // namespace pw
