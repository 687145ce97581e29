// PNG files through libpng, with text metadata and the physical pixel size,
// written atomically (files/atomic_file.h).
//
// Text chunks carry provenance — the software version, the config digest,
// the command line — as tEXt (Latin-1) when the value is ASCII and as iTXt
// (UTF-8) otherwise. The pHYs chunk records the resolution (dpi / 0.0254
// pixels per metre), so that a 2100-pixel-wide figure written at 300 dpi
// opens in a page layout program as 7 in wide.
//
//   atlas::WritePngAtomically("out/atlas.png", image,
//                             {{"Software", "atlas 0.1.0"}, {"Command line", "atlas render out"}},
//                             300);
//   atlas::PngFile back = atlas::ReadPng("out/atlas.png");   // back.dpi == 300 (±0.01)
#ifndef ATLAS_DRAW_PNG_IO_H_
#define ATLAS_DRAW_PNG_IO_H_

#include <filesystem>
#include <string>
#include <vector>

#include "draw/image.h"

namespace atlas {

struct PngText {
  std::string key;    // 1–79 printable Latin-1 characters (PNG spec §11.3.4)
  std::string value;  // any UTF-8
  friend bool operator==(const PngText&, const PngText&) = default;
};

// Throws RenderError (naming the path and libpng's reason) on failure, in
// which case no file, temporary or partial, is left behind and an existing
// file at `path` is untouched. `dpi` > 0 writes the pHYs chunk.
void WritePngAtomically(const std::filesystem::path& path, const Image& image,
                        const std::vector<PngText>& text = {}, double dpi = 0);

struct PngFile {
  Image image;                // expanded to 8-bit RGBA
  std::vector<PngText> text;  // tEXt, zTXt and iTXt chunks in file order
  double dpi = 0;             // from pHYs in metres; 0 without one
};

// Throws RenderError if the file is missing or not a readable PNG.
PngFile ReadPng(const std::filesystem::path& path);

}  // namespace atlas

#endif  // ATLAS_DRAW_PNG_IO_H_
