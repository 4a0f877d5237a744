// pipewalker/io/partial_file.cpp — chunk files and shard files: writing one, reading and
// verifying it (io/partial_file.hpp).
#include "io/partial_file.hpp"

#include "io/output_safety.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <type_traits>

#include "core/parameters.hpp"
#include "io/step_file.hpp"
#include "io/file_verify.hpp"
#include "io/steps_writer.hpp"
#include "io/sweep_file_parts.hpp"

namespace pw {

using namespace sweep_io;

// ---- partial files -----------------------------------------------------------------------------

struct PartialWriter::Impl {
  hid_t file = -1;
  const SweepMeta* meta = nullptr;  // the caller's, alive for the writer's life (no O(n) copy per file)
  std::vector<std::uint64_t> chunks;
  std::vector<double> chunk_seconds;
  hsize_t n_rows = 0, row = 0;
  FieldSet fields;
  Handle design;
  std::unique_ptr<StepsWriter> steps;
  bool encoded = false;  // steps come encoded (EncodedSteps), kept as they are
  bool whole = false;    // a chunk file: its rows written at once (FieldSet::write_whole)
};

PartialWriter::PartialWriter(hid_t file, const Job& job, const SweepMeta& meta, const SweepPart& part, bool chunk_file,
                             const std::vector<std::uint64_t>& chunks, std::uint64_t n_rows, std::uint64_t n_steps,
                             bool encoded)
    : impl_(new Impl) {
  try {
    auto& I = *impl_;
    I.file = file;
    I.meta = &meta;
    I.chunks = chunks;
    I.n_rows = n_rows;
    I.encoded = encoded;
    const JobFingerprint fp{meta.fingerprint, meta.resolved};
    write_common_attributes(file, "sweep_partial", job, meta.instruction_set, meta.resolved.empty() ? nullptr : &fp);
    meta_attributes(file, meta, part);
    h5::set_attr(file, "part", chunk_file ? "chunk" : "shard");
    if (!part.whole()) {
      h5::set_attr<std::int32_t>(file, "shard_index", part.shard_index);
      h5::set_attr<std::int32_t>(file, "shard_count", part.shard_count);
    }
    write_axis_scales(file, meta, true);
    Handle cds = h5::write_coordinate<std::uint64_t>(file, "chunk", chunks, "1", "chunks of the sweep held by this file");
    // A chunk file holds one chunk, written at once: every dataset one uncompressed HDF5 chunk.
    I.whole = chunk_file && chunks.size() == 1 && n_rows > 0;
    I.design = h5::create_dataset<std::int64_t>(file, "design", {hsize_t(n_rows)},
                                                I.whole ? std::vector<hsize_t>{hsize_t(n_rows)} : std::vector<hsize_t>{});
    h5::describe(I.design, "1", "index of each row's design in the sweep (C order over the coordinates)");
    h5::set_scale(I.design, "design");
    I.fields.create(file, {hsize_t(n_rows)}, meta.n_scenarios, I.whole);
    I.fields.attach({hid_t(I.design)});
    if (I.encoded) {
      h5::set_attr<std::uint64_t>(file, "n_steps", n_steps);
    } else if (meta.trajectories != "none")
      I.steps = std::make_unique<StepsWriter>(file, n_steps, meta.n_samples, std::vector<hsize_t>{},
                                              std::vector<std::string>{},
                                              meta.trajectories == "best" ? "steps of each chunk's best designs"
                                                                          : "steps of every design with V > 0",
                                              false);
  } catch (...) {
    delete impl_;
    throw;
  }
}

PartialWriter::~PartialWriter() { delete impl_; }

void PartialWriter::write_chunk(const ChunkResult& c) {
  auto& I = *impl_;
  const hsize_t n = c.columns.size();
  if (I.row + n > I.n_rows) throw std::logic_error("partial file rows overflow");
  std::vector<std::int64_t> design(n);
  for (hsize_t i = 0; i < n; ++i) design[i] = std::int64_t(c.begin + i);
  if (I.whole) {
    if (I.row != 0 || n != I.n_rows) throw std::logic_error("a chunk file is written at once");
    ChunkCodec codec;
    codec.shuffle = false;
    codec.compression = ChunkCompression::None;
    const std::vector<hsize_t> origin{0};
    write_encoded_chunk(I.design, origin, encode_chunk(codec, {reinterpret_cast<const std::uint8_t*>(design.data()), design.size() * 8}));
    I.fields.write_whole(c.columns);
  } else {
    h5::write_box<std::int64_t>(I.design, {I.row}, {n}, design.data());
    I.fields.write({I.n_rows}, I.row, c.columns);
  }
  if (I.encoded) {
    if (!c.encoded || I.chunks.size() != 1) throw std::logic_error("encoded steps: one chunk with its encoded steps");
    write_encoded_steps(I.file, final_trajectory_arrays(*I.meta), *c.encoded);
  } else if (I.steps && c.stored) {
    I.steps->append_stored(*c.stored);
  } else if (I.steps) {
    I.steps->append(c.steps);
  }
  I.chunk_seconds.push_back(c.compute_seconds);
  I.row += n;
}

void PartialWriter::finish(const SweepTiming& timing) {
  auto& I = *impl_;
  if (I.row != I.n_rows || I.chunk_seconds.size() != I.chunks.size()) throw std::logic_error("partial file incomplete");
  if (I.steps) I.steps->finish();
  I.steps.reset();
  Handle ds = h5::write_dataset<double>(I.file, "chunk_compute_seconds", {hsize_t(I.chunks.size())},
                                        I.chunk_seconds.data(), "s", "compute time of each chunk");
  h5::attach(ds, Handle(h5::open_dataset(I.file, "chunk")), 0);
  ds.reset();
  timing_attributes(I.file, timing);
  h5::set_attr(I.file, "complete", "yes");  // last: a file without it is unfinished
  I.fields = FieldSet{};
  I.design.reset();
}

void write_chunk_file(const std::string& path, const Job& job, const SweepMeta& meta, const SweepPart& part,
                      const ChunkResult& chunk) {
  const std::string tmp = path + ".tmp";
  Handle f;
  try {
    f = h5::create_file(tmp);
    {
      PartialWriter w(f, job, meta, part, true, {chunk.chunk}, chunk.columns.size(), chunk.step_count(),
                      chunk.encoded.has_value());
      w.write_chunk(chunk);
      SweepTiming t;
      t.compute_seconds = chunk.compute_seconds;
      w.finish(t);
    }
    h5::close_file(f, tmp);
  } catch (const h5::H5Error& e) {
    f.reset();
    std::remove(tmp.c_str());
    throw_write_error(path, e);
  } catch (...) {
    f.reset();
    std::remove(tmp.c_str());
    throw;
  }
  try {
    commit_file(tmp, path, true);  // in the run's locked chunk directory: a stale chunk is replaced
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
}

namespace {
PartialInfo read_partial_open(hid_t f) {
  PartialInfo s;
  s.meta = read_meta(f, s.part, true);
  const std::string part = h5::get_attr_string(f, "part").value_or("");
  if (part != "chunk" && part != "shard") throw std::runtime_error("root attribute 'part' is not chunk/shard");
  s.chunk_file = part == "chunk";
  s.threads = h5::get_attr<std::int32_t>(f, "threads").value_or(1);
  s.chunks = h5::read_all<std::uint64_t>(f, "chunk");
  s.chunk_compute_seconds = h5::read_all<double>(f, "chunk_compute_seconds");
  if (s.chunk_compute_seconds.size() != s.chunks.size()) throw std::runtime_error("chunk_compute_seconds has the wrong length");
  std::uint64_t rows = 0;
  for (std::size_t i = 0; i < s.chunks.size(); ++i) {
    const std::uint64_t c = s.chunks[i];
    if (c >= s.meta.n_chunks || (i > 0 && c <= s.chunks[i - 1])) throw std::runtime_error("chunk index out of range");
    rows += std::min(s.meta.n_designs, (c + 1) * s.meta.chunk_size) - c * s.meta.chunk_size;
  }
  {
    Handle d = h5::open_dataset(f, "design");
    const auto sh = h5::shape(d);
    s.n_rows = sh.empty() ? 0 : sh[0];
  }
  if (rows != s.n_rows) throw std::runtime_error("the rows do not match the chunks held");
  s.encoded_steps = has_encoded_steps(f);
  if (s.encoded_steps) s.steps_part_file = read_encoded_part_file(f);
  if (s.encoded_steps && (!s.chunk_file || s.chunks.size() != 1)) throw std::runtime_error("encoded steps outside a chunk file");
  s.n_steps = s.encoded_steps ? h5::get_attr<std::uint64_t>(f, "n_steps").value_or(0) : read_step_index(f).size();
  s.pipewalker_version = h5::get_attr_string(f, "pipewalker_version").value_or("");
  s.format_version = h5::get_attr<std::int32_t>(f, "format_version").value_or(0);
  s.job_text = h5::get_attr_string(f, "job_text").value_or("");
  s.job_path = h5::get_attr_string(f, "job_path").value_or("");
  s.job_overrides = h5::get_attr_string(f, "job_overrides").value_or("");
  return s;
}
}  // namespace

namespace {
// Checks kind and completeness of an open file and reads its description.
PartialInfo read_partial_checked(hid_t f, const std::string& path) {
  const std::string kind = h5::get_attr_string(f, "kind").value_or("");
  if (kind != "sweep_partial")
    throw InputError("'" + path + "' is not a partial sweep file (kind \"" + kind + "\", expected \"sweep_partial\")");
  if (h5::get_attr_string(f, "complete") != "yes") throw DamagedFile(path, "unfinished (no complete = yes)");
  try {
    return read_partial_open(f);
  } catch (const h5::H5Error& e) {
    throw DamagedFile(path, e.what());
  } catch (const std::runtime_error& e) {
    throw DamagedFile(path, e.what());
  }
}
}  // namespace

PartialInfo read_partial_info(const std::string& path) {
  auto f = h5::try_open_file(path);
  if (!f) throw DamagedFile(path, "cannot open it as an HDF5 file");
  return read_partial_checked(*f, path);
}

struct PartialReader::Impl {
  std::string path;
  Handle file;
  PartialInfo info;
  FieldSet fields;
  Handle design;
  std::vector<std::int64_t> step_design;
};

PartialReader::PartialReader(const std::string& path) : impl_(new Impl) {
  try {
    impl_->path = path;
    auto f = h5::try_open_file(path);
    if (!f) throw DamagedFile(path, "cannot open it as an HDF5 file");
    impl_->file = std::move(*f);
    impl_->info = read_partial_checked(impl_->file, path);
    try {
      impl_->fields.open(impl_->file, impl_->info.meta.n_scenarios);
      impl_->fields.check_length(impl_->info.n_rows);
      impl_->design = h5::open_dataset(impl_->file, "design");
      impl_->step_design = read_step_index(impl_->file);
      if (impl_->info.encoded_steps)
        for (std::uint64_t d : read_encoded_design(impl_->file)) impl_->step_design.push_back(std::int64_t(d));
      if (impl_->info.meta.trajectories != "none" && !impl_->info.encoded_steps && !h5::exists(impl_->file, "trajectories"))
        throw std::runtime_error("no /trajectories");
      for (std::size_t i = 1; i < impl_->step_design.size(); ++i)
        if (impl_->step_design[i] <= impl_->step_design[i - 1])
          throw std::runtime_error("trajectory design indices not ascending");
    } catch (const h5::H5Error& e) {
      throw DamagedFile(path, e.what());
    } catch (const std::runtime_error& e) {
      if (dynamic_cast<const InputError*>(&e)) throw;
      throw DamagedFile(path, e.what());
    }
  } catch (...) {
    delete impl_;
    throw;
  }
}
PartialReader::~PartialReader() { delete impl_; }
const PartialInfo& PartialReader::info() const { return impl_->info; }
const std::string& PartialReader::path() const { return impl_->path; }

void PartialReader::read_rows(std::uint64_t row, std::uint64_t n, std::uint64_t first_design, SweepColumns& columns) {
  auto& I = *impl_;
  try {
    if (row + n > I.info.n_rows) throw std::runtime_error("rows out of range");
    I.fields.read({hsize_t(I.info.n_rows)}, row, n, columns);
    std::vector<std::int64_t> design(n);
    h5::read_box<std::int64_t>(I.design, {row}, {n}, design.data());
    for (std::uint64_t i = 0; i < n; ++i)
      if (design[i] != std::int64_t(first_design + i))
        throw std::runtime_error("design index " + std::to_string(design[i]) + " at row " + std::to_string(row + i) +
                                 ", expected " + std::to_string(first_design + i));
  } catch (const h5::H5Error& e) {
    throw DamagedFile(I.path, e.what());
  } catch (const std::runtime_error& e) {
    throw DamagedFile(I.path, e.what());
  }
  if (auto why = check_columns(columns, I.info.meta.v_max, row)) throw DamagedFile(I.path, *why);
}

void PartialReader::read_steps(std::uint64_t lo, std::uint64_t hi, StackedSteps& steps) {
  auto& I = *impl_;
  if (I.info.encoded_steps) throw std::logic_error("read_steps of a chunk file with encoded steps");
  const auto& d = I.step_design;
  const auto b = std::lower_bound(d.begin(), d.end(), std::int64_t(lo));
  const auto e = std::lower_bound(d.begin(), d.end(), std::int64_t(hi));
  if (b == e) return;
  // Into `steps` itself when it is empty (a chunk at a time: its buffers are reused, nothing
  // copied twice); else into a scratch set appended after it is verified.
  const bool in_place = steps.count() == 0;
  StackedSteps scratch;
  StackedSteps& got = in_place ? steps : scratch;
  try {
    try {
      Handle g = h5::open_group(I.file, "trajectories");
      read_steps_rows(g, hsize_t(b - d.begin()), hsize_t(e - b), I.info.meta.n_samples, got);
    } catch (const h5::H5Error& ex) {
      throw DamagedFile(I.path, ex.what());
    } catch (const std::runtime_error& ex) {
      throw DamagedFile(I.path, ex.what());
    }
    if (auto why = check_steps(got, I.info.meta.n_designs, I.info.meta.v_max, true)) throw DamagedFile(I.path, *why);
  } catch (...) {
    if (in_place) steps.clear();  // nothing unverified handed over
    throw;
  }
  if (!in_place)
    for (std::size_t i = 0; i < got.count(); ++i) steps.append(got, i);
}

void PartialReader::read_stored_steps(std::uint64_t lo, std::uint64_t hi, StoredSteps& out, const EncodeRunner& runner) {
  auto& I = *impl_;
  if (I.info.encoded_steps) throw std::logic_error("read_stored_steps of a chunk file with encoded steps");
  const std::vector<StackedArray> layout = partial_step_arrays(I.info.meta.n_samples);
  out.rows.clear();
  out.rows.n_samples = I.info.meta.n_samples;
  out.chunks.assign(layout.size(), {});
  const auto& d = I.step_design;
  const auto b = std::lower_bound(d.begin(), d.end(), std::int64_t(lo));
  const auto e = std::lower_bound(d.begin(), d.end(), std::int64_t(hi));
  if (b == e) return;
  const hsize_t i0 = hsize_t(b - d.begin()), k = hsize_t(e - b);
  auto damaged = [&](const std::string& why) {
    out.rows.clear();
    out.chunks.assign(layout.size(), {});
    return DamagedFile(I.path, why);
  };
  try {
    Handle g = h5::open_group(I.file, "trajectories");
    read_steps_rows(g, i0, k, I.info.meta.n_samples, out.rows, false);
    for (std::size_t a = 0; a < layout.size(); ++a) {
      Handle ds = h5::open_dataset(g, layout[a].name);
      std::vector<hsize_t> shape = h5::shape(ds), offset(shape.size(), 0);
      hsize_t per = 1;
      for (std::size_t r = 1; r < shape.size(); ++r) per *= shape[r];
      if (shape.empty() || shape[0] < i0 + k || per != layout[a].row_values)
        throw std::runtime_error("trajectory array " + layout[a].name + " has the wrong shape");
      out.chunks[a].reserve(std::size_t(k));
      for (hsize_t j = 0; j < k; ++j) {
        offset[0] = i0 + j;
        out.chunks[a].push_back(read_encoded_chunk(ds, offset));
      }
    }
  } catch (const h5::H5Error& ex) {
    throw damaged(ex.what());
  } catch (const std::runtime_error& ex) {
    throw damaged(ex.what());
  }
  if (auto why = check_step_rows(out.rows, I.info.meta.n_designs, I.info.meta.v_max, true)) throw damaged(*why);
  // Every chunk: all filters applied, its size, its Fletcher32, supporting 0/1; on the workers.
  std::mutex m;
  std::string problem;
  runner(std::size_t(k), [&](std::size_t j, ChunkScratch&) {
    for (std::size_t a = 0; a < layout.size(); ++a) {
      const EncodedChunk& c = out.chunks[a][j];
      const std::size_t raw = layout[a].row_bytes();
      std::string why;
      if (c.filter_mask != 0 || c.bytes.size() != raw + 4)
        why = "trajectory array " + layout[a].name + ": a stored chunk of the wrong size";
      else if (!chunk_checksum_ok(c.bytes))
        why = "trajectory array " + layout[a].name + ": a chunk fails its Fletcher32 checksum";
      else if (layout[a].type == StackedType::U8 &&
               std::any_of(c.bytes.begin(), c.bytes.begin() + std::ptrdiff_t(raw), [](std::uint8_t v) { return v > 1; }))
        why = "trajectory " + layout[a].name + " is not 0/1";
      if (!why.empty()) {
        std::lock_guard<std::mutex> lock(m);
        if (problem.empty()) problem = why + " (step " + std::to_string(i0 + j) + ")";
        return;
      }
    }
  });
  if (!problem.empty()) throw damaged(problem);
}

std::uint64_t PartialReader::count_steps(std::uint64_t lo, std::uint64_t hi) const {
  if (impl_->info.encoded_steps) return impl_->info.n_steps;  // one chunk's
  const auto& d = impl_->step_design;
  return std::uint64_t(std::lower_bound(d.begin(), d.end(), std::int64_t(hi)) -
                       std::lower_bound(d.begin(), d.end(), std::int64_t(lo)));
}

EncodedSteps PartialReader::read_encoded(const SweepMeta& meta) {
  auto& I = *impl_;
  if (!I.info.encoded_steps) throw std::logic_error("read_encoded of a file without encoded steps");
  try {
    const std::filesystem::path dir = std::filesystem::path(I.path).parent_path();
    EncodedSteps e = read_encoded_steps(I.file, final_trajectory_arrays(meta), final_trajectory_codec(meta),
                                        dir.empty() ? std::string(".") : dir.string());
    if (e.n_rows != I.info.n_steps) throw std::runtime_error("encoded steps hold " + std::to_string(e.n_rows) + " steps, expected " + std::to_string(I.info.n_steps));
    return e;
  } catch (const h5::H5Error& ex) {
    throw DamagedFile(I.path, ex.what());
  } catch (const std::runtime_error& ex) {
    throw DamagedFile(I.path, ex.what());
  }
}

void PartialReader::verify_checksums(bool except_step_arrays) {
  std::vector<std::string> skip;
  if (except_step_arrays)
    for (const auto& a : partial_step_arrays(impl_->info.meta.n_samples)) skip.push_back("trajectories/" + a.name);
  try {
    verify_every_chunk(impl_->file, [&](const std::string& name) {
      return std::find(skip.begin(), skip.end(), name) != skip.end();
    });
  } catch (const h5::H5Error& e) {
    throw DamagedFile(impl_->path, e.what());
  } catch (const std::runtime_error& e) {
    throw DamagedFile(impl_->path, e.what());
  }
}

std::vector<std::uint64_t> PartialReader::step_designs() const {
  return std::vector<std::uint64_t>(impl_->step_design.begin(), impl_->step_design.end());
}

void PartialReader::verify(std::uint64_t chunk_size, const SweepMeta& meta) {
  const auto& info = impl_->info;
  // Every dataset at the root (the rows, their index and chunk list) and of encoded steps (where
  // their chunks are): each chunk's filter mask, size and Fletcher32, as stored. H5Dread alone
  // would trust a damaged mask that says the checksum was skipped. The steps below are checked
  // as they are read.
  try {
    verify_every_chunk(impl_->file, [](const std::string& name) {
      return name.find('/') != std::string::npos && name.rfind("encoded_steps/", 0) != 0;
    });
  } catch (const h5::H5Error& e) {
    throw DamagedFile(impl_->path, e.what());
  } catch (const std::runtime_error& e) {
    throw DamagedFile(impl_->path, e.what());
  }
  if (info.encoded_steps) {
    SweepColumns cols;
    const std::uint64_t c = info.chunks.at(0), b = c * chunk_size, e = std::min(info.meta.n_designs, b + chunk_size);
    read_rows(0, e - b, b, cols);
    read_encoded(meta);
    return;
  }
  std::uint64_t row = 0;
  SweepColumns cols;
  StackedSteps steps;
  for (std::uint64_t c : info.chunks) {
    const std::uint64_t b = c * chunk_size, e = std::min(info.meta.n_designs, b + chunk_size);
    read_rows(row, e - b, b, cols);
    steps.clear();
    read_steps(b, e, steps);
    row += e - b;
  }
  if (steps.count() + 0 > info.n_steps) throw DamagedFile(impl_->path, "more steps than stored");
}

}  // namespace pw
