// The sonar loop (VisualSonar): the same model, scan and command as the stages
// wired by hand; a late frame meets the odometry of its own time; what goes
// wrong comes back as warnings; the command slows on old knowledge.
#include "vsonar/sonar.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "sim_fixture.hpp"

namespace vsonar {
namespace {

constexpr double kFrameS = 0.04;  // 25 Hz
constexpr double kOdomS = 0.032;  // 31.25 Hz

// The robot walks ahead and turns slowly in the arena, its head panning.
Eigen::Vector3d robotAt(double t) { return {0.15 * t, 0.02 * t, 0.3 * t}; }
Eigen::Isometry3d cameraAt(double t) {
  return poseFromXyzRpy({0.05, 0, 0.25}, {0, 25 * kDeg, 30 * kDeg * std::sin(2.0 * t)}).value();
}

struct Sequence {
  Config config;
  ColorTable table;
  std::vector<testing::Frame> frames;
  int width = 176, height = 144;

  explicit Sequence(int n) : config(testing::robocupConfig(176, 144, 56.9)) {
    table = testing::trainOnArena(config);
    const CameraModel model =
        CameraModel::create(toIntrinsics(config.camera.camera_info).value()).value();
    const sim::Scene scene = testing::arena();
    for (int i = 0; i < n; ++i) {
      const double t = i * kFrameS;
      const Eigen::Vector3d p = robotAt(t);
      const Eigen::Isometry3d world_T_robot =
          Eigen::Translation3d(p.x(), p.y(), 0) * Eigen::AngleAxisd(p.z(), Eigen::Vector3d::UnitZ());
      frames.push_back(
          testing::render(scene, model, world_T_robot * cameraAt(t), config, 7 + i));
    }
  }
  ImageView view(int i) const { return frames[static_cast<std::size_t>(i)].view(width, height); }
};

const Sequence& sequence() {
  static const Sequence s(40);
  return s;
}

// Odometry samples at their own rate, the frames at theirs.
std::vector<double> odometryStamps(double until) {
  std::vector<double> t;
  for (int k = 1; k * kOdomS <= until + 1e-9; ++k) t.push_back(k * kOdomS);
  return t;
}

void expectSameScan(const std::vector<double>& a, const std::vector<double>& b, int frame) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (std::isnan(a[k])) {
      EXPECT_TRUE(std::isnan(b[k])) << "frame " << frame << " slice " << k;
    } else {
      EXPECT_EQ(a[k], b[k]) << "frame " << frame << " slice " << k;
    }
  }
}

TEST(VisualSonar, GivesTheScanAndCommandOfTheStagesWiredByHand) {
  const Sequence& seq = sequence();
  VisualSonar sonar = VisualSonar::create(seq.config, seq.table).value();
  // By hand: the order every front end used to wire itself.
  VisionPipeline pipeline = VisionPipeline::create(seq.config, seq.table).value();
  RadialModel model(seq.config.model, seq.config.scan.numAngles(), pipeline.objects().numTypes());
  OdometryTracker tracker(seq.config.model);
  WanderState state;
  VisionFrame vision;
  std::vector<double> scan_a, scan_b, nearest;
  const std::uint32_t avoid = avoidTypeMask(seq.config);
  const std::vector<double> odo = odometryStamps(40 * kFrameS);
  std::size_t next = 0;
  int finite = 0;
  for (int i = 0; i < 40; ++i) {
    const double t = i * kFrameS;
    for (; next < odo.size() && odo[next] <= t; ++next) {
      const Eigen::Vector3d p = robotAt(odo[next]);
      sonar.addOdometry(odo[next], p.x(), p.y(), p.z());
      feedOdometry(tracker, model, odo[next], p.x(), p.y(), p.z());
    }
    ASSERT_TRUE(sonar.addFrame(t, seq.view(i), cameraAt(t)));
    if (!tracker.started()) model.motionUpdate(Eigen::Isometry2d::Identity(), t);
    ASSERT_TRUE(pipeline.process(seq.view(i), cameraAt(t), vision).ok());
    ASSERT_TRUE(model.visionUpdate(vision, t).ok());
    model.nearestRanges(avoid, nearest);
    const WanderCommand by_hand = wander(nearest, seq.config.behavior, state);

    EXPECT_TRUE(sonar.lastFrameHadVision());
    sonar.scan(avoid, scan_a);
    model.scan(avoid, t, scan_b);
    expectSameScan(scan_a, scan_b, i);
    for (double r : scan_a) finite += std::isfinite(r);
    EXPECT_EQ(sonar.lastCommand().forward_mps, by_hand.forward_mps) << i;
    EXPECT_EQ(sonar.lastCommand().turn_rad_s, by_hand.turn_rad_s) << i;
    // At 25 Hz and on time the staleness limit does not bite.
    EXPECT_EQ(sonar.command(t).forward_mps, by_hand.forward_mps) << i;
  }
  EXPECT_GT(finite, 40 * 5) << "the arena's walls are in the scan";
  EXPECT_TRUE(sonar.warnings().empty()) << sonar.warnings().front().text;
}

// Frames 1 s late (the odometry of the second after each already in) and only
// one in 10: each frame still meets the odometry of its own stamp, so the
// model is the one of the same frames on time.
TEST(VisualSonar, ALateFrameMeetsTheOdometryOfItsOwnTime) {
  const Sequence& seq = sequence();
  VisualSonar on_time = VisualSonar::create(seq.config, seq.table).value();
  VisualSonar late = VisualSonar::create(seq.config, seq.table).value();
  const std::uint32_t avoid = avoidTypeMask(seq.config);
  const std::vector<double> odo = odometryStamps(40 * kFrameS + 1.0);
  std::size_t next_on_time = 0, next_late = 0;
  std::vector<double> a, b;
  for (int i = 0; i < 40; i += 10) {
    const double t = i * kFrameS;
    auto feed = [&](VisualSonar& s, std::size_t& next, double until) {
      for (; next < odo.size() && odo[next] <= until; ++next) {
        const Eigen::Vector3d p = robotAt(odo[next]);
        s.addOdometry(odo[next], p.x(), p.y(), p.z());
      }
    };
    feed(on_time, next_on_time, t);
    feed(late, next_late, t + 1.0);
    ASSERT_TRUE(on_time.addFrame(t, seq.view(i), cameraAt(t)));
    ASSERT_TRUE(late.addFrame(t, seq.view(i), cameraAt(t)));
    on_time.scan(avoid, a);
    late.scan(avoid, b);
    expectSameScan(a, b, i);
    EXPECT_EQ(on_time.odometry().lastTime(), late.odometry().lastTime());
    // Knowledge 1 s old walks slowly: at most max_blind_travel_m per 1.4 s.
    const WanderCommand c = late.command(t + 1.0);
    EXPECT_LE(std::abs(c.forward_mps),
              seq.config.behavior.max_blind_travel_m / (1.0 + late.frameInterval()) + 1e-12);
  }
}

TEST(VisualSonar, ReportsWhatGoesWrongAsWarnings) {
  const Sequence& seq = sequence();
  VisualSonar sonar = VisualSonar::create(seq.config, seq.table).value();
  sonar.addOdometry(0.0, 0, 0, 0, 1);
  ASSERT_TRUE(sonar.addFrame(0.0, seq.view(0), cameraAt(0)));
  sonar.addOdometry(0.02, 0.001, 0, 0, 2);
  sonar.addOdometry(0.03, std::numeric_limits<double>::quiet_NaN(), 0, 0, 3);
  sonar.addOdometry(0.035, 5.0, 3.0, 1.0, 4);  // metres in a few ms: a jump
  EXPECT_TRUE(sonar.warnings().empty()) << "held for the frame they come before";
  ASSERT_TRUE(sonar.addFrame(0.04, seq.view(1), cameraAt(0.04)));
  ASSERT_EQ(sonar.warnings().size(), 2u);
  EXPECT_EQ(sonar.warnings()[0].kind, SonarWarning::Kind::kOdometry);
  EXPECT_EQ(sonar.warnings()[0].event, OdometryEvent::kNotFinite);
  EXPECT_EQ(sonar.warnings()[0].id, 3);
  EXPECT_EQ(sonar.warnings()[1].event, OdometryEvent::kJump);
  EXPECT_EQ(sonar.warnings()[1].id, 4);
  EXPECT_NE(sonar.warnings()[1].text.find("the robot jumped"), std::string::npos);
  EXPECT_STREQ(kindName(sonar.warnings()[1].kind), "odometry");
  sonar.clearWarnings();

  // A sample older than the last frame is applied at once (and refused).
  sonar.addOdometry(0.01, 5.0, 3.0, 1.0, 5);
  ASSERT_EQ(sonar.warnings().size(), 1u);
  EXPECT_EQ(sonar.warnings()[0].event, OdometryEvent::kBackInTime);
  sonar.clearWarnings();

  // Out of order: skipped, nothing changes; the skipped frame has no vision of
  // its own (its line must not show the previous frame's detections).
  std::vector<double> before, after;
  sonar.scan(~0u, before);
  ASSERT_TRUE(sonar.lastFrameHadVision()) << "the frame at 0.04 s had";
  EXPECT_FALSE(sonar.addFrame(0.02, seq.view(2), cameraAt(0.02)));
  EXPECT_FALSE(sonar.lastFrameHadVision());
  EXPECT_TRUE(sonar.hasVision()) << "what was seen stays";
  EXPECT_FALSE(sonar.addFrameWithoutVision(std::numeric_limits<double>::quiet_NaN()));
  ASSERT_EQ(sonar.warnings().size(), 2u);
  EXPECT_EQ(sonar.warnings()[0].kind, SonarWarning::Kind::kFrameOrder);
  EXPECT_NE(sonar.warnings()[0].text.find("(out of order): skipped"), std::string::npos);
  EXPECT_EQ(sonar.time(), 0.04);
  sonar.scan(~0u, after);
  expectSameScan(before, after, 2);
  sonar.clearWarnings();

  // A gap: warned, the frame used. After expectGap(): not warned.
  ASSERT_TRUE(sonar.addFrame(1.0, seq.view(3), cameraAt(1.0)));
  ASSERT_EQ(sonar.warnings().size(), 1u);
  EXPECT_EQ(sonar.warnings()[0].kind, SonarWarning::Kind::kFrameGap);
  EXPECT_NE(sonar.warnings()[0].text.find("since the previous image (frames dropped?)"),
            std::string::npos);
  EXPECT_TRUE(sonar.lastFrameHadVision());
  sonar.clearWarnings();
  sonar.expectGap();
  ASSERT_TRUE(sonar.addFrame(3.0, seq.view(4), cameraAt(3.0)));
  EXPECT_TRUE(sonar.warnings().empty());

  // An image of another size: vision refuses it, the frame goes on without.
  const ImageView small{seq.frames[5].yuyv.data(), 88, 72, 2 * 88, PixelFormat::kYuyv};
  ASSERT_TRUE(sonar.addFrame(3.04, small, cameraAt(3.04)));
  ASSERT_EQ(sonar.warnings().size(), 1u);
  EXPECT_EQ(sonar.warnings()[0].kind, SonarWarning::Kind::kVision);
  EXPECT_FALSE(sonar.lastFrameHadVision());
  EXPECT_TRUE(sonar.hasVision()) << "the frame before had";
}

TEST(VisualSonar, HeldOdometryBeyondTheQueueGoesAheadOfItsFrame) {
  const Sequence& seq = sequence();
  SonarOptions options;
  options.odometry_queue = 8;
  VisualSonar sonar = VisualSonar::create(seq.config, seq.table, options).value();
  for (int k = 0; k < 20; ++k) sonar.addOdometry(0.01 * k, 0.001 * k, 0, 0);
  EXPECT_TRUE(sonar.odometry().started());
  EXPECT_DOUBLE_EQ(sonar.odometry().lastTime(), 0.11) << "the 12 oldest applied, 8 held";
  ASSERT_TRUE(sonar.addFrame(0.5, seq.view(0), cameraAt(0.5)));
  EXPECT_DOUBLE_EQ(sonar.odometry().lastTime(), 0.19);
  EXPECT_FALSE(VisualSonar::create(seq.config, seq.table, SonarOptions{0.5, 0}).ok());
}

TEST(VisualSonar, StandsStillWithoutVisionAndSlowsOnOldKnowledge) {
  const Sequence& seq = sequence();
  VisualSonar sonar = VisualSonar::create(seq.config, seq.table).value();
  ASSERT_TRUE(sonar.addFrameWithoutVision(0.0));
  EXPECT_EQ(sonar.command(0.0).forward_mps, 0.0) << "nothing seen yet";
  EXPECT_EQ(sonar.command(0.0).turn_rad_s, 0.0);
  {
    Config off = seq.config;  // even with the staleness limits off
    off.behavior.max_blind_travel_m = 0.0;
    off.behavior.stale_stop_s = 0.0;
    VisualSonar blind = VisualSonar::create(off, seq.table).value();
    ASSERT_TRUE(blind.addFrameWithoutVision(0.0));
    EXPECT_EQ(blind.command(0.0).forward_mps, 0.0);
    EXPECT_EQ(blind.command(0.0).turn_rad_s, 0.0);
  }
  ASSERT_TRUE(sonar.addFrame(0.04, seq.view(0), cameraAt(0)));
  ASSERT_TRUE(sonar.addFrame(0.08, seq.view(1), cameraAt(0.04)));
  const WanderCommand fresh = sonar.command(0.08);
  ASSERT_GT(fresh.forward_mps, 0.05) << "the arena is open ahead";
  EXPECT_EQ(fresh.forward_mps, sonar.lastCommand().forward_mps);
  const double stop = seq.config.behavior.stale_stop_s;
  EXPECT_LT(sonar.command(0.08 + 1.0).forward_mps, fresh.forward_mps);  // <= 0.05 / 1.04
  EXPECT_EQ(sonar.command(0.08 + stop + 0.01).forward_mps, 0.0);
  EXPECT_EQ(sonar.command(0.08 + stop + 0.01).turn_rad_s, 0.0);
}

TEST(SlowForStaleness, CapsTheForwardSpeedByTheBlindTime) {
  BehaviorOptions o;
  o.max_blind_travel_m = 0.05;
  o.stale_stop_s = 1.5;
  WanderCommand c;
  c.forward_mps = 0.2;
  c.turn_rad_s = 0.7;
  EXPECT_DOUBLE_EQ(slowForStaleness(c, 0.0, 0.04, o).forward_mps, 0.2);   // 1.25 m/s allowed
  EXPECT_DOUBLE_EQ(slowForStaleness(c, 0.0, 0.4, o).forward_mps, 0.125);  // one frame in 10
  EXPECT_DOUBLE_EQ(slowForStaleness(c, 1.0, 0.04, o).forward_mps, 0.05 / 1.04);  // 1 s late
  EXPECT_DOUBLE_EQ(slowForStaleness(c, 1.0, 0.04, o).turn_rad_s, 0.7);
  EXPECT_EQ(slowForStaleness(c, 1.6, 0.04, o).forward_mps, 0.0);
  EXPECT_EQ(slowForStaleness(c, 1.6, 0.04, o).turn_rad_s, 0.0);
  c.forward_mps = -0.08;  // backing up: the same limit on the speed
  EXPECT_DOUBLE_EQ(slowForStaleness(c, 1.0, 0.0, o).forward_mps, -0.05);
  EXPECT_EQ(slowForStaleness(c, std::nan(""), 0.04, o).forward_mps, 0.0) << "a NaN clock stops";
  o.max_blind_travel_m = 0.0;
  o.stale_stop_s = 0.0;  // off
  EXPECT_EQ(slowForStaleness(c, 100.0, 1.0, o).forward_mps, -0.08);
}

// Ground the robot stands on, in a sequence (objects.near_ground_memory_m):
// what it stands on changes only as it travels. A robot that walked on the
// carpet and turns in place towards a low wide box right in front (floor
// beyond it: one frame reads it as a mat it stands on) sees an obstacle at the
// near edge; a robot put down on a mat walks on it as ground.
struct Walk {
  double x0, x1, yaw1;  // along +x from x0 to x1 in 2 s, then a turn in place to yaw1 in 1 s
  Eigen::Vector3d at(double t) const {
    if (t <= 2.0) return {x0 + (x1 - x0) * t / 2.0, 0.0, 0.0};
    return {x1, 0.0, yaw1 * std::min(1.0, t - 2.0)};
  }
};

// A sonar of the test config (176x144, the arena's table) with its camera
// 0.25 m up, pitched 25 degrees, fed frames of a scene rendered where the
// robot stands.
struct Looker {
  Config config;
  CameraModel model;
  Eigen::Isometry3d camera;
  VisualSonar sonar;
  int type;  // unknown_obstacle

  explicit Looker(const Config& c)
      : config(c),
        model(CameraModel::create(toIntrinsics(c.camera.camera_info).value()).value()),
        camera(poseFromXyzRpy({0.05, 0, 0.25}, {0, 25 * kDeg, 0}).value()),
        sonar(VisualSonar::create(c, table(c)).value()),
        type(objectTypeId(c.objects, "unknown_obstacle")) {}
  static const ColorTable& table(const Config& c) {
    static const ColorTable t = testing::trainOnArena(c);
    return t;
  }
  // The frame at `t` with the robot at `p` (x, y, yaw), odometry `odom_dx` off in x.
  void look(const sim::Scene& scene, double t, const Eigen::Vector3d& p, unsigned seed,
            double odom_dx = 0.0) {
    const Eigen::Isometry3d world_T_robot =
        Eigen::Translation3d(p.x(), p.y(), 0) * Eigen::AngleAxisd(p.z(), Eigen::Vector3d::UnitZ());
    const testing::Frame f = testing::render(scene, model, world_T_robot * camera, config, seed);
    sonar.addOdometry(t, p.x() + odom_dx, p.y(), p.z());
    EXPECT_TRUE(sonar.addFrame(t, f.view(176, 144), camera));
  }
};

Config testConfig() { return testing::robocupConfig(176, 144, 56.9); }

// The centre ray's unknown obstacle after each frame of `walk` in `scene`;
// from frame `jump_at` on, the odometry says the robot is 5 m further (carried).
std::vector<Detection> walkAndLook(const sim::Scene& scene, const Walk& walk, double memory_m,
                                   std::vector<double>* standing = nullptr, int jump_at = -1) {
  Config config = testConfig();
  config.objects.near_ground_memory_m = memory_m;
  Looker l(config);
  VisualSonar& sonar = l.sonar;
  const int type = l.type;
  std::vector<Detection> seen;
  for (int i = 0; i <= 75; ++i) {  // 3 s at 25 Hz
    const double t = i * kFrameS;
    l.look(scene, t, walk.at(t), 50 + i, jump_at >= 0 && i >= jump_at ? 5.0 : 0.0);
    const VisionFrame& v = sonar.vision();
    int centre = 0;
    for (int k = 0; k < v.numRays(); ++k)
      if (std::abs(v.ray(k).angle_rad) < std::abs(v.ray(centre).angle_rad)) centre = k;
    seen.push_back(v.at(centre, type));
    if (standing) standing->push_back(sonar.standingShare());
  }
  return seen;
}

TEST(VisualSonar, GroundItStandsOnChangesOnlyAsItTravels) {
  sim::Scene with_box = testing::arena();
  sim::Box low;  // 10 cm high, 30 cm wide: from y = 0.25 m its top shows floor beyond it
  low.centre = {-0.15, 0.45};
  low.size = {0.3, 0.4, 0.1};
  low.surface = testing::surface({120, 82, 52}, "unknown", "unknown_obstacle");
  with_box.boxes.push_back(low);
  const Walk to_the_box{-0.45, -0.15, 90 * kDeg};  // the box never in view until the turn
  const std::vector<Detection> gated = walkAndLook(with_box, to_the_box, 0.1);
  const std::vector<Detection> alone = walkAndLook(with_box, to_the_box, 0.0);
  // Facing it: each frame on its own reads ground the robot stands on; the
  // loop knows it walked on carpet and turned without moving.
  EXPECT_FALSE(alone.back().valid && alone.back().at_near_edge);
  ASSERT_TRUE(gated.back().valid);
  EXPECT_TRUE(gated.back().at_near_edge);

  sim::Scene with_mat = testing::arena();
  sim::FloorRegion mat;  // grey like the room beyond the carpet (unknown), under the start
  mat.polygon = {{-1.0, -0.6}, {0.6, -0.6}, {0.6, 0.6}, {-1.0, 0.6}};
  mat.surface = testing::surface({105, 98, 92}, "unknown", "");
  with_mat.regions.insert(with_mat.regions.begin(), mat);
  std::vector<double> standing;
  const std::vector<Detection> on_mat =
      walkAndLook(with_mat, Walk{-0.8, -0.35, 0.0}, 0.1, &standing);
  for (std::size_t i = 0; i < on_mat.size(); ++i) {
    EXPECT_GE(standing[i], 0.5) << "frame " << i;
    EXPECT_FALSE(on_mat[i].valid && on_mat[i].at_near_edge) << "frame " << i;
  }

  // Carried (an odometry jump, the model cleared) after walking on the carpet:
  // put down anew, perhaps on a mat; the memory starts again at 1.
  std::vector<double> carried;
  walkAndLook(with_box, to_the_box, 0.1, &carried, 50);
  EXPECT_LT(carried[49], 0.5);  // 0.3 m on the carpet
  EXPECT_DOUBLE_EQ(carried[50], 1.0);
  EXPECT_DOUBLE_EQ(carried.back(), 1.0);  // and turning in place does not change it
}

// model.keep_near_m (docs/algorithm.md §6): the robot sees a box ahead on its
// right, walks on until the box is beside its body (out of view: below and
// beside the camera's), then turns in place away from it. 5 s later the box
// was last seen more than too_old_s (4 s) before: the paper's model has
// forgotten it, the preset's holds it where it is. Turning on, faster, moves
// it past keep_near_moved_m: then it is forgotten too.
TEST(VisualSonar, WhatLiesBesideTheBodyIsForgottenByMotionNotByTime) {
  sim::Scene scene = testing::arena();
  sim::Box box;
  box.centre = {0.0, -0.2};  // in the world; the robot starts at x = -0.5, facing +x
  box.size = {0.1, 0.1, 0.15};
  box.surface = testing::surface({120, 82, 52}, "unknown", "unknown_obstacle");
  scene.boxes.push_back(box);
  constexpr double kWalked = 4.0 / 3.0, kHeld = kWalked + 5.0, kEnd = kHeld + 4.0;
  auto robotAt = [&](double t) -> Eigen::Vector3d {
    if (t <= kWalked) return {-0.5 + 0.3 * t, 0.0, 0.0};      // 0.4 m at 0.3 m/s
    if (t <= kHeld) return {-0.1, 0.0, 0.3 * (t - kWalked)};  // 0.3 rad/s to the left
    return {-0.1, 0.0, 1.5 + 0.6 * (t - kHeld)};              // then 0.6 rad/s
  };
  for (const double keep_near_m : {0.0, 0.3}) {
    Config config = testConfig();
    config.model.keep_near_m = keep_near_m;
    config.model.keep_near_moved_m = 0.8;
    Looker l(config);
    VisualSonar& sonar = l.sonar;
    const int type = l.type;
    const RadialModel& m = sonar.model();
    double last_seen = -1.0;
    // The box's points in the model (the slices within 20 degrees of its
    // direction: it spans about 28): the nearest, how far it moved, and the scan there.
    struct Held {
      double nearest = std::numeric_limits<double>::infinity(), moved = 0.0;
      double scanned = std::numeric_limits<double>::infinity(), range = 0.0;
    };
    auto held = [&](double t) {
      const Eigen::Vector3d p = robotAt(t);
      const Eigen::Vector2d rel =
          Eigen::Rotation2Dd(-p.z()) * (box.centre - Eigen::Vector2d(p.x(), p.y()));
      Held h;
      h.range = rel.norm() - 0.05;
      std::vector<double> scan;
      sonar.scan(sonar.avoidMask(), scan);
      const int centre = m.sliceOf(std::atan2(rel.y(), rel.x()));
      for (int d = -4; d <= 4; ++d) {
        const int k = (centre + d + m.numAngles()) % m.numAngles();
        const ModelPoint q = m.at(k, type);
        if (q.valid && q.range() < h.nearest) {
          h.nearest = q.range();
          h.moved = q.moved_m;
        }
        if (std::isfinite(scan[static_cast<std::size_t>(k)]))
          h.scanned = std::min(h.scanned, scan[static_cast<std::size_t>(k)]);
      }
      return h;
    };
    for (int i = 0; i * 0.1 <= kEnd + 1e-9; ++i) {  // 10 Hz is enough for the model
      const double t = i * 0.1;
      const Eigen::Vector3d p = robotAt(t);
      l.look(scene, t, p, 90 + i);
      for (int k = 0; k < sonar.vision().numRays(); ++k) {
        const Detection& d = sonar.vision().at(k, type);
        const Eigen::Vector2d w = Eigen::Vector2d(p.x(), p.y()) +
                                  Eigen::Rotation2Dd(p.z()) * Eigen::Vector2d(d.x_m, d.y_m);
        if (d.valid && (w - box.centre).norm() < 0.15) last_seen = t;  // the box, not the room
      }
      if (i != static_cast<int>(std::lround(10 * kHeld)) - 1)
        continue;  // the last frame before kHeld
      ASSERT_GE(last_seen, 0.0) << "the box was seen";
      ASSERT_LT(last_seen, t - config.model.too_old_s) << "and not since too_old_s";
      const Held h = held(t);
      if (keep_near_m == 0.0) {
        EXPECT_FALSE(std::isfinite(h.nearest)) << "the paper: forgotten after too_old_s";
        EXPECT_FALSE(std::isfinite(h.scanned));
      } else {
        EXPECT_NEAR(h.nearest, h.range, 0.05) << "kept where it is";
        EXPECT_EQ(h.scanned, h.nearest) << "and the scan says so";
        EXPECT_GT(h.moved, 0.2) << "it moved as the robot walked and turned";
        EXPECT_LT(h.moved, 0.7) << "but well within keep_near_moved_m";
      }
    }
    const Held gone = held(kEnd);
    EXPECT_FALSE(std::isfinite(gone.nearest))
        << "moved past keep_near_moved_m: forgotten (" << gone.moved << " m)";
  }
}

}  // namespace
}  // namespace vsonar
