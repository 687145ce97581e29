// A 2-D drawing surface on an off-screen GL context: filled triangles,
// rectangles, convex polygons, circles, (dashed) lines of any width and
// anti-aliased text, in pixel coordinates with the origin at the top-left
// corner and y pointing down (pixel (i, j) covers [i, i+1] × [j, j+1]).
// Geometry is anti-aliased by multisampling (4 samples where the driver has
// them); text by FreeType's coverage. The canvas renders into framebuffer
// objects of its own — never the context's default framebuffer — so it runs
// on any OffscreenContext backend.
//
//   auto gl = atlas::CreateOffscreenContext();
//   atlas::Canvas canvas(*gl, 640, 480);
//   canvas.Clear(atlas::kWhite);
//   canvas.FillRect({10, 10, 100, 50}, {0.2f, 0.4f, 0.8f, 1});
//   atlas::Font font;
//   canvas.DrawText(font, "μ = (1, 0, 0)", {320, 30}, {.pixel_size = 16,
//                   .h_align = atlas::HAlign::kCenter});
//   atlas::Image image = canvas.ReadImage();
#ifndef ATLAS_DRAW_CANVAS_H_
#define ATLAS_DRAW_CANVAS_H_

#include <memory>
#include <span>
#include <string_view>

#include "draw/colormap.h"
#include "draw/font.h"
#include "draw/image.h"
#include "draw/offscreen_context.h"

namespace atlas {

struct Point {
  float x = 0, y = 0;
};

struct Rect {
  float x = 0, y = 0, width = 0, height = 0;
  float right() const { return x + width; }
  float bottom() const { return y + height; }
  bool Contains(Point p) const { return p.x >= x && p.x <= right() && p.y >= y && p.y <= bottom(); }
  bool Intersects(const Rect& o) const {
    return x < o.right() && o.x < right() && y < o.bottom() && o.y < bottom();
  }
  // True if `inner` lies wholly inside this rectangle.
  bool Encloses(const Rect& inner) const {
    return inner.x >= x && inner.y >= y && inner.right() <= right() && inner.bottom() <= bottom();
  }
  Rect Inflated(float by) const { return {x - by, y - by, width + 2 * by, height + 2 * by}; }
};

struct Colour {
  float r = 0, g = 0, b = 0, a = 1;
  Colour() = default;
  Colour(float r_, float g_, float b_, float a_ = 1) : r(r_), g(g_), b(b_), a(a_) {}
  Colour(const Rgb& rgb, float a_ = 1) : r(rgb.r), g(rgb.g), b(rgb.b), a(a_) {}
};

inline const Colour kWhite{1, 1, 1, 1};
inline const Colour kBlack{0, 0, 0, 1};

enum class HAlign { kLeft, kCenter, kRight };
enum class VAlign { kTop, kMiddle, kBaseline, kBottom };

struct TextStyle {
  int pixel_size = 14;
  Colour colour = kBlack;
  HAlign h_align = HAlign::kLeft;
  VAlign v_align = VAlign::kBaseline;
  bool vertical = false;  // rotated 90° anticlockwise, reading upwards
};

class Canvas {
 public:
  // Throws RenderError if the size is not positive or exceeds the driver's
  // limit, or if the framebuffer cannot be made.
  Canvas(OffscreenContext& context, int width, int height, int samples = 4);
  ~Canvas();
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }
  int samples() const { return samples_; }

  void Clear(const Colour& colour);
  // Triangles as vertex triples, one colour (blended with its alpha).
  void FillTriangles(std::span<const Point> vertices, const Colour& colour);
  // Triangles with a colour per vertex (vertices.size() == colours.size()).
  void FillTriangles(std::span<const Point> vertices, std::span<const Colour> colours);
  void FillRect(const Rect& rect, const Colour& colour);
  void FillConvexPolygon(std::span<const Point> corners, const Colour& colour);
  void FillCircle(Point centre, float radius, const Colour& colour);
  void StrokeCircle(Point centre, float radius, float width, const Colour& colour);
  // A polyline `width` pixels wide with butt ends; `dash` alternates on and
  // off lengths in pixels (empty: solid).
  void StrokePolyline(std::span<const Point> points, float width, const Colour& colour,
                      std::span<const float> dash = {});
  void StrokeLine(Point a, Point b, float width, const Colour& colour,
                  std::span<const float> dash = {});
  void StrokeRect(const Rect& rect, float width, const Colour& colour);

  // Where DrawText would put `text`: its box snapped to whole pixels.
  Rect TextBox(const Font& font, std::string_view text, Point anchor, const TextStyle& style) const;
  // Draws `text` aligned on `anchor` and returns its box (as TextBox).
  Rect DrawText(const Font& font, std::string_view text, Point anchor, const TextStyle& style);

  // Resolves the samples and reads the picture back, rows top first.
  Image ReadImage();

 private:
  struct Impl;
  int width_, height_, samples_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace atlas

#endif  // ATLAS_DRAW_CANVAS_H_
