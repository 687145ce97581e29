// Files that appear whole or not at all. The bytes go to a temporary file
// beside the target (".<name>.XXXXXX"), which is fsynced, renamed over the
// target, and the directory fsynced: a reader sees the old file or the whole
// new one, and a failure at any point (a full disk, a signal, a bad path)
// removes the temporary and leaves any old file untouched.
//
//   atlas::WriteBytesAtomically("out/atlas.pdf", pdf_bytes);
#ifndef ATLAS_DRAW_ATOMIC_FILE_H_
#define ATLAS_DRAW_ATOMIC_FILE_H_

#include <filesystem>
#include <string_view>

namespace atlas {

// Throws RenderError naming the path and the failing step.
void WriteBytesAtomically(const std::filesystem::path& path, std::string_view bytes);

}  // namespace atlas

#endif  // ATLAS_DRAW_ATOMIC_FILE_H_
