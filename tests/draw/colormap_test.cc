#include "draw/colormap.h"

#include <gtest/gtest.h>

#include <cmath>

namespace atlas {
namespace {

// Relative luminance of an sRGB colour (IEC 61966-2-1 decoding, Rec. 709
// weights): a proxy for the lightness a reader sees.
double Luminance(const Rgb& c) {
  auto linear = [](double v) {
    return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
  };
  return 0.2126 * linear(c.r) + 0.7152 * linear(c.g) + 0.0722 * linear(c.b);
}

TEST(Colormap, ViridisEndsAreThePublishedEntries) {
  const Colormap& map = Viridis();
  ASSERT_EQ(map.size(), 256u);  // matplotlib's _viridis_data has 256 rows
  // First and last rows of the published table.
  EXPECT_FLOAT_EQ(map.Map(0).r, 0.267004f);
  EXPECT_FLOAT_EQ(map.Map(0).g, 0.004874f);
  EXPECT_FLOAT_EQ(map.Map(0).b, 0.329415f);
  EXPECT_FLOAT_EQ(map.Map(1).r, 0.993248f);
  EXPECT_FLOAT_EQ(map.Map(1).g, 0.906157f);
  EXPECT_FLOAT_EQ(map.Map(1).b, 0.143936f);
}

TEST(Colormap, GridPointsHitEntriesAndMidpointsAverageThem) {
  const Colormap& map = Viridis();
  // t = k/255 lands exactly on entry k; halfway between lands on the mean.
  for (std::size_t k : {0u, 17u, 128u, 254u}) {
    const double t = static_cast<double>(k) / 255.0;
    EXPECT_NEAR(map.Map(t).g, map.Entry(k).g, 1e-6) << "entry " << k;
    const double half = (k + 0.5) / 255.0;
    EXPECT_NEAR(map.Map(half).b, 0.5f * (map.Entry(k).b + map.Entry(k + 1).b), 1e-6);
  }
  // Out-of-range values clamp to the ends.
  EXPECT_FLOAT_EQ(map.Map(-3).r, map.Entry(0).r);
  EXPECT_FLOAT_EQ(map.Map(7).r, map.Entry(255).r);
}

TEST(Colormap, ViridisLightnessRisesMonotonically) {
  // The defining property of a sequential map: lightness rises with value.
  const Colormap& map = Viridis();
  for (std::size_t k = 1; k < map.size(); ++k) {
    EXPECT_GT(Luminance(map.Entry(k)), Luminance(map.Entry(k - 1))) << "entry " << k;
  }
}

TEST(Colormap, CoolWarmIsNeutralAtItsCentreAndSymmetricInLightness) {
  const Colormap& map = CoolWarm();
  ASSERT_EQ(map.size(), 33u);  // Moreland's CoolWarmFloat33 table
  // Moreland's centre entry is the grey (0.865, 0.865, 0.865).
  const Rgb centre = map.Map(0.5);
  EXPECT_NEAR(centre.r, 0.865, 1e-3);
  EXPECT_NEAR(centre.g, 0.865, 1e-3);
  EXPECT_NEAR(centre.b, 0.865, 1e-3);
  // A diverging map: lightness peaks at the centre, falls towards both ends,
  // and the two ends are about equally dark (within 0.03 in luminance, the
  // table being designed in Msh with equal end lightness).
  for (std::size_t k = 1; k <= 16; ++k) {
    EXPECT_GT(Luminance(map.Entry(k)), Luminance(map.Entry(k - 1)));
    EXPECT_GT(Luminance(map.Entry(32 - k)), Luminance(map.Entry(33 - k)));
  }
  EXPECT_NEAR(Luminance(map.Entry(0)), Luminance(map.Entry(32)), 0.03);
}

TEST(Colormap, FailedColourIsFarFromEveryEntry) {
  // A failed cell must not be mistaken for a value: its colour is at least
  // 0.3 (Euclidean, sRGB units) from every table entry.
  for (const Colormap* map : Colormaps()) {
    const Rgb f = map->failed_colour();
    for (std::size_t k = 0; k < map->size(); ++k) {
      const Rgb e = map->Entry(k);
      const double d = std::hypot(f.r - e.r, f.g - e.g, f.b - e.b);
      EXPECT_GT(d, 0.3) << map->name() << " entry " << k;
    }
  }
}

TEST(Colormap, EveryNamedMapIsDrawnUnderItsName) {
  // figure_spec/colormaps.h names the maps; each name finds the map that
  // carries it, so a layer drawn in "cool-warm" gets Moreland's table.
  ASSERT_EQ(Colormaps().size(), kColormaps.size());
  for (const ColormapEntry& entry : kColormaps) {
    EXPECT_EQ(ColormapOf(entry.id).name(), entry.name);
    EXPECT_EQ(FindColormap(entry.name), &ColormapOf(entry.id)) << entry.name;
  }
  EXPECT_EQ(&ColormapOf(ColormapId::kViridis), &Viridis());
  EXPECT_EQ(&ColormapOf(ColormapId::kCoolWarm), &CoolWarm());
  EXPECT_EQ(FindColormap("jet"), nullptr);
}

TEST(Colormap, ToRgba8RoundsToNearestByte) {
  // 0.5·255 = 127.5 rounds away from zero to 128; 1/255 is exactly byte 1.
  const Rgba8 p = ToRgba8({0.5f, 1.0f / 255.0f, 1.2f}, 0.0f);
  EXPECT_EQ(p.r, 128);
  EXPECT_EQ(p.g, 1);
  EXPECT_EQ(p.b, 255);  // clamped
  EXPECT_EQ(p.a, 0);
}

}  // namespace
}  // namespace atlas
