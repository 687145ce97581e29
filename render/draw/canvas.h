// A 2-D raster surface on an off-screen GL context — the engine behind the
// raster backend (draw/raster.h): filled triangles, rectangles, convex
// polygons, circles, (dashed) lines of any width, 8-bit coverage bitmaps
// (text, from draw/font.h) and RGBA images, in pixel coordinates with the
// origin at the top-left corner and y pointing down (pixel (i, j) covers
// [i, i+1] × [j, j+1]). Geometry is anti-aliased by multisampling (4 samples
// where the driver has them). The canvas renders into framebuffer objects of
// its own — never the context's default framebuffer — so it runs on any
// OffscreenContext backend.
//
//   auto gl = atlas::CreateOffscreenContext();
//   atlas::Canvas canvas(*gl, 640, 480);
//   canvas.Clear(atlas::kWhite);
//   canvas.FillRect({10, 10, 100, 50}, {0.2f, 0.4f, 0.8f, 1});
//   atlas::Image image = canvas.ReadImage();
#ifndef ATLAS_DRAW_CANVAS_H_
#define ATLAS_DRAW_CANVAS_H_

#include <memory>
#include <span>

#include "draw/font.h"
#include "draw/geometry.h"
#include "draw/image.h"
#include "draw/offscreen_context.h"

namespace atlas {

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

  // `colour` with the bitmap's coverage as alpha, its top-left pixel at
  // `top_left` (whole pixels, so that texels land on pixels); `vertical`
  // turns it 90° anticlockwise (text reading upwards).
  void DrawCoverage(const TextBitmap& bitmap, Point top_left, const Colour& colour, bool vertical);
  // `image` stretched over `dest` with nearest-neighbour sampling.
  void DrawImage(const Image& image, const Rect& dest);

  // Resolves the samples and reads the picture back, rows top first.
  Image ReadImage();

 private:
  struct Impl;
  int width_, height_, samples_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace atlas

#endif  // ATLAS_DRAW_CANVAS_H_
