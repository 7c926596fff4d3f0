#include "cli_parse.hpp"

#include <gtest/gtest.h>

namespace vsonar::tools {
namespace {

TEST(CliParse, ImageSizes) {
  const Result<io::ImageSize> s = parseImageSize("640x480");
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->width, 640);
  EXPECT_EQ(s->height, 480);
  EXPECT_EQ(parseImageSize("176X144")->width, 176);
  for (const char* bad : {"640x", "0x480", "640x480x3", "-1x5", "640*480", ""}) {
    const Result<io::ImageSize> r = parseImageSize(bad);
    ASSERT_FALSE(r.ok()) << bad;
    EXPECT_NE(r.error().find("WIDTHxHEIGHT"), std::string::npos) << r.error();
  }
}

TEST(CliParse, PolygonsReadPointsAndRejectBadText) {
  const Result<std::vector<Point2>> p = parsePolygon("0,100,320,100,320,240.5");
  ASSERT_TRUE(p.ok());
  ASSERT_EQ(p->size(), 3u);
  EXPECT_DOUBLE_EQ((*p)[1].x, 320.0);
  EXPECT_DOUBLE_EQ((*p)[2].y, 240.5);
  EXPECT_FALSE(parsePolygon("1,2,3,4").ok());    // two points
  EXPECT_FALSE(parsePolygon("1,2,3,4,5").ok());  // odd
  const Result<std::vector<Point2>> x = parsePolygon("1,2,3,x,5,6");
  ASSERT_FALSE(x.ok());
  EXPECT_NE(x.error().find("'x' is not a number"), std::string::npos) << x.error();
  EXPECT_FALSE(parsePolygon("1,2,3,nan,5,6").ok());
  EXPECT_FALSE(parsePolygon("1,2,,4,5,6").ok());
  EXPECT_FALSE(parsePolygon("").ok());
}

}  // namespace
}  // namespace vsonar::tools
