#include "files/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "files/owned_files.h"

namespace atlas {
namespace {

std::string SystemError(const std::string& what, const std::string& path) {
  return what + " " + path + ": " + std::strerror(errno);
}

// The set this thread's commits are staged into, if any.
thread_local AtomicFileSet* active_set = nullptr;

}  // namespace

AtomicFile::AtomicFile(const std::string& path) : path_(path) {
  temporary_ = TemporaryPathFor(path).string();
  // A new file or none: never through a link (or onto a file) planted at
  // the temporary's predictable name, whose target would be truncated.
  fd_ = ::open(temporary_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error(SystemError("cannot create a temporary for", path_));
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) {
    ::close(fd_);
    ::unlink(temporary_.c_str());
  }
}

void AtomicFile::Write(std::string_view bytes) {
  std::size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + written, bytes.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (n == 0) errno = ENOSPC;  // no progress on a regular file: it is full
      throw std::runtime_error(SystemError("cannot write", path_));
    }
    written += static_cast<std::size_t>(n);
  }
}

void AtomicFile::Commit() {
  const int fd = fd_;
  fd_ = -1;
  // Both always run: a failed fsync must not leak the descriptor.
  const bool synced = ::fsync(fd) == 0;
  const std::string sync_error = synced ? "" : SystemError("cannot sync", path_);
  const bool closed = ::close(fd) == 0;
  if (!synced || !closed) {
    const std::string message = synced ? SystemError("cannot close", path_) : sync_error;
    ::unlink(temporary_.c_str());
    throw std::runtime_error(message);
  }
  if (active_set != nullptr) {
    active_set->staged_.emplace_back(temporary_, path_);  // renamed by its Commit
    return;
  }
  if (::rename(temporary_.c_str(), path_.c_str()) != 0) {
    const std::string message = SystemError("cannot rename onto", path_);
    ::unlink(temporary_.c_str());
    throw std::runtime_error(message);
  }
  // The rename itself is durable only once the directory is synced.
  SyncDirectory(DirectoryOf(path_));
}

void WriteFileAtomically(const std::string& path, std::string_view contents) {
  AtomicFile file(path);
  file.Write(contents);
  file.Commit();
}

AtomicFileSet::AtomicFileSet() : outer_(active_set) { active_set = this; }

AtomicFileSet::~AtomicFileSet() {
  if (active_set == this) active_set = outer_;
  for (const auto& [temporary, target] : staged_) ::unlink(temporary.c_str());
}

void AtomicFileSet::Commit() {
  active_set = outer_;
  while (!staged_.empty()) {
    const auto& [temporary, target] = staged_.front();
    if (::rename(temporary.c_str(), target.c_str()) != 0) {
      throw std::runtime_error(SystemError("cannot rename onto", target));
    }
    SyncDirectory(DirectoryOf(target));
    staged_.erase(staged_.begin());
  }
}

}  // namespace atlas
