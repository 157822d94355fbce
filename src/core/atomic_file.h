// Output files are written atomically: the content goes to a temporary file in the same folder,
// is flushed to disk, and only then renamed over the destination. A crash or Ctrl-C leaves either
// the old file or the new one, never a half-written one; a failed write never replaces a good file.
//
// What may be replaced: a missing path or a regular file. A path that is a directory, a device,
// a FIFO or a socket is refused (Error kIo) and left as it is. A symbolic link is followed: the
// file it points to is replaced atomically and the link stays.
//
// Inputs are read whole, from regular files of at most kMaxInputBytes.
#pragma once

#include <cstddef>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace mfgp {

// The largest input file any program reads (256 MiB; the CMU clips are below 0.5 MiB).
inline constexpr std::size_t kMaxInputBytes = std::size_t{256} << 20;

// Calls `write` with a stream to a temporary file beside `path`, then renames it to `path`.
// If `write` throws, or any write, fsync, close or rename fails, the temporary file is removed and
// `path` is untouched; the exception (or an Error of kind kIo naming the path) propagates.
void WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write);

// Convenience for content already held in memory.
void WriteFileAtomically(const std::string& path, const std::string& content);

// Several outputs of one command, replaced all together or not at all: Add() writes each to its
// temporary file at once (every check of WriteFileAtomically happens there), Commit() renames them
// all. If anything fails before Commit(), or the object is destroyed uncommitted, every temporary
// file is removed and no destination is touched.
class AtomicOutputs {
 public:
  AtomicOutputs() = default;
  AtomicOutputs(const AtomicOutputs&) = delete;
  AtomicOutputs& operator=(const AtomicOutputs&) = delete;
  ~AtomicOutputs();

  void Add(const std::string& path, const std::string& content);
  // Renames every staged file into place, in the order added. Returns the paths written.
  std::vector<std::string> Commit();

 private:
  struct Staged {
    std::string path, target, temporary;
  };
  std::vector<Staged> staged_;
};

// Reads a whole file. Error(kIo) naming the file when it cannot be read, is not a regular file
// (a directory, a device such as /dev/zero, a FIFO), or is larger than kMaxInputBytes.
std::string ReadFile(const std::string& path);

}  // namespace mfgp
