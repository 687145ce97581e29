// A file that appears at its path whole or not at all: written to a
// temporary beside it (files/owned_files.h's TemporaryPathFor), then fsync,
// rename over the path, fsync of the directory on Commit. Destroyed without
// Commit, it leaves no trace, and any old file stays as it was. The
// temporary is opened O_EXCL|O_NOFOLLOW: a file or a link planted at its
// name is refused, never written through.
//
//   atlas::AtomicFile file("out/atlas.csv");
//   file.Write("panel,mu_1\n");
//   file.Commit();
//   atlas::WriteFileAtomically("out/manifest.json", "{}\n");  // the same in one call
//
// A set of files that must appear together (the paper's tables and
// figures) is written under an AtomicFileSet: while it lives, this thread's
// AtomicFile::Commit syncs each file under its temporary name and stages it,
// and the set's Commit renames them all into place; destroyed before Commit
// (a full disk on the third file), it removes every temporary, and no part
// of the new set replaces the old one.
//
//   atlas::AtomicFileSet files;
//   atlas::WriteFileAtomically("out/table.md", "| δ | effort |");
//   atlas::WriteFileAtomically("out/table.tex", "\\begin{tabular}");
//   files.Commit();
//
// Every failure throws std::runtime_error naming the path and the failing
// step ("cannot write out/atlas.csv: No space left on device").
#ifndef ATLAS_FILES_ATOMIC_FILE_H_
#define ATLAS_FILES_ATOMIC_FILE_H_

#include <string>
#include <string_view>
#include <utility>
#include <vector>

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

class AtomicFileSet {
 public:
  AtomicFileSet();   // this thread's AtomicFile commits are staged into it
  ~AtomicFileSet();  // without Commit: every staged temporary removed
  AtomicFileSet(const AtomicFileSet&) = delete;
  AtomicFileSet& operator=(const AtomicFileSet&) = delete;

  // Renames every file staged since into place. Throws on failure.
  void Commit();

 private:
  friend class AtomicFile;
  AtomicFileSet* outer_;
  std::vector<std::pair<std::string, std::string>> staged_;  // temporary, target
};

}  // namespace atlas

#endif  // ATLAS_FILES_ATOMIC_FILE_H_
