// The plane geometry and colours of the drawing layer: points and rectangles
// in the drawing's units (points, 1/72 in, for a Drawing; pixels for a
// Canvas), origin at the top-left corner, y pointing down; colours as
// straight-alpha sRGB in [0, 1].
//
//   atlas::Rect plot{40, 20, 300, 200};
//   bool inside = plot.Contains({100, 50});
//   atlas::Colour ink{0.08f, 0.08f, 0.08f};
#ifndef ATLAS_DRAW_GEOMETRY_H_
#define ATLAS_DRAW_GEOMETRY_H_

#include "draw/colormap.h"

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
  Rect Translated(Point d) const { return {x + d.x, y + d.y, width, height}; }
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

}  // namespace atlas

#endif  // ATLAS_DRAW_GEOMETRY_H_
