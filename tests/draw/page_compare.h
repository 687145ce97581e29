// Test helpers: a PDF or SVG page rasterised by a real reader (pdftoppm from
// poppler-utils, rsvg-convert from librsvg2-bin) and compared with the PNG
// the GL backend draws from the same Drawing.
#ifndef ATLAS_TESTS_DRAW_PAGE_COMPARE_H_
#define ATLAS_TESTS_DRAW_PAGE_COMPARE_H_

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "draw/image.h"
#include "draw/png_io.h"

namespace atlas::testing {

// The page at `dpi` as poppler (PDF) or librsvg (SVG) draws it; throws if
// the reader fails (a file it cannot open is what these tests look for).
inline Image RasterisePage(const std::filesystem::path& file, double dpi) {
  const std::filesystem::path png = file.string() + ".reader.png";
  const std::string d = std::to_string(static_cast<int>(dpi));
  std::string command;
  if (file.extension() == ".pdf") {
    // -singlefile: no page-number suffix; -png writes <root>.png.
    const std::string root = png.string().substr(0, png.string().size() - 4);
    command = "pdftoppm -r " + d + " -png -singlefile '" + file.string() + "' '" + root + "'";
  } else {
    command = "rsvg-convert -d " + d + " -p " + d + " -b white -o '" + png.string() + "' '" +
              file.string() + "'";
  }
  command += " 2>" + file.string() + ".reader.log";
  if (std::system(command.c_str()) != 0) {
    throw std::runtime_error("the reader refused " + file.string() + ": " + command);
  }
  return ReadPng(png).image;
}

struct PageDifference {
  bool same_size = false;
  double mean_abs = 0;       // per channel, in 0…255, over every pixel
  double fraction_over = 0;  // of pixels with some channel differing by more than `over`
  double worst_block = 0;    // largest difference of the means of a block × block tile
};

// Compares RGB (the pages are opaque white), `over` and `block` as the
// caller's tolerance is stated.
inline PageDifference ComparePages(const Image& a, const Image& b, int over = 64, int block = 8) {
  PageDifference d;
  d.same_size = a.width() == b.width() && a.height() == b.height();
  if (!d.same_size) return d;
  double sum = 0;
  long over_count = 0;
  for (int y = 0; y < a.height(); ++y) {
    for (int x = 0; x < a.width(); ++x) {
      const Rgba8 p = a.At(x, y), q = b.At(x, y);
      const int dr = std::abs(p.r - q.r), dg = std::abs(p.g - q.g), db = std::abs(p.b - q.b);
      sum += dr + dg + db;
      over_count += std::max({dr, dg, db}) > over;
    }
  }
  const double pixels = static_cast<double>(a.width()) * a.height();
  d.mean_abs = sum / (3 * pixels);
  d.fraction_over = over_count / pixels;
  for (int by = 0; by + block <= a.height(); by += block) {
    for (int bx = 0; bx + block <= a.width(); bx += block) {
      for (int c = 0; c < 3; ++c) {
        double ma = 0, mb = 0;
        for (int y = by; y < by + block; ++y) {
          for (int x = bx; x < bx + block; ++x) {
            const Rgba8 p = a.At(x, y), q = b.At(x, y);
            ma += c == 0 ? p.r : c == 1 ? p.g : p.b;
            mb += c == 0 ? q.r : c == 1 ? q.g : q.b;
          }
        }
        d.worst_block = std::max(d.worst_block, std::abs(ma - mb) / (block * block));
      }
    }
  }
  return d;
}

// The tolerances of a page rasterised by a reader against the GL PNG of the
// same Drawing at the same dpi (≥ 150). Both draw the same shapes at the same
// places in the same colours; they differ only in how edges fall on pixels:
//   - GL anti-aliases with 4 samples per pixel (coverage in quarters), the
//     readers with exact area coverage; glyphs are rasterised by different
//     renderers (FreeType light hinting here, poppler's Splash and cairo's
//     there): up to a full step at every edge and glyph stem;
//   - poppler snaps the edges of the embedded heat-map image to whole pixels,
//     so a cell boundary can land one pixel from GL's: a 1-pixel band along
//     each boundary differs by the difference of the neighbouring cells'
//     colours (in the noisy MLE layers ~100 of 255, cells ~7 px wide at
//     200 dpi, so ~1/7 of heat-map pixels carry ~40 on average: ≈ 3 over a
//     page that is half heat map).
// Hence: a mean absolute difference per channel of at most 5 (of 255);
// at most 4 % of pixels differing by more than a quarter of the range (64),
// all of them on edges; and no 8 × 8 block whose mean differs by more than
// 40 — a misplaced boundary between cells differing by ≤ 100 (the atlas's
// fields; a test page must not have sharper steps between its cells) moves
// a block's mean by ≤ 100·15/64 ≈ 23 even where two cross it, and a
// glyph stem by ~30, whereas a missing, added or moved element (a label,
// a marker, a line, a wrong colour) moves it by far more. Flat areas are
// checked to the byte separately where a test can name them.
inline constexpr double kPageMeanTolerance = 5.0;
inline constexpr double kPageEdgeFraction = 0.04;
inline constexpr double kPageBlockTolerance = 40.0;

inline bool WithinPageTolerance(const PageDifference& d) {
  return d.same_size && d.mean_abs <= kPageMeanTolerance && d.fraction_over <= kPageEdgeFraction &&
         d.worst_block <= kPageBlockTolerance;
}

}  // namespace atlas::testing

#endif  // ATLAS_TESTS_DRAW_PAGE_COMPARE_H_
