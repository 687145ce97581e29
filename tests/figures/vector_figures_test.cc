// Every figure (a panel, Figure 1, the orbit plot, the control chart; the
// atlas itself in atlas_figure_test) written as PNG, PDF and SVG from one
// Drawing: the PDF and SVG open in real readers (poppler's pdftoppm,
// librsvg's rsvg-convert) and their pages match the PNG within the
// tolerances of tests/draw/page_compare.h.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "draw/figure_file.h"
#include "figures/control_chart.h"
#include "figures/paper_figures.h"
#include "figures/sphere_plot.h"
#include "tests/draw/page_compare.h"

namespace atlas {
namespace {

namespace fs = std::filesystem;
constexpr double kDpi = 200;

void ExpectPagesMatchThePng(const Drawing& drawing, const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("atlas-figures-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  auto gl = CreateOffscreenContext();
  const FigureFileOptions options{.dpi = kDpi, .metadata = {{"Title", name}}, .context = gl.get()};
  for (const char* ext : {"png", "pdf", "svg"})
    WriteFigure(dir / (name + "." + ext), drawing, options);
  const Image png = ReadPng(dir / (name + ".png")).image;
  for (const char* ext : {"pdf", "svg"}) {
    const Image page = testing::RasterisePage(dir / (name + "." + ext), kDpi);
    const testing::PageDifference d = testing::ComparePages(png, page);
    EXPECT_TRUE(testing::WithinPageTolerance(d)) << name << "." << ext;
    std::printf("%s.%s vs PNG: mean |d| %.3f, %.4f over 64, worst block %.1f\n", name.c_str(), ext,
                d.mean_abs, d.fraction_over, d.worst_block);
  }
  if (!::testing::Test::HasFailure()) fs::remove_all(dir);  // kept to look at when it fails
}

TEST(VectorFigures, Figure1) {
  // A field whose neighbouring cells differ by up to a tenth of the scale,
  // as the atlas's do (the page tolerance assumes no sharper steps).
  ScalarField mle = ScalarField::Filled(36, 24, {0.05, 3.0}, {0.05, 2.0}, 0);
  for (int j = 0; j < 24; ++j) {
    for (int i = 0; i < 36; ++i)
      mle.Set(i, j, 0.02 + 0.1 * (0.5 + 0.5 * std::sin(0.5 * i + 0.3 * j)));
  }
  ExpectPagesMatchThePng(
      DrawFigure1(std::make_shared<const Font>(), &mle, 1.0, Vec3(1, 0, 0)).drawing, "figure1");
}

TEST(VectorFigures, OrbitPlot) {
  SpherePlotData data;
  for (int k = 0; k <= 2000; ++k) {
    const double t = 0.01 * k;
    data.gamma.push_back(
        Vec3(std::cos(t) * std::cos(0.4 * t), std::sin(t) * std::cos(0.4 * t), std::sin(0.4 * t)));
  }
  data.duration = 20;
  data.staude_axes = {Vec3(1, 0, 0), Vec3(-1, 0, 0)};
  data.title = "\u0393(t), I = (2, 2, 1), \u03bc = (1, 0, 0)";
  ExpectPagesMatchThePng(DrawPoissonSphere(std::make_shared<const Font>(), data), "orbit");
}

TEST(VectorFigures, ControlChart) {
  ControlChartCase c;
  for (const char* name : {"gcct", "optimal", "baseline"}) {
    ControlChartMethod m{name, {}};
    for (int n = 0; n <= 200; ++n) {
      m.run.t.push_back(0.1 * n);
      // Off the family by a growing spin: a smooth, growing balance residual.
      State x = FamilyState(c.manoeuvre.body, c.manoeuvre.theta0());
      x.head<3>() *= 1 + 0.002 * n;
      m.run.x.push_back(x);
      m.run.u.push_back(Vec3(std::sin(0.05 * n), 0, 0.3));
    }
    c.methods.push_back(m);
  }
  ExpectPagesMatchThePng(DrawControlChart(std::make_shared<const Font>(), {c, c, c}), "control");
}

}  // namespace
}  // namespace atlas
