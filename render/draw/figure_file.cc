#include "draw/figure_file.h"

#include <algorithm>
#include <cctype>
#include <string>

#include "draw/raster.h"
#include "draw/render_error.h"
#include "draw/vector_output.h"

namespace atlas {

FigureFormat FigureFormatOf(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (!extension.empty()) {
    if (const auto format = ParseFigureFormat(extension.substr(1))) return *format;
  }
  std::string message = path.string();
  message += ": unknown figure format '";
  message += path.extension().string();
  message += "' (the extension chooses it: ";
  message += FigureExtensionList();
  message += ")";
  throw RenderError(message);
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
