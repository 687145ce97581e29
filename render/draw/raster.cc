#include "draw/raster.h"

#include <cmath>
#include <string>
#include <type_traits>

#include "draw/canvas.h"
#include "draw/render_error.h"

namespace atlas {

int RasterSize(double points, double dpi) {
  return static_cast<int>(std::ceil(points * dpi / 72.0 - 1e-6));
}

Image RasterizeDrawing(OffscreenContext& context, const Drawing& drawing, double dpi, int samples) {
  if (!(dpi >= 10 && dpi <= 2400)) {
    throw RenderError("raster: " + std::to_string(dpi) + " dpi is outside 10…2400");
  }
  const float scale = static_cast<float>(dpi / 72.0);
  Canvas canvas(context, RasterSize(drawing.width(), dpi), RasterSize(drawing.height(), dpi),
                samples);
  canvas.Clear(kWhite);
  auto px = [scale](Point p) { return Point{p.x * scale, p.y * scale}; };
  for (const DrawCommand& command : drawing.commands()) {
    std::visit(
        [&](const auto& c) {
          using T = std::decay_t<decltype(c)>;
          if constexpr (std::is_same_v<T, FillPolygonCommand>) {
            std::vector<Point> corners;
            for (Point p : c.corners) corners.push_back(px(p));
            canvas.FillConvexPolygon(corners, c.colour);
          } else if constexpr (std::is_same_v<T, FillCircleCommand>) {
            canvas.FillCircle(px(c.centre), c.radius * scale, c.colour);
          } else if constexpr (std::is_same_v<T, StrokeCommand>) {
            std::vector<Point> points;
            for (Point p : c.points) points.push_back(px(p));
            std::vector<float> dash;
            for (float d : c.dash) dash.push_back(d * scale);
            canvas.StrokePolyline(points, c.width * scale, c.colour, dash);
          } else if constexpr (std::is_same_v<T, StrokeCircleCommand>) {
            canvas.StrokeCircle(px(c.centre), c.radius * scale, c.width * scale, c.colour);
          } else if constexpr (std::is_same_v<T, ImageCommand>) {
            const Point a = px({c.dest.x, c.dest.y}), b = px({c.dest.right(), c.dest.bottom()});
            canvas.DrawImage(*c.image, {a.x, a.y, b.x - a.x, b.y - a.y});
          } else {
            const Point o = px(c.origin);
            if (!c.vertical) {
              // Whole-pixel baseline; the fraction of a pixel along the line
              // goes into the glyphs' outlines.
              const float x0 = std::floor(o.x);
              const TextBitmap bitmap = c.font->Rasterize(c.run, scale, o.x - x0);
              canvas.DrawCoverage(bitmap, {x0 - bitmap.origin_x, std::round(o.y) - bitmap.origin_y},
                                  c.colour, false);
            } else {
              // Likewise upwards: the line runs along −y, so its start lies
              // the fraction ⌈y⌉ − y of a pixel above a whole-pixel row, and
              // that fraction goes into the outlines (a line drawn in pieces,
              // as subscripts are, keeps each piece where the layout put it).
              const float oy = std::ceil(o.y), ox = std::round(o.x);
              const TextBitmap bitmap = c.font->Rasterize(c.run, scale, oy - o.y);
              canvas.DrawCoverage(bitmap,
                                  {ox - bitmap.origin_y, oy + bitmap.origin_x - bitmap.width},
                                  c.colour, true);
            }
          }
        },
        command);
  }
  return canvas.ReadImage();
}

}  // namespace atlas
