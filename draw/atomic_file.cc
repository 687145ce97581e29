#include "draw/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

#include "draw/render_error.h"

namespace atlas {

void WriteBytesAtomically(const std::filesystem::path& path, std::string_view bytes) {
  const std::filesystem::path directory =
      path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  // Appended piecewise: GCC 12 warns (-Wrestrict, a false positive) on the
  // one-line concatenation.
  std::string name = ".";
  name += path.filename().string();
  name += ".XXXXXX";
  std::string pattern = (directory / name).string();
  const int fd = mkstemp(pattern.data());
  if (fd < 0) {
    throw RenderError(path.string() + ": cannot create a temporary file in '" + directory.string() +
                      "': " + std::strerror(errno));
  }
  // mkstemp makes the file 0600; give it the mode a plain create would have.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::fchmod(fd, 0666 & ~mask);
  std::string error;
  for (std::size_t done = 0; done < bytes.size() && error.empty();) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      error = std::string("write: ") + std::strerror(n < 0 ? errno : ENOSPC);
    } else {
      done += static_cast<std::size_t>(n);
    }
  }
  if (error.empty() && ::fsync(fd) != 0) error = std::string("fsync: ") + std::strerror(errno);
  if (::close(fd) != 0 && error.empty()) error = std::string("close: ") + std::strerror(errno);
  if (error.empty() && std::rename(pattern.c_str(), path.c_str()) != 0) {
    error = std::string("rename: ") + std::strerror(errno);
  }
  if (!error.empty()) {
    std::remove(pattern.c_str());
    throw RenderError(path.string() + ": " + error);
  }
  // Make the rename itself durable.
  const int directory_fd = ::open(directory.c_str(), O_RDONLY | O_DIRECTORY);
  if (directory_fd >= 0) {
    ::fsync(directory_fd);
    ::close(directory_fd);
  }
}

}  // namespace atlas
