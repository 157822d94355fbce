#include "core/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "core/error.h"

namespace mfgp {

namespace fs = std::filesystem;

namespace {

std::string ErrnoText() { return std::strerror(errno); }

const char* FileKind(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// Writes all of `data` to `fd`; false on failure (errno set).
bool WriteAll(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    if (n == 0) {  // no progress and no error: treat as a full device
      errno = ENOSPC;
      return false;
    }
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

// The file an output path names: the path itself, or the file a symbolic link points to (links
// are followed, so the link stays). Error(kIo) when it exists and is not a regular file.
std::string OutputTarget(const std::string& path) {
  std::error_code ec;
  fs::path target(path);
  if (fs::is_symlink(fs::symlink_status(target, ec))) {
    const fs::path resolved = fs::weakly_canonical(target, ec);
    if (ec) throw Error(ErrorKind::kIo, path, "cannot resolve the symbolic link: " + ec.message());
    target = resolved;
  }
  struct stat st {};
  if (::stat(target.c_str(), &st) == 0) {
    if (!S_ISREG(st.st_mode)) {
      throw Error(ErrorKind::kIo, path,
                  std::string("is ") + FileKind(st.st_mode) + ", not a regular file: not replaced");
    }
  } else if (errno != ENOENT) {
    throw Error(ErrorKind::kIo, path, "cannot inspect the output path: " + ErrnoText());
  }
  return target.string();
}

// Writes `content` to a new temporary file beside `target`, flushed and closed; returns its path.
std::string WriteTemporary(const std::string& path, const std::string& target, const std::string& content) {
  const fs::path t(target);
  const fs::path folder = t.has_parent_path() ? t.parent_path() : fs::path(".");
  std::string pattern = (folder / ("." + t.filename().string() + ".tmp-XXXXXX")).string();
  const int fd = ::mkstemp(pattern.data());
  if (fd < 0) {
    throw Error(ErrorKind::kIo, path, "cannot create a temporary file in '" + folder.string() + "': " + ErrnoText());
  }
  std::string failure;
  if (!WriteAll(fd, content.data(), content.size())) {
    failure = "cannot write: " + ErrnoText();
  } else if (::fsync(fd) != 0) {
    failure = "cannot flush to disk: " + ErrnoText();
  }
  // Regular permissions (mkstemp creates 0600); respect the umask as an ordinary open would.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::fchmod(fd, static_cast<mode_t>(0666 & ~mask));
  if (::close(fd) != 0 && failure.empty()) failure = "cannot close: " + ErrnoText();
  if (!failure.empty()) {
    ::unlink(pattern.c_str());
    throw Error(ErrorKind::kIo, path, failure);
  }
  return pattern;
}

void RenameInto(const std::string& path, const std::string& temporary, const std::string& target) {
  if (std::rename(temporary.c_str(), target.c_str()) != 0) {
    const std::string reason = ErrnoText();
    ::unlink(temporary.c_str());
    throw Error(ErrorKind::kIo, path, "cannot rename the temporary file into place: " + reason);
  }
}

}  // namespace

void WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  std::ostringstream buffer;
  buffer.precision(17);
  write(buffer);  // may throw: nothing has touched the disk yet
  WriteFileAtomically(path, buffer.str());
}

void WriteFileAtomically(const std::string& path, const std::string& content) {
  const std::string target = OutputTarget(path);
  RenameInto(path, WriteTemporary(path, target, content), target);
}

AtomicOutputs::~AtomicOutputs() {
  for (const Staged& s : staged_) ::unlink(s.temporary.c_str());
}

void AtomicOutputs::Add(const std::string& path, const std::string& content) {
  const std::string target = OutputTarget(path);
  for (const Staged& s : staged_) {
    if (s.target == target) throw Error(ErrorKind::kUsage, path, "the same file is named twice as an output");
  }
  staged_.push_back({path, target, WriteTemporary(path, target, content)});
}

std::vector<std::string> AtomicOutputs::Commit() {
  std::vector<std::string> written;
  // Renames are atomic one by one; each staged file is complete, so a failure part-way (which
  // needs the folder to change under us) leaves every output either old or new, never partial.
  for (std::size_t i = 0; i < staged_.size(); ++i) {
    try {
      RenameInto(staged_[i].path, staged_[i].temporary, staged_[i].target);
    } catch (...) {
      staged_.erase(staged_.begin(), staged_.begin() + static_cast<std::ptrdiff_t>(i) + 1);
      throw;
    }
    written.push_back(staged_[i].path);
  }
  staged_.clear();
  return written;
}

std::string ReadFile(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) throw Error(ErrorKind::kIo, path, "cannot open for reading: " + ErrnoText());
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const std::string reason = ErrnoText();
    ::close(fd);
    throw Error(ErrorKind::kIo, path, "cannot inspect: " + reason);
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    throw Error(ErrorKind::kIo, path, std::string("is ") + FileKind(st.st_mode) + ", not a regular file");
  }
  if (static_cast<std::size_t>(st.st_size) > kMaxInputBytes) {
    ::close(fd);
    throw Error(ErrorKind::kIo, path,
                "is " + std::to_string(st.st_size >> 20) + " MiB; inputs are limited to " +
                    std::to_string(kMaxInputBytes >> 20) + " MiB (kMaxInputBytes)");
  }
  std::string text(static_cast<std::size_t>(st.st_size), '\0');
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::read(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const std::string reason = ErrnoText();
      ::close(fd);
      throw Error(ErrorKind::kIo, path, "read failed: " + reason);
    }
    if (n == 0) break;  // the file shrank while we read it
    done += static_cast<std::size_t>(n);
  }
  ::close(fd);
  text.resize(done);
  return text;
}

}  // namespace mfgp
