// PNG files through libpng, with text metadata, written atomically.
//
// WritePngAtomically encodes into a temporary file next to the target
// (".<name>.XXXXXX"), fsyncs it, renames it over the target and fsyncs the
// directory: a reader sees the old file or the whole new one, and a failure
// at any point (a bad text key, a full disk, a signal) removes the temporary
// and leaves no partial file. Text chunks carry provenance — the software
// version, the config digest, the command line — as tEXt (Latin-1) when the
// value is ASCII and as iTXt (UTF-8) otherwise.
//
//   atlas::WritePngAtomically("out/atlas.png", image,
//                             {{"Software", "atlas 0.1.0"}, {"Command line", "atlas render out"}});
//   atlas::PngFile back = atlas::ReadPng("out/atlas.png");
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
// file at `path` is untouched.
void WritePngAtomically(const std::filesystem::path& path, const Image& image,
                        const std::vector<PngText>& text = {});

struct PngFile {
  Image image;                // expanded to 8-bit RGBA
  std::vector<PngText> text;  // tEXt, zTXt and iTXt chunks in file order
};

// Throws RenderError if the file is missing or not a readable PNG.
PngFile ReadPng(const std::filesystem::path& path);

}  // namespace atlas

#endif  // ATLAS_DRAW_PNG_IO_H_
