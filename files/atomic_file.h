// A file that appears at its path whole or not at all: written to a
// temporary beside it (files/owned_files.h's TemporaryPathFor), then fsync,
// rename over the path, fsync of the directory on Commit. Destroyed without
// Commit, it leaves no trace, and any old file stays as it was.
//
//   atlas::AtomicFile file("out/atlas.csv");
//   file.Write("panel,mu_1\n");
//   file.Commit();
//   atlas::WriteFileAtomically("out/manifest.json", "{}\n");  // the same in one call
#ifndef ATLAS_FILES_ATOMIC_FILE_H_
#define ATLAS_FILES_ATOMIC_FILE_H_

#include <string>
#include <string_view>

namespace atlas {

class AtomicFile {
 public:
  explicit AtomicFile(const std::string& path);  // throws on failure
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  void Write(std::string_view bytes);  // throws on failure
  void Commit();                       // throws on failure

 private:
  std::string path_, temporary_;
  int fd_ = -1;
};

// Writes `contents` to `path` atomically, as AtomicFile. Throws
// std::runtime_error naming the path and the failing step.
void WriteFileAtomically(const std::string& path, std::string_view contents);

}  // namespace atlas

#endif  // ATLAS_FILES_ATOMIC_FILE_H_
