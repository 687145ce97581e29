#include "draw/render_error.h"

#include <string>

#include "files/atomic_file.h"

namespace atlas {

void WriteRenderedFile(const std::filesystem::path& path, std::string_view bytes) {
  try {
    WriteFileAtomically(path.string(), bytes);
  } catch (const std::runtime_error& e) {
    throw RenderError(e.what());
  }
}

}  // namespace atlas
