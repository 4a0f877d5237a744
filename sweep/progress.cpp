#include "sweep/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>

namespace pw {
namespace {
double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
std::string hms(double s) {
  if (!(s >= 0) || s > 1e8) return "--:--";
  auto t = static_cast<long long>(s + 0.5);
  char buf[32];
  if (t >= 3600) std::snprintf(buf, sizeof buf, "%lld:%02lld:%02lld", t / 3600, t / 60 % 60, t % 60);
  else std::snprintf(buf, sizeof buf, "%lld:%02lld", t / 60, t % 60);
  return buf;
}
// 1234567 -> "1,234,567"
std::string grouped(std::uint64_t n) {
  const std::string digits = std::to_string(n);
  std::string s;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) s += ',';
    s += digits[i];
  }
  return s;
}
}  // namespace

std::string progress_start_line(const std::string& label, const ProgressStart& s) {
  std::string line = label + ": " + grouped(s.designs) + " designs in " + grouped(s.chunks) +
                     (s.chunks == 1 ? " chunk" : " chunks");
  if (s.chunks_reused > 0) line += " (" + grouped(s.chunks_reused) + " done by an earlier run)";
  return line + ", " + std::to_string(s.threads) + (s.threads == 1 ? " thread" : " threads");
}

double Progress::log_interval_seconds() {
  if (const char* e = std::getenv("PIPEWALKER_PROGRESS_SECONDS")) {
    char* end = nullptr;
    const double v = std::strtod(e, &end);
    if (end != e && v > 0 && v < 1e6) return v;
  }
  return 10.0;
}

Progress::Progress(std::string label, std::uint64_t total, bool quiet, std::optional<ProgressStart> start)
    : label_(std::move(label)), total_(total), quiet_(quiet), tty_(::isatty(2) == 1), start_(now()) {
  if (!quiet_ && start) {
    std::fprintf(stderr, "%s\n", progress_start_line(label_, *start).c_str());
    std::fflush(stderr);
  }
  if (!quiet_ && total_ > 0) thread_ = std::thread([this] { loop(); });
}

Progress::~Progress() { finish(); }

void Progress::finish() {
  {
    std::lock_guard lock(m_);
    if (stopping_) return;
    stopping_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
  if (quiet_ || total_ == 0) return;
  if (tty_ && printed_) {
    print(true);
    std::fputc('\n', stderr);
  } else if (!tty_) {
    print(true);  // the closing line of a log
  }
}

void Progress::loop() {
  const auto period = tty_ ? std::chrono::duration<double>(0.2) : std::chrono::duration<double>(log_interval_seconds());
  std::unique_lock lock(m_);
  while (!cv_.wait_for(lock, period, [this] { return stopping_; })) print(false);
}

void Progress::print(bool final) {
  const std::uint64_t done = std::min(done_.load(std::memory_order_relaxed), total_);
  const double el = now() - start_;
  const double rate = el > 0 ? double(done) / el : 0.0;
  const double eta = rate > 0 ? double(total_ - done) / rate : -1.0;
  const double frac = total_ ? double(done) / double(total_) : 1.0;
  if (tty_) {
    constexpr int width = 30;
    int fill = int(frac * width);
    std::string bar(std::size_t(fill), '#');
    bar.resize(width, '.');
    std::fprintf(stderr, "\r%s [%s] %5.1f%% %llu/%llu  %.0f designs/s  %s %s\x1b[K", label_.c_str(), bar.c_str(),
                 100 * frac, static_cast<unsigned long long>(done), static_cast<unsigned long long>(total_), rate,
                 final ? "elapsed" : "ETA", final ? hms(el).c_str() : hms(eta).c_str());
  } else {
    std::fprintf(stderr, "%s: %s/%s designs (%.1f%%), %.0f designs/s, %s %s\n", label_.c_str(), grouped(done).c_str(),
                 grouped(total_).c_str(), 100 * frac, rate, final ? "elapsed" : "ETA",
                 final ? hms(el).c_str() : hms(eta).c_str());
  }
  std::fflush(stderr);
  printed_ = true;
}

}  // namespace pw
