#include "core/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"

namespace mfgp {

namespace fs = std::filesystem;

namespace {

std::string ErrnoText() { return std::strerror(errno); }

// Writes all of `data` to `fd`; false on failure.
bool WriteAll(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace

void WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  std::ostringstream buffer;
  buffer.precision(17);
  write(buffer);  // may throw: nothing has touched the disk yet
  WriteFileAtomically(path, buffer.str());
}

void WriteFileAtomically(const std::string& path, const std::string& content) {
  const fs::path target(path);
  const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::string pattern = (folder / ("." + target.filename().string() + ".tmp-XXXXXX")).string();
  const int fd = ::mkstemp(pattern.data());
  if (fd < 0) {
    throw Error(ErrorKind::kIo, path, "cannot create a temporary file in '" + folder.string() + "': " + ErrnoText());
  }
  const bool ok = WriteAll(fd, content.data(), content.size()) && ::fsync(fd) == 0;
  const std::string write_error = ok ? "" : ErrnoText();
  // Regular permissions (mkstemp creates 0600); respect the umask as an ordinary open would.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::fchmod(fd, static_cast<mode_t>(0666 & ~mask));
  if (::close(fd) != 0 || !ok) {
    ::unlink(pattern.c_str());
    throw Error(ErrorKind::kIo, path, "cannot write: " + (ok ? ErrnoText() : write_error));
  }
  if (std::rename(pattern.c_str(), path.c_str()) != 0) {
    const std::string reason = ErrnoText();
    ::unlink(pattern.c_str());
    throw Error(ErrorKind::kIo, path, "cannot rename the temporary file into place: " + reason);
  }
}

std::string ReadFile(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw Error(ErrorKind::kIo, path, "is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorKind::kIo, path, "cannot open for reading: " + ErrnoText());
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw Error(ErrorKind::kIo, path, "read failed");
  return text.str();
}

}  // namespace mfgp
