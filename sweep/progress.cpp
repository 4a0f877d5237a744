#include "sweep/progress.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>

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
}  // namespace

Progress::Progress(std::string label, std::uint64_t total, bool quiet)
    : label_(std::move(label)), total_(total), quiet_(quiet), tty_(::isatty(2) == 1), start_(now()) {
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
  if (!quiet_ && tty_ && printed_) {
    print(true);
    std::fputc('\n', stderr);
  }
}

void Progress::loop() {
  const auto period = tty_ ? std::chrono::milliseconds(200) : std::chrono::milliseconds(5000);
  std::unique_lock lock(m_);
  while (!cv_.wait_for(lock, period, [this] { return stopping_; })) print(false);
}

void Progress::print(bool final) {
  const std::uint64_t done = done_.load(std::memory_order_relaxed);
  const double el = now() - start_;
  const double rate = el > 0 ? double(done) / el : 0.0;
  const double eta = rate > 0 ? double(total_ - std::min(done, total_)) / rate : -1.0;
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
    std::fprintf(stderr, "%s: %llu/%llu designs (%.1f%%), %.0f designs/s, ETA %s\n", label_.c_str(),
                 static_cast<unsigned long long>(done), static_cast<unsigned long long>(total_), 100 * frac, rate,
                 hms(eta).c_str());
  }
  std::fflush(stderr);
  printed_ = true;
}

}  // namespace pw
