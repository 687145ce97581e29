#include "files/owned_files.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace atlas {
namespace fs = std::filesystem;
namespace {

// What a non-regular file is, for the one-line refusal.
const char* KindOf(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "a special file";
}

bool AllDigits(std::string_view text) {
  return !text.empty() && std::all_of(text.begin(), text.end(), [](char c) {
    return std::isdigit(static_cast<unsigned char>(c)) != 0;
  });
}

}  // namespace

fs::path TemporaryPathFor(const fs::path& target) {
  static std::atomic<unsigned long> serial{0};
  std::string name(kTemporaryMarker);
  name += std::to_string(::getpid());
  name += '.';
  name += std::to_string(serial++);
  name += '.';
  name += target.filename().string();
  return target.has_parent_path() ? target.parent_path() / name : fs::path(name);
}

bool IsTemporaryName(std::string_view name) {
  if (name.substr(0, kTemporaryMarker.size()) != kTemporaryMarker) return false;
  name.remove_prefix(kTemporaryMarker.size());
  const std::size_t pid_end = name.find('.');
  if (pid_end == std::string_view::npos || !AllDigits(name.substr(0, pid_end))) return false;
  name.remove_prefix(pid_end + 1);
  const std::size_t serial_end = name.find('.');
  return serial_end != std::string_view::npos && AllDigits(name.substr(0, serial_end)) &&
         serial_end + 1 < name.size();
}

InputFile::~InputFile() {
  if (fd_ >= 0) ::close(fd_);
}

bool InputFile::Open(const std::string& path, std::string* error) {
  path_ = path;
  // Non-blocking: opening a FIFO for reading would wait for a writer.
  fd_ = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) {
    missing_ = errno == ENOENT;
    *error = path + ": cannot open (" + std::strerror(errno) + ")";
    return false;
  }
  struct stat info {};
  if (::fstat(fd_, &info) != 0) {
    *error = path + ": cannot stat (" + std::strerror(errno) + ")";
    return false;
  }
  if (!S_ISREG(info.st_mode)) {
    *error = path + ": is " + KindOf(info.st_mode) + ", not a regular file";
    ::close(fd_);
    fd_ = -1;
    return false;
  }
  size_ = static_cast<std::uint64_t>(info.st_size);
  return true;
}

bool InputFile::ReadSome(char* buffer, std::size_t capacity, std::size_t* got, std::string* error) {
  for (;;) {
    const ssize_t n = ::read(fd_, buffer, capacity);
    if (n >= 0) {
      *got = static_cast<std::size_t>(n);
      return true;
    }
    if (errno != EINTR) {
      *error = path_ + ": cannot read (" + std::strerror(errno) + ")";
      return false;
    }
  }
}

bool InputFile::ReadAll(std::uint64_t max_bytes, std::string* bytes, std::string* error) {
  const auto too_big = [&](std::uint64_t size) {
    *error = path_ + ": " + std::to_string(size) + " bytes, more than the " +
             std::to_string(max_bytes) + " such a file can hold";
    return false;
  };
  if (size_ > max_bytes) return too_big(size_);
  bytes->assign(static_cast<std::size_t>(size_), '\0');
  std::size_t done = 0;
  // One byte beyond the size seen: a file that grew since is noticed.
  for (;;) {
    if (done == bytes->size()) bytes->resize(done + 1);
    std::size_t got = 0;
    if (!ReadSome(bytes->data() + done, bytes->size() - done, &got, error)) return false;
    if (got == 0) break;
    done += got;
    if (done > max_bytes) return too_big(done);
  }
  bytes->resize(done);
  return true;
}

bool ReadRegularFile(const std::string& path, std::uint64_t max_bytes, std::string* bytes,
                     std::string* error) {
  InputFile file;
  return file.Open(path, error) && file.ReadAll(max_bytes, bytes, error);
}

bool IsReadableRegularFile(const std::string& path, std::string* error) {
  InputFile file;
  return file.Open(path, error);
}

std::string WhyNotOwnDirectory(const fs::path& dir) {
  std::error_code error;
  const fs::file_status status = fs::symlink_status(dir, error);
  if (status.type() == fs::file_type::not_found) return "";
  if (error) return dir.string() + ": cannot be examined (" + error.message() + ")";
  if (status.type() == fs::file_type::symlink) {
    return dir.string() +
           " is a symbolic link; refusing to write through it (give the directory itself)";
  }
  if (status.type() != fs::file_type::directory) {
    return dir.string() + ": exists and is not a directory";
  }
  return "";
}

void MakeOwnDirectory(const fs::path& dir) {
  if (std::string why = WhyNotOwnDirectory(dir); !why.empty()) throw std::runtime_error(why);
  std::error_code error;
  fs::create_directories(dir, error);
  if (error) {
    throw std::runtime_error(dir.string() + ": cannot create the directory (" + error.message() +
                             ")");
  }
  // Created by someone else in between as a link: still refused.
  if (std::string why = WhyNotOwnDirectory(dir); !why.empty()) throw std::runtime_error(why);
}

fs::path DirectoryOf(const fs::path& path) {
  return path.has_parent_path() ? path.parent_path() : fs::path(".");
}

void SyncDirectory(const fs::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

}  // namespace atlas
