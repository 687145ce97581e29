// A figure description: a drawing on a page of width × height points
// (1 pt = 1/72 in), recorded as a list of primitives — filled convex polygons
// and circles, stroked (dashed) polylines and circles, images (heat maps)
// and lines of text — in painting order. The figures compose a Drawing once;
// every output is made from that same list: the GL raster backend draws it at
// any DPI for PNG (draw/raster.h), the cairo backend writes it as PDF or SVG
// with text and lines as vectors and images embedded (draw/vector_output.h).
// Coordinates have the origin at the top-left corner and y pointing down.
//
//   auto font = std::make_shared<const atlas::Font>();
//   atlas::Drawing d(252, 180);                       // 3.5 in × 2.5 in
//   d.FillRect({0, 0, 252, 180}, atlas::kWhite);
//   d.StrokeLine({20, 160}, {230, 20}, 0.8f, {0.1f, 0.1f, 0.1f});
//   d.DrawText(font, "I₂/I₁", {126, 174}, {.size = 8, .h_align = atlas::HAlign::kCenter});
//   // then atlas::WriteFigure("line.pdf", d), or .png, .svg (draw/figure_file.h)
#ifndef ATLAS_DRAW_DRAWING_H_
#define ATLAS_DRAW_DRAWING_H_

#include <memory>
#include <span>
#include <string_view>
#include <variant>
#include <vector>

#include "draw/font.h"
#include "draw/geometry.h"
#include "draw/image.h"

namespace atlas {

struct TextStyle {
  double size = 8;  // em size, points
  Colour colour = kBlack;
  HAlign h_align = HAlign::kLeft;
  VAlign v_align = VAlign::kBaseline;
  bool vertical = false;  // rotated 90° anticlockwise, reading upwards
};

// The primitives. A polygon is convex (every figure's is: rectangles,
// clipped half-planes, markers); strokes have butt ends.
struct FillPolygonCommand {
  std::vector<Point> corners;
  Colour colour;
};
struct FillCircleCommand {
  Point centre;
  float radius;
  Colour colour;
};
struct StrokeCommand {
  std::vector<Point> points;
  float width;
  Colour colour;
  std::vector<float> dash;  // on, off, on, … lengths; empty: solid
};
struct StrokeCircleCommand {
  Point centre;
  float radius, width;
  Colour colour;
};
// `image` stretched over `dest`, each pixel a sharp-edged block (no
// interpolation): a heat map's cells stay cells at any zoom.
struct ImageCommand {
  std::shared_ptr<const Image> image;
  Rect dest;
};
struct TextCommand {
  std::shared_ptr<const Font> font;
  TextRun run;
  Point origin;  // the start of the baseline
  Colour colour;
  bool vertical;
};
using DrawCommand = std::variant<FillPolygonCommand, FillCircleCommand, StrokeCommand,
                                 StrokeCircleCommand, ImageCommand, TextCommand>;

class Drawing {
 public:
  // Throws RenderError unless both sizes are positive and finite.
  Drawing(double width, double height);

  double width() const { return width_; }
  double height() const { return height_; }
  const std::vector<DrawCommand>& commands() const { return commands_; }

  void FillRect(const Rect& rect, const Colour& colour);
  void FillConvexPolygon(std::span<const Point> corners, const Colour& colour);
  void FillCircle(Point centre, float radius, const Colour& colour);
  void StrokeCircle(Point centre, float radius, float width, const Colour& colour);
  void StrokePolyline(std::span<const Point> points, float width, const Colour& colour,
                      std::span<const float> dash = {});
  void StrokeLine(Point a, Point b, float width, const Colour& colour,
                  std::span<const float> dash = {});
  // A frame `width` wide centred on the rectangle's edges (four fills, so
  // that its corners are square in every backend).
  void StrokeRect(const Rect& rect, float width, const Colour& colour);
  void DrawImage(std::shared_ptr<const Image> image, const Rect& dest);

  // Where DrawText would put `text`: its box (advance × ascent + descent).
  static Rect TextBox(const Font& font, std::string_view text, Point anchor,
                      const TextStyle& style);
  // Draws `text` aligned on `anchor` and returns its box.
  Rect DrawText(const std::shared_ptr<const Font>& font, std::string_view text, Point anchor,
                const TextStyle& style);

  // Text with subscripts: each "_{…}" of `text` is set at kSubscriptScale
  // of the size with its baseline kSubscriptDrop em below the line's
  // ("K_{geo}" draws K with a small lowered "geo", "T_{kin}(t)" likewise),
  // one TextCommand per piece; the braces and the underscore are not drawn.
  // The box is the line's, as DrawText's: the advance of every piece, the
  // ascent and descent of the full size. Throws RenderError for a "_{" that
  // is not closed.
  static constexpr double kSubscriptScale = 0.7, kSubscriptDrop = 0.18;
  static Rect SubscriptedTextBox(const Font& font, std::string_view text, Point anchor,
                                 const TextStyle& style);
  Rect DrawSubscriptedText(const std::shared_ptr<const Font>& font, std::string_view text,
                           Point anchor, const TextStyle& style);

  // Every command of `other`, moved by `offset`, painted over this drawing.
  void Append(const Drawing& other, Point offset);

 private:
  double width_, height_;
  std::vector<DrawCommand> commands_;
};

}  // namespace atlas

#endif  // ATLAS_DRAW_DRAWING_H_
