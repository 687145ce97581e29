#include "draw/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

#include "draw/render_error.h"
#include "files/owned_files.h"

namespace atlas {
namespace {

// The set this thread's writes go into, if any.
thread_local AtomicFileSet* active_set = nullptr;

}  // namespace

void WriteBytesAtomically(const std::filesystem::path& path, std::string_view bytes) {
  const std::filesystem::path directory = DirectoryOf(path);
  const std::string temporary = TemporaryPathFor(path).string();
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) {
    throw RenderError(path.string() + ": cannot create a temporary file in '" + directory.string() +
                      "': " + std::strerror(errno));
  }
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
  if (error.empty() && active_set != nullptr) {
    active_set->staged_.emplace_back(temporary, path);  // renamed by its Commit
    return;
  }
  if (error.empty() && std::rename(temporary.c_str(), path.c_str()) != 0) {
    error = std::string("rename: ") + std::strerror(errno);
  }
  if (!error.empty()) {
    std::remove(temporary.c_str());
    throw RenderError(path.string() + ": " + error);
  }
  SyncDirectory(directory);
}

AtomicFileSet::AtomicFileSet() : outer_(active_set) { active_set = this; }

AtomicFileSet::~AtomicFileSet() {
  if (active_set == this) active_set = outer_;
  for (const auto& [temporary, target] : staged_) std::remove(temporary.c_str());
}

void AtomicFileSet::Commit() {
  active_set = outer_;
  while (!staged_.empty()) {
    const auto& [temporary, target] = staged_.front();
    if (std::rename(temporary.c_str(), target.c_str()) != 0) {
      throw RenderError(target.string() + ": rename: " + std::strerror(errno));
    }
    SyncDirectory(DirectoryOf(target));
    staged_.erase(staged_.begin());
  }
}

}  // namespace atlas
