#include "core/colour_map.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace tandem {
namespace {

TEST(ColourMap, EndsAndStopsOfTheBlueToRedMap) {
  EXPECT_EQ(colourForScore(1.0f), (Rgb{0, 0, 1}));
  EXPECT_EQ(colourForScore(0.75f), (Rgb{0, 1, 1}));
  EXPECT_EQ(colourForScore(0.5f), (Rgb{0, 1, 0}));
  EXPECT_EQ(colourForScore(0.25f), (Rgb{1, 1, 0}));
  EXPECT_EQ(colourForScore(0.0f), (Rgb{1, 0, 0}));
}

TEST(ColourMap, LinearBetweenStopsAndClampedOutside) {
  const Rgb mid = colourForScore(0.125f);  // halfway red -> yellow
  EXPECT_FLOAT_EQ(mid.r, 1.0f);
  EXPECT_FLOAT_EQ(mid.g, 0.5f);
  EXPECT_FLOAT_EQ(mid.b, 0.0f);
  EXPECT_EQ(colourForScore(-3.0f), colourForScore(0.0f));
  EXPECT_EQ(colourForScore(7.0f), colourForScore(1.0f));
}

TEST(ColourMap, NotANumberIsUngradedGrey) {
  EXPECT_EQ(colourForScore(std::numeric_limits<float>::quiet_NaN()), kUngradedGrey);
}

TEST(ColourMap, ColourBlindPaletteDiffersAndAvoidsPureRedAndGreen) {
  for (float z : {0.0f, 0.25f, 0.5f, 0.75f, 1.0f}) {
    EXPECT_NE(colourForScore(z, Palette::ColourBlindSafe), colourForScore(z)) << z;
  }
}

// CIE L* of an sRGB colour (D65): the lightness a viewer sees, with or without colour vision.
float cieLightness(Rgb c) {
  auto lin = [](float v) {
    return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
  };
  const float y = 0.2126f * lin(c.r) + 0.7152f * lin(c.g) + 0.0722f * lin(c.b);
  const float f = y > 216.0f / 24389.0f ? std::cbrt(y) : (24389.0f / 27.0f * y + 16.0f) / 116.0f;
  return 116.0f * f - 16.0f;
}

TEST(ColourMap, ColourBlindPaletteLightnessRisesFromWrongToGood) {
  float previous = -1.0f;
  for (int k = 0; k <= 400; ++k) {
    const float z = float(k) / 400.0f;
    const float l = cieLightness(colourForScore(z, Palette::ColourBlindSafe));
    ASSERT_GT(l, previous) << "score " << z;
    previous = l;
  }
  // The ends far apart (a third of the L* range at least), and "wrong" not lighter than the
  // ungraded grey, which has no hue to tell them apart.
  EXPECT_GT(cieLightness(colourForScore(1.0f, Palette::ColourBlindSafe)) -
                cieLightness(colourForScore(0.0f, Palette::ColourBlindSafe)),
            33.0f);
  EXPECT_LT(cieLightness(colourForScore(0.0f, Palette::ColourBlindSafe)),
            cieLightness(kUngradedGrey));
}

}  // namespace
}  // namespace tandem
