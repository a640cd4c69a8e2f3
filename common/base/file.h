// Whole-file reads and atomic writes. A file Mimic writes (profiles,
// recordings, JSON reports, PNGs) is either the old version or the complete
// new one, never half of each: it is written to a temporary file beside the
// target, flushed to disk, then renamed over it.
//
// Thread-safety: functions are reentrant; two writers of one path race on
// which complete version wins, never on a torn file.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "common/base/status.h"

namespace mimic {

// Reads all of `path`; refuses files larger than `max_bytes` (kCorrupt) so a
// hostile file cannot exhaust memory.
StatusOr<std::string> ReadFile(const std::string& path, size_t max_bytes = 256u << 20);

// Writes `bytes` to `path` atomically (temp file + fsync + rename).
Status WriteFileAtomic(const std::string& path, std::string_view bytes);

// Creates `dir` and its parents if missing.
Status MakeDirs(const std::string& dir);

}  // namespace mimic
