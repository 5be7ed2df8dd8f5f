#pragma once
// Reading and writing whole files with clear errors. Writes are atomic: the
// content goes to a temporary file in the same directory, is flushed, and is
// renamed over the target, so a reader never sees a half-written file.

#include "handshape/core/result.h"

#include <string>

namespace handshape {

/// Reads a file, or standard input when path is "-". Errors name the path.
Result<std::string> readTextFile(const std::string& path);
/// Atomically replaces `path` with `content`.
Status writeFileAtomic(const std::string& path, const std::string& content);

}  // namespace handshape
