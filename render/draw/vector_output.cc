#include "draw/vector_output.h"

#include <cairo-ft.h>
#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>
#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>
#include <type_traits>

#include "draw/render_error.h"

namespace atlas {
namespace {

cairo_status_t AppendToString(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

void SetColour(cairo_t* cr, const Colour& c) { cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a); }

// An Image as a cairo surface (premultiplied ARGB32, native byte order),
// each pixel repeated into a `factor` × `factor` block.
cairo_surface_t* ToSurface(const Image& image, int factor) {
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, image.width() * factor,
                                                        image.height() * factor);
  cairo_surface_flush(surface);
  unsigned char* data = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  for (int y = 0; y < image.height() * factor; ++y) {
    auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    for (int x = 0; x < image.width() * factor; ++x) {
      const Rgba8 p = image.At(x / factor, y / factor);
      auto pre = [&](std::uint8_t v) { return static_cast<std::uint32_t>((v * p.a + 127) / 255); };
      row[x] =
          (static_cast<std::uint32_t>(p.a) << 24) | (pre(p.r) << 16) | (pre(p.g) << 8) | pre(p.b);
    }
  }
  cairo_surface_mark_dirty(surface);
  return surface;
}

class CairoPainter {
 public:
  explicit CairoPainter(cairo_t* cr) : cr_(cr) {}
  ~CairoPainter() {
    for (auto& [font, face] : faces_) cairo_font_face_destroy(face);
  }

  void Paint(const Drawing& drawing) {
    SetColour(cr_, kWhite);
    cairo_paint(cr_);
    cairo_set_line_cap(cr_, CAIRO_LINE_CAP_BUTT);
    cairo_set_line_join(cr_, CAIRO_LINE_JOIN_MITER);
    for (const DrawCommand& command : drawing.commands()) std::visit(*this, command);
  }

  void operator()(const FillPolygonCommand& c) {
    cairo_new_path(cr_);
    for (const Point& p : c.corners) cairo_line_to(cr_, p.x, p.y);
    cairo_close_path(cr_);
    SetColour(cr_, c.colour);
    cairo_fill(cr_);
  }
  void operator()(const FillCircleCommand& c) {
    cairo_new_path(cr_);
    cairo_arc(cr_, c.centre.x, c.centre.y, c.radius, 0, 2 * std::numbers::pi);
    SetColour(cr_, c.colour);
    cairo_fill(cr_);
  }
  void operator()(const StrokeCommand& c) {
    cairo_new_path(cr_);
    for (const Point& p : c.points) cairo_line_to(cr_, p.x, p.y);
    std::vector<double> dash(c.dash.begin(), c.dash.end());
    cairo_set_dash(cr_, dash.data(), static_cast<int>(dash.size()), 0);
    cairo_set_line_width(cr_, c.width);
    SetColour(cr_, c.colour);
    cairo_stroke(cr_);
  }
  void operator()(const StrokeCircleCommand& c) {
    cairo_new_path(cr_);
    cairo_arc(cr_, c.centre.x, c.centre.y, c.radius, 0, 2 * std::numbers::pi);
    cairo_set_dash(cr_, nullptr, 0, 0);
    cairo_set_line_width(cr_, c.width);
    SetColour(cr_, c.colour);
    cairo_stroke(cr_);
  }
  void operator()(const ImageCommand& c) {
    // Cells must stay sharp, but readers differ: poppler honours the PDF's
    // /Interpolate false, librsvg smooths every SVG image whatever its
    // image-rendering. So the image is embedded at about 300 pixels per inch
    // of the page, each cell a block of whole pixels, and smoothing can blur
    // no more than a 300th of an inch at a cell's edge.
    const double wanted = c.dest.width / 72.0 * 300.0 / c.image->width();
    const int factor =
        std::clamp(static_cast<int>(std::ceil(wanted)), 1,
                   std::max(1, 4096 / std::max(c.image->width(), c.image->height())));
    cairo_surface_t* surface = ToSurface(*c.image, factor);
    cairo_save(cr_);
    cairo_rectangle(cr_, c.dest.x, c.dest.y, c.dest.width, c.dest.height);
    cairo_clip(cr_);
    cairo_translate(cr_, c.dest.x, c.dest.y);
    cairo_scale(cr_, c.dest.width / (factor * c.image->width()),
                c.dest.height / (factor * c.image->height()));
    cairo_set_source_surface(cr_, surface, 0, 0);
    cairo_pattern_set_filter(cairo_get_source(cr_), CAIRO_FILTER_NEAREST);
    cairo_paint(cr_);
    cairo_restore(cr_);
    cairo_surface_destroy(surface);
  }
  void operator()(const TextCommand& c) {
    cairo_save(cr_);
    cairo_translate(cr_, c.origin.x, c.origin.y);
    if (c.vertical) cairo_rotate(cr_, -std::numbers::pi / 2);
    cairo_set_font_face(cr_, FaceOf(*c.font));
    cairo_set_font_size(cr_, c.run.size);
    std::vector<cairo_glyph_t> glyphs;
    for (const PlacedGlyph& g : c.run.glyphs) glyphs.push_back({g.index, g.x, 0});
    SetColour(cr_, c.colour);
    cairo_show_glyphs(cr_, glyphs.data(), static_cast<int>(glyphs.size()));
    cairo_restore(cr_);
  }

 private:
  cairo_font_face_t* FaceOf(const Font& font) {
    auto found = faces_.find(&font);
    if (found != faces_.end()) return found->second;
    // Unhinted outlines: the vector page keeps the font's own shapes.
    cairo_font_face_t* face =
        cairo_ft_font_face_create_for_ft_face(font.face(), FT_LOAD_NO_HINTING);
    faces_[&font] = face;
    return face;
  }

  cairo_t* cr_;
  std::map<const Font*, cairo_font_face_t*> faces_;
};

std::string Lookup(const std::vector<PngText>& metadata, const std::string& key) {
  for (const PngText& t : metadata) {
    if (t.key == key) return t.value;
  }
  return "";
}

std::string EscapeXml(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

enum class VectorFormat { kPdf, kSvg };

std::string Render(const Drawing& drawing, VectorFormat format,
                   const std::vector<PngText>& metadata, const std::string& where) {
  std::string bytes;
  cairo_surface_t* surface = format == VectorFormat::kPdf
                                 ? cairo_pdf_surface_create_for_stream(
                                       AppendToString, &bytes, drawing.width(), drawing.height())
                                 : cairo_svg_surface_create_for_stream(
                                       AppendToString, &bytes, drawing.width(), drawing.height());
  if (format == VectorFormat::kPdf) {
    std::string subject;
    for (const PngText& t : metadata) {
      if (t.key == "Title" || t.key == "Software") continue;
      subject += (subject.empty() ? "" : "; ") + t.key + ": " + t.value;
    }
    if (const std::string title = Lookup(metadata, "Title"); !title.empty()) {
      cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_TITLE, title.c_str());
    }
    if (const std::string software = Lookup(metadata, "Software"); !software.empty()) {
      cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_CREATOR, software.c_str());
    }
    if (!subject.empty()) {
      cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_SUBJECT, subject.c_str());
    }
  } else {
    cairo_svg_surface_restrict_to_version(surface, CAIRO_SVG_VERSION_1_1);
    cairo_svg_surface_set_document_unit(surface, CAIRO_SVG_UNIT_PT);
  }
  cairo_t* cr = cairo_create(surface);
  {
    CairoPainter painter(cr);
    painter.Paint(drawing);
    cairo_show_page(cr);
    cairo_destroy(cr);
    cairo_surface_finish(surface);  // the faces stay alive until the glyphs are written
  }
  const cairo_status_t status = cairo_surface_status(surface);
  cairo_surface_destroy(surface);
  if (status != CAIRO_STATUS_SUCCESS) {
    throw RenderError(where + ": cairo: " + cairo_status_to_string(status));
  }
  if (format == VectorFormat::kSvg && !metadata.empty()) {
    // cairo has no SVG metadata API: <title> and <desc> go after the root tag.
    std::string head;
    if (const std::string title = Lookup(metadata, "Title"); !title.empty()) {
      head += "<title>" + EscapeXml(title) + "</title>\n";
    }
    head += "<desc>";
    for (const PngText& t : metadata) head += EscapeXml(t.key + ": " + t.value) + "\n";
    head += "</desc>\n";
    const std::size_t root = bytes.find("<svg");
    const std::size_t end = root == std::string::npos ? root : bytes.find('>', root);
    if (end != std::string::npos) bytes.insert(end + 1, "\n" + head);
  }
  return bytes;
}

}  // namespace

void WritePdf(const std::filesystem::path& path, const Drawing& drawing,
              const std::vector<PngText>& metadata) {
  WriteRenderedFile(path, Render(drawing, VectorFormat::kPdf, metadata, path.string()));
}

void WriteSvg(const std::filesystem::path& path, const Drawing& drawing,
              const std::vector<PngText>& metadata) {
  WriteRenderedFile(path, Render(drawing, VectorFormat::kSvg, metadata, path.string()));
}

}  // namespace atlas
