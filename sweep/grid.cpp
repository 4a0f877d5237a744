#include "sweep/grid.hpp"

#include <algorithm>
#include <limits>
#include <sstream>

namespace pw {
namespace {

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

}  // namespace

SweepGrid::SweepGrid(const SweepSpec& spec, const std::atomic<bool>* stop) {
  auto check_stop = [&](std::size_t i) {
    if ((i & 0xFFFF) == 0 && stop && stop->load(std::memory_order_relaxed)) throw PreparationStopped();
  };
  if (spec.axes.empty() && spec.zip.empty()) throw InputError("[sweep]: no axes given");
  for (const auto& a : spec.axes) {
    const ParameterSpec* p = find_parameter(a.key);
    if (!p) throw InputError("[sweep] axis \"" + a.key + "\": unknown parameter key");
    if (a.values.empty()) throw InputError("[sweep] axis \"" + a.key + "\": no values (empty range or list)");
    for (const auto& prev : axes_)
      if (keys_overlap(prev.key, a.key))
        throw InputError("[sweep] axis \"" + a.key + "\" overlaps axis \"" + prev.key +
                         "\": each parameter may be swept once");
    for (std::size_t i = 0; i < a.values.size(); ++i) {
      check_stop(i);
      if (auto why = check_value(*p, a.values[i]))
        throw InputError("[sweep] axis \"" + a.key + "\": value " + fmt(a.values[i]) + " " + *why);
    }
    // No value twice: a strictly monotone axis (every range) in one pass, others sorted (a copy).
    bool increasing = true, decreasing = true;
    for (std::size_t i = 1; i < a.values.size() && (increasing || decreasing); ++i) {
      check_stop(i);
      increasing = increasing && a.values[i - 1] < a.values[i];
      decreasing = decreasing && a.values[i - 1] > a.values[i];
    }
    if (!increasing && !decreasing) {
      std::vector<double> sorted = a.values;
      if (stop && stop->load()) throw PreparationStopped();
      std::sort(sorted.begin(), sorted.end());
      for (std::size_t i = 1; i < sorted.size(); ++i) {
        check_stop(i);
        if (sorted[i] == sorted[i - 1])
          throw InputError("[sweep] axis \"" + a.key + "\": value " + fmt(sorted[i]) + " appears twice");
      }
    }
    axes_.push_back({a.key, p, a.values});
    std::uint64_t n = a.values.size();
    if (size_ > std::numeric_limits<std::uint64_t>::max() / n / 64)
      throw InputError("[sweep]: grid too large");
    size_ *= n;
    shape_.push_back(n);
  }
  // Zipped axes: one more dimension `zip` (last, fastest); entry k sets value k of every member.
  if (!spec.zip.empty()) {
    const std::size_t m = spec.zip.front().values.size();
    for (const auto& a : spec.zip) {
      const ParameterSpec* p = find_parameter(a.key);
      if (!p) throw InputError("[sweep] zip \"" + a.key + "\": unknown parameter key");
      if (a.values.size() != m || m == 0)
        throw InputError("[sweep] zip \"" + a.key + "\": zipped axes need the same number of values (" + std::to_string(m) + ")");
      for (const auto& prev : axes_)
        if (keys_overlap(prev.key, a.key)) throw InputError("[sweep] zip \"" + a.key + "\" overlaps axis \"" + prev.key + "\"");
      for (const auto& prev : zip_)
        if (keys_overlap(prev.key, a.key)) throw InputError("[sweep] zip \"" + a.key + "\" overlaps zipped \"" + prev.key + "\"");
      for (double v : a.values)
        if (auto why = check_value(*p, v)) throw InputError("[sweep] zip \"" + a.key + "\": value " + fmt(v) + " " + *why);
      zip_.push_back({a.key, p, a.values});
    }
    std::vector<double> index(m);
    for (std::size_t k = 0; k < m; ++k) index[k] = double(k);
    axes_.push_back({"zip", nullptr, std::move(index)});
    if (size_ > std::numeric_limits<std::uint64_t>::max() / m / 64) throw InputError("[sweep]: grid too large");
    size_ *= m;
    shape_.push_back(m);
  }
  strides_.assign(shape_.size(), 1);
  for (std::size_t k = shape_.size(); k-- > 1;) strides_[k - 1] = strides_[k] * shape_[k];
}

void SweepGrid::unravel(std::uint64_t linear, std::span<std::uint64_t> index) const {
  for (std::size_t k = 0; k < shape_.size(); ++k) {
    index[k] = linear / strides_[k];
    linear %= strides_[k];
  }
}

std::vector<std::uint64_t> SweepGrid::unravel(std::uint64_t linear) const {
  std::vector<std::uint64_t> idx(shape_.size());
  unravel(linear, idx);
  return idx;
}

std::uint64_t SweepGrid::ravel(std::span<const std::uint64_t> index) const {
  std::uint64_t l = 0;
  for (std::size_t k = 0; k < shape_.size(); ++k) l += index[k] * strides_[k];
  return l;
}

void SweepGrid::apply(Design& design, std::uint64_t linear) const {
  for (std::size_t k = 0; k < shape_.size(); ++k) {
    const std::uint64_t i = linear / strides_[k];
    if (axes_[k].spec) {
      axes_[k].spec->set(design, axes_[k].values[i]);
    } else {  // the zip dimension
      for (const auto& z : zip_) z.spec->set(design, z.values[i]);
    }
    linear %= strides_[k];
  }
}

bool SweepGrid::sweeps(std::string_view key) const {
  return std::any_of(axes_.begin(), axes_.end(), [&](const GridAxis& a) { return a.spec && keys_overlap(a.key, key); }) ||
         std::any_of(zip_.begin(), zip_.end(), [&](const GridAxis& a) { return keys_overlap(a.key, key); });
}

Design design_at(const Design& base, const SweepGrid& grid, std::uint64_t linear) {
  Design d = base;
  grid.apply(d, linear);
  return d;
}

ChunkPlan plan_chunks(std::uint64_t n_designs, TrajectoryOutput trajectories, int samples, std::uint64_t scenarios) {
  // ~16 chunks for small grids, at least 256 designs (one chunk for the paper's tables); large
  // grids up to ~2^20 samples a chunk: a power of two in [4096, 65536].
  std::uint64_t cap = 4096;
  while (cap < 65536 && 2 * cap * (std::uint64_t(std::max(samples, 1)) + 1) <= (std::uint64_t(1) << 20)) cap *= 2;
  std::uint64_t size = 256;
  while (size < cap && size * 16 < n_designs) size *= 2;
  // k scenarios: a chunk holds k V_exact per design; at most 2^22 of them (32 MiB).
  if (scenarios > 1) size = std::min(size, std::max<std::uint64_t>(1, (std::uint64_t(1) << 22) / scenarios));
  if (trajectories == TrajectoryOutput::All) {
    // keep a chunk's steps under ~64 MB: ~ (samples+1) * 92 doubles per design
    const std::uint64_t per_design = (std::uint64_t(std::max(samples, 1)) + 1) * 92 * 8;
    while (size > 1 && size * per_design > (64u << 20)) size /= 2;
  }
  ChunkPlan plan;
  plan.n_designs = n_designs;
  plan.chunk_size = size;
  plan.n_chunks = (n_designs + size - 1) / size;
  return plan;
}

}  // namespace pw
