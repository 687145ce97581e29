// The vector backends: a Drawing written through cairo as PDF or SVG, page
// size = the drawing's size in points. Lines, polygons, circles and text stay
// vectors (text as the font's glyph outlines, placed where the layout put
// them, so the page matches the PNG); images (heat maps) are embedded as
// images with nearest-neighbour scaling. Files are written atomically.
//
//   atlas::WritePdf("atlas.pdf", drawing, {{"Title", "Curvature atlas"}});
//   atlas::WriteSvg("atlas.svg", drawing);
#ifndef ATLAS_DRAW_VECTOR_OUTPUT_H_
#define ATLAS_DRAW_VECTOR_OUTPUT_H_

#include <filesystem>
#include <string>
#include <vector>

#include "draw/drawing.h"
#include "draw/png_io.h"

namespace atlas {

// Metadata: "Title" becomes the PDF title, "Software" its creator, the other
// entries its subject ("key: value; …"). In SVG, the title becomes <title>
// and every entry is a line of <desc>.
void WritePdf(const std::filesystem::path& path, const Drawing& drawing,
              const std::vector<PngText>& metadata = {});
void WriteSvg(const std::filesystem::path& path, const Drawing& drawing,
              const std::vector<PngText>& metadata = {});

}  // namespace atlas

#endif  // ATLAS_DRAW_VECTOR_OUTPUT_H_
