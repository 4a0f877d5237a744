// pipewalker/sweep/chunk_source.cpp — where each chunk's results are: the chunk and shard files a
// run or a merge assembles from, read back verified.
#include "sweep/run_stages.hpp"

#include <algorithm>

#include "core/build_info.hpp"

namespace pw::sweep_run {

void ChunkSource::add(File f) {
  std::uint64_t row = 0;
  for (std::size_t i = 0; i < f.chunks.size(); ++i) {
    const std::uint64_t c = f.chunks[i];
    where[c] = {files.size(), row, f.chunk_seconds.at(i)};
    row += plan.end(c) - plan.begin(c);
  }
  files.push_back(std::move(f));
}
void ChunkSource::add(std::unique_ptr<PartialReader> r, bool keep_open) {
  File f;
  f.path = r->path();
  f.chunks = r->info().chunks;
  f.chunk_seconds = r->info().chunk_compute_seconds;
  f.keep_open = keep_open;
  f.step_design = r->step_designs();
  f.instruction_set = r->info().meta.instruction_set;
  f.part_file = r->info().steps_part_file;
  if (keep_open) f.reader = std::move(r);
  add(std::move(f));
}
void ChunkSource::add_written(const std::string& path, const ChunkResult& c) {
  File f;
  f.path = path;
  f.chunks = {c.chunk};
  f.chunk_seconds = {c.compute_seconds};
  f.step_design = c.encoded ? c.encoded->design : c.steps.design;
  f.instruction_set = build_instruction_set();
  if (c.encoded) f.part_file = c.encoded->part_file;
  add(std::move(f));
}
std::string ChunkSource::instruction_sets(const std::vector<std::uint64_t>& computed) const {
  std::map<std::uint64_t, std::string> of;  // chunk -> its build(s), in chunk order
  for (const auto& [c, w] : where) of[c] = files[w.file].instruction_set;
  for (std::uint64_t c : computed) of[c] = build_instruction_set();
  std::vector<std::string> lists;
  for (const auto& [c, list] : of) lists.push_back(list);
  return join_instruction_sets(lists);
}
std::uint64_t ChunkSource::steps_in(std::uint64_t c) const {
  const auto& d = files[where.at(c).file].step_design;
  return std::uint64_t(std::lower_bound(d.begin(), d.end(), plan.end(c)) - std::lower_bound(d.begin(), d.end(), plan.begin(c)));
}
void ChunkSource::read(std::uint64_t c, ChunkResult& out) {
  const Where& w = where.at(c);
  File& f = files[w.file];
  if (!f.reader) f.reader = std::make_unique<PartialReader>(f.path);
  out.chunk = c;
  out.begin = plan.begin(c);
  f.reader->read_rows(w.row, plan.end(c) - plan.begin(c), plan.begin(c), out.columns);
  out.steps.clear();
  out.steps.n_samples = f.reader->info().meta.n_samples;
  out.encoded.reset();
  out.stored.reset();
  if (f.reader->info().encoded_steps) {
    out.encoded = f.reader->read_encoded(*meta);
  } else if (stored_steps) {
    out.stored.emplace();
    f.reader->read_stored_steps(plan.begin(c), plan.end(c), *out.stored, verify_runner);
  } else {
    f.reader->read_steps(plan.begin(c), plan.end(c), out.steps);
  }
  out.compute_seconds = w.seconds;
  if (!f.keep_open) f.reader.reset();
}

}  // namespace pw::sweep_run
