// pipewalker/sweep/work_dir.cpp — stages 1-3 of a run: an existing output, the locked chunk directory, the chunks an earlier run finished.
#include "sweep/run_stages.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <set>

#include "io/fingerprint.hpp"
#include "io/output_safety.hpp"
#include "sweep/manifest.hpp"

namespace pw::sweep_run {
namespace fs = std::filesystem;

DirLock::DirLock(const std::string& dir) {
  const std::string p = (fs::path(dir) / "LOCK").string();
  fd_ = ::open(p.c_str(), O_CREAT | O_RDWR, 0644);
  if (fd_ < 0) throw std::runtime_error("cannot create " + p);
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd_);
    fd_ = -1;
    throw InputError("another pipewalker run is writing '" + dir + "'");
  }
}

DirLock::~DirLock() {
  if (fd_ >= 0) ::close(fd_);
}

namespace {

// A finished output taken as done by --resume: of this version, and verified in full (every
// chunk's checksum, the values' domains); otherwise refused, naming the file (exit 2).
void verify_finished_output(const RunPlan& r) {
  const auto versions = read_file_versions(r.out);
  if (versions) require_same_version(r.out, versions->pipewalker_version, versions->format_version, "resume");
  try {
    if (r.part.whole()) {
      (void)read_sweep_file(r.out);
    } else {
      PartialReader reader(r.out);
      const PartialInfo& info = reader.info();
      if (info.chunk_file || info.part != r.part || info.chunks != r.chunks || info.meta.n_designs != r.meta.n_designs ||
          info.meta.chunk_size != r.meta.chunk_size)
        throw DamagedFile(r.out, "it does not hold the chunks of shard " + r.part.text() + " of this job");
      reader.verify(r.meta.chunk_size, r.meta);
      reader.verify_checksums(false);
    }
  } catch (const InputError& e) {
    throw InputError(std::string(e.what()) + "; --resume takes a finished output as done only when it is whole: " +
                     "use --force to compute it again");
  }
}

bool has_chunk_files(const std::string& dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    auto name = e.path().filename().string();
    if (name.rfind("chunk-", 0) == 0 && e.path().extension() == ".h5") return true;
  }
  return false;
}

std::string describe_manifest(const std::optional<Manifest>& m) {
  if (!m) return "no MANIFEST";
  return "job " + (m->job_path.empty() ? std::string("?") : m->job_path) + ", fingerprint " + m->fingerprint +
         ", shard " + m->shard;
}

}  // namespace

// Stage 1: an existing output. With --resume, a finished run of this job and this part is done;
// a file of this job holding another part (a shard for a whole run, or the reverse) is refused.
bool output_already_done(const RunPlan& r, const SweepOptions& opt, SweepSummary& sum) {
  std::error_code ec;
  if (!fs::exists(r.out, ec) || opt.force) return false;
  if (opt.resume && read_root_string_attribute(r.out, "job_fingerprint") == r.fp) {
    const std::string kind = read_root_string_attribute(r.out, "kind").value_or("");
    const std::string shard = read_root_string_attribute(r.out, "shard").value_or(kind == "sweep" ? "whole" : "?");
    const bool mine = r.part.whole() ? kind == "sweep" && shard == "whole"
                                     : kind == "sweep_partial" && shard == r.part.text();
    if (!mine)
      throw InputError("output '" + r.out + "' holds " + (shard == "whole" ? std::string("the whole sweep") : "shard " + shard) +
                       " of this job, not " + (r.part.whole() ? std::string("the whole sweep") : "shard " + r.part.text()) +
                       ": refusing to take one for the other; choose another -o or use --force");
    verify_finished_output(r);
    if (is_owned_directory(r.dir)) {  // left by a run stopped right after its rename
      DirLock l(r.dir);
      try {
        remove_owned_directory(r.dir);
      } catch (const std::runtime_error& e) {  // the user's files in it stay
        std::fprintf(stderr, "pipewalker: warning: %s\n", e.what());
      }
    }
    sum.chunks_total = sum.chunks_done = r.chunks.size();
    return true;
  }
  if (opt.resume)  // a finished file of another version: say so, naming both
    if (const auto v = read_root_string_attribute(r.out, "pipewalker_version"); v && *v != PIPEWALKER_VERSION)
      require_same_version(r.out, *v, kFileFormatVersion, "resume");
  throw InputError("output '" + r.out + "' exists; use --force to overwrite");
}

// Stage 2: the chunk directory: reused (--resume), refused, or started over (--force). Only a
// directory pipewalker made (its marker inside) is reused or emptied; the user's directory, or a
// symlink to one, is refused untouched. A damaged or missing MANIFEST, or another version's, is
// named; --force discards the run in pipewalker's own directory.
std::unique_ptr<DirLock> open_work_dir(const RunPlan& r, const Job& job, const SweepOptions& opt) {
  const std::string shard = shard_text(opt.shard_index, opt.shard_count);
  const Manifest mine{r.fp, job.path, shard, r.meta.n_designs, r.meta.chunk_size, PIPEWALKER_VERSION, kFileFormatVersion};
  std::unique_ptr<DirLock> lock;
  std::error_code ec;
  if (fs::exists(r.dir, ec) || fs::is_symlink(r.dir, ec)) {
    require_owned_directory(r.dir, opt.force ? "empty" : "resume in");
    lock = std::make_unique<DirLock>(r.dir);  // refused while another run writes it
    std::optional<Manifest> m;
    std::string damaged;
    try {
      m = read_manifest(r.dir);
    } catch (const InputError& e) {
      damaged = e.what();
    }
    const bool empty_own = damaged.empty() && !m && !has_chunk_files(r.dir);
    const bool versions_ok = m && m->pipewalker_version == PIPEWALKER_VERSION && m->format_version == kFileFormatVersion;
    const bool same = empty_own || (versions_ok && m->fingerprint == r.fp && m->n_designs == r.meta.n_designs &&
                                    m->chunk_size == r.meta.chunk_size && m->shard == shard);
    if (opt.resume && same) {
      // continue
    } else if (!opt.force) {
      if (!damaged.empty()) throw InputError(damaged);
      if (!m)
        throw InputError("'" + r.dir + "' holds chunk files but no MANIFEST (removed, or the run was killed while " +
                         "starting): which run they belong to is unknown; use --force to discard them");
      if (!versions_ok)
        require_same_version(manifest_path(r.dir), m->pipewalker_version, m->format_version,
                             opt.resume ? "resume" : "reuse");
      if (same)
        throw InputError("an interrupted run of this job is in '" + r.dir +
                         "': use --resume to continue or --force to start over");
      throw InputError("'" + r.dir + "' holds an interrupted run of a different job (" + describe_manifest(m) +
                       "; this job: " + job.path + ", fingerprint " + r.fp + ", shard " + shard + "): refusing to " +
                       (opt.resume ? "resume" : "overwrite") + "; use --force to discard it");
    } else {
      empty_owned_directory(r.dir, {"LOCK"});
    }
  } else {
    create_owned_directory(r.dir);
    lock = std::make_unique<DirLock>(r.dir);
  }
  write_manifest(r.dir, mine);
  return lock;
}

// Stage 3: the chunks an earlier run finished, each read in full and verified; a damaged one
// is named, removed and computed again. Returns the chunks still to compute.
std::vector<std::uint64_t> reuse_finished_chunks(const RunPlan& r, ChunkSource& src, SweepSummary& sum,
                                                 double& resumed_compute) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(r.dir))
    if (e.path().extension() == ".tmp" && is_owned_entry_name(e.path().filename().string()))
      fs::remove(e.path(), ec);  // a chunk file or MANIFEST a killed run did not commit
  std::vector<std::uint64_t> todo;
  for (std::uint64_t c : r.chunks) {
    const std::string p = chunk_path(r.dir, c);
    if (!fs::exists(p, ec)) {
      todo.push_back(c);
      continue;
    }
    try {
      auto reader = std::make_unique<PartialReader>(p);
      const PartialInfo& info = reader->info();
      if (info.meta.fingerprint != r.meta.fingerprint)
        throw InputError("'" + p + "' belongs to a different job (fingerprint " + fingerprint_hex(info.meta.fingerprint) +
                         ", expected " + r.fp + "): use --force to discard '" + r.dir + "'");
      if (!info.chunk_file || info.part != r.part || info.chunks != std::vector<std::uint64_t>{c} ||
          info.meta.n_designs != r.meta.n_designs || info.meta.chunk_size != r.meta.chunk_size ||
          info.meta.trajectories != r.meta.trajectories || info.meta.n_samples != r.meta.n_samples)
        throw DamagedFile(p, "it is not chunk " + std::to_string(c) + " of this run");
      if (info.pipewalker_version != PIPEWALKER_VERSION || info.format_version != kFileFormatVersion)
        throw DamagedFile(p, "it was written by pipewalker " +
                                 (info.pipewalker_version.empty() ? std::string("(unknown version)") : info.pipewalker_version) +
                                 " (file format " + std::to_string(info.format_version) + "), not this one");
      reader->verify(r.meta.chunk_size, r.meta);
      sum.skipped += r.plan.end(c) - r.plan.begin(c);
      resumed_compute += info.chunk_compute_seconds.at(0);
      src.add(std::move(reader), false);
    } catch (const DamagedFile& e) {
      std::fprintf(stderr, "pipewalker: %s: computing chunk %llu again\n", e.what(), static_cast<unsigned long long>(c));
      fs::remove(p, ec);
      todo.push_back(c);
    }
  }
  // An earlier run's output in the directory (a whole "all" run's part file) that no chunk file
  // kept refers to holds nothing to reuse: it goes.
  std::set<std::string> referred;
  for (const auto& f : src.files) referred.insert(f.part_file);
  for (const auto& e : fs::directory_iterator(r.dir))
    if (const std::string name = e.path().filename().string(); !referred.count(name)) remove_run_part_file(r.dir, name);
  return todo;
}

}  // namespace pw::sweep_run
