// pipewalker/sweep/progress.hpp — progress on stderr: a bar with rate and ETA on a terminal,
// else a log line every ~5 s. A background thread reads an atomic counter.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>

namespace pw {

class Progress {
 public:
  // `total` designs to compute; `quiet` prints nothing.
  Progress(std::string label, std::uint64_t total, bool quiet);
  ~Progress();  // stops the thread, ends the bar line
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void add(std::uint64_t n) { done_.fetch_add(n, std::memory_order_relaxed); }
  void finish();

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
