// Whole-file reads and all-or-nothing writes.
#pragma once

#include <string>

#include "vsonar/result.hpp"

namespace vsonar::io {

Result<std::string> readFileBytes(const std::string& path);

// Writes `bytes` to a temporary file beside `path`, flushes it and renames it
// over `path`: readers see the old file or the whole new one, never a part.
// On failure the temporary file is removed and `path` is untouched. A symlink
// is written through (its target is replaced, the link stays); "-" (standard
// output), a FIFO or a device (/dev/stdout) is streamed to, not replaced.
Status writeFileAtomic(const std::string& path, const std::string& bytes);

}  // namespace vsonar::io
