// Object identification on hand-built scan lines: a label image of horizontal
// bands (so the ray straight ahead, the image's centre column, crosses them in
// order), each band placed by the ground range of its edges.
#include "vsonar/config.hpp"
#include "vsonar/objects.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "vsonar/angles.hpp"

namespace vsonar {
namespace {

constexpr std::uint8_t kUnknown = 0, kFloor = 1, kWhite = 2, kRed = 3;
enum Type { kWallType = 0, kStripeType, kObstacleType, kRobotType };

// The preset's rules (config/robocup_aibo.yaml), on four classes.
Config config() {
  Config c;
  c.colors.unknown_class = "unknown";
  c.colors.classes = {{"unknown", {128, 128, 128}, 0.5, {}},
                      {"floor", {0, 160, 0}, 0.5, {}},
                      {"white", {255, 255, 255}, 0.5, {}},
                      {"red", {220, 0, 0}, 0.5, {}}};
  c.objects.floor_classes = {"floor"};
  ObjectRule wall;
  wall.name = "wall";
  wall.ok = {"white", "unknown"};
  wall.best = "white";
  wall.k = 3;
  wall.min_width_m = 0.05;
  wall.min_width_rel = 0.25;
  wall.max_floor_after = 0.5;
  wall.floor_after_px = 3;
  wall.min_across_m = 0.1;
  ObjectRule stripe;
  stripe.name = "stripe";
  stripe.ok = {"white"};
  stripe.best = "white";
  stripe.k = 2;
  stripe.unless = "wall";
  stripe.occludes = false;
  ObjectRule obstacle;
  obstacle.name = "unknown_obstacle";
  obstacle.ok = {"unknown"};
  obstacle.best = "unknown";
  obstacle.k = 5;
  obstacle.min_width_m = 0.04;
  obstacle.edge_of = {"white"};
  obstacle.edge_px = 2;
  obstacle.peek_types = {"red_robot"};
  obstacle.peek_px = 20;
  obstacle.peek_m = 0.1;
  ObjectRule robot;
  robot.name = "red_robot";
  robot.ok = {"red"};
  robot.best = "red";
  robot.k = 3;
  c.objects.types = {wall, stripe, obstacle, robot};
  return c;
}

// A 320x240 camera (60 degrees wide) 0.25 m up, pitched 20 degrees down; at
// 1 m a pixel row covers ~1.5 cm of floor, at 2 m ~6 cm.
class Bands {
 public:
  explicit Bands(double max_range_m = 5.0, Config c = config()) : config_(std::move(c)) {
    camera_ = PlacedCamera::create(model_, poseFromXyzRpy({0, 0, 0.25}, {0, 20 * kDeg, 0}).value())
                  .value();
    ImageLayout layout;
    layout.width = 320;
    layout.height = 240;
    layout.stride_bytes = 640;
    ScanOptions scan;
    scan.max_range_m = max_range_m;
    EXPECT_TRUE(computeScanGeometry(camera_, scan, layout, BodyMask{}, geometry_).ok());
    labels_.assign(320 * 240, kFloor);
  }
  // Image row of the floor point `range_m` straight ahead.
  double row(double range_m) const {
    return camera_.pointToPixel(Eigen::Vector3d(range_m, 0, 0))->y();
  }
  // Paints the rows whose centres lie between the images of the two ranges.
  Bands& paint(double near_m, double far_m, std::uint8_t cls) {
    const double v_near = row(near_m), v_far = far_m > 1e3 ? -1.0 : row(far_m);
    for (int v = 0; v < 240; ++v) {
      if (v > v_far && v <= v_near) std::fill_n(labels_.begin() + v * 320, 320, cls);
    }
    return *this;
  }
  void paintRow(int v, std::uint8_t cls) { std::fill_n(labels_.begin() + v * 320, 320, cls); }
  // Paints `n` rows from the one holding `near_m` upwards (towards the far end).
  Bands& paintRows(double near_m, int n, std::uint8_t cls) {
    const int v0 = static_cast<int>(std::floor(row(near_m)));
    for (int v = v0; v > v0 - n; --v) std::fill_n(labels_.begin() + v * 320, 320, cls);
    return *this;
  }
  // Paints the floor points straight ahead between the two ranges and within
  // `half_width_m` of the ray: a flat strip along it, seen end-on.
  Bands& paintStrip(double near_m, double far_m, double half_width_m, std::uint8_t cls) {
    for (int v = 0; v < 240; ++v) {
      for (int u = 0; u < 320; ++u) {
        const std::optional<Eigen::Vector3d> g = camera_.pixelToGround(Eigen::Vector2d(u, v));
        if (g && g->x() >= near_m && g->x() < far_m && std::abs(g->y()) <= half_width_m)
          labels_[v * 320 + u] = cls;
      }
    }
    return *this;
  }
  void set(int u, int v, std::uint8_t cls) { labels_[v * 320 + u] = cls; }
  // What the identifier reports straight ahead for `type`; `beside`: with the
  // frame's pixels off the scan line (ObjectRule::min_across_m).
  Detection detect(int type, bool beside = true) {
    return frame(beside).at(0, type);  // ray 0: straight ahead
  }
  // `near_ground`: identify()'s (false: the sonar loop's robot has not stood
  // on such ground, ObjectOptions::near_ground_memory_m).
  VisionFrame frame(bool beside = true, bool near_ground = true) {
    ScanRuns runs;
    EXPECT_TRUE(runLengthEncodeLabels(geometry_, labels_.data(), 320, runs).ok());
    const ObjectIdentifier id = ObjectIdentifier::create(config_.colors, config_.objects).value();
    VisionFrame out;
    id.identify(geometry_, runs, out,
                beside ? PixelClasses(geometry_, labels_.data(), 320) : PixelClasses{},
                near_ground);
    return out;
  }
  // Sets the luminance of the rows between the two ranges (the rest: 150),
  // for frames classified from an image (imageFrame).
  Bands& shade(double near_m, double far_m, std::uint8_t y) {
    const double v_near = row(near_m), v_far = far_m > 1e3 ? -1.0 : row(far_m);
    for (int v = 0; v < 240; ++v) {
      if (v > v_far && v <= v_near) std::fill_n(luma_.begin() + v * 320, 320, y);
    }
    return *this;
  }
  void shadeRow(int v, std::uint8_t y) { std::fill_n(luma_.begin() + v * 320, 320, y); }
  // Sets the V (red chroma) of columns u0..u1 of the rows between the two
  // ranges (the rest: 128): colours that the table, which looks at U only,
  // gives the same class.
  Bands& tint(double near_m, double far_m, int u0, int u1, std::uint8_t v_chroma) {
    const double v_near = row(near_m), v_far = far_m > 1e3 ? -1.0 : row(far_m);
    for (int v = 0; v < 240; ++v) {
      if (v > v_far && v <= v_near)
        std::fill(chroma_.begin() + v * 320 + u0, chroma_.begin() + v * 320 + u1 + 1, v_chroma);
    }
    return *this;
  }
  // The frame of a YUYV image of the bands: each class its own U, the
  // luminance shade() painted; classified with a table of those U values and
  // the luminance kept, as the vision pipeline does for ObjectOptions::darker_type.
  VisionFrame imageFrame(bool near_ground = true) {
    std::vector<std::uint8_t> yuyv(320 * 240 * 2);
    for (int i = 0; i < 320 * 240; i += 2) {
      yuyv[2 * i] = luma_[i];
      yuyv[2 * i + 1] = classU(labels_[i]);
      yuyv[2 * i + 2] = luma_[i + 1];
      yuyv[2 * i + 3] = chroma_[i];
    }
    ColorTable table(kUnknown);
    for (std::uint8_t c : {kUnknown, kFloor, kWhite, kRed}) {
      for (int y = 0; y < ColorTable::kYBins; ++y)
        for (int v = 0; v < ColorTable::kVBins; ++v) table.setBox(y, classU(c) >> 2, v, c);
    }
    const ImageView image{yuyv.data(), 320, 240, 640, PixelFormat::kYuyv};
    ScanRuns runs;
    EXPECT_TRUE(classifyScanLines(geometry_, table, image, runs, true, true, true).ok());
    const ObjectIdentifier id = ObjectIdentifier::create(config_.colors, config_.objects).value();
    VisionFrame out;
    id.identify(geometry_, runs, out, PixelClasses(geometry_, table, image), near_ground);
    return out;
  }
  // Paints the columns u0..u1 (inclusive) of the rows between the two ranges.
  Bands& paintColumns(double near_m, double far_m, int u0, int u1, std::uint8_t cls) {
    const double v_near = row(near_m), v_far = far_m > 1e3 ? -1.0 : row(far_m);
    for (int v = 0; v < 240; ++v) {
      if (v > v_far && v <= v_near) std::fill(labels_.begin() + v * 320 + u0,
                                              labels_.begin() + v * 320 + u1 + 1, cls);
    }
    return *this;
  }

 private:
  Config config_;
  CameraModel model_ = CameraModel::create(pinholeIntrinsics(320, 240, 60.0)).value();
  PlacedCamera camera_;  // refers to model_
  ScanGeometry geometry_;
  std::vector<std::uint8_t> labels_;
  std::vector<std::uint8_t> luma_ = std::vector<std::uint8_t>(320 * 240, 150);
  std::vector<std::uint8_t> chroma_ = std::vector<std::uint8_t>(320 * 240, 128);
  static std::uint8_t classU(std::uint8_t c) { return static_cast<std::uint8_t>(40 + 40 * c); }
};

// Ranges are where the set's first pixel begins: within a pixel row of the band.
constexpr double kRowTol = 0.03;

// `type` is found straight ahead, its range within `tol` of `range_m`.
void expectFoundAt(Bands& b, int type, double range_m, double tol = kRowTol) {
  const Detection d = b.detect(type);
  ASSERT_TRUE(d.valid) << "type " << type << " not found";
  EXPECT_NEAR(d.range_m, range_m, tol) << "type " << type;
}

TEST(WallOrStripe, ALineWithFloorBeyondItIsAStripe) {
  Bands b;
  b.paint(1.0, 1.05, kWhite);
  EXPECT_FALSE(b.detect(kWallType).valid);
  const Detection s = b.detect(kStripeType);
  ASSERT_TRUE(s.valid);
  EXPECT_NEAR(s.range_m, 1.0, kRowTol);
}

TEST(WallOrStripe, ALineFollowedByAnObstacleIsAStripeForItIsThin) {
  Bands b;
  b.paint(1.0, 1.05, kWhite).paint(1.05, 1.6, kUnknown);
  EXPECT_FALSE(b.detect(kWallType).valid);
  EXPECT_TRUE(b.detect(kStripeType).valid);
  const Detection o = b.detect(kObstacleType);
  ASSERT_TRUE(o.valid);
  EXPECT_NEAR(o.range_m, 1.05, kRowTol);
}

TEST(WallOrStripe, AnUprightWallRisesAndHasNoFloorAboveIt) {
  // A 10 cm wall at 2 m seen from 0.25 m covers 2..3.33 m as if flat; above
  // it the room (unknown).
  Bands b;
  b.paint(2.0, 2.0 * 0.25 / 0.15, kWhite).paint(2.0 * 0.25 / 0.15, 1e9, kUnknown);
  const Detection w = b.detect(kWallType);
  ASSERT_TRUE(w.valid);
  EXPECT_NEAR(w.range_m, 2.0, 0.1);
  EXPECT_FALSE(b.detect(kStripeType).valid);
}

TEST(WallOrStripe, AnUprightWhiteSetWithFloorRightAfterItIsFlat) {
  // Wide enough for a wall, but floor fills what follows: a line seen end-on.
  Bands b;
  b.paint(1.0, 2.0, kWhite);
  EXPECT_FALSE(b.detect(kWallType).valid);
  EXPECT_TRUE(b.detect(kStripeType).valid);
}

TEST(WallOrStripe, ABorderLineBeforeAWallIsAStripeAndTheWallBehindIsStillFound) {
  Bands b;
  b.paint(1.0, 1.05, kWhite).paint(1.2, 2.0, kWhite).paint(2.0, 1e9, kUnknown);
  const Detection w = b.detect(kWallType);
  ASSERT_TRUE(w.valid);
  EXPECT_NEAR(w.range_m, 1.2, kRowTol);
  const Detection s = b.detect(kStripeType);
  ASSERT_TRUE(s.valid);
  EXPECT_NEAR(s.range_m, 1.0, kRowTol);
}

TEST(WallOrStripe, AMatBeforeAWallIsFlatForFloorFollowsItRightAway) {
  // A white mat from 0.6 to 1.6 m, 15 cm of floor, then a 10 cm wall: the mat
  // rises as far as a wall would, and of as many pixels after it as it has,
  // most are the wall's; only the first few are floor.
  const double wall_top = 1.75 * 0.25 / 0.15;
  auto scene = [&](Bands& b) {
    b.paint(0.6, 1.6, kWhite).paint(1.75, wall_top, kWhite).paint(wall_top, 1e9, kUnknown);
  };
  Config whole = config();
  whole.objects.types[kWallType].floor_after_px = 0;  // the window as long as the set
  Bands before(5.0, whole);
  scene(before);
  const Detection mat = before.detect(kWallType);
  ASSERT_TRUE(mat.valid);
  EXPECT_NEAR(mat.range_m, 0.6, kRowTol) << "the mat taken for a wall hides the wall";

  Bands b;
  scene(b);
  expectFoundAt(b, kWallType, 1.75, 0.05);
  expectFoundAt(b, kStripeType, 0.6);
  // One floor pixel (noise) right above a wall does not make it flat.
  Bands n;
  n.paint(2.0, 2.0 * 0.25 / 0.15, kWhite).paint(2.0 * 0.25 / 0.15, 1e9, kUnknown);
  n.paintRow(static_cast<int>(std::floor(n.row(2.0 * 0.25 / 0.15))), kFloor);
  EXPECT_TRUE(n.detect(kWallType).valid);
}

TEST(WallOrStripe, AWallTheTableCallsPartlyUnknownIsOneSet) {
  // A beige wall 10 cm high at 1 m whose rows go 2 to white, 1 to unknown: no
  // white run reaches k = 3, white and unknown together do (white 2/3 of it).
  const double top = 1.0 * 0.25 / 0.15;
  auto wall = [&](Bands& b, std::uint8_t room = kRed) {
    b.paint(1.0, top, kWhite).paint(top, 1e9, room);
    const int v0 = static_cast<int>(std::floor(b.row(1.0)));
    const int v1 = static_cast<int>(std::ceil(b.row(top)));
    for (int v = v0 - 2; v > v1; v -= 3) b.paintRow(v, kUnknown);
  };
  Config white_only = config();
  white_only.objects.types[kWallType].ok = {"white"};
  Bands before(5.0, white_only);
  wall(before);
  EXPECT_FALSE(before.detect(kWallType).valid);
  Bands b;
  wall(b);
  expectFoundAt(b, kWallType, 1.0);
  // Under a room the table calls unknown too (more unknown than white in all),
  // the set is its part that passes the count: the wall, ending at its top.
  Bands r;
  wall(r, kUnknown);
  const Detection u = r.detect(kWallType);
  ASSERT_TRUE(u.valid);
  EXPECT_NEAR(u.range_m, 1.0, kRowTol);
  const double wall_rows = r.row(1.0) - r.row(top);  // one pixel per row straight ahead
  EXPECT_LE(u.last_pixel - u.first_pixel + 1, wall_rows + 2);
}

TEST(WallOrStripe, ALineSeenEndOnThatRunsIntoABoxIsThinInItsLead) {
  // A 5 cm line from 0.6 to 1.5 m straight ahead, an unknown box beyond it:
  // one set of white, then unknown, wide across in the box but thin where it
  // begins. The line is a stripe and the box an obstacle at its own range.
  Bands b;
  b.paintStrip(0.6, 1.5, 0.025, kWhite).paint(1.5, 1e9, kUnknown);
  EXPECT_FALSE(b.detect(kWallType).valid);
  expectFoundAt(b, kStripeType, 0.6);
  expectFoundAt(b, kObstacleType, 1.5);
}

TEST(WallOrStripe, ALineRunningOntoAMatIsThinInItsOwnClassAndTheWallBehindIsFound) {
  // A 5 cm line from 0.6 to 1.5 m straight ahead runs onto a mat the table
  // calls unknown (beside it from 0.8 m, across the ray from 1.5 to 1.7 m);
  // behind the mat, a 10 cm wall. Walked over white and unknown, the line's
  // middle is wide (the mat beside it); over white alone it is 5 cm.
  const double top = 1.7 * 0.25 / 0.15;
  Bands b;
  b.paintStrip(0.8, 1.7, 0.6, kUnknown).paintStrip(0.6, 1.5, 0.025, kWhite);
  b.paint(1.7, top, kWhite).paint(top, 1e9, kRed);
  expectFoundAt(b, kWallType, 1.7, 0.05);
  expectFoundAt(b, kStripeType, 0.6);
}

TEST(WallOrStripe, ASetRunningToTheEndOfTheViewNeedsOnlyItsAbsoluteWidth) {
  // Scanned to 3 m, a wall from 2.6 m is cut off: 0.4 m < a quarter of its
  // range, yet it may rise beyond the view.
  Bands b(3.0);
  b.paint(2.6, 1e9, kWhite);
  EXPECT_TRUE(b.detect(kWallType).valid);
  // A set as wide that ends before the view does is held to the relative width.
  Bands c(3.0);
  c.paint(2.3, 2.6, kWhite).paint(2.6, 1e9, kUnknown);
  EXPECT_FALSE(c.detect(kWallType).valid);
  EXPECT_TRUE(c.detect(kStripeType).valid);
}

TEST(WallOrStripe, ALineSeenEndOnIsThinAcrossTheRayAndSoAStripe) {
  // A 5 cm line from 0.6 to 2.5 m straight ahead, a box beyond it: along the
  // ray it rises like a wall and no floor follows it; across, it is 5 cm.
  Bands b;
  b.paintStrip(0.6, 2.5, 0.025, kWhite).paint(2.5, 1e9, kUnknown);
  EXPECT_TRUE(b.detect(kWallType, false).valid) << "without looking beside the line";
  EXPECT_FALSE(b.detect(kWallType).valid);
  const Detection s = b.detect(kStripeType);
  ASSERT_TRUE(s.valid);
  EXPECT_NEAR(s.range_m, 0.6, kRowTol);
  // 30 cm across is no line: a wall (a white box) as before.
  Bands w;
  w.paintStrip(0.6, 2.5, 0.15, kWhite).paint(2.5, 1e9, kUnknown);
  EXPECT_TRUE(w.detect(kWallType).valid);
}

TEST(WallOrStripe, TheWalkAcrossStepsOverNoiseAndCountsTheImageSideAsWide) {
  // A wall of full rows with speckle of another class: columns of 1-2 pixels beside the
  // ray do not end the walk across it.
  Bands b;
  b.paint(1.0, 1.5, kWhite).paint(1.5, 1e9, kUnknown);
  for (int v = 0; v < 240; ++v) {
    for (int u : {157, 158, 163, 170, 171}) b.set(u, v, kRed);
  }
  EXPECT_TRUE(b.detect(kWallType).valid);
  // Three such columns in a row end it on that side: 4 cm of white between
  // them, and the other side reaches the image's border: still wide.
  Bands c;
  c.paint(1.0, 1.5, kWhite).paint(1.5, 1e9, kUnknown);
  for (int v = 0; v < 240; ++v) {
    for (int u : {163, 164, 165}) c.set(u, v, kRed);
  }
  EXPECT_TRUE(c.detect(kWallType).valid);
  // Closed on both sides within 5 cm: a line.
  for (int v = 0; v < 240; ++v) {
    for (int u : {153, 154, 155}) c.set(u, v, kRed);
  }
  EXPECT_FALSE(c.detect(kWallType).valid);
}

TEST(WallOrStripe, AWalkAcrossABridgedSetStartsOnItsOwnClass) {
  // A wall that bridges noise: a 2-row band of another class across the ray right at
  // the set's middle pixel must not close the walk at once.
  Config c = config();
  c.objects.types[kWallType].bridge_px = 2;
  Bands b(5.0, c);
  b.paint(1.0, 1.5, kWhite).paint(1.5, 1e9, kUnknown);
  const int v_hi = static_cast<int>(std::floor(b.row(1.0)));
  const int v_lo = static_cast<int>(std::floor(b.row(1.5))) + 1;
  const int mid = v_hi - (v_hi - v_lo) / 2;
  b.paintRow(mid, kRed);
  b.paintRow(mid + 1, kRed);
  const Detection w = b.detect(kWallType);
  ASSERT_TRUE(w.valid);
  EXPECT_NEAR(w.range_m, 1.0, kRowTol);
}

TEST(MinimumSize, AWidthInMetresCountsFarPixelsAndNotNearSpeckle) {
  Config c = config();
  c.objects.types[kObstacleType].k = 2;
  c.objects.types[kObstacleType].min_width_m = 0.05;
  Bands near(5.0, c);
  near.paintRows(0.5, 2, kUnknown);  // 2 rows at 0.5 m: ~1.4 cm of floor
  EXPECT_FALSE(near.detect(kObstacleType).valid);
  Bands far(5.0, c);
  far.paintRows(2.0, 2, kUnknown);  // 2 rows at 2 m: ~12 cm
  const Detection d = far.detect(kObstacleType);
  ASSERT_TRUE(d.valid);
  EXPECT_NEAR(d.range_m, 2.0, 0.1);
}

// The preset's unknown obstacle: k = 5 pixels and 4 cm of floor as if flat.
// Near the robot 5 rows are under 4 cm (speckle, a shadow's or a line's mixed
// pixels); further out the same rows are an obstacle, and near one the 4 cm
// are 8 or so rows.
TEST(MinimumSize, ThePresetsUnknownObstacleCoversFourCentimetresOfFloor) {
  Bands near;
  near.paintRows(0.5, 5, kUnknown);  // 5 rows at 0.5 m: ~2.3 cm of floor
  EXPECT_FALSE(near.detect(kObstacleType).valid);
  Bands far;
  far.paintRows(1.0, 5, kUnknown);  // 5 rows at 1 m: ~7.5 cm
  const Detection d = far.detect(kObstacleType);
  ASSERT_TRUE(d.valid);
  EXPECT_NEAR(d.range_m, 1.0, kRowTol);
  Bands deep;
  deep.paint(0.5, 0.55, kUnknown);  // 5 cm at 0.5 m
  const Detection e = deep.detect(kObstacleType);
  ASSERT_TRUE(e.valid);
  EXPECT_NEAR(e.range_m, 0.5, kRowTol);
}

TEST(MinimumSize, MixedPixelsAtTheEdgeOfALineAreNoObstacle) {
  Config c = config();
  c.objects.types[kObstacleType].k = 1;
  Bands edge(5.0, c);
  edge.paint(1.0, 1.05, kWhite);
  edge.paintRows(1.05, 2, kUnknown);  // the blurred far edge of the line
  EXPECT_FALSE(edge.detect(kObstacleType).valid);
  EXPECT_TRUE(edge.detect(kStripeType).valid);
  // Three pixels are more than an edge; two in open floor are no edge.
  Bands wide(5.0, c);
  wide.paint(1.0, 1.05, kWhite);
  wide.paintRows(1.05, 3, kUnknown);
  EXPECT_TRUE(wide.detect(kObstacleType).valid);
  Bands open(5.0, c);
  open.paintRows(1.5, 2, kUnknown);
  EXPECT_TRUE(open.detect(kObstacleType).valid);
}

TEST(PeekAhead, ARobotDirectlyAboveTheObstacleIsThatRobot) {
  Bands b;
  b.paint(1.0, 1.1, kUnknown).paint(1.1, 1.3, kRed);
  EXPECT_FALSE(b.detect(kObstacleType).valid);
  const Detection r = b.detect(kRobotType);
  ASSERT_TRUE(r.valid);
  EXPECT_NEAR(r.range_m, 1.0, kRowTol);  // the dark body's foot
}

TEST(PeekAhead, ARobotBehindFloorIsAnotherThing) {
  // 0.15 m of floor between: within 20 pixels, but not within 0.1 m of ground.
  Bands b;
  b.paint(1.0, 1.1, kUnknown).paint(1.25, 1.5, kRed);
  const Detection o = b.detect(kObstacleType);
  ASSERT_TRUE(o.valid);
  EXPECT_NEAR(o.range_m, 1.0, kRowTol);
  const Detection r = b.detect(kRobotType);
  ASSERT_TRUE(r.valid);
  EXPECT_NEAR(r.range_m, 1.25, kRowTol);
}

TEST(Bridging, NoiseInsideARobotKeepsItOneSetAndNoiseAloneIsNoRobot) {
  // A red uniform from 1.5 to 2 m (12 rows) with two single floor pixels of
  // noise inside, splitting it into pieces of at most 4 rows.
  auto uniform = [](Bands& b) {
    b.paint(1.5, 2.0, kRed);
    b.paintRows(1.6, 1, kFloor).paintRows(1.75, 1, kFloor);
  };
  Config c = config();
  c.objects.types[kRobotType].k = 5;  // more than each piece holds alone
  Bands paper(5.0, c);
  uniform(paper);
  EXPECT_FALSE(paper.detect(kRobotType).valid);  // the paper's sets: split, each too small
  c.objects.types[kRobotType].bridge_px = 2;
  Bands bridged(5.0, c);
  uniform(bridged);
  const Detection r = bridged.detect(kRobotType);
  ASSERT_TRUE(r.valid);
  EXPECT_NEAR(r.range_m, 1.5, kRowTol);
  // Scattered red pixels with floor between count the floor against red.
  Bands speckle(5.0, c);
  for (int i = 0; i < 8; ++i) speckle.paintRows(1.2 + 0.06 * i, 1, kRed);
  EXPECT_FALSE(speckle.detect(kRobotType).valid);
}

TEST(Bridging, ABridgedSetThatFailsStillFindsThePieceThatPasses) {
  // red 6, floor 2, red 1, floor 2, red 1 (rows from 1.5 m): bridged, 8 red
  // against 4 floor fails k = 5; the first piece alone passes, as without bridging.
  Config c = config();
  c.objects.types[kRobotType].k = 5;
  c.objects.types[kRobotType].bridge_px = 2;
  Bands b(5.0, c);
  const double start = 1.5;
  b.paintRows(start, 6, kRed);
  const int v0 = static_cast<int>(std::floor(b.row(start)));
  auto rowsFrom = [&](int first_row_above, int n, std::uint8_t cls) {
    for (int v = v0 - first_row_above; v > v0 - first_row_above - n; --v) b.paintRow(v, cls);
  };
  rowsFrom(6, 2, kFloor);
  rowsFrom(8, 1, kRed);
  rowsFrom(9, 2, kFloor);
  rowsFrom(11, 1, kRed);
  const Detection r = b.detect(kRobotType);
  ASSERT_TRUE(r.valid);
  EXPECT_NEAR(r.range_m, start, kRowTol);
}

TEST(Bridging, OnlyOverTheClassesItMayCross) {
  // unknown 4, then 2 rows of `gap`, then unknown 4 (rows from 1 m): each piece
  // fails k = 5; bridged, 8 unknown against 2 passes. Over red (another
  // object's colour, noise inside a dark box) the bridge holds; over floor (the
  // floor between two things) or white (a line between its mixed edges) it
  // does not, once bridge_over names the classes it may cross.
  auto scene = [](const Config& c, std::uint8_t gap) {
    Bands b(5.0, c);
    const int v0 = static_cast<int>(std::floor(b.row(1.0)));
    for (int i = 0; i < 10; ++i) b.paintRow(v0 - i, i == 4 || i == 5 ? gap : kUnknown);
    return b.detect(kObstacleType);
  };
  Config c = config();
  c.objects.types[kObstacleType].bridge_px = 4;
  for (const std::uint8_t gap : {kRed, kFloor, kWhite}) {  // any class: all three bridged
    const Detection d = scene(c, gap);
    ASSERT_TRUE(d.valid) << int{gap};
    EXPECT_NEAR(d.range_m, 1.0, kRowTol);
  }
  c.objects.types[kObstacleType].bridge_over = {"red"};
  const Detection over_red = scene(c, kRed);
  ASSERT_TRUE(over_red.valid);
  EXPECT_NEAR(over_red.range_m, 1.0, kRowTol);
  EXPECT_FALSE(scene(c, kFloor).valid);
  EXPECT_FALSE(scene(c, kWhite).valid);
  c.objects.types[kObstacleType].bridge_px = 0;  // the paper's sets
  EXPECT_FALSE(scene(c, kRed).valid);
}

// --- ground the robot stands on (objects.near_ground_classes) -----------------

Config groundConfig() {
  Config c = config();
  c.objects.near_ground_classes = {"unknown", "white"};
  return c;
}

TEST(NearGround, AMatUnderTheRobotEndedByFloorIsGroundAndWhatLiesBeyondIsFound) {
  // A grey mat from under the robot to 0.6 m, floor, then an obstacle at 1.2 m.
  for (bool rule : {false, true}) {
    Bands b(5.0, rule ? groundConfig() : config());
    b.paint(0.0, 0.6, kUnknown).paint(1.2, 1e9, kUnknown);
    const VisionFrame f = b.frame();
    const Detection o = f.at(0, kObstacleType);
    ASSERT_TRUE(o.valid) << rule;
    if (!rule) {  // the paper's reading: an obstacle at the near edge, the box behind hidden
      EXPECT_TRUE(o.at_near_edge);
      continue;
    }
    EXPECT_FALSE(o.at_near_edge);
    EXPECT_NEAR(o.range_m, 1.2, kRowTol);
    // The view starts where the floor does: the model keeps what it knew nearer.
    EXPECT_NEAR(f.ray(0).visible_start_m, 0.6, kRowTol);
  }
}

// The sonar loop's word (near_ground_memory_m): the robot has not stood on
// such ground, so the same mat is what the paper reads, an obstacle at the
// near edge; the share of rays that showed it is measured either way.
TEST(NearGround, NotAllowedTheStretchIsAnObstacleAndItsShareIsStillMeasured) {
  Bands b(5.0, groundConfig());
  b.paint(0.0, 0.6, kUnknown).paint(1.2, 1e9, kUnknown);
  const VisionFrame allowed = b.frame(true, true), refused = b.frame(true, false);
  EXPECT_FALSE(allowed.at(0, kObstacleType).at_near_edge);
  ASSERT_TRUE(refused.at(0, kObstacleType).valid);
  EXPECT_TRUE(refused.at(0, kObstacleType).at_near_edge);
  // Most rays in view begin with it (the outer ones cross the painted rows on
  // less than near_ground_m of ground), allowed or not.
  EXPECT_GT(allowed.nearGroundShare(), 0.5);
  EXPECT_DOUBLE_EQ(refused.nearGroundShare(), allowed.nearGroundShare());
  Bands carpet(5.0, groundConfig());  // floor at the near edge: no such ground
  carpet.paint(1.2, 1e9, kUnknown);
  EXPECT_DOUBLE_EQ(carpet.frame().nearGroundShare(), 0.0);
}

TEST(NearGround, WithoutFloorAfterItOrTooShortItIsStillAnObstacle) {
  Bands near;
  const double near_m = near.frame().ray(0).visible_start_m;  // the view's near edge
  ASSERT_GT(near_m, 0.2);
  {
    Bands b(5.0, groundConfig());  // a wall-high box right in front: no floor above it
    b.paint(0.0, 1e9, kUnknown);
    EXPECT_TRUE(b.detect(kObstacleType).at_near_edge);
  }
  {
    Bands b(5.0, groundConfig());  // 7 cm of it on the ground: tape or a low thing
    b.paint(0.0, near_m + 0.07, kUnknown);
    EXPECT_TRUE(b.detect(kObstacleType).at_near_edge);
  }
  for (double m : {0.13, 0.25}) {  // ground: longer than near_ground_m (0.1 m)
    Bands b(5.0, groundConfig());
    b.paint(0.0, near_m + m, kUnknown);
    EXPECT_FALSE(b.detect(kObstacleType).valid) << m;
  }
}

TEST(NearGround, AnotherClassOnTheStretchLeavesTheRayAsItWas) {
  // A robot's uniform (red) on the mat: not ground, whatever the mat is.
  Bands b(5.0, groundConfig());
  b.paint(0.0, 0.5, kUnknown).paint(0.5, 0.6, kRed);
  const Detection r = b.detect(kRobotType);  // the dark body under a uniform: peek-ahead
  ASSERT_TRUE(r.valid);
  EXPECT_TRUE(r.at_near_edge);
  // Noise on it (a red row, 2 pixels of floor) does not end the stretch.
  Bands n(5.0, groundConfig());
  n.paint(0.0, 0.7, kUnknown);
  const int v = static_cast<int>(n.row(0.45));
  n.paintRow(v, kRed);
  n.paintRow(v - 3, kFloor);
  n.paintRow(v - 4, kFloor);
  EXPECT_FALSE(n.detect(kObstacleType).valid);
  EXPECT_NEAR(n.frame().ray(0).visible_start_m, 0.7, kRowTol);
}

TEST(NearGround, AMatJustAheadIsGroundWithinTheGapOnly) {
  Bands near;
  const double near_m = near.frame().ray(0).visible_start_m;
  // Floor for the first 10 cm of the view, a mat 40 cm long, floor, a box at 1.5 m.
  auto scene = [&](double gap_m, double floor_m) {
    Config c = groundConfig();
    c.objects.near_ground_gap_m = gap_m;
    Bands b(5.0, c);
    b.paint(near_m + floor_m, near_m + floor_m + 0.4, kUnknown).paint(1.5, 1e9, kUnknown);
    return b.frame();
  };
  {
    const VisionFrame f = scene(0.0, 0.1);  // no gap: the mat is an obstacle (as the paper)
    ASSERT_TRUE(f.at(0, kObstacleType).valid);
    EXPECT_NEAR(f.at(0, kObstacleType).range_m, near_m + 0.1, kRowTol);
  }
  {
    const VisionFrame f = scene(0.2, 0.1);  // within the gap: ground; the box is found
    ASSERT_TRUE(f.at(0, kObstacleType).valid);
    EXPECT_NEAR(f.at(0, kObstacleType).range_m, 1.5, kRowTol);
    // The view starts where the floor after the mat does: the strip before
    // it and the mat stay as the model remembers them.
    EXPECT_NEAR(f.ray(0).visible_start_m, near_m + 0.5, kRowTol);
    // Ground just ahead is not ground under the robot (near_ground_memory_m's share).
    EXPECT_DOUBLE_EQ(f.nearGroundShare(), 0.0);
  }
  {
    const VisionFrame f = scene(0.2, 0.3);  // beyond the gap: an obstacle again
    ASSERT_TRUE(f.at(0, kObstacleType).valid);
    EXPECT_NEAR(f.at(0, kObstacleType).range_m, near_m + 0.3, kRowTol);
  }
}

TEST(NearGround, OnlyWhenHalfTheRaysInViewShowIt) {
  // A low box in front of the robot, narrower than the view (the centre fifth
  // of the image): the rays beside it start on floor, so it stays an obstacle.
  Bands b(5.0, groundConfig());
  b.paintColumns(0.0, 0.6, 128, 191, kUnknown);
  EXPECT_TRUE(b.detect(kObstacleType).at_near_edge);
  // The same across the whole view: ground.
  Bands w(5.0, groundConfig());
  w.paintColumns(0.0, 0.6, 0, 319, kUnknown);
  EXPECT_FALSE(w.detect(kObstacleType).valid);
  // With a share of 0 one ray is enough.
  Config any = groundConfig();
  any.objects.near_ground_share = 0.0;
  Bands a(5.0, any);
  a.paintColumns(0.0, 0.6, 128, 191, kUnknown);
  EXPECT_FALSE(a.detect(kObstacleType).valid);
}

// --- obstacles of the floor's colour, darker (objects.darker_type) -----------

// --- the colours of that ground, learned (objects.near_ground_learn) ---------

Config learnConfig() {
  Config c = groundConfig();
  c.objects.near_ground_learn = {"unknown"};
  return c;
}

// A grey mat (unknown, V 90) from under the robot to 0.6 m, floor, and a box
// of another grey (V 170) from 1.2 m to the end of the view; in the middle of
// the image (the ray straight ahead and its neighbours) the mat runs on up to
// the box with no floor between them.
Bands& matAndBox(Bands& b, std::uint8_t box_v = 170) {
  b.paint(0.0, 0.6, kUnknown).tint(0.0, 0.6, 0, 319, 90);
  b.paint(1.2, 1e9, kUnknown).tint(1.2, 1e9, 0, 319, box_v);
  b.paintColumns(0.6, 1.2, 130, 190, kUnknown).tint(0.6, 1.2, 130, 190, 90);
  return b;
}

TEST(NearGroundLearn, TheMatsColourIsFloorWhereOneRayCannotTellAndTheBoxOnItIsFound) {
  {  // the stretch rule alone: straight ahead, mat and box are one set at the near edge
    Bands b(5.0, groundConfig());
    const Detection d = matAndBox(b).imageFrame().at(0, kObstacleType);
    ASSERT_TRUE(d.valid);
    EXPECT_TRUE(d.at_near_edge);
  }
  Bands b(5.0, learnConfig());
  const VisionFrame f = matAndBox(b).imageFrame();
  // Learned from the rays beside it, where floor ends the mat: the mat is
  // floor straight ahead too, and the box is found where it stands.
  const Detection d = f.at(0, kObstacleType);
  ASSERT_TRUE(d.valid);
  EXPECT_FALSE(d.at_near_edge);
  EXPECT_NEAR(d.range_m, 1.2, kRowTol);
  // No ray in view reports the mat: each finds the box or, if it leaves the
  // image before the box, nothing.
  int found = 0;
  for (int k = 0; k < f.numRays(); ++k) {
    if (!f.ray(k).in_view) continue;
    const Detection& e = f.at(k, kObstacleType);
    if (!e.valid) {
      EXPECT_LT(f.ray(k).visible_end_m, 1.2) << "ray " << k;
      continue;
    }
    ++found;
    EXPECT_FALSE(e.at_near_edge) << "ray " << k;
    EXPECT_GT(e.range_m, 1.15) << "ray " << k;
  }
  EXPECT_GE(found, 5);
}

TEST(NearGroundLearn, OnlyTheColoursSeenAreLearnedABoxOfTheMatsColourIsTheLimit) {
  {  // a box one colour-table box away from the mat (V 94 vs 90): another colour
    Bands b(5.0, learnConfig());
    const Detection d = matAndBox(b, 94).imageFrame().at(0, kObstacleType);
    ASSERT_TRUE(d.valid);
    EXPECT_NEAR(d.range_m, 1.2, kRowTol);
  }
  {  // a box of the mat's very colour is floor: one frame cannot tell (algorithm.md §5)
    Bands b(5.0, learnConfig());
    EXPECT_FALSE(matAndBox(b, 90).imageFrame().at(0, kObstacleType).valid);
  }
}

TEST(NearGroundLearn, NothingIsLearnedFromAStretchMostlyOfOtherClassesOrWhenNotOnIt) {
  // A white mat with two rows of grey (V 170) noise on it, floor, a box of
  // that grey from 1.2 m: the noise is not the mat's colour, the box stays.
  Bands b(5.0, learnConfig());
  b.paint(0.0, 0.6, kWhite);
  const int v = static_cast<int>(b.row(0.4));
  b.paintRow(v, kUnknown);
  b.paintRow(v - 1, kUnknown);
  b.tint(0.0, 0.6, 0, 319, 170);
  b.paint(1.2, 1e9, kUnknown).tint(1.2, 1e9, 0, 319, 170);
  const Detection d = b.imageFrame().at(0, kObstacleType);
  ASSERT_TRUE(d.valid);
  EXPECT_NEAR(d.range_m, 1.2, kRowTol);
  // The sonar loop's robot has not stood on the mat: nothing is learned, and
  // straight ahead the mat and the box are one set at the near edge again.
  Bands m(5.0, learnConfig());
  const Detection e = matAndBox(m).imageFrame(false).at(0, kObstacleType);
  ASSERT_TRUE(e.valid);
  EXPECT_TRUE(e.at_near_edge);
  // A segmented image has no colours to learn: the stretch rule alone.
  Bands l(5.0, learnConfig());
  l.paint(0.0, 0.6, kUnknown).paint(1.2, 1e9, kUnknown).paintColumns(0.6, 1.2, 130, 190, kUnknown);
  EXPECT_TRUE(l.detect(kObstacleType).at_near_edge);
}

Config darkerConfig() {
  Config c = config();
  c.objects.darker_type = "unknown_obstacle";
  return c;
}

TEST(Darker, AFloorColouredObstacleDarkerThanTheFloorThatRisesIsAnObstacle) {
  {  // taller than the camera: dark up to the end of the view
    Bands b(5.0, darkerConfig());
    b.shade(1.0, 1e9, 70);
    const Detection d = b.imageFrame().at(0, kObstacleType);
    ASSERT_TRUE(d.valid);
    EXPECT_NEAR(d.range_m, 1.0, kRowTol);
    EXPECT_FALSE(d.at_near_edge);
  }
  {  // lower: its face covers 1.0-2.5 m as if flat (rises: 1.5 >= 0.8 x 1.0), floor beyond
    Bands b(5.0, darkerConfig());
    b.shade(1.0, 2.5, 70);
    const Detection d = b.imageFrame().at(0, kObstacleType);
    ASSERT_TRUE(d.valid);
    EXPECT_NEAR(d.range_m, 1.0, kRowTol);
  }
  {  // noise inside it (2 rows of the floor's shade) keeps it one set
    Bands b(5.0, darkerConfig());
    b.shade(1.0, 1e9, 70);
    const int v = static_cast<int>(b.row(1.6));
    b.shadeRow(v, 150);
    b.shadeRow(v - 1, 150);
    const Detection d = b.imageFrame().at(0, kObstacleType);
    ASSERT_TRUE(d.valid);
    EXPECT_NEAR(d.range_m, 1.0, kRowTol);
  }
}

TEST(Darker, ADarkBoxThatIsPartlyUnknownIsOneSet) {
  // A dark box of the floor's hue from 1 m to the end of the view whose rows
  // the table gives alternately to floor (dark) and to unknown, 3 rows each:
  // no unknown set reaches k = 5, no floor set is unbroken by more than the
  // 2 pixels of noise; together they are one set that rises.
  auto box = [](Bands& b, double far_m) {
    b.shade(1.0, far_m, 70);
    const int v0 = static_cast<int>(std::floor(b.row(1.0)));
    const int v1 = far_m > 1e3 ? 0 : static_cast<int>(std::ceil(b.row(far_m)));
    for (int v = v0; v > v1; v -= 6) {
      for (int i = 0; i < 3 && v - i > v1; ++i) b.paintRow(v - i, kUnknown);
    }
  };
  Config plain = darkerConfig();
  plain.objects.darker_type.clear();
  Bands without(5.0, plain);
  box(without, 1e9);
  EXPECT_FALSE(without.imageFrame().at(0, kObstacleType).valid) << "the classes alone miss it";
  Bands b(5.0, darkerConfig());
  box(b, 1e9);
  const Detection d = b.imageFrame().at(0, kObstacleType);
  ASSERT_TRUE(d.valid);
  EXPECT_NEAR(d.range_m, 1.0, kRowTol);
  // The same mixture flat on the floor (a speckled shadow 0.3 m deep) does not rise.
  Bands flat(5.0, darkerConfig());
  box(flat, 1.3);
  EXPECT_FALSE(flat.imageFrame().at(0, kObstacleType).valid);
}

TEST(Darker, AFlatShadowAndSlightlyDarkerFloorAreFloor) {
  {  // a shadow 0.3 m deep at 1 m: flat (0.3 < 0.8 x 1.0), whatever its darkness
    Bands b(5.0, darkerConfig());
    b.shade(1.0, 1.3, 40);
    EXPECT_FALSE(b.imageFrame().at(0, kObstacleType).valid);
  }
  {  // 100 of 150 is above 0.6 x 150: a darker patch of the floor
    Bands b(5.0, darkerConfig());
    b.shade(1.0, 1e9, 100);
    EXPECT_FALSE(b.imageFrame().at(0, kObstacleType).valid);
  }
  {  // light that fades slowly along the ray (150 to 60 over 4 m) is followed
    Bands b(5.0, darkerConfig());
    for (double r = 0.5; r < 4.5; r += 0.05) {
      b.shade(r, r + 0.05, static_cast<std::uint8_t>(150 - 90 * (r - 0.5) / 4.0));
    }
    EXPECT_FALSE(b.imageFrame().at(0, kObstacleType).valid);
  }
}

TEST(Darker, TheReferenceIsTheFloorRightBeforeTheSetHoweverLongTheFloorBefore) {
  // Floor of 100 from the near edge to 1.2 m (dozens of pixels), of 150 on to
  // 1.6 m, then 85 that rises. 85 is darker than 0.6 x 150 = 90 but not than
  // 0.6 x 100 = 60: the set is found only if the reference, after the long walk
  // (taken in chunks where no pixel can be darker), is the last 8 floor pixels.
  Bands probe(5.0, darkerConfig());
  ASSERT_GE(probe.row(0.5) - probe.row(1.2), 40.0) << "a long floor before";
  ASSERT_GE(probe.row(1.2) - probe.row(1.6), 9.0) << "8 pixels of 150 at least";
  {
    Bands b(5.0, darkerConfig());
    b.shade(0.0, 1.2, 100).shade(1.2, 1.6, 150).shade(1.6, 1e9, 85);
    const Detection d = b.imageFrame().at(0, kObstacleType);
    ASSERT_TRUE(d.valid);
    EXPECT_NEAR(d.range_m, 1.6, kRowTol);
  }
  {  // without the brighter floor just before it, 85 is floor of a shade the rule follows
    Bands b(5.0, darkerConfig());
    b.shade(0.0, 1.6, 100).shade(1.6, 1e9, 85);
    EXPECT_FALSE(b.imageFrame().at(0, kObstacleType).valid);
  }
  {  // 3 rows of 150 only: the reference is 5 of 100 and 3 of 150 (mean 119, x 0.6 = 71)
    Bands b(5.0, darkerConfig());
    b.shade(0.0, 1.6, 100).shade(1.6, 1e9, 85);
    const int v = static_cast<int>(std::floor(b.row(1.6)));
    for (int i = 1; i <= 3; ++i) b.shadeRow(v + i, 150);
    EXPECT_FALSE(b.imageFrame().at(0, kObstacleType).valid);
  }
}

// The reference, exactly, on random floor: rows of random shades of 100-160
// (none can be darker than 0.6 x another), then from a row on a shade one
// level below or at the threshold of the 8 floor pixels before it
// (y * 8 * 256 < 154 * their sum). Just below, the set begins at that row; at
// the threshold, it is floor, the reference sinks towards it, and nothing is
// found. Another window than the last 8 pixels would (but for equal sums) move
// the threshold. Every length of floor, so that the dark row falls at every
// place of the walk's chunks.
TEST(Darker, TheReferenceIsExactlyTheLastEightFloorPixelsOnRandomFloor) {
  std::mt19937 rng(20261221);
  std::uniform_int_distribution<int> shade(100, 160);
  Bands probe(5.0, darkerConfig());
  const int bottom = 239;  // the scan line straight ahead starts at the image's last row
  ASSERT_NEAR(probe.row(probe.imageFrame().ray(0).visible_start_m), bottom + 0.5, 1.0);
  // Nearer than 2.6 m: a set from there to the end of the view (5 m) rises
  // (2.4 m >= 0.8 x 2.6 m), and it lies within darker_max_range_m (3 m).
  const int last_row = static_cast<int>(std::ceil(probe.row(2.6)));
  ASSERT_GT(bottom - last_row, 100);
  for (int floor_rows = 20; floor_rows <= bottom - last_row; ++floor_rows) {
    std::vector<int> y(static_cast<std::size_t>(floor_rows));
    for (int& v : y) v = shade(rng);
    int sum = 0;
    for (int i = floor_rows - 8; i < floor_rows; ++i) sum += y[static_cast<std::size_t>(i)];
    const int threshold = (154 * sum + 2047) / 2048;  // the least shade that is not darker
    for (const bool darker : {true, false}) {
      Bands b(5.0, darkerConfig());
      for (int i = 0; i < floor_rows; ++i)
        b.shadeRow(bottom - i, static_cast<std::uint8_t>(y[static_cast<std::size_t>(i)]));
      const int dark = darker ? threshold - 1 : threshold;
      for (int v = bottom - floor_rows; v >= 0; --v) b.shadeRow(v, static_cast<std::uint8_t>(dark));
      const Detection d = b.imageFrame().at(0, kObstacleType);
      ASSERT_EQ(d.valid, darker) << floor_rows << " rows, shade " << dark;
      if (darker) {
        EXPECT_EQ(d.first_pixel, static_cast<std::uint32_t>(floor_rows)) << floor_rows;
      }
    }
  }
}

TEST(Darker, OnlyBeforeTheTypesOwnDetectionAndOnlyWhenAsked) {
  {  // an unknown obstacle at 0.8 m comes first: it stays the detection
    Bands b(5.0, darkerConfig());
    b.paint(0.8, 0.9, kUnknown);
    b.shade(1.0, 1e9, 70);
    const Detection d = b.imageFrame().at(0, kObstacleType);
    ASSERT_TRUE(d.valid);
    EXPECT_NEAR(d.range_m, 0.8, kRowTol);
  }
  {  // the dark set at 1.0 m before an unknown obstacle at 2 m is nearer: it is the detection
    Bands b(5.0, darkerConfig());
    b.shade(1.0, 1e9, 70);
    b.paint(2.0, 2.2, kUnknown);
    const Detection d = b.imageFrame().at(0, kObstacleType);
    ASSERT_TRUE(d.valid);
    EXPECT_NEAR(d.range_m, 1.0, kRowTol);
  }
  {  // within darker_max_range_m (3 m) it is found; beyond it, it may be light falling off
    Bands b(5.0, darkerConfig());
    b.shade(2.5, 1e9, 70);
    const Detection d = b.imageFrame().at(0, kObstacleType);
    ASSERT_TRUE(d.valid);
    EXPECT_NEAR(d.range_m, 2.5, 0.1);
    Config c = darkerConfig();
    c.objects.darker_max_range_m = 2.0;
    Bands nearer(5.0, c);
    nearer.shade(2.5, 1e9, 70);
    EXPECT_FALSE(nearer.imageFrame().at(0, kObstacleType).valid);
  }
  {  // darker_type unset (the library's default): the floor's colour is floor
    Bands b;
    b.shade(1.0, 1e9, 70);
    EXPECT_FALSE(b.imageFrame().at(0, kObstacleType).valid);
  }
}

TEST(ObjectRules, NewKeysAreValidated) {
  {
    Config c = groundConfig();
    EXPECT_TRUE(validate(c).ok());
    c.objects.near_ground_classes = {"floor"};
    EXPECT_NE(validate(c).error().find("a floor class already"), std::string::npos);
    c.objects.near_ground_classes = {"purple"};
    EXPECT_NE(validate(c).error().find("near_ground_classes"), std::string::npos);
    c = groundConfig();
    c.objects.near_ground_m = std::nan("");
    EXPECT_NE(validate(c).error().find("near_ground_m"), std::string::npos);
    c = groundConfig();
    c.objects.near_ground_share = 1.5;
    EXPECT_NE(validate(c).error().find("near_ground_share"), std::string::npos);
    c = groundConfig();
    c.objects.near_ground_floor_px = 0;
    EXPECT_NE(validate(c).error().find("near_ground_floor_px"), std::string::npos);
    c = config();
    c.objects.near_ground_gap_m = -0.1;
    EXPECT_NE(validate(c).error().find("near_ground_gap_m"), std::string::npos);
    c = groundConfig();
    c.objects.near_ground_learn = {"red"};  // defined, but not ground the robot stands on
    EXPECT_NE(validate(c).error().find("near_ground_learn: 'red' is not one of"),
              std::string::npos);
    c.objects.near_ground_learn = {"white"};  // the wall's best: its walks read the table
    EXPECT_NE(validate(c).error().find("'white' is the best class of type 'wall'"),
              std::string::npos);
    c.objects.near_ground_learn = {"unknown"};
    EXPECT_TRUE(validate(c).ok());
    c.objects.floor_classes.clear();
    EXPECT_NE(validate(c).error().find("near_ground_learn: needs a floor class"),
              std::string::npos);
  }
  for (double bad : {-0.1, std::nan(""), 1e9}) {
    Config c = groundConfig();
    c.objects.near_ground_memory_m = bad;
    EXPECT_NE(validate(c).error().find("near_ground_memory_m"), std::string::npos) << bad;
  }
  {
    Config c = darkerConfig();
    EXPECT_TRUE(validate(c).ok());
    c.objects.darker_type = "purple_blob";
    EXPECT_NE(validate(c).error().find("objects.darker_type: no object type 'purple_blob'"),
              std::string::npos);
    c = darkerConfig();
    c.objects.darker_ratio = 1.0;
    EXPECT_NE(validate(c).error().find("darker_ratio"), std::string::npos);
    c = darkerConfig();
    c.objects.darker_ref_px = kMaxDarkerRefPx + 1;
    EXPECT_NE(validate(c).error().find("darker_ref_px"), std::string::npos);
    c = darkerConfig();
    c.objects.darker_min_px = 0;
    EXPECT_NE(validate(c).error().find("darker_min_px"), std::string::npos);
    c = darkerConfig();
    c.objects.darker_min_width_rel = std::nan("");
    EXPECT_NE(validate(c).error().find("darker_min_width_rel"), std::string::npos);
    c = darkerConfig();
    c.objects.darker_max_range_m = -1.0;
    EXPECT_NE(validate(c).error().find("darker_max_range_m"), std::string::npos);
  }
  Config c = config();
  c.objects.types[kWallType].max_floor_after = 1.5;
  EXPECT_FALSE(validate(c).ok());
  c = config();
  c.objects.types[kWallType].min_width_rel = -0.1;
  EXPECT_FALSE(validate(c).ok());
  c = config();
  c.objects.types[kObstacleType].edge_of = {"purple"};
  EXPECT_NE(validate(c).error().find("purple"), std::string::npos);
  c = config();
  c.objects.types[kObstacleType].bridge_over = {"mauve"};
  EXPECT_NE(validate(c).error().find("bridge_over"), std::string::npos);
  EXPECT_NE(validate(c).error().find("mauve"), std::string::npos);
  c = config();
  c.objects.types[kWallType].floor_after_px = -1;
  EXPECT_NE(validate(c).error().find("floor_after_px"), std::string::npos);
  c = config();
  c.objects.types[kObstacleType].edge_px = -1;
  EXPECT_FALSE(validate(c).ok());
  c = config();
  c.objects.types[kWallType].unless = "stripe";  // stripe is already `unless: wall`
  EXPECT_NE(validate(c).error().find("cycle"), std::string::npos) << validate(c).error();
  c = config();
  c.objects.types[kRobotType].bridge_px = -2;
  EXPECT_NE(validate(c).error().find("bridge_px"), std::string::npos);
  c = config();
  c.objects.types[kWallType].min_across_m = -0.1;
  EXPECT_NE(validate(c).error().find("min_across_m"), std::string::npos);
  c.objects.types[kWallType].min_across_m = std::nan("");
  EXPECT_NE(validate(c).error().find("min_across_m"), std::string::npos);
  EXPECT_TRUE(validate(config()).ok());
}

}  // namespace
}  // namespace vsonar
