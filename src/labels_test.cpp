#include "vsonar/labels.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace vsonar {
namespace {

TEST(LabelsFromMask, MapsDisplayColoursAndIgnoresOthers) {
  std::vector<ColorClass> classes(2);
  classes[0].name = "a";
  classes[0].display_rgb = {1, 2, 3};
  classes[1].name = "b";
  classes[1].display_rgb = {4, 5, 6};
  const std::vector<std::uint8_t> rgb{1, 2, 3, 4, 5, 6, 4, 5, 6, 0, 0, 0, 1, 2, 4, 1, 2, 3};
  const LabelImage l = labelsFromMask(rgb.data(), 3, 2, classes);
  EXPECT_EQ(l.ids, (std::vector<std::uint8_t>{0, 1, 1, kNoLabel, kNoLabel, 0}));
}

TEST(FillPolygon, MarksPixelsWhoseCentresAreInside) {
  LabelImage l;
  l.width = 10;
  l.height = 8;
  l.ids.assign(80, kNoLabel);
  // Rectangle from (2,1) to (6,4): pixel centres 2.5..5.5 x 1.5..3.5 → 4 x 3.
  EXPECT_EQ(fillPolygon(l, {{2, 1}, {6, 1}, {6, 4}, {2, 4}}, 3), 12);
  EXPECT_EQ(l.ids[1 * 10 + 2], 3);
  EXPECT_EQ(l.ids[3 * 10 + 5], 3);
  EXPECT_EQ(l.ids[4 * 10 + 5], kNoLabel);
  EXPECT_EQ(l.ids[1 * 10 + 6], kNoLabel);
  // A polygon larger than the image is clipped to it.
  LabelImage all = l;
  EXPECT_EQ(fillPolygon(all, {{-5, -5}, {50, -5}, {50, 50}, {-5, 50}}, 1), 80);
  // A triangle covers about half its bounding box.
  LabelImage tri = l;
  std::fill(tri.ids.begin(), tri.ids.end(), kNoLabel);
  const int n = fillPolygon(tri, {{0, 0}, {10, 8}, {0, 8}}, 2);
  EXPECT_NEAR(n, 40, 4);
}

// Issue 15: vertices far off the image (a --floor-region of +-1e10, a body
// mask out to 1e300) clip like any other: no crossing is cast to int unclamped.
TEST(FillPolygon, VerticesFarOffTheImageClipToIt) {
  LabelImage l;
  l.width = 10;
  l.height = 8;
  for (double far : {1e9, 1e10, 1e300}) {
    l.ids.assign(80, kNoLabel);
    EXPECT_EQ(fillPolygon(l, {{-far, -far}, {far, -far}, {far, far}, {-far, far}}, 1), 80) << far;
    l.ids.assign(80, kNoLabel);
    // The right half, its left edge at x = 5, its other corners far away.
    EXPECT_EQ(fillPolygon(l, {{5, -far}, {far, -far}, {far, far}, {5, far}}, 1), 40) << far;
  }
  l.ids.assign(80, kNoLabel);
  const double big = std::numeric_limits<double>::max();  // crossings overflow to inf or NaN
  const int n = fillPolygon(l, {{-big, 0}, {big, 0}, {big, 8}, {-big, 8}}, 1);
  EXPECT_GE(n, 0);
  EXPECT_LE(n, 80);
}

}  // namespace
}  // namespace vsonar
