// The file formats a figure can be written in: one table of (format, name),
// the name being the file's extension, lower case, without its dot. The
// config checks render.formats against it and takes all of them by default
// (sweep/config/config.h), the result directory knows the atlas figure in
// each as its own (sweep/results/run_directory.h), and draw/figure_file.h
// writes each. A new format is a row here and its writer in draw/.
//
//   std::optional<atlas::FigureFormat> format = atlas::ParseFigureFormat("pdf");
//   std::string_view extension = atlas::FigureFormatName(atlas::FigureFormat::kSvg);  // "svg"
#ifndef ATLAS_FIGURE_SPEC_FIGURE_FORMATS_H_
#define ATLAS_FIGURE_SPEC_FIGURE_FORMATS_H_

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "figure_spec/named_table.h"

namespace atlas {

enum class FigureFormat { kPng, kPdf, kSvg };

using FigureFormatEntry = NamedEntry<FigureFormat>;  // the name is the extension

// Every format, in the order a render writes them.
inline constexpr std::array<FigureFormatEntry, 3> kFigureFormats{{
    {FigureFormat::kPng, "png"},  // raster (OpenGL)
    {FigureFormat::kPdf, "pdf"},  // vectors (cairo)
    {FigureFormat::kSvg, "svg"},  // vectors (cairo)
}};

// "png", "pdf", "svg".
constexpr std::string_view FigureFormatName(FigureFormat format) {
  return NameIn(kFigureFormats, format);
}
constexpr std::optional<FigureFormat> ParseFigureFormat(std::string_view name) {
  return IdIn(kFigureFormats, name);
}
inline std::vector<std::string> FigureFormatNames() { return NamesIn(kFigureFormats); }

// ".png, .pdf or .svg": the extensions in the table's order, for messages
// and help texts.
inline std::string FigureExtensionList() {
  std::string list;
  for (std::size_t k = 0; k < kFigureFormats.size(); ++k) {
    if (k > 0) list += k + 1 < kFigureFormats.size() ? ", " : " or ";
    list += '.';
    list += kFigureFormats[k].name;
  }
  return list;
}

}  // namespace atlas

#endif  // ATLAS_FIGURE_SPEC_FIGURE_FORMATS_H_
