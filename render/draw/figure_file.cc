#include "draw/figure_file.h"

#include <algorithm>
#include <cctype>
#include <string>

#include "draw/raster.h"
#include "draw/render_error.h"
#include "draw/vector_output.h"

namespace atlas {

std::string_view FigureFormatName(FigureFormat format) {
  switch (format) {
    case FigureFormat::kPng:
      return "png";
    case FigureFormat::kPdf:
      return "pdf";
    case FigureFormat::kSvg:
      return "svg";
  }
  return "?";
}

std::optional<FigureFormat> ParseFigureFormat(std::string_view name) {
  for (FigureFormat f : {FigureFormat::kPng, FigureFormat::kPdf, FigureFormat::kSvg}) {
    if (FigureFormatName(f) == name) return f;
  }
  return std::nullopt;
}

FigureFormat FigureFormatOf(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (!extension.empty()) {
    if (const auto format = ParseFigureFormat(extension.substr(1))) return *format;
  }
  throw RenderError(path.string() + ": unknown figure format '" + path.extension().string() +
                    "' (the extension chooses it: .png, .pdf or .svg)");
}

void WriteFigure(const std::filesystem::path& path, const Drawing& drawing,
                 const FigureFileOptions& options) {
  switch (FigureFormatOf(path)) {
    case FigureFormat::kPng: {
      std::unique_ptr<OffscreenContext> own;
      OffscreenContext* context = options.context;
      if (context == nullptr) {
        own = CreateOffscreenContext();
        context = own.get();
      }
      std::vector<PngText> text = options.metadata;
      text.push_back({"Renderer", context->Describe()});
      WritePngAtomically(path, RasterizeDrawing(*context, drawing, options.dpi, options.samples),
                         text, options.dpi);
      return;
    }
    case FigureFormat::kPdf:
      WritePdf(path, drawing, options.metadata);
      return;
    case FigureFormat::kSvg:
      WriteSvg(path, drawing, options.metadata);
      return;
  }
}

}  // namespace atlas
