#include "vsonar/evaluation.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "vsonar/angles.hpp"

namespace vsonar {
namespace {

// Classes unknown, floor, white, tape (ignored); types wall, stripe (does not
// occlude), unknown_obstacle.
Config config() {
  Config c;
  c.colors.unknown_class = "unknown";
  c.colors.classes = {{"unknown", {128, 128, 128}, 0.5, {}},
                      {"floor", {0, 160, 0}, 0.5, {}},
                      {"white", {255, 255, 255}, 0.5, {}},
                      {"tape", {255, 255, 0}, 0.5, {}}};
  c.objects.floor_classes = {"floor"};
  c.objects.ignore_classes = {"tape"};
  ObjectRule wall;
  wall.name = "wall";
  wall.ok = {"white"};
  wall.best = "white";
  ObjectRule stripe = wall;
  stripe.name = "stripe";
  stripe.occludes = false;
  ObjectRule obstacle;
  obstacle.name = "unknown_obstacle";
  obstacle.ok = {"unknown"};
  obstacle.best = "unknown";
  c.objects.types = {wall, stripe, obstacle};
  return c;
}
constexpr int kWall = 0, kStripe = 1, kObstacle = 2;

// A 320x240 camera 0.25 m up, pitched 20 degrees down: rays from -30 to 30 degrees in view.
struct ScoredRays {
  CameraModel model = CameraModel::create(pinholeIntrinsics(320, 240, 60.0)).value();
  ScanGeometry geometry;
  VisionFrame frame;
  ScoredRays() {
    const PlacedCamera cam =
        PlacedCamera::create(model, poseFromXyzRpy({0, 0, 0.25}, {0, 20 * kDeg, 0}).value())
            .value();
    ImageLayout layout;
    layout.width = 320;
    layout.height = 240;
    layout.stride_bytes = 640;
    EXPECT_TRUE(computeScanGeometry(cam, ScanOptions{}, layout, BodyMask{}, geometry).ok());
    frame.reset(static_cast<int>(geometry.rays().size()), 3);
    for (std::size_t k = 0; k < geometry.rays().size(); ++k) {
      frame.ray(static_cast<int>(k)).angle_rad = geometry.rays()[k].angle_rad;
      frame.ray(static_cast<int>(k)).in_view = geometry.rays()[k].in_view;
    }
  }
  // Ray k's index (k · 5 degrees).
  int ray(int k) const {
    for (std::size_t i = 0; i < geometry.rays().size(); ++i)
      if (std::abs(geometry.rays()[i].angle_rad - k * 5 * kDeg) < 1e-9) return static_cast<int>(i);
    return -1;
  }
  void report(int k, int type, double range, bool near_edge = false) {
    Detection& d = frame.at(ray(k), type);
    d.valid = true;
    d.range_m = range;
    d.at_near_edge = near_edge;
  }
  double nearM(int k) const { return geometry.rays()[static_cast<std::size_t>(ray(k))].near_m; }
};

TruthObject object(const char* type, TruthKind kind, double range, bool seen = true,
                   const char* cls = "") {
  TruthObject t;
  t.type = type;
  t.kind = kind;
  t.range_m = range;
  t.seen = seen;
  t.color_class = cls;
  return t;
}

RayTruth ray(int k, std::vector<TruthObject> objects) {
  RayTruth r;
  r.angle_rad = k * 5 * kDeg;
  r.in_view = true;
  r.visible_start_m = 0.3;
  r.visible_end_m = 4.0;
  r.objects = std::move(objects);
  return r;
}

SceneScore score(const ScoredRays& s, const SceneTruth& truth) {
  return Scorer::create(config()).value().score("scene", s.geometry, s.frame, truth);
}

TEST(Scorer, AnObjectWithinTenPercentIsFoundAndItsErrorMeasured) {
  ScoredRays s;
  s.report(0, kWall, 1.03);
  s.report(1, kObstacle, 1.2);  // 20 % too far: missed, but not a false obstacle
  const SceneTruth truth{{ray(0, {object("wall", TruthKind::kWall, 1.0)}),
                          ray(1, {object("box", TruthKind::kObstacle, 1.0)})}};
  const SceneScore r = score(s, truth);
  EXPECT_EQ(r.rays_in_view, 2);
  EXPECT_EQ(r.objects, 2);
  EXPECT_EQ(r.found, 1);
  EXPECT_EQ(r.by_kind[static_cast<int>(TruthKind::kWall)].found, 1);
  EXPECT_EQ(r.by_kind[static_cast<int>(TruthKind::kObstacle)].found, 0);
  EXPECT_EQ(r.false_obstacle_rays, 0);
  ASSERT_EQ(r.errors_rel.size(), 1u);
  EXPECT_NEAR(r.errors_rel[0], 0.03, 1e-12);
  // 3 cm at 1 m is a few pixels at 320x240: the two ground points' images.
  ASSERT_EQ(r.errors_px.size(), 1u);
  EXPECT_GT(r.errors_px[0], 1.0);
  EXPECT_LT(r.errors_px[0], 10.0);
  EXPECT_EQ(r.confusion.at("wall").at("wall"), 1);
  EXPECT_EQ(r.confusion.at("obstacle").at("none"), 1);
  ASSERT_EQ(r.marks.size(), 1u);
  EXPECT_EQ(r.marks[0].what, EvalMark::What::kMissed);
}

// What a missed object was seen as: the class of most of its first three
// scan pixels (the pixel its near boundary crosses is mixed, left out).
TEST(Scorer, AMissedObjectIsCountedUnderTheClassItsPixelsWereSeenAs) {
  ScoredRays s;
  const int w = 320, h = 240;
  constexpr std::uint8_t kU = 0, kF = 1, kW = 2;  // unknown, floor, white
  std::vector<std::uint8_t> labels(static_cast<std::size_t>(w) * h, kF);
  // Paints scan pixels of ray k (5k degrees) from pixel `first` on; returns the
  // range of the boundary before `first`, where the truth's object begins.
  auto paint = [&](int k, std::uint32_t first, std::vector<std::uint8_t> classes) {
    const ScanRay& ray = s.geometry.rays()[static_cast<std::size_t>(s.ray(k))];
    const ScanPixel* px = s.geometry.pixels(ray);
    for (std::size_t q = 0; q < classes.size() && first + q < ray.num_pixels; ++q)
      labels[static_cast<std::size_t>(px[first + q].v) * w + px[first + q].u] = classes[q];
    return s.geometry.rangeBefore(ray, first);
  };
  auto pixels = [&](int k) {
    return s.geometry.rays()[static_cast<std::size_t>(s.ray(k))].num_pixels;
  };
  const double r0 = paint(0, 20, {kU, kU, kW, kW, kW});  // most of the first three: unknown
  const double r1 = paint(1, 20, {kU, kW, kW, kU});      // two of three white: white
  const double r2 = paint(2, 20, {});                    // floor-hued: floor
  const double r3 = paint(3, pixels(3) - 1, {kU});       // the last pixel: only it counts
  const double r4 = s.nearM(4) + 100.0;                  // beyond the scan
  ScanRuns runs;
  ASSERT_TRUE(runLengthEncodeLabels(s.geometry, labels.data(), w, runs).ok());
  const SceneTruth truth{{ray(0, {object("box", TruthKind::kObstacle, r0)}),
                          ray(1, {object("box", TruthKind::kObstacle, r1)}),
                          ray(2, {object("tape", TruthKind::kTape, r2)}),
                          ray(3, {object("box", TruthKind::kObstacle, r3)}),
                          ray(4, {object("wall", TruthKind::kWall, r4)})}};
  const Scorer scorer = Scorer::create(config()).value();
  const SceneScore r = scorer.score("scene", s.geometry, s.frame, truth, &runs);
  EXPECT_EQ(r.found, 0);  // nothing reported: all missed
  EXPECT_EQ(r.missed_seen_as.at("obstacle").at("unknown"), 2);
  EXPECT_EQ(r.missed_seen_as.at("obstacle").at("white"), 1);
  EXPECT_EQ(r.missed_seen_as.at("tape").at("floor"), 1);
  EXPECT_EQ(r.missed_seen_as.at("wall").at("beyond_scan"), 1);
  // A found object is not counted; without runs nothing is.
  s.report(0, kObstacle, r0);
  const SceneScore f = scorer.score("scene", s.geometry, s.frame, truth, &runs);
  EXPECT_EQ(f.missed_seen_as.at("obstacle").at("unknown"), 1);
  EXPECT_TRUE(scorer.score("scene", s.geometry, s.frame, truth).missed_seen_as.empty());
  // The summary adds them up.
  const EvalSummary sum = summarize({r, f});
  EXPECT_EQ(sum.missed_seen_as.at("obstacle").at("unknown"), 3);
  EXPECT_EQ(sum.missed_seen_as.at("tape").at("floor"), 2);
}

TEST(Scorer, AnyObstacleTypeFindsAnObjectButAStripeDoesNot) {
  ScoredRays s;
  s.report(0, kObstacle, 1.0);  // a wall reported as an unknown obstacle: found
  s.report(1, kStripe, 1.0);    // a stripe does not occlude: not a report of an obstacle
  const SceneTruth truth{{ray(0, {object("wall", TruthKind::kWall, 1.0)}),
                          ray(1, {object("wall", TruthKind::kWall, 1.0)})}};
  const SceneScore r = score(s, truth);
  EXPECT_EQ(r.found, 1);
  EXPECT_EQ(r.confusion.at("wall").at("unknown_obstacle"), 1);
  EXPECT_EQ(r.confusion.at("wall").at("none"), 1);
}

TEST(Scorer, AReportWhereNothingIsIsAFalseObstacleOfTheFloor) {
  ScoredRays s;
  s.report(0, kObstacle, 0.6);   // free floor all the way
  s.report(1, kObstacle, 0.85);  // before a box at 1.0: closer than 90 %
  s.report(2, kObstacle, 0.95);  // within 10 %: the box, found
  const SceneTruth truth{{ray(0, {}), ray(1, {object("box", TruthKind::kObstacle, 1.0)}),
                          ray(2, {object("box", TruthKind::kObstacle, 1.0)})}};
  const SceneScore r = score(s, truth);
  EXPECT_EQ(r.false_obstacle_rays, 2);
  EXPECT_EQ(r.lines_as_obstacles, 0);
  EXPECT_EQ(r.confusion.at("floor").at("unknown_obstacle"), 2);
  EXPECT_EQ(r.found, 1);
  EXPECT_EQ(r.objects, 2);
}

TEST(Scorer, ALineTakenForAWallIsCountedAndHidesNothingItShouldNot) {
  ScoredRays s;
  // A line at 0.6 m in front of a wall at 1.5 m; the wall type's first white
  // set is the line: a false wall, and the real wall is missed.
  s.report(0, kWall, 0.6);
  // On the next ray the line is called a stripe (crossed) and the wall found.
  s.report(1, kStripe, 0.6);
  s.report(1, kWall, 1.5);
  const SceneTruth truth{
      {ray(0, {object("stripe", TruthKind::kLine, 0.6), object("wall", TruthKind::kWall, 1.5)}),
       ray(1, {object("stripe", TruthKind::kLine, 0.6), object("wall", TruthKind::kWall, 1.5)})}};
  const SceneScore r = score(s, truth);
  EXPECT_EQ(r.objects, 2);  // lines are not objects
  EXPECT_EQ(r.found, 1);
  EXPECT_EQ(r.false_obstacle_rays, 1);
  EXPECT_EQ(r.lines_as_obstacles, 1);
  EXPECT_EQ(r.confusion.at("line").at("wall"), 1);
  EXPECT_EQ(r.confusion.at("line").at("stripe"), 1);
  EXPECT_EQ(r.confusion.count("floor"), 0u);
}

TEST(Scorer, TapeOfAnIgnoredClassIsLikeALineOtherTapeIsAnObject) {
  ScoredRays s;
  s.report(0, kObstacle, 0.8);
  s.report(1, kObstacle, 0.8);
  const SceneTruth truth{{ray(0, {object("tape", TruthKind::kTape, 0.8, true, "tape")}),
                          ray(1, {object("tape", TruthKind::kTape, 0.8, true, "unknown")})}};
  const SceneScore r = score(s, truth);
  EXPECT_EQ(r.objects, 1);
  EXPECT_EQ(r.found, 1);
  EXPECT_EQ(r.by_kind[static_cast<int>(TruthKind::kTape)].found, 1);
  EXPECT_EQ(r.lines_as_obstacles, 1);  // the ignored tape reported as an obstacle
}

TEST(Scorer, AHiddenObjectIsNotCounted) {
  ScoredRays s;
  s.report(0, kObstacle, 1.0);
  const SceneTruth truth{{ray(0, {object("box", TruthKind::kObstacle, 1.0),
                                  object("wall", TruthKind::kWall, 1.2, /*seen=*/false)})}};
  const SceneScore r = score(s, truth);
  EXPECT_EQ(r.objects, 1);
  EXPECT_EQ(r.found, 1);
  EXPECT_EQ(r.confusion.count("wall"), 0u);
}

TEST(Scorer, AReportAtTheNearEdgeIsAnUpperBound) {
  ScoredRays s;
  const double near = s.nearM(0);
  // Blocked at the near edge: finds an object at or before it, no range error.
  s.report(0, kObstacle, near, true);
  s.report(1, kObstacle, s.nearM(1), true);
  TruthObject edge = object("box", TruthKind::kObstacle, near);
  edge.near_edge = true;
  // On ray 2 the box stands just beyond the edge: found, and not a false obstacle
  // (the near-edge rule meets the false-obstacle rule exactly at 90 %).
  s.report(2, kObstacle, s.nearM(2), true);
  const SceneTruth truth{{ray(0, {edge}), ray(1, {object("box", TruthKind::kObstacle, 1.0)}),
                          ray(2, {object("box", TruthKind::kObstacle, 0.999 * s.nearM(2) / 0.9)})}};
  const SceneScore r = score(s, truth);
  EXPECT_EQ(r.found, 2);
  EXPECT_TRUE(r.errors_rel.empty());
  EXPECT_EQ(r.false_obstacle_rays, 1);  // ray 1: blocked at the edge, the box is at 1 m
}

TEST(Scorer, TruthOfRaysThePipelineDoesNotHaveIsLeftOut) {
  ScoredRays s;
  RayTruth odd = ray(0, {object("box", TruthKind::kObstacle, 1.0)});
  odd.angle_rad = 2.5 * kDeg;  // between two of the pipeline's rays
  RayTruth away = ray(36, {object("box", TruthKind::kObstacle, 1.0)});
  away.in_view = false;
  const SceneScore r = score(s, SceneTruth{{odd, away}});
  EXPECT_EQ(r.rays_in_view, 0);
  EXPECT_EQ(r.objects, 0);
}

TEST(Summarize, AddsUpScenesAndRanksTheWorstFirst) {
  SceneScore a, b, c;
  a.name = "a";
  a.rays_in_view = 10;
  a.objects = 4;
  a.found = 4;
  a.errors_rel = {0.01, 0.03};
  a.errors_px = {0.5, 1.5};
  b.name = "b";
  b.rays_in_view = 10;
  b.objects = 4;
  b.found = 1;
  b.false_obstacle_rays = 2;
  b.errors_rel = {0.02};
  b.errors_px = {1.0};
  b.confusion["floor"]["wall"] = 2;
  c.name = "c";
  c.objects = 1;
  c.found = 0;
  c.confusion["floor"]["wall"] = 1;
  const EvalSummary s = summarize({a, b, c});
  EXPECT_EQ(s.scenes, 3);
  EXPECT_EQ(s.rays_in_view, 20);
  EXPECT_EQ(s.objects, 9);
  EXPECT_EQ(s.found, 5);
  EXPECT_NEAR(s.recall, 5.0 / 9.0, 1e-12);
  EXPECT_NEAR(s.false_obstacle_rate, 0.1, 1e-12);
  EXPECT_EQ(s.range_samples, 3);
  EXPECT_DOUBLE_EQ(s.range_error_median_rel, 0.02);
  EXPECT_DOUBLE_EQ(s.range_error_p95_rel, 0.03);
  EXPECT_DOUBLE_EQ(s.range_error_median_px, 1.0);
  EXPECT_EQ(s.confusion.at("floor").at("wall"), 3);
  ASSERT_EQ(s.worst.size(), 3u);
  EXPECT_EQ(s.worst[0], 1);  // b: 3 missed + 2 false
  EXPECT_EQ(s.worst[1], 2);  // c: 1 missed
  EXPECT_EQ(s.worst[2], 0);
}

TEST(TruthFromLabels, TheFirstPixelThatIsNotFloorAndLinesBeforeIt) {
  ScoredRays s;
  // Rows from the bottom: floor up to v = 150, a tape line at 150..147, floor,
  // an obstacle from v = 120 up.
  std::vector<std::uint8_t> labels(320 * 240, 1);
  for (int v = 0; v <= 120; ++v)
    for (int u = 0; u < 320; ++u) labels[static_cast<std::size_t>(v) * 320 + u] = 0;
  for (int v = 147; v <= 150; ++v)
    for (int u = 0; u < 320; ++u) labels[static_cast<std::size_t>(v) * 320 + u] = 3;
  const Config c = config();
  const SceneTruth t = truthFromLabels(s.geometry, labels.data(), 320, c.colors, c.objects);
  ASSERT_EQ(t.rays.size(), s.geometry.rays().size());
  const RayTruth& r = t.rays[static_cast<std::size_t>(s.ray(0))];
  ASSERT_TRUE(r.in_view);
  ASSERT_EQ(r.objects.size(), 2u);
  EXPECT_EQ(r.objects[0].kind, TruthKind::kLine);
  EXPECT_EQ(r.objects[1].kind, TruthKind::kObstacle);
  EXPECT_EQ(r.objects[1].type, "unknown");
  EXPECT_LT(r.objects[0].range_m, r.objects[1].range_m);
  EXPECT_DOUBLE_EQ(r.visible_end_m, r.objects[1].range_m);
  // The obstacle's range is the ground range of the boundary at v = 120.5.
  const PlacedCamera& cam = s.geometry.camera();
  const double want = cam.pixelToGround({160, 120.5})->x();
  EXPECT_NEAR(r.objects[1].range_m, want, 0.02 * want);
  // Scored against a pipeline that saw the same: found, no false obstacle.
  s.report(0, kObstacle, r.objects[1].range_m);
  const SceneScore sc = Scorer::create(c).value().score("x", s.geometry, s.frame, t);
  EXPECT_EQ(sc.found, 1);
  EXPECT_EQ(sc.false_obstacle_rays, 0);
}

TEST(TruthKinds, NamesRoundTripAndTypesSuggestKinds) {
  for (int i = 0; i < kNumTruthKinds; ++i) {
    const TruthKind k = static_cast<TruthKind>(i);
    EXPECT_EQ(parseTruthKind(truthKindName(k)), k);
  }
  EXPECT_FALSE(parseTruthKind("chair").has_value());
  EXPECT_EQ(truthKindOfType("wall"), TruthKind::kWall);
  EXPECT_EQ(truthKindOfType("blue_robot"), TruthKind::kRobot);
  EXPECT_EQ(truthKindOfType("ball"), TruthKind::kBall);
  EXPECT_EQ(truthKindOfType("stripe"), TruthKind::kLine);
  EXPECT_EQ(truthKindOfType("tape"), TruthKind::kTape);
  EXPECT_EQ(truthKindOfType("cyan_goal"), TruthKind::kObstacle);
  EXPECT_FALSE((EvalOptions{0.0, 0.9}).validate().ok());
  EXPECT_FALSE((EvalOptions{0.1, 1.5}).validate().ok());
}

}  // namespace
}  // namespace vsonar
