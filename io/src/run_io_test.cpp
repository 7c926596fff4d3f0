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

// Issue 16: model.png says what its marks mean. With the scan and the command:
// +inf slices a green tick at the edge, NaN ones grey, -inf a red dot by the
// robot, the command an arc to where it goes in 2 s; a key for them and for
// the points' fading, top right.
int pixelsOf(const RgbImage& img, std::uint8_t r, std::uint8_t g, std::uint8_t b, int u0 = 0,
             int u1 = -1, int v0 = 0, int v1 = -1) {
  if (u1 < 0) u1 = img.width;
  if (v1 < 0) v1 = img.height;
  int n = 0;
  for (int v = v0; v < v1; ++v)
    for (int u = u0; u < u1; ++u) {
      const std::uint8_t* p = &img.rgb[(static_cast<std::size_t>(v) * img.width + u) * 3];
      n += p[0] == r && p[1] == g && p[2] == b;
    }
  return n;
}

TEST(ModelPicture, DrawsTheScansMarksTheCommandAndAKey) {
  const RadialModel m = modelWithBall();
  ModelPictureOptions o;
  o.size_px = 400;
  o.radius_m = 2.0;
  const RgbImage plain = drawModel(m, twoTypes(), 1.0, 4.0, nullptr, o);
  std::vector<double> scan(72, std::numeric_limits<double>::quiet_NaN());
  for (int k = 10; k < 20; ++k) scan[k] = std::numeric_limits<double>::infinity();
  scan[0] = 1.0;
  scan[36] = -std::numeric_limits<double>::infinity();  // behind
  WanderCommand c;
  c.forward_mps = 0.3;
  c.turn_rad_s = 0.0;
  o.scan = &scan;
  o.command = &c;
  const RgbImage img = drawModel(m, twoTypes(), 1.0, 4.0, nullptr, o);
  // The marks below the key's rows (top 80 px): in the picture only with the scan.
  EXPECT_EQ(pixelsOf(plain, 110, 190, 110), 0);
  EXPECT_GT(pixelsOf(img, 110, 190, 110, 0, 400, 80, 400), 5) << "+inf ticks";
  EXPECT_GT(pixelsOf(img, 110, 110, 110, 0, 400, 80, 400), 20) << "NaN ticks";
  // -inf straight behind, 0.16 m: below the centre.
  const double scale = (200.0 - 12.0) / 2.0;
  const int v = static_cast<int>(std::lround(200 + 0.16 * scale));
  EXPECT_GT(pixelsOf(img, 240, 60, 60, 190, 211, v - 4, v + 5), 5) << "-inf dot";
  // The command: 0.6 m straight ahead, above the centre.
  const int ahead = static_cast<int>(std::lround(200 - 0.6 * scale));
  EXPECT_GT(pixelsOf(img, 90, 200, 250, 195, 206, ahead - 4, ahead + 5), 5) << "the command's end";
  EXPECT_EQ(pixelsOf(plain, 90, 200, 250), 0);
  // The key, top right: more light pixels there than without scan and command
  // (at 640 px; a picture under 480 px keeps only the age's row).
  auto light = [](const RgbImage& i) {
    int n = 0;
    for (int vv = 0; vv < 80; ++vv)
      for (int u = i.width / 2; u < i.width; ++u)
        n += i.rgb[(static_cast<std::size_t>(vv) * i.width + u) * 3] > 200;
    return n;
  };
  EXPECT_GT(light(plain), 50) << "the age key";
  EXPECT_LT(light(img), light(plain) + 50) << "small: the age's row only";
  o.size_px = 640;
  const RgbImage big = drawModel(m, twoTypes(), 1.0, 4.0, nullptr, o);
  o.scan = nullptr;
  o.command = nullptr;
  const RgbImage big_plain = drawModel(m, twoTypes(), 1.0, 4.0, nullptr, o);
  EXPECT_GT(light(big), light(big_plain) + 100) << "the scan's and the command's rows";
}

}  // namespace
}  // namespace vsonar::io
