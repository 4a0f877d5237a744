// pipewalker/io/text_file.hpp — a whole text file read for parsing (job files, points CSV), with
// a size limit, and a UTF-8 byte order mark dropped. (A points CSV is read line by line:
// io/points_csv.hpp.)
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace pw {

// Job files are short TOML texts (an axis of 10^6 values is some 10 MB); designs by the million
// go in a points CSV.
inline constexpr std::uint64_t kMaxJobFileBytes = std::uint64_t(64) << 20;   // 64 MiB

// The file's bytes. Throws InputError "cannot open WHAT 'PATH': REASON", or "WHAT 'PATH' is larger
// than LIMIT" (read no further than the limit: /dev/zero is refused, not read forever).
std::string read_text_file(const std::string& path, std::string_view what, std::uint64_t max_bytes);

// `text` without a leading UTF-8 byte order mark (EF BB BF), which editors on some systems write.
std::string_view without_bom(std::string_view text);

}  // namespace pw
