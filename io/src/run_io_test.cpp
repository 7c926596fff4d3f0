#include "vsonar/io/run_io.hpp"

#include <gtest/gtest.h>

#include <limits>

#include <cmath>
#include <nlohmann/json.hpp>

#include "vsonar/angles.hpp"

namespace vsonar::io {
namespace {

ObjectOptions twoTypes() {
  ObjectOptions o;
  o.types.resize(2);
  o.types[0].name = "wall";
  o.types[0].display_rgb = {255, 255, 255};
  o.types[1].name = "ball";
  o.types[1].display_rgb = {255, 128, 0};
  return o;
}

// A model with one ball 1 m ahead, seen at t = 1.
RadialModel modelWithBall() {
  RadialModel m({}, 72, 2);
  VisionFrame f;
  f.reset(72, 2);
  for (int k = 0; k < 72; ++k) {
    f.ray(k).angle_rad = k * kPi / 36;
    for (int t = 0; t < 2; ++t) f.at(k, t).valid = false;
  }
  for (int k : {71, 0, 1}) {
    f.ray(k).in_view = true;
    f.ray(k).visible_start_m = 0.3;
    f.ray(k).visible_end_m = 2.0;
  }
  Detection& d = f.at(0, 1);
  d.valid = true;
  d.range_m = 1.0;
  d.x_m = 1.0;
  d.y_m = 0.0;
  f.ray(0).visible_end_m = 1.0;
  EXPECT_TRUE(m.visionUpdate(f, 1.0).ok());
  return m;
}

TEST(RunJson, OneLineWithTheModelScanAndCommand) {
  const RadialModel m = modelWithBall();
  std::vector<double> scan;
  m.scan(3u, 1.5, scan);
  RunRecord r;
  r.frame = 7;
  r.t = 1.5;
  r.name = "0007.png";
  r.vision = true;
  r.model = &m;
  r.scan = &scan;
  r.command.forward_mps = 0.1;
  r.warnings = {"odometry.csv:3: skipped"};
  const std::string line = runJsonLine(r, twoTypes());
  EXPECT_EQ(line.find('\n'), std::string::npos);
  const nlohmann::json j = nlohmann::json::parse(line);
  EXPECT_EQ(j["frame"], 7);
  EXPECT_TRUE(j["odometry"].is_null());
  ASSERT_EQ(j["scan"]["ranges"].size(), 72u);
  EXPECT_DOUBLE_EQ(j["scan"]["ranges"][0].get<double>(), 1.0);
  EXPECT_EQ(j["scan"]["ranges"][1], "inf");        // seen free
  EXPECT_TRUE(j["scan"]["ranges"][36].is_null());  // never seen
  EXPECT_FALSE(j["model"].contains("wall"));       // types without points are left out
  ASSERT_EQ(j["model"]["ball"].size(), 1u);
  EXPECT_DOUBLE_EQ(j["model"]["ball"][0][1].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["model"]["ball"][0][3].get<double>(), 1.0);  // last seen
  EXPECT_EQ(j["warnings"][0], "odometry.csv:3: skipped");
}

TEST(ModelPicture, PointsWhereTheyAreForwardUp) {
  const RadialModel m = modelWithBall();
  ModelPictureOptions o;
  o.size_px = 400;
  o.radius_m = 2.0;
  const RgbImage img = drawModel(m, twoTypes(), 1.0, 4.0, nullptr, o);
  ASSERT_EQ(img.width, 400);
  ASSERT_EQ(img.height, 400);
  // 1 m ahead: straight up from the centre by half the radius.
  const double scale = (200.0 - 12.0) / 2.0;
  const int u = 200, v = static_cast<int>(std::lround(200 - 1.0 * scale));
  const std::uint8_t* p = &img.rgb[(static_cast<std::size_t>(v) * 400 + u) * 3];
  EXPECT_EQ(p[0], 255);  // the ball's orange
  EXPECT_EQ(p[1], 128);
  EXPECT_EQ(p[2], 0);
  // Nothing orange 1 m behind.
  const std::uint8_t* q = &img.rgb[(static_cast<std::size_t>(400 - v) * 400 + u) * 3];
  EXPECT_FALSE(q[0] == 255 && q[1] == 128);
}

// Rings crossed by the column 5 px right of the robot, below it (the
// background is dark grey, rings a lighter grey).
int ringsBelow(const RgbImage& img) {
  const int u = img.width / 2 + 5;
  int runs = 0;
  bool in = false;
  for (int v = img.height / 2 + 25; v < img.height; ++v) {
    const std::uint8_t* p = &img.rgb[(static_cast<std::size_t>(v) * img.width + u) * 3];
    const bool ring = p[0] > 60 && p[0] < 130 && p[0] == p[1] && p[1] == p[2];
    runs += ring && !in;
    in = ring;
  }
  return runs;
}

// Issue 15: a scan may reach any finite range; the picture then draws rings
// further apart (at most 12), instead of one every 0.5 m for ever.
TEST(ModelPicture, AFarViewDrawsAFewWideRings) {
  const RadialModel m = modelWithBall();
  ModelPictureOptions o;
  o.size_px = 400;
  o.radius_m = 2.0;
  EXPECT_EQ(ringsBelow(drawModel(m, twoTypes(), 1.0, 4.0, nullptr, o)), 4);  // 0.5 m apart
  for (double far : {37.0, 1e6, 1e12, 1e150, 1e308}) {
    o.radius_m = far;
    const int rings = ringsBelow(drawModel(m, twoTypes(), 1.0, 4.0, nullptr, o));
    EXPECT_GE(rings, 5) << far;
    EXPECT_LE(rings, 12) << far;
  }
  o.radius_m = std::numeric_limits<double>::infinity();  // ends (no ring can be drawn)
  EXPECT_EQ(drawModel(m, twoTypes(), 1.0, 4.0, nullptr, o).width, 400);
}

}  // namespace
}  // namespace vsonar::io
