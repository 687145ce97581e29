// Files that appear whole or not at all. The bytes go to a temporary file
// beside the target (files/owned_files.h's TemporaryPathFor, the one name
// every temporary of the program has), which is fsynced, renamed over the
// target, and the directory fsynced: a reader sees the old file or the whole
// new one, and a failure at any point (a full disk, a signal, a bad path)
// removes the temporary and leaves any old file untouched.
//
//   const std::string pdf_bytes = "%PDF-1.5 …";
//   atlas::WriteBytesAtomically("out/atlas.pdf", pdf_bytes);
//
// A set of files that must appear together (the paper's tables and
// figures) is written under an AtomicFileSet: while it lives, this thread's
// WriteBytesAtomically leaves each file under its temporary name, and
// Commit renames them all into place; destroyed before Commit (a full disk
// on the third file), it removes every temporary, and no part of the new
// set replaces the old one.
//
//   const std::string markdown = "| δ | effort |", latex = "\\begin{tabular}";
//   atlas::AtomicFileSet files;
//   atlas::WriteBytesAtomically("out/table.md", markdown);
//   atlas::WriteBytesAtomically("out/table.tex", latex);
//   files.Commit();
#ifndef ATLAS_DRAW_ATOMIC_FILE_H_
#define ATLAS_DRAW_ATOMIC_FILE_H_

#include <filesystem>
#include <string_view>
#include <utility>
#include <vector>

namespace atlas {

// Throws RenderError naming the path and the failing step.
void WriteBytesAtomically(const std::filesystem::path& path, std::string_view bytes);

class AtomicFileSet {
 public:
  AtomicFileSet();
  ~AtomicFileSet();  // without Commit: every temporary removed
  AtomicFileSet(const AtomicFileSet&) = delete;
  AtomicFileSet& operator=(const AtomicFileSet&) = delete;

  // Renames every file written since into place. Throws RenderError.
  void Commit();

 private:
  friend void WriteBytesAtomically(const std::filesystem::path& path, std::string_view bytes);
  AtomicFileSet* outer_;
  std::vector<std::pair<std::filesystem::path, std::filesystem::path>>
      staged_;  // temporary, target
};

}  // namespace atlas

#endif  // ATLAS_DRAW_ATOMIC_FILE_H_
