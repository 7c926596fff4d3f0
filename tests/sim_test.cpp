// The simulator's closed loop (issue 5, first steps): collision geometry,
// what counts as an obstacle, and a short run of the real loop.
#include "vsonar/sim/closed_loop.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "sim_fixture.hpp"
#include "vsonar/angles.hpp"
#include "vsonar/sim/arena.hpp"
#include "vsonar/sim/hard_scene.hpp"
#include "vsonar/sim/render.hpp"
#include "vsonar/sim_io/world_io.hpp"

namespace vsonar::sim {
namespace {

TEST(Clearance, BoxesAndCirclesAgainstTheFootprint) {
  Obstacle box;
  box.centre = {1.0, 0.0};
  box.half = {0.1, 0.1};
  EXPECT_NEAR(clearance(box, makePose(0, 0, 0), 0.2, 0.15), 0.8, 1e-12);
  EXPECT_NEAR(clearance(box, makePose(0, 0, kPi / 2), 0.2, 0.15), 0.825,
              1e-12);                                               // turned: narrower ahead
  EXPECT_LE(clearance(box, makePose(0.85, 0, 0), 0.2, 0.15), 0.0);  // overlapping
  Obstacle can;
  can.shape = Obstacle::Shape::kCircle;
  can.centre = {0.0, 0.5};
  can.radius = 0.1;
  EXPECT_NEAR(clearance(can, makePose(0, 0, 0), 0.2, 0.15), 0.325, 1e-9);
  // A box rotated 45 degrees whose corner points at the robot.
  Obstacle diamond;
  diamond.centre = {0.5, 0.0};
  diamond.half = {0.1, 0.1};
  diamond.yaw = kPi / 4;
  EXPECT_NEAR(clearance(diamond, makePose(0, 0, 0), 0.2, 0.15), 0.5 - 0.1 * std::sqrt(2.0) - 0.1,
              1e-12);
  // A cross: a long thin box across the footprint, no corner of either inside
  // the other, still overlaps.
  Obstacle bar;
  bar.centre = {0.0, 0.0};
  bar.half = {0.02, 0.5};
  EXPECT_LT(clearance(bar, makePose(0, 0, 0), 0.2, 0.15), 0.0);
  EXPECT_NEAR(clearance(bar, makePose(0.2, 0, 0), 0.2, 0.15), 0.08, 1e-12);
}

// Boost.Geometry's polygons: either order of the vertices, concave shapes,
// the border counts as inside; the area whichever the order.
TEST(Polygons, ContainmentAndAreaInEitherOrder) {
  // An L: the unit square's upper right quarter cut away.
  std::vector<Eigen::Vector2d> l = {{0, 0}, {1, 0}, {1, 0.5}, {0.5, 0.5}, {0.5, 1}, {0, 1}};
  for (int order = 0; order < 2; ++order) {
    SCOPED_TRACE(order ? "clockwise" : "counter-clockwise");
    EXPECT_TRUE(insidePolygon(l, {0.25, 0.25}));
    EXPECT_TRUE(insidePolygon(l, {0.25, 0.9}));
    EXPECT_FALSE(insidePolygon(l, {0.75, 0.75})) << "the cut-away quarter";
    EXPECT_FALSE(insidePolygon(l, {1.5, 0.25}));
    EXPECT_TRUE(insidePolygon(l, {1.0, 0.25})) << "on the border";
    EXPECT_NEAR(polygonArea(l), 0.75, 1e-12);
    std::reverse(l.begin(), l.end());
  }
  EXPECT_FALSE(insidePolygon({{0, 0}, {1, 1}}, {0.5, 0.5})) << "two points enclose nothing";
  EXPECT_EQ(polygonArea({{0, 0}, {1, 0}, {2, 0}}), 0.0) << "a degenerate triangle";
}

TEST(Separation, BetweenObstacles) {
  Obstacle a, b;
  a.half = b.half = {0.1, 0.1};
  b.centre = {0.5, 0.0};
  EXPECT_NEAR(separation(a, b), 0.3, 1e-12);
  b.yaw = kPi / 4;  // a corner towards a
  EXPECT_NEAR(separation(a, b), 0.5 - 0.1 * std::sqrt(2.0) - 0.1, 1e-12);
  Obstacle c;
  c.shape = Obstacle::Shape::kCircle;
  c.centre = {0.0, 0.3};
  c.radius = 0.05;
  EXPECT_NEAR(separation(a, c), 0.15, 1e-12);
  EXPECT_NEAR(separation(c, a), 0.15, 1e-12);
  Obstacle d = c;
  d.centre = {0.0, 0.38};
  EXPECT_NEAR(separation(c, d), -0.02, 1e-12);
}

TEST(Renderer, CullsOnlyWhatIsOutOfViewAndMatchesOneRayPerPixel) {
  // The renderer skips objects outside the camera's view pyramid; every pixel
  // must still see what a plain cast of its ray through the whole scene sees.
  const Config c = testing::robocupConfig(88, 72, 60.0);
  const CameraModel model = CameraModel::create(toIntrinsics(c.camera.camera_info).value()).value();
  ArenaOptions a;
  a.obstacles = 8;
  const Scene scene = paperArena(a);
  Renderer renderer(model);
  RenderOptions ro;
  ro.noise_sigma = 0.0;
  std::vector<std::uint8_t> rgb, labels;
  const std::vector<std::string> names = testing::classNames(c);
  int checked = 0;
  for (double yaw : {0.0, 1.3, 2.6, -2.0}) {
    const Eigen::Isometry3d pose = poseFromXyzRpy({0.0, 0.0, 0.2}, {0.0, 20 * kDeg, yaw}).value();
    const PlacedCamera cam = PlacedCamera::create(model, pose).value();
    renderer.render(scene, cam, ro, rgb, &labels, names);
    for (int v = 0; v < model.height(); ++v) {
      for (int u = 0; u < model.width(); ++u) {
        const Eigen::Vector3d d =
            (cam.robotTOptical().linear() * model.pixelToRay({u, v}).value()).normalized();
        const Hit hit = castRay(scene, cam.position(), d);
        const auto it = std::find(names.begin(), names.end(), hit.surface->color_class);
        const int want = it == names.end() ? 255 : static_cast<int>(it - names.begin());
        ASSERT_EQ(labels[static_cast<std::size_t>(v) * model.width() + u], want)
            << "pixel " << u << "," << v << " yaw " << yaw;
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 4 * 88 * 72);
}

TEST(Obstacles, OnlyAvoidedTypesLowerThanTheRobot) {
  Scene s;
  Box wall;
  wall.surface = {{255, 255, 255}, "white", "wall"};
  s.boxes.push_back(wall);
  Box table = wall;
  table.surface.object_type = "unknown_obstacle";
  table.z_min = 0.4;  // a table top above the robot
  s.boxes.push_back(table);
  Sphere ball;
  ball.surface = {{255, 128, 0}, "orange", "ball"};
  s.spheres.push_back(ball);
  Cylinder pole;
  pole.surface = {{60, 60, 60}, "unknown", "unknown_obstacle"};
  s.cylinders.push_back(pole);
  const std::vector<Obstacle> o = obstaclesOf(s, {"wall", "unknown_obstacle"}, 0.25);
  ASSERT_EQ(o.size(), 2u);
  EXPECT_EQ(o[0].type, "wall");
  EXPECT_EQ(o[1].shape, Obstacle::Shape::kCircle);
}

World arenaWorld(unsigned seed, int moving_robots = 0) {
  ArenaOptions a;
  a.robot_x = a.robot_y = a.robot_yaw = 0.0;
  a.clutter_seed = seed;
  a.obstacles = 8;
  a.moving_robots = moving_robots;
  return paperWorld(a);
}

// A closed loop run through to its end.
std::unique_ptr<ClosedLoop> runToEnd(const Config& c, const ColorTable& table, const World& world,
                                     const SimOptions& o) {
  auto loop = ClosedLoop::create(c, table, world, o).value();
  while (loop->step()) {
  }
  return loop;
}

Config robocup() {
  return io::loadConfig(std::string(VSONAR_SOURCE_DIR) + "/config/robocup_aibo.yaml", {})
      .value()
      .config;
}

TEST(ClosedLoop, AShortRunDrivesSeesAndMeasures) {
  const Config c = robocup();
  const World world = arenaWorld(1);
  const ColorTable table = trainOnWorld(c, world, SimOptions::plain()).value();
  SimOptions o = SimOptions::plain();
  o.seconds = 4.0;
  o.robot.odometry_noise = 0.0;  // exact odometry: belief equals truth
  auto loop = runToEnd(c, table, world, o);
  const RunMetrics m = loop->metrics();
  EXPECT_EQ(m.frames, 101);  // 0 .. 4 s at 25 Hz
  EXPECT_GT(m.distance_m, 0.3);
  EXPECT_GT(m.coverage, 0.0);
  EXPECT_GT(m.range_samples, 20);
  EXPECT_LT(m.range_error_median_m, 0.03);  // vision against the world's exact truth
  EXPECT_LT(m.final_odometry_error_m, 1e-6);
  EXPECT_EQ(loop->path().size(), 126u);  // the start and 125 motion steps at 31.25 Hz

  // Odometry noise makes the belief drift.
  o.robot.odometry_noise = 0.2;
  auto noisy = runToEnd(c, table, world, o);
  EXPECT_GT(noisy->metrics().final_odometry_error_m, 1e-4);
}

TEST(ClosedLoop, AStartOnAnObstacleIsAnError) {
  const Config c = robocup();
  World world = arenaWorld(1);
  world.start = makePose(2.3, 0.0, 0.0);  // inside the cyan goal
  const ColorTable table = trainOnWorld(c, arenaWorld(1), SimOptions::plain()).value();
  const auto loop = ClosedLoop::create(c, table, world, SimOptions::plain());
  ASSERT_FALSE(loop.ok());
  EXPECT_NE(loop.error().find("overlaps a cyan_goal"), std::string::npos) << loop.error();
}

// Issue 5's end-to-end check: the whole loop on vision alone, fixed seed.
TEST(ClosedLoop, ThirtySecondsInAClutteredArenaWithoutACollision) {
  const Config c = robocup();
  const World world = arenaWorld(3);
  const ColorTable table = trainOnWorld(c, world, SimOptions::plain()).value();
  SimOptions o = SimOptions::plain();
  o.seconds = 30.0;
  o.seed = 3;
  auto loop = runToEnd(c, table, world, o);
  const RunMetrics m = loop->metrics();
  EXPECT_EQ(m.collisions, 0);
  // The metrics against the path itself: every pose of it clear of every
  // obstacle by the least clearance reported, the distance its length.
  double least = 1e9, length = 0.0;
  const std::vector<Eigen::Isometry2d>& path = loop->path();
  ASSERT_GT(path.size(), 900u);  // 30 s of 31.25 Hz motion steps
  for (std::size_t i = 0; i < path.size(); ++i) {
    for (const Obstacle& ob : loop->obstacles())
      least = std::min(least, clearance(ob, path[i], o.robot.length_m, o.robot.width_m));
    if (i > 0) length += (path[i].translation() - path[i - 1].translation()).norm();
  }
  EXPECT_GT(least, 0.0) << "the path touches an obstacle";
  EXPECT_NEAR(least, m.min_clearance_m, 1e-9);
  EXPECT_NEAR(length, m.distance_m, 1e-9);
  EXPECT_GT(m.distance_m, 2.0);
  // It went places: the path spans more than a metre of the arena.
  Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
  for (const Eigen::Isometry2d& p : path) {
    lo = lo.cwiseMin(p.translation());
    hi = hi.cwiseMax(p.translation());
  }
  EXPECT_GT((hi - lo).maxCoeff(), 1.0);
  EXPECT_GT(m.coverage, 0.05);
  // Vision against the exact truth, over hundreds of detections.
  EXPECT_GT(m.range_samples, 200);
  EXPECT_LT(m.range_error_median_m, 0.02);
  EXPECT_LT(m.range_error_p95_m, 0.2);
}

// Issue 14: frames starved (one in 10; each 1 s late). Every scan the sonar
// gives, compared with the truth where the robot stood when the frame was
// taken: no +inf (seen free) where an obstacle stood within 1 m, and the robot,
// slowed by how old its knowledge is, touches nothing.
TEST(ClosedLoop, FramesDroppedOrLateNeverSayFreeWhereAnObstacleStood) {
  const Config c = robocup();
  const World world = arenaWorld(3);
  const ColorTable table = trainOnWorld(c, world, SimOptions::plain()).value();
  struct Case {
    int every;
    double latency_s;
  };
  for (const Case& k : {Case{10, 0.0}, Case{1, 1.0}}) {
    SimOptions o = SimOptions::plain();
    o.seconds = 30.0;
    o.seed = 3;
    o.deliver_every_n_frames = k.every;
    o.deliver_latency_s = k.latency_s;
    auto loop = ClosedLoop::create(c, table, world, o).value();
    const std::uint32_t avoid = avoidTypeMask(c);
    struct Taken {
      Eigen::Isometry2d pose;
      Eigen::Vector3d camera;
    };
    std::map<double, Taken> taken;  // frames by their stamp
    double seen = -1.0;
    int scans = 0, ranges = 0, free_near = 0, near = 0;
    std::vector<double> scan;
    while (loop->step()) {
      taken[loop->lastFrameTime()] = {loop->truePose(), loop->lastWorldTCamera().translation()};
      const VisualSonar& sonar = loop->sonar();
      if (!sonar.hasFrame() || sonar.time() == seen) continue;
      seen = sonar.time();
      if (++scans % (k.every == 1 ? 8 : 1) != 0) continue;  // the truth is costly: a sample
      const Taken& at = taken.at(seen);
      sonar.scan(avoid, scan);
      for (int i = 0; i < static_cast<int>(scan.size()); ++i) {
        double truth = std::numeric_limits<double>::infinity();
        for (const std::string& type : c.behavior.avoid_types) {
          const std::optional<double> r =
              trueRangeFrom(world.scene, at.camera, at.pose.translation(),
                            yawOf(at.pose) + i * sonar.model().angleIncrementRad(), type, 3.0);
          if (r) truth = std::min(truth, *r);
        }
        ++ranges;
        near += truth < 1.0;
        free_near += truth < 1.0 &&
                     scan[static_cast<std::size_t>(i)] == std::numeric_limits<double>::infinity();
      }
    }
    const RunMetrics m = loop->metrics();
    SCOPED_TRACE("1 frame in " + std::to_string(k.every) + ", " + std::to_string(k.latency_s) +
                 " s late");
    EXPECT_GT(scans, 60);  // 75 frames in 30 s at one in 10
    EXPECT_GT(near, 200) << "obstacles within 1 m were there to miss";
    // Not none: "seen clear" turns with the robot whole slices at a time and
    // says nothing of the blind zone before the visible part of the ray.
    // Measured, of the ranges where an obstacle stood within 1 m: 0.8 % on
    // time, 0.1 % at one frame in 10, 1.3 % with frames 1 s late (slowed, the
    // robot turns more per metre); of all ranges 0.4 %, 0.04 %, 0.3 %. The
    // truth of every 8th scan when every frame arrives (a ray march per slice).
    EXPECT_LE(free_near, ranges / 100) << free_near << " of " << near << " near ranges said free";
    EXPECT_EQ(m.collisions, 0);
    EXPECT_GT(m.distance_m, 0.5) << "slowed, not stopped";
    // 751 frames in 0 .. 30 s; one in 10 (0, 10, .., 750) reaches the sonar.
    EXPECT_EQ(m.frames_dropped, k.every == 10 ? 751 - 76 : 0);
  }
}

TEST(ClosedLoop, MoversWalkTheirLinesAndWaitForTheRobot) {
  Config c = robocup();
  c.behavior.max_speed_mps = 0.0;  // the robot stands still
  c.behavior.backup_speed_mps = 0.0;
  c.behavior.max_turn_rad_s = 0.0;
  World world = arenaWorld(1);
  world.scene.boxes.clear();  // no walls either: only the mover
  world.scene.cylinders.clear();
  world.scene.spheres.clear();
  Box robot;
  robot.size = {0.28, 0.16, 0.22};
  robot.surface = {{200, 30, 40}, "red", "red_robot"};
  world.scene.boxes.push_back(robot);
  Mover m;
  m.box = 0;
  m.waypoints = {{-1.5, 0.5}, {-0.5, 0.5}};
  m.speed_mps = 0.1;
  world.movers = {m};
  const ColorTable table = trainOnWorld(c, arenaWorld(1), SimOptions::plain()).value();
  SimOptions o = SimOptions::plain();
  o.seconds = 5.0;
  auto loop = runToEnd(c, table, world, o);
  ASSERT_EQ(loop->obstacles().size(), 1u);
  // 5 s at 0.1 m/s along x from -1.5.
  EXPECT_NEAR(loop->world().scene.boxes[0].centre.x(), -1.0, 0.01);
  EXPECT_NEAR(loop->world().scene.boxes[0].centre.y(), 0.5, 1e-9);
  EXPECT_NEAR(loop->obstacles()[0].centre.x(), -1.0, 0.01);  // its footprint moves along

  // Across the robot's start: it stops 10 cm short and waits.
  world.movers[0].waypoints = {{-1.0, 0.0}, {1.0, 0.0}};
  o.seconds = 9.0;
  auto blocked = runToEnd(c, table, world, o);
  const double gap = clearance(blocked->obstacles()[0], blocked->truePose(), 0.2, 0.15);
  EXPECT_GT(gap, 0.09);
  EXPECT_LT(gap, 0.11);
  EXPECT_EQ(blocked->metrics().collisions, 0);
}

TEST(ClosedLoop, WalkingIntoAMoverCountsAsASeenMovingCollision) {
  Config c = robocup();
  // Careless: obstacles matter only closer than 1 cm, the body is a point.
  c.behavior.max_avoid_dist_m = 0.01;
  c.behavior.stop_avoid_dist_m = 0.005;
  c.behavior.body_length_m = c.behavior.body_width_m = 0.0;
  World world = arenaWorld(1);
  world.scene.boxes.resize(6);  // the walls and goals only
  world.scene.cylinders.clear();
  world.scene.spheres.clear();
  Box robot;
  robot.size = {0.28, 0.16, 0.22};
  robot.surface = {{40, 60, 180}, "blue", "blue_robot"};
  world.scene.boxes.push_back(robot);
  Mover m;
  m.box = static_cast<int>(world.scene.boxes.size()) - 1;
  m.waypoints = {{0.8, 0.3}, {0.8, -0.3}};  // to and fro across the robot's way, in view
  m.speed_mps = 0.05;
  world.movers = {m};
  const ColorTable table = trainOnWorld(c, arenaWorld(1), SimOptions::plain()).value();
  SimOptions o = SimOptions::plain();
  o.seconds = 8.0;
  auto loop = runToEnd(c, table, world, o);
  const RunMetrics r = loop->metrics();
  EXPECT_GT(r.distance_m, 0.5);
  EXPECT_GE(r.collisions, 1);
  EXPECT_GE(r.collisions_moving, 1);
  EXPECT_EQ(r.collisions_moving_unseen, 0);  // it was in view all along
}

TEST(ClosedLoop, ACameraThatSeesNoFloorIsAnError) {
  Config c = robocup();
  const World world = arenaWorld(1);
  const ColorTable table = trainOnWorld(c, world, SimOptions::plain()).value();
  c.camera.pose.rpy = {0.0, -40 * kDeg, 0.0};  // looking up at the ceiling
  const auto loop = ClosedLoop::create(c, table, world, SimOptions::plain());
  ASSERT_FALSE(loop.ok());
  EXPECT_NE(loop.error().find("sees no floor"), std::string::npos) << loop.error();
}

}  // namespace
}  // namespace vsonar::sim

namespace vsonar::io {
namespace {

std::string worldPath(const char* name) {
  return std::string(VSONAR_SOURCE_DIR) + "/config/worlds/" + name;
}

// A bad world names what is wrong and where.
void expectWorldError(const std::string& yaml, const std::string& words) {
  const Result<LoadedWorld> w = parseWorld(yaml, "w.yaml", 1);
  ASSERT_FALSE(w.ok()) << yaml;
  EXPECT_NE(w.error().find(words), std::string::npos) << w.error();
  EXPECT_EQ(w.error().rfind("w.yaml: ", 0), 0u) << w.error();
}

const char* kRoom = R"(
base: none
floor_extent: [[-2, -2], [2, -2], [2, 2], [-2, 2]]
)";

TEST(WorldFiles, TheShippedWorldsLoad) {
  for (const char* name : {"paper_arena.yaml", "robocup_clutter.yaml", "living_room.yaml"}) {
    const Result<LoadedWorld> w = loadWorld(worldPath(name), 1);
    ASSERT_TRUE(w.ok()) << name << ": " << w.error();
    EXPECT_FALSE(w->world.scene.boxes.empty()) << name;
    EXPECT_GE(w->world.free_area.size() + w->world.scene.floor_extent.size(), 3u) << name;
  }
  const LoadedWorld clutter = loadWorld(worldPath("robocup_clutter.yaml"), 1).value();
  EXPECT_EQ(clutter.world.movers.size(), 2u);
  EXPECT_NEAR(clutter.world.start.translation().x(), -1.4, 1e-12);
}

// Mats (vsonar sim --mats): flat rectangles of the mat colours under the
// stripe, drawn from their own stream, so the rest of the arena is the same.
TEST(Arena, MatsLieUnderTheStripeAndLeaveTheRestAsItWas) {
  for (unsigned seed : {3u, 11u}) {
    const sim::World plain = sim::defaultWorld(seed, 8, 0);
    const sim::World matted = sim::defaultWorld(seed, 8, 0, 3);
    const std::vector<sim::FloorRegion>& r0 = plain.scene.regions;
    const std::vector<sim::FloorRegion>& r3 = matted.scene.regions;
    ASSERT_EQ(r3.size(), r0.size() + 3);
    for (std::size_t i = 0; i < r0.size(); ++i) {  // the stripe last: painted over the mats
      ASSERT_EQ(r3[i + 3].polygon.size(), r0[i].polygon.size());
      for (std::size_t k = 0; k < r0[i].polygon.size(); ++k)
        EXPECT_TRUE(r3[i + 3].polygon[k].isApprox(r0[i].polygon[k]));
    }
    for (int i = 0; i < 3; ++i) {
      const sim::FloorRegion& m = r3[static_cast<std::size_t>(i)];
      EXPECT_EQ(m.surface.color_class, "floor_green");  // floor, flat: nothing to hit
      EXPECT_EQ(m.surface.object_type, "");
      ASSERT_EQ(m.polygon.size(), 4u);
      const double a = (m.polygon[1] - m.polygon[0]).norm(),
                   b = (m.polygon[2] - m.polygon[1]).norm();
      EXPECT_GE(a * b, 0.5 * 0.4 - 1e-9);
      EXPECT_LE(a * b, 1.6 * 1.2 + 1e-9);
      for (const Eigen::Vector2d& p : m.polygon)  // on the carpet
        EXPECT_TRUE(std::abs(p.x()) <= 2.1 + 1e-9 && std::abs(p.y()) <= 1.35 + 1e-9)
            << p.transpose();
      bool a_mat_colour = false;
      for (const Eigen::Vector3d& c : sim::matColours()) {
        const Eigen::Vector3d q = m.surface.rgb.cwiseQuotient(c);
        a_mat_colour =
            a_mat_colour || (q.maxCoeff() <= 1.15 + 1e-9 && q.minCoeff() >= 0.85 - 1e-9 &&
                             q.maxCoeff() - q.minCoeff() < 1e-9);
      }
      EXPECT_TRUE(a_mat_colour) << m.surface.rgb.transpose();
    }
    ASSERT_EQ(matted.scene.boxes.size(), plain.scene.boxes.size());
    for (std::size_t i = 0; i < plain.scene.boxes.size(); ++i)
      EXPECT_TRUE(matted.scene.boxes[i].centre.isApprox(plain.scene.boxes[i].centre)) << i;
    ASSERT_EQ(matted.scene.cylinders.size(), plain.scene.cylinders.size());
    for (std::size_t i = 0; i < plain.scene.cylinders.size(); ++i)
      EXPECT_TRUE(matted.scene.cylinders[i].centre.isApprox(plain.scene.cylinders[i].centre)) << i;
  }
  // One seed's first mat, pinned: the draws are named, so every compiler lays the same mats.
  const sim::World pinned = sim::defaultWorld(3, 8, 0, 3);
  const sim::FloorRegion& first = pinned.scene.regions[0];
  EXPECT_TRUE(first.surface.rgb.isApprox(Eigen::Vector3d(81.412164, 94.980858, 117.595348), 1e-6))
      << first.surface.rgb.transpose();  // the blue-grey, x 0.905
  EXPECT_TRUE(first.polygon[0].isApprox(Eigen::Vector2d(0.673557, -0.365649), 1e-5))
      << first.polygon[0].transpose();
  // Mats are clutter: an arena without clutter has none; a world file asks for them.
  sim::ArenaOptions bare;
  bare.clutter = false;
  bare.mats = 3;
  EXPECT_EQ(sim::paperArena(bare).regions.size(), 1u);
  const Result<LoadedWorld> w = parseWorld("base: paper_arena\nclutter: {mats: 2}\n", "w.yaml", 1);
  ASSERT_TRUE(w.ok()) << w.error();
  EXPECT_EQ(w.value().world.scene.regions.size(), 3u);
  // With a floor of its own the mats are labelled with its class.
  const Result<LoadedWorld> turf = parseWorld(
      "base: paper_arena\nfloor: {rgb: [60, 140, 70], class: turf}\nclutter: {mats: 2}\n", "w.yaml",
      1);
  ASSERT_TRUE(turf.ok()) << turf.error();
  EXPECT_EQ(turf.value().world.scene.regions[0].surface.color_class, "turf");
  EXPECT_EQ(turf.value().world.scene.regions[1].surface.color_class, "turf");
  EXPECT_EQ(turf.value().world.scene.regions[2].surface.color_class, "white");  // the stripe
  expectWorldError("base: paper_arena\nclutter: {mats: 11}\n", "clutter.mats: at most 10");
  expectWorldError("base: paper_arena\nclutter: {moving_robots: 21}\n",
                   "clutter.moving_robots: at most 20");
}

TEST(WorldFiles, PaperArenaFileIsTheDefaultWorld) {
  // `vsonar sim` without --world and with config/worlds/paper_arena.yaml build
  // the same world from the same seed.
  for (unsigned seed : {1u, 7u}) {
    const sim::World file = loadWorld(worldPath("paper_arena.yaml"), seed).value().world;
    sim::ArenaOptions a;
    a.robot_x = a.robot_y = a.robot_yaw = 0.0;
    a.clutter_seed = seed;
    a.obstacles = 8;
    const sim::World code = sim::paperWorld(a);
    ASSERT_EQ(file.scene.boxes.size(), code.scene.boxes.size());
    ASSERT_EQ(file.scene.cylinders.size(), code.scene.cylinders.size());
    for (std::size_t i = 0; i < code.scene.boxes.size(); ++i)
      EXPECT_TRUE(file.scene.boxes[i].centre.isApprox(code.scene.boxes[i].centre)) << i;
  }
}

TEST(WorldFiles, ObjectsOfEveryKind) {
  const LoadedWorld w = parseWorld(std::string(kRoom) + R"(
start: {x: -1, y: 0, yaw_deg: 90}
regions: [{polygon: [[0, 0], [1, 0], [1, 0.05], [0, 0.05]], rgb: [40, 40, 44], class: unknown, type: tape}]
boxes: [{centre: [1.5, 1.5], size: [0.2, 0.3, 0.4], yaw_deg: 30}]
cylinders: [{centre: [1.0, -1.0], radius: 0.012, height: 0.5}]
balls: [{centre: [0.5, -0.5]}]
tables: [{centre: [0.5, 1.0], size: [0.6, 0.4], height: 0.4}]
movers: [{waypoints: [[-1.5, -1.5], [1.5, -1.5]], speed_mps: 0.1}]
)",
                                   "w.yaml", 1)
                            .value();
  const sim::Scene& s = w.world.scene;
  EXPECT_NEAR(sim::yawOf(w.world.start), kPi / 2, 1e-12);
  ASSERT_EQ(s.regions.size(), 1u);
  EXPECT_EQ(s.regions[0].surface.object_type, "tape");
  ASSERT_EQ(s.boxes.size(), 3u);  // the box, the table's top, the mover
  EXPECT_NEAR(s.boxes[0].yaw, kPi / 6, 1e-12);
  EXPECT_NEAR(s.boxes[1].z_min, 0.37, 1e-12);  // the top: 3 cm thick by default
  EXPECT_EQ(s.cylinders.size(), 5u);           // the pole and four legs
  EXPECT_EQ(s.spheres.size(), 1u);
  ASSERT_EQ(w.world.movers.size(), 1u);
  EXPECT_EQ(w.world.movers[0].box, 2);
  // What the robot must not touch: the box, the pole, the legs and the mover;
  // the table top is above it, the tape is flat, the ball is walked through.
  const std::vector<sim::Obstacle> o =
      sim::obstaclesOf(s, {"unknown_obstacle", "red_robot"}, sim::RobotOptions{}.height_m);
  EXPECT_EQ(o.size(), 1u + 1u + 4u + 1u);
}

TEST(WorldFiles, LightsTextureAndKinds) {
  const LoadedWorld w = parseWorld(std::string(kRoom) + R"(
lighting:
  ambient: 0.2
  brightness: 0.7
  lights: [{x: 1, y: -1, z: 2.4, radius: 0.4, intensity: 0.6, temperature_k: 3200}]
floor_texture: {fine: 0.05, patches: 0.15, seed: 4}
regions: [{polygon: [[0, 0], [1, 0], [1, 0.05], [0, 0.05]], rgb: [236, 236, 236], class: white,
           type: edge, kind: line}]
rings: [{centre: [0.5, 0.5], radius: 0.6, width: 0.05}]
)",
                                   "w.yaml", 1)
                            .value();
  const sim::Scene& s = w.world.scene;
  EXPECT_DOUBLE_EQ(s.lighting.ambient, 0.2);
  EXPECT_DOUBLE_EQ(s.lighting.brightness, 0.7);
  ASSERT_EQ(s.lighting.lights.size(), 1u);
  EXPECT_TRUE(s.lighting.lights[0].centre.isApprox(Eigen::Vector3d(1, -1, 2.4)));
  EXPECT_TRUE(s.lighting.lights[0].rgb.isApprox(sim::lightColour(3200)));
  EXPECT_DOUBLE_EQ(s.floor_texture.patches, 0.15);
  EXPECT_EQ(s.floor_texture.seed, 4u);
  EXPECT_EQ(sim::kindOf(s.regions[0].surface), TruthKind::kLine);  // said, not guessed from "edge"
  ASSERT_EQ(s.regions.size(), 2u);
  ASSERT_TRUE(s.regions[1].ring.has_value());
  EXPECT_TRUE(s.regions[1].contains({0.5 + 0.6, 0.5}));    // on the circle
  EXPECT_FALSE(s.regions[1].contains({0.5, 0.5}));         // in the middle
  EXPECT_FALSE(s.regions[1].contains({0.5 + 0.63, 0.5}));  // just outside it
  EXPECT_EQ(s.regions[1].surface.object_type, "stripe");
  // The paper arena keeps the file's light too.
  const LoadedWorld arena =
      parseWorld("base: paper_arena\nlighting: {lights: [{x: 0, y: 0}]}\n", "a.yaml", 1).value();
  EXPECT_EQ(arena.world.scene.lighting.lights.size(), 1u);
  const std::string room(kRoom);
  expectWorldError(room + "lighting: {lights: [{x: 0, y: 0, z: 0.1}]}", "lighting.lights[0].z");
  expectWorldError(room + "lighting: {lights: [{temperature_k: 100}]}", "temperature_k");
  expectWorldError(room + "lighting: {brightness: 0}", "lighting.brightness");
  expectWorldError(room + "floor_texture: {fine: 2}", "floor_texture: fine and patches");
  expectWorldError(room + "rings: [{centre: [0, 0], radius: 0.1, width: 0.3}]",
                   "rings[0].width: must be less than twice the radius");
  expectWorldError(room + "boxes: [{centre: [1, 1], size: [0.2, 0.2, 0.2], kind: chair}]",
                   "boxes[0].kind: expected wall, obstacle");
}

TEST(WorldFiles, BadWorldsAreClearErrors) {
  const std::string room(kRoom);
  expectWorldError(room + "boxes: [{centre: [1, 1], size: [0.2, 0.2, 0.2], hieght: 1}]",
                   "boxes[0].hieght: unknown key");
  expectWorldError(room + "obstacles: 3", "obstacles: unknown key");
  expectWorldError(room + "boxes: [{centre: [1, 1], size: [0.2, 0, 0.2]}]",
                   "boxes[0].size: sizes must be > 0");
  expectWorldError(room + "cylinders: [{centre: [1, 1], radius: -0.1}]",
                   "cylinders[0].radius: must be > 0");
  expectWorldError(room + "regions: [{polygon: [[0, 0], [1, 1]]}]",
                   "regions[0].polygon: needs at least 3 points");
  expectWorldError(room + "regions: [{polygon: [[0, 0], [1, 1], [2, 2]]}]", "has no area");
  expectWorldError(room + R"(
boxes: [{centre: [1, 1], size: [0.4, 0.4, 0.2]}]
cylinders: [{centre: [1.25, 1], radius: 0.1}])",
                   "boxes[0]: overlaps cylinders[0]");
  expectWorldError(room + "cylinders: [{centre: [0.05, 0], radius: 0.05}]",
                   "cylinders[0]: overlaps the robot's start (0, 0)");
  expectWorldError(room + R"(
boxes: [{centre: [0, 1], size: [0.3, 0.3, 0.2]}]
movers: [{waypoints: [[-1.5, 1], [1.5, 1]]}])",
                   "movers[0]: walks through boxes[0]");
  expectWorldError(room + "start: {x: 3, y: 0}", "start: is outside the floor");
  expectWorldError(room + "clutter: {obstacles: 3}", "clutter: random clutter needs base");
  expectWorldError("base: none\n", "floor_extent: missing");
  expectWorldError("base: paper_arena\ncylinders: [{centre: [2.15, 0.9], radius: 0.05}]",
                   "cylinders[0]: overlaps the arena's wall");
  expectWorldError("base: moon\n", "base: expected paper_arena or none");
  expectWorldError("boxes: [unclosed", "not valid YAML");
  expectWorldError("", "empty world file");
  const Result<LoadedWorld> missing = loadWorld("/nonexistent/world.yaml", 1);
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().find("/nonexistent/world.yaml"), std::string::npos);
}

TEST(WorldFiles, TooLittleRoomForWalkersIsAWarning) {
  const Result<LoadedWorld> w =
      parseWorld("base: paper_arena\nclutter: {obstacles: 40, moving_robots: 6}\n", "w.yaml", 1);
  ASSERT_TRUE(w.ok()) << w.error();
  ASSERT_EQ(w->warnings.size(), 1u);
  EXPECT_NE(w->warnings[0].find("walking robots found a free line"), std::string::npos);
}

}  // namespace
}  // namespace vsonar::io
