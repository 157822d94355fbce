// Output files are written atomically: the content goes to a temporary file in the same folder,
// is flushed to disk, and only then renamed over the destination. A crash or Ctrl-C leaves either
// the old file or the new one, never a half-written one; a failed write never replaces a good file.
#pragma once

#include <functional>
#include <ostream>
#include <string>

namespace mfgp {

// Calls `write` with a stream to a temporary file beside `path`, then renames it to `path`.
// If `write` throws, or any write fails, the temporary file is removed and `path` is untouched;
// the exception (or an Error of kind kIo) propagates.
void WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write);

// Convenience for content already held in memory.
void WriteFileAtomically(const std::string& path, const std::string& content);

// Reads a whole file; Error(kIo) naming the file when it cannot be read.
std::string ReadFile(const std::string& path);

}  // namespace mfgp
