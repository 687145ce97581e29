#include "draw/drawing.h"

#include <cmath>
#include <string>

#include "draw/render_error.h"

namespace atlas {
namespace {

// The run's box and baseline origin for a style: offsets along the text's
// own direction (u) and across it (v, downwards).
struct Placement {
  Rect box;
  Point origin;
};

Placement Place(const TextRun& run, Point anchor, const TextStyle& style) {
  const float w = static_cast<float>(run.advance), h = static_cast<float>(run.height());
  const float ascent = static_cast<float>(run.ascent);
  float du = 0, dv = 0;
  switch (style.h_align) {
    case HAlign::kLeft:
      du = 0;
      break;
    case HAlign::kCenter:
      du = w / 2;
      break;
    case HAlign::kRight:
      du = w;
      break;
  }
  switch (style.v_align) {
    case VAlign::kTop:
      dv = 0;
      break;
    case VAlign::kMiddle:
      dv = h / 2;
      break;
    case VAlign::kBaseline:
      dv = ascent;
      break;
    case VAlign::kBottom:
      dv = h;
      break;
  }
  if (!style.vertical) {
    const Rect box{anchor.x - du, anchor.y - dv, w, h};
    return {box, {box.x, box.y + ascent}};
  }
  // Rotated anticlockwise: the text runs upwards, its top faces left.
  const Rect box{anchor.x - dv, anchor.y - (w - du), h, w};
  return {box, {box.x + ascent, box.bottom()}};
}

// A line with subscripts, laid out: its box metrics (`line`: the advance of
// every piece, the full size's ascent and descent) and each piece's run, pen
// position along the line and drop below its baseline.
struct SubscriptedLine {
  TextRun line;
  std::vector<TextRun> runs;
  std::vector<double> at, drop;
};

SubscriptedLine LayOutSubscripted(const Font& font, std::string_view text, double size) {
  SubscriptedLine out;
  out.line = font.Layout("", size);
  double pen = 0;
  auto add = [&](std::string_view piece, bool sub) {
    if (piece.empty()) return;
    out.runs.push_back(font.Layout(piece, sub ? size * Drawing::kSubscriptScale : size));
    out.at.push_back(pen);
    out.drop.push_back(sub ? size * Drawing::kSubscriptDrop : 0);
    pen += out.runs.back().advance;
  };
  std::size_t plain = 0;
  for (std::size_t open = text.find("_{"); open != std::string_view::npos;
       open = text.find("_{", plain)) {
    const std::size_t close = text.find('}', open + 2);
    if (close == std::string_view::npos) {
      throw RenderError("drawing: '" + std::string(text) + "' opens a subscript it does not close");
    }
    add(text.substr(plain, open - plain), false);
    add(text.substr(open + 2, close - open - 2), true);
    plain = close + 1;
  }
  add(text.substr(plain), false);
  out.line.text = std::string(text);
  out.line.advance = pen;
  return out;
}

void Move(Point& p, Point d) {
  p.x += d.x;
  p.y += d.y;
}

}  // namespace

Drawing::Drawing(double width, double height) : width_(width), height_(height) {
  if (!(width > 0) || !(height > 0) || !std::isfinite(width) || !std::isfinite(height)) {
    throw RenderError("drawing: size " + std::to_string(width) + " × " + std::to_string(height) +
                      " pt is not positive and finite");
  }
}

void Drawing::FillRect(const Rect& r, const Colour& colour) {
  const Point corners[] = {
      {r.x, r.y}, {r.right(), r.y}, {r.right(), r.bottom()}, {r.x, r.bottom()}};
  FillConvexPolygon(corners, colour);
}

void Drawing::FillConvexPolygon(std::span<const Point> corners, const Colour& colour) {
  if (corners.size() < 3) return;
  commands_.push_back(FillPolygonCommand{{corners.begin(), corners.end()}, colour});
}

void Drawing::FillCircle(Point centre, float radius, const Colour& colour) {
  commands_.push_back(FillCircleCommand{centre, radius, colour});
}

void Drawing::StrokeCircle(Point centre, float radius, float width, const Colour& colour) {
  commands_.push_back(StrokeCircleCommand{centre, radius, width, colour});
}

void Drawing::StrokePolyline(std::span<const Point> points, float width, const Colour& colour,
                             std::span<const float> dash) {
  if (points.size() < 2) return;
  commands_.push_back(
      StrokeCommand{{points.begin(), points.end()}, width, colour, {dash.begin(), dash.end()}});
}

void Drawing::StrokeLine(Point a, Point b, float width, const Colour& colour,
                         std::span<const float> dash) {
  const Point points[] = {a, b};
  StrokePolyline(points, width, colour, dash);
}

void Drawing::StrokeRect(const Rect& r, float width, const Colour& colour) {
  const float h = width / 2;
  FillRect({r.x - h, r.y - h, r.width + width, width}, colour);
  FillRect({r.x - h, r.bottom() - h, r.width + width, width}, colour);
  FillRect({r.x - h, r.y + h, width, r.height - width}, colour);
  FillRect({r.right() - h, r.y + h, width, r.height - width}, colour);
}

void Drawing::DrawImage(std::shared_ptr<const Image> image, const Rect& dest) {
  if (!image || image->empty()) throw RenderError("drawing: an empty image");
  commands_.push_back(ImageCommand{std::move(image), dest});
}

Rect Drawing::TextBox(const Font& font, std::string_view text, Point anchor,
                      const TextStyle& style) {
  return Place(font.Layout(text, style.size), anchor, style).box;
}

Rect Drawing::DrawText(const std::shared_ptr<const Font>& font, std::string_view text, Point anchor,
                       const TextStyle& style) {
  if (!font) throw RenderError("drawing: text without a font");
  TextRun run = font->Layout(text, style.size);
  const Placement placed = Place(run, anchor, style);
  commands_.push_back(
      TextCommand{font, std::move(run), placed.origin, style.colour, style.vertical});
  return placed.box;
}

Rect Drawing::SubscriptedTextBox(const Font& font, std::string_view text, Point anchor,
                                 const TextStyle& style) {
  return Place(LayOutSubscripted(font, text, style.size).line, anchor, style).box;
}

Rect Drawing::DrawSubscriptedText(const std::shared_ptr<const Font>& font, std::string_view text,
                                  Point anchor, const TextStyle& style) {
  if (!font) throw RenderError("drawing: text without a font");
  SubscriptedLine laid = LayOutSubscripted(*font, text, style.size);
  const Placement placed = Place(laid.line, anchor, style);
  for (std::size_t k = 0; k < laid.runs.size(); ++k) {
    // Along the line and down across it: upwards and rightwards when vertical.
    const float u = static_cast<float>(laid.at[k]), v = static_cast<float>(laid.drop[k]);
    const Point origin = style.vertical ? Point{placed.origin.x + v, placed.origin.y - u}
                                        : Point{placed.origin.x + u, placed.origin.y + v};
    commands_.push_back(
        TextCommand{font, std::move(laid.runs[k]), origin, style.colour, style.vertical});
  }
  return placed.box;
}

void Drawing::Append(const Drawing& other, Point d) {
  for (DrawCommand command : other.commands_) {
    std::visit(
        [&](auto& c) {
          using T = std::decay_t<decltype(c)>;
          if constexpr (std::is_same_v<T, FillPolygonCommand>) {
            for (Point& p : c.corners) Move(p, d);
          } else if constexpr (std::is_same_v<T, StrokeCommand>) {
            for (Point& p : c.points) Move(p, d);
          } else if constexpr (std::is_same_v<T, FillCircleCommand> ||
                               std::is_same_v<T, StrokeCircleCommand>) {
            Move(c.centre, d);
          } else if constexpr (std::is_same_v<T, ImageCommand>) {
            c.dest = c.dest.Translated(d);
          } else {
            Move(c.origin, d);
          }
        },
        command);
    commands_.push_back(std::move(command));
  }
}

}  // namespace atlas
