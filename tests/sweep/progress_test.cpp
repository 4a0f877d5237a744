// sweep/progress without a terminal (a Slurm log): a start line, then lines with rate and ETA
// at a steady interval, then a closing line.
#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "sweep/progress.hpp"

namespace {

namespace fs = std::filesystem;

// Runs f with stderr sent to a file (not a terminal); returns what was written.
template <class F>
std::string capture_stderr(F&& f) {
  const fs::path p = fs::temp_directory_path() / ("pw-progress-" + std::to_string(::getpid()) + ".txt");
  std::fflush(stderr);
  const int saved = ::dup(2);
  const int fd = ::open(p.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  ::dup2(fd, 2);
  ::close(fd);
  f();
  std::fflush(stderr);
  ::dup2(saved, 2);
  ::close(saved);
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  fs::remove(p);
  return ss.str();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> v;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) v.push_back(l);
  return v;
}

TEST(Progress, StartLineThenSteadyRateAndEtaLines) {
  ::setenv("PIPEWALKER_PROGRESS_SECONDS", "0.1", 1);
  EXPECT_EQ(pw::Progress::log_interval_seconds(), 0.1);
  const std::string text = capture_stderr([] {
    pw::Progress p("sweep", 1000, false, pw::ProgressStart{1234567, 12, 3, 2});
    for (int i = 0; i < 10; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(60));
      p.add(50);
    }
    p.finish();
  });
  ::unsetenv("PIPEWALKER_PROGRESS_SECONDS");
  const auto lines = lines_of(text);
  ASSERT_GE(lines.size(), 3u) << text;
  EXPECT_EQ(lines[0], "sweep: 1,234,567 designs in 12 chunks (3 done by an earlier run), 2 threads") << text;
  // ~0.6 s at 0.1 s: about 6 lines with rate and ETA (a loaded machine may drop some).
  int with_eta = 0;
  for (const auto& l : lines) with_eta += l.find("designs/s, ETA ") != std::string::npos;
  EXPECT_GE(with_eta, 3) << text;
  EXPECT_LE(with_eta, 8) << text;
  EXPECT_NE(lines[1].find("sweep: "), std::string::npos) << text;
  EXPECT_NE(lines[1].find("/1,000 designs ("), std::string::npos) << text;
  EXPECT_NE(lines.back().find("sweep: 500/1,000 designs (50.0%)"), std::string::npos) << text;
  EXPECT_NE(lines.back().find("elapsed"), std::string::npos) << text;
  EXPECT_EQ(text.find('\r'), std::string::npos) << "no bar redraws in a log";
}

TEST(Progress, QuietPrintsNothing) {
  const std::string text = capture_stderr([] {
    pw::Progress p("sweep", 10, true, pw::ProgressStart{10, 1, 0, 1});
    p.add(10);
  });
  EXPECT_EQ(text, "");
  EXPECT_EQ(pw::progress_start_line("sweep shard 2/4", {5, 1, 0, 1}), "sweep shard 2/4: 5 designs in 1 chunk, 1 thread");
}

}  // namespace
