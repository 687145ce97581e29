// One call that writes a Drawing to a file whose extension chooses the
// format (figure_spec/figure_formats.h lists them): .png (GL raster at `dpi`, with the pHYs chunk
// and the metadata as text chunks), .pdf or .svg (cairo vectors). Any other extension is an error,
// raised before anything is drawn or written.
//
//   atlas::FigureFileOptions options{.dpi = 300, .metadata = {{"Title", "atlas"}}};
//   atlas::WriteFigure("out/atlas.pdf", drawing, options);
#ifndef ATLAS_DRAW_FIGURE_FILE_H_
#define ATLAS_DRAW_FIGURE_FILE_H_

#include <filesystem>
#include <vector>

#include "draw/drawing.h"
#include "draw/offscreen_context.h"
#include "draw/png_io.h"
#include "figure_spec/figure_formats.h"

namespace atlas {

// The format of `path` by its extension (case-insensitive); throws
// RenderError naming the path and the formats there are.
FigureFormat FigureFormatOf(const std::filesystem::path& path);

struct FigureFileOptions {
  double dpi = 300;                     // PNG only
  std::vector<PngText> metadata{};      // every format (see png_io.h, vector_output.h)
  OffscreenContext* context = nullptr;  // PNG: this context, or a new one of kAuto
  int samples = 4;                      // PNG multisampling
};

void WriteFigure(const std::filesystem::path& path, const Drawing& drawing,
                 const FigureFileOptions& options = {});

}  // namespace atlas

#endif  // ATLAS_DRAW_FIGURE_FILE_H_
