// pipewalker/sweep/merge.cpp — shard files assembled into the file a one-machine run writes.
#include "sweep/run.hpp"

#include <algorithm>
#include <filesystem>
#include <map>
#include <memory>

#include "io/fingerprint.hpp"
#include "io/uncertainty_file.hpp"
#include "sweep/run_stages.hpp"
#include "sweep/test_hook.hpp"

namespace pw {
namespace fs = std::filesystem;
using namespace sweep_run;

namespace {

std::vector<std::string> split_overrides(const std::string& s) {
  std::vector<std::string> v;
  if (s.empty()) return v;
  std::size_t p = 0;
  while (true) {
    auto q = s.find('\n', p);
    v.push_back(s.substr(p, q == std::string::npos ? std::string::npos : q - p));
    if (q == std::string::npos) break;
    p = q + 1;
  }
  return v;
}

// The study a shard file holds, from its design_set attribute (none: a grid, a sweep).
Study study_of_file(const std::string& path) {
  const auto set = read_design_set(path);
  if (set && *set == "sensitivity") return Study::Sensitivity;
  if (set && *set == "uncertainty") return Study::Uncertainty;
  return Study::Sweep;
}

}  // namespace

SweepSummary merge_shards(const MergeOptions& opt) {
  const double t_run = now_seconds();
  if (opt.shards.empty()) throw InputError("merge: no shard files given");
  check_test_hook();
  std::error_code ec;
  if (fs::exists(opt.output, ec) && !opt.force)
    throw InputError("output '" + opt.output + "' exists; use --force to overwrite");

  // Read every shard's description; unfinished, damaged and unreadable ones are named.
  std::vector<PartialInfo> infos;
  std::vector<std::string> problems;
  for (const auto& p : opt.shards) {
    if (!fs::exists(p, ec)) {
      if (fs::exists(chunk_directory(p), ec))
        problems.push_back("shard '" + p + "' is unfinished: its interrupted run is in '" + chunk_directory(p) +
                           "' (continue it with pipewalker sweep ... --shard K/N --resume)");
      else
        problems.push_back("shard file '" + p + "' does not exist");
      continue;
    }
    try {
      // Another pipewalker version or file format is refused naming both, also when it cannot
      // be read as this version's shard at all.
      const auto versions = read_file_versions(p);
      const auto same_versions = [&] {
        // a shard without its version is refused like one of another version
        if (versions) require_same_version(p, versions->pipewalker_version, versions->format_version, "merge");
      };
      PartialInfo info;
      try {
        info = read_partial_info(p);
      } catch (const InputError&) {
        same_versions();
        throw;
      }
      same_versions();
      if (info.chunk_file || info.part.whole())
        problems.push_back("'" + p + "' is not a shard file (" + (info.chunk_file ? "a chunk file" : "a whole sweep") + ")");
      else
        infos.push_back(std::move(info));
    } catch (const InputError& e) {
      problems.push_back(e.what());
    }
  }
  auto fail = [&]() {
    std::string msg = "merge refused:";
    for (const auto& p : problems) msg += "\n  " + p;
    throw InputError(msg);
  };
  if (!problems.empty()) fail();

  // One job, one way of sharding it.
  const PartialInfo& first = infos[0];
  for (std::size_t i = 1; i < infos.size(); ++i) {
    const PartialInfo& s = infos[i];
    if (s.meta.fingerprint != first.meta.fingerprint)
      problems.push_back("'" + opt.shards[i] + "' is a shard of a different job (" + s.job_path + ", fingerprint " +
                         fingerprint_hex(s.meta.fingerprint) + ") than '" + opt.shards[0] + "' (" + first.job_path +
                         ", fingerprint " + fingerprint_hex(first.meta.fingerprint) + ")");
    else if (s.part.shard_count != first.part.shard_count || s.meta.chunk_size != first.meta.chunk_size ||
             s.meta.n_chunks != first.meta.n_chunks || s.meta.n_designs != first.meta.n_designs)
      problems.push_back("'" + opt.shards[i] + "' is shard " + s.part.text() + ", not of the same split as '" +
                         opt.shards[0] + "' (of " + std::to_string(first.part.shard_count) + ")");
  }
  if (!problems.empty()) fail();
  const int N = first.part.shard_count;
  std::map<int, std::size_t> by_index;
  for (std::size_t i = 0; i < infos.size(); ++i) {
    auto [it, fresh] = by_index.emplace(infos[i].part.shard_index, i);
    if (!fresh)
      problems.push_back("duplicate shard " + infos[i].part.text() + ": '" + opt.shards[it->second] + "' and '" +
                         opt.shards[i] + "'");
  }
  std::string missing;
  for (int k = 1; k <= N; ++k)
    if (!by_index.count(k)) missing += (missing.empty() ? "" : ", ") + std::to_string(k) + "/" + std::to_string(N);
  if (!missing.empty()) problems.push_back("missing shard(s) " + missing);
  if (!problems.empty()) fail();

  // The job, from the text stored in the shards.
  Job job = parse_job(first.job_text, first.job_path, split_overrides(first.job_overrides));
  job.study = study_of_file(opt.shards[0]);  // the study the shards computed (their design_set)
  if (job_fingerprint(job) != first.meta.fingerprint)
    throw InputError("'" + opt.shards[0] + "': stored job does not reproduce its fingerprint");
  const std::unique_ptr<DesignSet> set = check_sweep_design_set(job);
  const SweepMeta meta = make_meta(job, *set);
  const ChunkPlan plan = plan_of(meta);
  if (meta.n_chunks != first.meta.n_chunks || meta.chunk_size != first.meta.chunk_size)
    throw InputError("'" + opt.shards[0] + "' was cut into chunks differently (another pipewalker version?)");

  ChunkSource src;
  src.plan = plan;
  src.meta = &meta;
  SweepTiming timing;
  for (std::size_t i = 0; i < infos.size(); ++i) {
    const PartialInfo& s = infos[i];
    if (s.chunks != shard_chunks(plan, s.part.shard_index, N))
      problems.push_back("'" + opt.shards[i] + "' does not hold the chunks of shard " + s.part.text());
    timing.threads = std::max(timing.threads, s.threads);
    for (double x : s.chunk_compute_seconds) timing.compute_seconds += x;
  }
  if (!problems.empty()) fail();
  for (const auto& p : opt.shards) {
    auto reader = std::make_unique<PartialReader>(p);
    try {  // every dataset but the step arrays, which are checked as they are copied
      reader->verify_checksums(true);
    } catch (const DamagedFile& e) {
      throw InputError(std::string("merge refused: ") + e.what());
    }
    src.add(std::move(reader), true);
  }

  SweepSummary sum;
  sum.output = opt.output;
  sum.n_designs = meta.n_designs;
  sum.skipped = meta.n_designs;
  sum.chunks_total = sum.chunks_done = meta.n_chunks;
  sum.threads = timing.threads;
  const double t_write = now_seconds();
  timing.run_seconds = t_write - t_run;
  timing.designs_per_second = timing.compute_seconds > 0 ? double(meta.n_designs) / timing.compute_seconds : 0.0;
  // Every shard's data is verified as it is copied: a damaged shard refuses the merge (exit 2).
  try {
    assemble_final(opt.output, job, *set, meta, src, timing, t_write, opt.stop, opt.force);
  } catch (const DamagedFile& e) {
    throw InputError(std::string("merge refused: ") + e.what());
  } catch (const Stopped&) {  // the partial output is removed; the shards are untouched
    sum.interrupted = true;
    sum.run_seconds = now_seconds() - t_run;
    return sum;
  }
  sum.write_seconds = now_seconds() - t_write;
  sum.run_seconds = now_seconds() - t_run;
  return sum;
}

}  // namespace pw
