#include "io/encoded_steps.hpp"

#include "io/hdf5.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <optional>
#include <cstring>
#include <stdexcept>
#include <string>

#include "io/output_safety.hpp"

namespace pw {

namespace {

struct Id {
  hid_t id = -1;
  herr_t (*close)(hid_t) = nullptr;
  Id(hid_t i, herr_t (*c)(hid_t), const std::string& what) : id(i), close(c) {
    if (i < 0) h5::fail(what);  // h5::H5Error, with the OS's reason
  }
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;
  ~Id() {
    if (id >= 0) close(id);
  }
  operator hid_t() const { return id; }
};

void check(herr_t r, const std::string& what) {
  if (r < 0) h5::fail(what);
}

constexpr const char* kGroup = "encoded_steps";

template <class T> hid_t file_type();
template <> hid_t file_type<std::uint64_t>() { return H5T_STD_U64LE; }
template <class T> hid_t mem_type();
template <> hid_t mem_type<std::uint64_t>() { return H5T_NATIVE_UINT64; }

// A 1-d dataset, chunked with Fletcher32 (extendible, so it may be empty).
template <class T>
void write_vector(hid_t loc, const std::string& name, const std::vector<T>& v) {
  const hsize_t n = v.size(), maxn = H5S_UNLIMITED;
  const hsize_t chunk = std::clamp<hsize_t>(n, 1, (hsize_t(1) << 20) / sizeof(T));
  Id space(H5Screate_simple(1, &n, &maxn), H5Sclose, "create dataspace");
  Id dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "create property list");
  check(H5Pset_chunk(dcpl, 1, &chunk), "set chunk");
  check(H5Pset_fletcher32(dcpl), "set fletcher32");
  Id ds(H5Dcreate2(loc, name.c_str(), file_type<T>(), space, H5P_DEFAULT, dcpl, H5P_DEFAULT), H5Dclose,
        "create dataset " + name);
  if (n > 0) check(H5Dwrite(ds, mem_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), "write " + name);
}

template <class T>
std::vector<T> read_vector(hid_t loc, const std::string& name) {
  Id ds(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), H5Dclose, "open dataset " + name);
  Id space(H5Dget_space(ds), H5Sclose, "get dataspace");
  if (H5Sget_simple_extent_ndims(space) != 1) throw std::runtime_error(name + ": not 1-d");
  std::vector<T> v(std::size_t(H5Sget_simple_extent_npoints(space)));
  if (!v.empty())  // checksums verified by the pipeline
    check(H5Dread(ds, mem_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), "read " + name + " (damaged?)");
  return v;
}

// The completed chunks of every array as one table: a row per chunk (kChunkColumns below), the
// arrays' rows one after another in the arrays' order. A 2-d dataset, chunked with Fletcher32
// (extendible in rows, so it may be empty).
enum ChunkColumn : std::size_t { kArray, kChunk, kAddress, kSize, kFilterMask, kFletcher32, kChunkColumns };
constexpr const char* kChunkTable = "chunks";

void write_table(hid_t loc, const char* name, const std::vector<std::uint64_t>& v) {
  const hsize_t dims[2] = {v.size() / kChunkColumns, kChunkColumns}, maxdims[2] = {H5S_UNLIMITED, kChunkColumns};
  const hsize_t chunk[2] = {std::clamp<hsize_t>(dims[0], 1, (hsize_t(1) << 20) / (8 * kChunkColumns)), kChunkColumns};
  Id space(H5Screate_simple(2, dims, maxdims), H5Sclose, "create dataspace");
  Id dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "create property list");
  check(H5Pset_chunk(dcpl, 2, chunk), "set chunk");
  check(H5Pset_fletcher32(dcpl), "set fletcher32");
  Id ds(H5Dcreate2(loc, name, H5T_STD_U64LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT), H5Dclose,
        std::string("create dataset ") + name);
  if (!v.empty()) check(H5Dwrite(ds, H5T_NATIVE_UINT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), std::string("write ") + name);
}

std::vector<std::uint64_t> read_table(hid_t loc, const char* name) {
  Id ds(H5Dopen2(loc, name, H5P_DEFAULT), H5Dclose, std::string("open dataset ") + name);
  Id space(H5Dget_space(ds), H5Sclose, "get dataspace");
  hsize_t dims[2] = {0, 0};
  if (H5Sget_simple_extent_ndims(space) != 2 || H5Sget_simple_extent_dims(space, dims, nullptr) != 2 ||
      dims[1] != kChunkColumns)
    throw std::runtime_error(std::string(name) + ": not a table of " + std::to_string(kChunkColumns) + " columns");
  const std::size_t n_values = std::size_t(dims[0]) * kChunkColumns;
  std::vector<std::uint64_t> v(n_values);
  if (!v.empty())  // checksums verified by the pipeline
    check(H5Dread(ds, H5T_NATIVE_UINT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), std::string("read ") + name + " (damaged?)");
  return v;
}

void set_u64(hid_t obj, const char* name, std::uint64_t v) {
  Id space(H5Screate(H5S_SCALAR), H5Sclose, "create dataspace");
  Id a(H5Acreate2(obj, name, H5T_STD_U64LE, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose, std::string("create ") + name);
  check(H5Awrite(a, H5T_NATIVE_UINT64, &v), std::string("write ") + name);
}

std::uint64_t get_u64(hid_t obj, const char* name) {
  if (H5Aexists(obj, name) <= 0) throw std::runtime_error(std::string("attribute ") + name + " missing");
  Id a(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose, std::string("open ") + name);
  std::uint64_t v = 0;
  check(H5Aread(a, H5T_NATIVE_UINT64, &v), std::string("read ") + name);
  return v;
}

}  // namespace


std::vector<StackedArray> trajectory_arrays(int n_samples, std::size_t n_parameters, std::size_t grid_rank,
                                           bool float32) {
  const std::size_t ns = std::size_t(std::max(n_samples, 1));
  const StackedType f = float32 ? StackedType::F32 : StackedType::F64;
  const std::uint64_t R = trajectory_chunk_rows(ns * 8 * 3 * 8);  // reaction, the widest, at float64
  const std::uint64_t S = kSmallArrayChunkRows;
  return {
      {"speed", 1, StackedType::F64, S},
      {"t", ns, f, R},
      {"q", ns * 16, f, R},
      {"qdot", ns * 16, f, R},
      {"qddot", ns * 16, f, R},
      {"torque", ns * 16, f, R},
      {"foot", ns * 16, f, R},
      {"reaction", ns * 24, f, R},
      {"supporting", ns * 8, StackedType::U8, R},
      {"design_values", std::max<std::size_t>(n_parameters, 1), StackedType::F64, S},
      {"derived_values", 5, StackedType::F64, S},
      {"grid_index", std::max<std::size_t>(grid_rank, 1), StackedType::I64, S},
  };
}

std::vector<std::uint64_t> read_encoded_design(hid_t loc) {
  Id g(H5Gopen2(loc, kGroup, H5P_DEFAULT), H5Gclose, "open group encoded_steps");
  return read_vector<std::uint64_t>(g, "design");
}

std::string read_encoded_part_file(hid_t loc) {
  Id g(H5Gopen2(loc, kGroup, H5P_DEFAULT), H5Gclose, "open group encoded_steps");
  return h5::get_attr_string(g, "part_file").value_or("");
}

bool has_encoded_steps(hid_t loc) { return H5Lexists(loc, kGroup, H5P_DEFAULT) > 0; }

void write_encoded_steps(hid_t loc, const std::vector<StackedArray>& arrays, const EncodedSteps& s) {
  if (s.runs.size() != arrays.size() || s.addresses.size() != arrays.size())
    throw std::logic_error("encoded steps: one run and one address list per stacked array expected");
  if (!is_run_part_file_name(s.part_file)) throw std::logic_error("encoded steps: no part file to refer to");
  Id g(H5Gcreate2(loc, kGroup, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, "create group encoded_steps");
  set_u64(g, "first_row", s.first_row);
  set_u64(g, "n_rows", s.n_rows);
  h5::set_attr(g, "part_file", s.part_file);
  if (s.design.size() != s.n_rows) throw std::logic_error("encoded steps: one design index per row expected");
  write_vector(g, "design", s.design);
  std::vector<std::uint64_t> table;  // kChunkColumns a completed chunk
  for (std::size_t a = 0; a < arrays.size(); ++a) {
    const auto& chunks = s.runs[a].chunks;
    if (s.addresses[a].size() != chunks.size()) throw std::logic_error("encoded steps: one address per completed chunk");
    for (std::size_t k = 0; k < chunks.size(); ++k) {
      const EncodedChunk& c = chunks[k];
      if (c.bytes.size() < 4) throw std::logic_error("encoded chunk without its checksum");
      const std::uint64_t row[kChunkColumns] = {a, s.runs[a].first_chunk + k, s.addresses[a][k], c.bytes.size(),
                                                c.filter_mask, stored_fletcher32(c.bytes)};
      table.insert(table.end(), row, row + kChunkColumns);
    }
  }
  write_table(g, kChunkTable, table);
}

namespace {
// The part file a chunk file refers to, opened for reading: a name pipewalker gives its part
// files, a regular file in `dir` (not a link). Throws std::runtime_error naming it.
class PartFileReader {
 public:
  PartFileReader(const std::string& dir, const std::string& name) : path_(dir + "/" + name) {
    if (!is_run_part_file_name(name)) throw std::runtime_error("it refers to '" + name + "', not a part file's name");
    fd_ = ::open(path_.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
    if (fd_ < 0) throw std::runtime_error("its trajectories are in '" + path_ + "', which cannot be read: " + std::strerror(errno));
    struct stat st {};
    if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) throw std::runtime_error("'" + path_ + "' is not a regular file");
    size_ = std::uint64_t(st.st_size);
  }
  ~PartFileReader() {
    if (fd_ >= 0) ::close(fd_);
  }
  PartFileReader(const PartFileReader&) = delete;
  PartFileReader& operator=(const PartFileReader&) = delete;
  const std::string& path() const { return path_; }
  // `n` bytes at `address`, or why not.
  std::string read(std::uint64_t address, std::uint64_t n, std::vector<std::uint8_t>& out) const {
    if (address > size_ || n > size_ - address) return "past its end (" + std::to_string(size_) + " bytes)";
    out.resize(n);
    std::uint64_t got = 0;
    while (got < n) {
      const ssize_t k = ::pread(fd_, out.data() + got, n - got, off_t(address + got));
      if (k < 0 && errno == EINTR) continue;
      if (k <= 0) return k < 0 ? std::string(std::strerror(errno)) : std::string("past its end");
      got += std::uint64_t(k);
    }
    return "";
  }

 private:
  std::string path_;
  int fd_ = -1;
  std::uint64_t size_ = 0;
};
}  // namespace

EncodedSteps read_encoded_steps(hid_t loc, const std::vector<StackedArray>& arrays, const ChunkCodec& codec,
                                const std::string& dir) {
  Id g(H5Gopen2(loc, kGroup, H5P_DEFAULT), H5Gclose, "open group encoded_steps");
  EncodedSteps s;
  s.part_file = h5::get_attr_string(g, "part_file").value_or("");
  std::optional<PartFileReader> part;  // opened for the first completed chunk (a chunk may complete none)
  s.first_row = get_u64(g, "first_row");
  s.n_rows = get_u64(g, "n_rows");
  const std::uint64_t end = s.first_row + s.n_rows;
  s.design = read_vector<std::uint64_t>(g, "design");
  if (s.design.size() != s.n_rows) throw std::runtime_error("encoded steps: " + std::to_string(s.design.size()) + " design indices for " + std::to_string(s.n_rows) + " rows");
  for (std::size_t i = 1; i < s.design.size(); ++i)
    if (s.design[i] <= s.design[i - 1]) throw std::runtime_error("encoded steps: design indices not ascending");
  const std::vector<std::uint64_t> table = read_table(g, kChunkTable);
  const std::size_t n_table = table.size() / kChunkColumns;
  std::size_t t = 0;  // the table's next row
  for (std::size_t a = 0; a < arrays.size(); ++a) {
    const StackedArray& arr = arrays[a];
    const std::string& n = arr.name;
    // the rows [first_row, end) complete chunks [first_row / R, end / R): the next `expect` rows
    // of the table, this array's, in chunk order
    const std::uint64_t R = arr.chunk_rows, expect = end / R - s.first_row / R;
    EncodedChunkRun run;
    run.first_chunk = s.first_row / R;
    std::vector<std::uint64_t> addresses;
    for (std::uint64_t k = 0; k < expect; ++k, ++t) {
      const std::uint64_t* row = t < n_table ? table.data() + t * kChunkColumns : nullptr;
      if (!row || row[kArray] != a || row[kChunk] != run.first_chunk + k)
        throw std::runtime_error(n + ": encoded chunks do not match rows " + std::to_string(s.first_row) + ".." +
                                 std::to_string(end));
      EncodedChunk c;
      const std::uint64_t address = row[kAddress], size = row[kSize];
      const std::string what = "chunk " + std::to_string(run.first_chunk + k);
      if (row[kFilterMask] > 0xffffffffu || row[kFletcher32] > 0xffffffffu)
        throw std::runtime_error(n + ": " + what + " has a filter mask or checksum beyond 32 bits (damaged)");
      c.filter_mask = std::uint32_t(row[kFilterMask]);
      // in the part file, where the output got it: read back and checked
      if (size < 4) throw std::runtime_error(n + ": " + what + " is too small to hold its checksum");
      if (!part) part.emplace(dir, s.part_file);
      if (const std::string why = part->read(address, size, c.bytes); !why.empty())
        throw std::runtime_error(n + ": " + what + " at byte " + std::to_string(address) + " of '" + part->path() +
                                 "' cannot be read: " + why);
      if (stored_fletcher32(c.bytes) != row[kFletcher32] || !chunk_checksum_ok(c.bytes))
        throw std::runtime_error(n + ": " + what + " at byte " + std::to_string(address) + " of '" + part->path() +
                                 "' is not the chunk this file recorded (damaged, or another run's file)");
      // The mask's domain: every filter applied; only deflate skips itself (a chunk that did
      // not shrink, then stored raw: its size says so). A rewritten mask is refused here.
      if (c.filter_mask != 0) {
        const ChunkCodec ac = arr.codec(codec);
        const bool deflate_skipped = ac.compression == ChunkCompression::Deflate &&
                                     c.filter_mask == (1u << unsigned(ac.compression_bit())) &&
                                     c.bytes.size() == arr.chunk_bytes() + 4;
        if (!deflate_skipped)
          throw std::runtime_error(n + ": " + what + " has filter mask " + std::to_string(c.filter_mask) +
                                   ", outside its domain (damaged)");
      }
      addresses.push_back(address);
      run.chunks.push_back(std::move(c));
    }
    s.addresses.push_back(std::move(addresses));
    s.runs.push_back(std::move(run));
  }
  if (t != n_table)
    throw std::runtime_error("encoded steps: " + std::to_string(n_table) + " chunks recorded, " + std::to_string(t) +
                             " expected for rows " + std::to_string(s.first_row) + ".." + std::to_string(end));
  return s;
}

}  // namespace pw
