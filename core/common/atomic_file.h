#pragma once

#include <string>

namespace rehearse::core {

/// Writes `text` to `path` atomically: a temporary file beside it, then rename, so a reader
/// (or an interrupted run) never sees half a file. Throws std::runtime_error naming the path
/// when it cannot; the temporary file is removed on failure.
void WriteFileAtomically(const std::string& path, const std::string& text);

}  // namespace rehearse::core
