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
  for (const char* bad : {"640x", "0x480", "640x480x3", "-1x5", "640*480", "", " 640x480",
                          "99999999999x1", "4294967936x480"}) {  // sscanf once overflowed
    const Result<io::ImageSize> r = parseImageSize(bad);
    ASSERT_FALSE(r.ok()) << bad;
    EXPECT_NE(r.error().find("WIDTHxHEIGHT"), std::string::npos) << r.error();
  }
  // Issue 15: a size over the image limit is refused where it is given.
  const Result<io::ImageSize> big = parseImageSize("9000x9000");
  ASSERT_FALSE(big.ok());
  EXPECT_NE(big.error().find("over the limit"), std::string::npos) << big.error();
  EXPECT_TRUE(parseImageSize("8192x4096").ok());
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
