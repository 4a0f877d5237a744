// pipewalker/sweep/progress.hpp — progress on stderr. On a terminal: a bar with rate and ETA,
// redrawn 5 times a second. Without one (a Slurm log, a pipe): a start line (designs, chunks,
// threads), then a line with done/total, rate and ETA every `interval` (default 10 s,
// PIPEWALKER_PROGRESS_SECONDS overrides), and a closing line. A background thread reads an
// atomic counter; workers only add to it.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

namespace pw {

// What the run is about to do, for the start line.
struct ProgressStart {
  std::uint64_t designs = 0;         // in the grid (or this shard)
  std::uint64_t chunks = 0;          // chunks of the grid (or this shard)
  std::uint64_t chunks_reused = 0;   // of those, done by an earlier run
  int threads = 1;
};

// The start line: "LABEL: 290,000 designs in 12 chunks (3 reused from an earlier run), 2 threads".
std::string progress_start_line(const std::string& label, const ProgressStart& start);

class Progress {
 public:
  // `total` designs to compute; `quiet` prints nothing. With `start`, its line is printed first.
  Progress(std::string label, std::uint64_t total, bool quiet, std::optional<ProgressStart> start = std::nullopt);
  ~Progress();  // stops the thread, ends the bar line
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void add(std::uint64_t n) { done_.fetch_add(n, std::memory_order_relaxed); }
  void finish();

  // The log interval without a terminal: PIPEWALKER_PROGRESS_SECONDS if a positive number, else 10 s.
  static double log_interval_seconds();

 private:
  void loop();
  void print(bool final);

  std::string label_;
  std::uint64_t total_;
  bool quiet_, tty_;
  std::atomic<std::uint64_t> done_{0};
  double start_;
  std::mutex m_;
  std::condition_variable cv_;
  bool stopping_ = false;
  bool printed_ = false;
  std::thread thread_;
};

}  // namespace pw
