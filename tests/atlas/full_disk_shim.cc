// A full disk for the fault tests where no small file system can be mounted
// (not root, or a container without CAP_SYS_ADMIN): loaded with LD_PRELOAD,
// it lets the first ATLAS_FULL_DISK_BYTES bytes written to files below
// ATLAS_FULL_DISK_DIR through, then fails every further write there with
// ENOSPC, as a file system that has filled up does.
//
//   LD_PRELOAD=libfull_disk_shim.so ATLAS_FULL_DISK_DIR=/tmp/out
//       ATLAS_FULL_DISK_BYTES=20000 atlas run --out /tmp/out   (one command line)
//
// It wraps write, pwrite and fwrite: the program's own atomic writes and
// libstdc++ streams go through write, libpng through fwrite. (What glibc's
// stdio flushes internally bypasses it; the program writes none of its
// results that way.)
#include <dlfcn.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <string>

namespace {

std::atomic<long long> g_written{0};

// Whether fd is a regular file below ATLAS_FULL_DISK_DIR.
bool Limited(int fd) {
  static const char* dir = getenv("ATLAS_FULL_DISK_DIR");
  if (dir == nullptr) return false;
  struct stat info;
  if (fstat(fd, &info) != 0 || !S_ISREG(info.st_mode)) return false;
  char path[4096];
  const std::string link = "/proc/self/fd/" + std::to_string(fd);
  const ssize_t n = readlink(link.c_str(), path, sizeof path - 1);
  if (n <= 0) return false;
  path[n] = '\0';
  return strncmp(path, dir, strlen(dir)) == 0;
}

// How many of `want` bytes may still be written: all, some, or none.
size_t Room(int fd, size_t want) {
  if (!Limited(fd)) return want;
  static const long long budget = [] {
    const char* bytes = getenv("ATLAS_FULL_DISK_BYTES");
    return bytes ? atoll(bytes) : -1LL;
  }();
  if (budget < 0) return want;
  const long long before = g_written.fetch_add(static_cast<long long>(want));
  if (before + static_cast<long long>(want) <= budget) return want;
  const long long room = budget - before;
  if (room > 0) g_written = budget;
  return room > 0 ? static_cast<size_t>(room) : 0;
}

template <typename F>
F Next(const char* name) {
  return reinterpret_cast<F>(dlsym(RTLD_NEXT, name));
}

}  // namespace

// A write of `count` bytes to fd: the real one with what fits, or ENOSPC.
template <typename Real>
ssize_t Guarded(int fd, size_t count, Real real) {
  const size_t room = Room(fd, count);
  if (room == 0 && count > 0) {
    errno = ENOSPC;
    return -1;
  }
  return real(room);
}

extern "C" ssize_t write(int fd, const void* buffer, size_t count) {
  static auto real = Next<ssize_t (*)(int, const void*, size_t)>("write");
  return Guarded(fd, count, [&](size_t n) { return real(fd, buffer, n); });
}

extern "C" ssize_t pwrite(int fd, const void* buffer, size_t count, off_t offset) {
  static auto real = Next<ssize_t (*)(int, const void*, size_t, off_t)>("pwrite");
  return Guarded(fd, count, [&](size_t n) { return real(fd, buffer, n, offset); });
}

// The 64-bit-offset name libraries built with _FILE_OFFSET_BITS=64 call.
extern "C" ssize_t pwrite64(int fd, const void* buffer, size_t count, off_t offset) {
  static auto real = Next<ssize_t (*)(int, const void*, size_t, off_t)>("pwrite64");
  return Guarded(fd, count, [&](size_t n) { return real(fd, buffer, n, offset); });
}

extern "C" size_t fwrite(const void* buffer, size_t size, size_t items, FILE* stream) {
  static auto real = Next<size_t (*)(const void*, size_t, size_t, FILE*)>("fwrite");
  if (size == 0 || items == 0) return real(buffer, size, items, stream);
  const size_t room = Room(fileno(stream), size * items);
  if (room < size * items) {
    const size_t whole = room / size;
    const size_t done = whole > 0 ? real(buffer, size, whole, stream) : 0;
    errno = ENOSPC;
    return done;
  }
  return real(buffer, size, items, stream);
}
