// pipewalker/io/points_csv.cpp — see io/points_csv.hpp.
#include "io/points_csv.hpp"

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <cmath>
#include <string_view>
#include <system_error>
#include <vector>

#include "core/parameters.hpp"
#include "io/key_readers.hpp"
#include "io/text_file.hpp"

namespace pw {
namespace {

std::string_view trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

bool integer_rule(ValueRule r) { return r == ValueRule::Sign || r == ValueRule::PositiveInteger; }

// One field as a double, or the reason it is not one a design can take.
double field_value(std::string_view f, const std::string& path, std::size_t line_no, const std::string& key) {
  const auto at = [&] { return path + ":" + std::to_string(line_no); };
  std::string_view digits = f;
  if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);  // from_chars takes no '+'
  double x = 0;
  const auto r = std::from_chars(digits.data(), digits.data() + digits.size(), x);
  const std::string shown(f);
  if (f.empty() || r.ptr != digits.data() + digits.size() || (r.ec != std::errc() && r.ec != std::errc::result_out_of_range))
    throw InputError(at() + ": " + key + ": expected a number, got '" + shown + "'");
  if (r.ec == std::errc::result_out_of_range) {
    // Beyond double either way: say which, rather than "not finite".
    const bool tiny = digits.find_first_of("eE") != std::string_view::npos &&
                      digits.find('-', digits.find_first_of("eE")) != std::string_view::npos;
    throw InputError(at() + ": " + key + ": '" + shown +
                     (tiny ? "' underflows: its magnitude is below the smallest double (4.9e-324); write 0 if 0 is meant"
                           : "' overflows: its magnitude is above the largest double (1.8e308)"));
  }
  if (!std::isfinite(x)) throw InputError(at() + ": " + key + ": expected a finite number, got '" + shown + "'");
  return x;
}

// The CSV line by line: a file is read in blocks and never held whole (a points file of 10^8
// designs holds their values, not their text), and a line longer than kMaxLine is refused (a
// device that never ends, a binary file).
class CsvReader {
 public:
  static constexpr std::size_t kMaxLine = std::size_t(1) << 20;

  explicit CsvReader(const std::string& path) : path_(path) {
    pl_.source = path;
    pl_.resolved_path = path;
  }

  void line(std::string_view raw) {
    ++line_no_;
    if (line_no_ == 1) raw = without_bom(raw);
    const std::string_view t = trim(raw);
    if (t.empty() || t[0] == '#') return;
    fields_.clear();
    for (std::size_t p = 0;;) {
      const std::size_t c = t.find(',', p);
      fields_.push_back(trim(t.substr(p, c == std::string_view::npos ? std::string_view::npos : c - p)));
      if (c == std::string_view::npos) break;
      p = c + 1;
    }
    if (!header_) {
      header_line();
      return;
    }
    if (fields_.size() != pl_.keys.size())
      throw InputError(at() + ": expected " + std::to_string(pl_.keys.size()) + " values (one per header key), got " +
                       std::to_string(fields_.size()));
    if (pl_.size() >= kMaxSampledPoints) throw InputError(at() + ": more than 10^8 designs");
    for (std::size_t k = 0; k < fields_.size(); ++k) {
      const std::string& key = pl_.keys[k];
      const double x = field_value(fields_[k], path_, line_no_, key);
      if (integer_rule(specs_[k]->rule) && x != std::floor(x))
        throw InputError(at() + ": " + key + ": expected " + std::string(describe_rule(specs_[k]->rule)) +
                         " (an integer), got " + std::string(fields_[k]));
      if (auto why = check_value(*specs_[k], x))
        throw InputError(at() + ": " + key + ": " + *why + ", got " + std::string(fields_[k]));
      pl_.values.push_back(x);
    }
  }

  std::string at() const { return path_ + ":" + std::to_string(line_no_); }
  std::size_t line_no() const { return line_no_; }

  PointList finish() {
    if (!header_)
      throw InputError(path_ + ": empty points file: expected a header line naming the keys, then one design per row");
    if (pl_.size() == 0) throw InputError(path_ + ": no designs: expected one row of numbers per design after the header");
    return std::move(pl_);
  }

 private:
  std::string path_;
  PointList pl_;
  std::vector<const ParameterSpec*> specs_;
  std::vector<std::string_view> fields_;
  std::size_t line_no_ = 0;
  bool header_ = false;

  void header_line() {
    header_ = true;
    for (std::size_t k = 0; k < fields_.size(); ++k) {
      std::string key(fields_[k]);
      if (key.size() >= 2 && key.front() == '"' && key.back() == '"') key = key.substr(1, key.size() - 2);
      if (key.empty()) throw InputError(at() + ": column " + std::to_string(k + 1) + ": empty key in the header");
      const ParameterSpec* spec = find_parameter(key);
      if (!spec)
        throw InputError(at() + ": column " + std::to_string(k + 1) + ": unknown key '" + key + "'" +
                         key_read::nearest_parameter(key) +
                         "; the header names numeric parameters, e.g. robot.l2, gait.s, gait.x2[1]");
      for (const auto& other : pl_.keys)
        if (keys_overlap(other, key))
          throw InputError(at() + ": column " + std::to_string(k + 1) + ": '" + key + "' overlaps column '" + other + "'");
      pl_.keys.push_back(key);
      specs_.push_back(spec);
    }
  }
};

}  // namespace

PointList parse_points_csv(std::string_view text, const std::string& path) {
  CsvReader csv(path);
  for (std::size_t pos = 0; pos <= text.size();) {
    std::size_t eol = text.find('\n', pos);
    if (eol == std::string_view::npos) eol = text.size();
    csv.line(text.substr(pos, eol - pos));
    pos = eol + 1;
  }
  return csv.finish();
}

PointList read_points_csv(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw InputError("cannot open points file '" + path + "': " + std::strerror(errno));
  struct Closer {
    std::FILE* f;
    ~Closer() { std::fclose(f); }
  } closer{f};
  CsvReader csv(path);
  std::string pending;  // the part of a line read so far
  char buf[1 << 16];
  std::size_t got = 0;
  while ((got = std::fread(buf, 1, sizeof buf, f)) > 0) {
    std::string_view block(buf, got);
    for (std::size_t eol; (eol = block.find('\n')) != std::string_view::npos; block.remove_prefix(eol + 1)) {
      if (pending.empty()) {
        csv.line(block.substr(0, eol));
      } else {
        pending.append(block.substr(0, eol));
        csv.line(pending);
        pending.clear();
      }
    }
    pending.append(block);
    if (pending.size() > CsvReader::kMaxLine)
      throw InputError("points file '" + path + "': line " + std::to_string(csv.line_no() + 1) +
                       " is longer than 1 MiB (is it a CSV file?)");
  }
  if (std::ferror(f)) throw InputError("cannot read points file '" + path + "': " + std::strerror(errno));
  csv.line(pending);
  return csv.finish();
}

}  // namespace pw
