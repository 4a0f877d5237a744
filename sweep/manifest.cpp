// pipewalker/sweep/manifest.cpp — see sweep/manifest.hpp.
#include "sweep/manifest.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>

#include "io/job.hpp"
#include "io/output_safety.hpp"

namespace pw {
namespace fs = std::filesystem;

namespace {
constexpr const char* kHeader = "pipewalker sweep chunks";

// A value on one line: backslash, newline and carriage return escaped (\\, \n, \r); a job
// path may hold any of them.
std::string escape_line(const std::string& v) {
  std::string s;
  for (char c : v) {
    if (c == '\\') s += "\\\\";
    else if (c == '\n') s += "\\n";
    else if (c == '\r') s += "\\r";
    else s += c;
  }
  return s;
}

std::string unescape_line(const std::string& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (v[i] != '\\' || i + 1 == v.size()) {
      s += v[i];
      continue;
    }
    const char c = v[++i];
    s += c == 'n' ? '\n' : c == 'r' ? '\r' : c;
  }
  return s;
}
}  // namespace

std::string manifest_path(const std::string& dir) { return (fs::path(dir) / "MANIFEST").string(); }

void write_manifest(const std::string& dir, const Manifest& m) {
  const std::string path = manifest_path(dir), tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << kHeader << "\n"
        << "job_fingerprint " << m.fingerprint << "\n"
        << "n_designs " << m.n_designs << "\n"
        << "chunk_size " << m.chunk_size << "\n"
        << "shard " << m.shard << "\n"
        << "pipewalker_version " << m.pipewalker_version << "\n"
        << "format_version " << m.format_version << "\n"
        << "job_path " << escape_line(m.job_path) << "\n";
    out.flush();
    if (!out) throw std::runtime_error("cannot write '" + tmp + "': " + std::strerror(errno));
  }
  commit_file(tmp, path, true);
}

std::optional<Manifest> read_manifest(const std::string& dir) {
  const std::string path = manifest_path(dir);
  std::error_code ec;
  if (!fs::exists(path, ec)) return std::nullopt;
  std::ifstream in(path);
  if (!in) throw InputError("cannot read '" + path + "': " + std::strerror(errno));
  auto bad = [&](int line, const std::string& what) -> InputError {
    return InputError(path + ":" + std::to_string(line) + ": " + what +
                      " (the file is damaged; use --force to discard the interrupted run in '" + dir + "')");
  };
  std::string line;
  int n = 1;
  if (!std::getline(in, line) || line != kHeader) throw bad(1, "expected the line '" + std::string(kHeader) + "'");
  Manifest m;
  std::set<std::string> seen;
  auto number = [&](const std::string& k, const std::string& v) {
    std::uint64_t x = 0;
    const auto r = std::from_chars(v.data(), v.data() + v.size(), x);
    if (v.empty() || r.ec != std::errc() || r.ptr != v.data() + v.size())
      throw bad(n, "'" + k + "': expected a whole number, got '" + v + "'");
    return x;
  };
  while (std::getline(in, line)) {
    ++n;
    if (line.empty()) continue;
    const auto sp = line.find(' ');
    const std::string k = line.substr(0, sp), v = sp == std::string::npos ? std::string() : line.substr(sp + 1);
    if (k == "job_fingerprint") m.fingerprint = v;
    else if (k == "n_designs") m.n_designs = number(k, v);
    else if (k == "chunk_size") m.chunk_size = number(k, v);
    else if (k == "shard") m.shard = v;
    else if (k == "job_path") m.job_path = unescape_line(v);
    else if (k == "pipewalker_version") m.pipewalker_version = v;
    else if (k == "format_version") m.format_version = static_cast<int>(std::min<std::uint64_t>(number(k, v), 1 << 20));
    else throw bad(n, "unknown key '" + k + "'");
    seen.insert(k);
  }
  for (const char* k : {"job_fingerprint", "n_designs", "chunk_size", "shard"})
    if (!seen.count(k)) throw bad(n, std::string("missing '") + k + "'");
  return m;
}

}  // namespace pw
