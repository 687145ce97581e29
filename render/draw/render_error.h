// The one exception type of the rendering library. Everything that can go
// wrong while drawing a figure — no GL context, a missing font, a glyph the
// font lacks, a PNG that cannot be written — throws a RenderError whose
// message names the thing that failed, so that the command line can print it
// as one line:
//
//   try {
//     atlas::Font font("/no/such/font.ttf");
//   } catch (const atlas::RenderError& e) {
//     std::fprintf(stderr, "atlas: error: %s\n", e.what());
//   }
#ifndef ATLAS_DRAW_RENDER_ERROR_H_
#define ATLAS_DRAW_RENDER_ERROR_H_

#include <filesystem>
#include <stdexcept>
#include <string_view>

namespace atlas {

class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Every file the drawing layer and the figures write: files/atomic_file.h's
// WriteFileAtomically (whole or not at all, staged into this thread's
// AtomicFileSet if one is open), its failure rethrown as a RenderError with
// the writer's message, which names the path and the failing step.
void WriteRenderedFile(const std::filesystem::path& path, std::string_view bytes);

}  // namespace atlas

#endif  // ATLAS_DRAW_RENDER_ERROR_H_
