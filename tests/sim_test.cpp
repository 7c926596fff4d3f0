// The simulator's closed loop (issue 5, first steps): collision geometry,
// what counts as an obstacle, and a short run of the real loop.
#include "vsonar/sim/closed_loop.hpp"

#include <gtest/gtest.h>

#include "sim_fixture.hpp"
#include "vsonar/sim/arena.hpp"

namespace vsonar::sim {
namespace {

TEST(Clearance, BoxesAndCirclesAgainstTheFootprint) {
  Obstacle box;
  box.centre = {1.0, 0.0};
  box.half = {0.1, 0.1};
  EXPECT_NEAR(clearance(box, {0, 0, 0}, 0.2, 0.15), 0.8, 0.006);
  EXPECT_NEAR(clearance(box, {0, 0, M_PI / 2}, 0.2, 0.15), 0.825, 0.006);  // turned: narrower ahead
  EXPECT_LE(clearance(box, {0.85, 0, 0}, 0.2, 0.15), 0.0);                 // overlapping
  Obstacle can;
  can.shape = Obstacle::Shape::kCircle;
  can.centre = {0.0, 0.5};
  can.radius = 0.1;
  EXPECT_NEAR(clearance(can, {0, 0, 0}, 0.2, 0.15), 0.325, 1e-9);
  // A box rotated 45 degrees whose corner points at the robot.
  Obstacle diamond;
  diamond.centre = {0.5, 0.0};
  diamond.half = {0.1, 0.1};
  diamond.yaw = M_PI / 4;
  EXPECT_NEAR(clearance(diamond, {0, 0, 0}, 0.2, 0.15), 0.5 - 0.1 * std::sqrt(2.0) - 0.1, 0.006);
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

World arenaWorld(unsigned seed) {
  ArenaOptions a;
  a.robot_x = a.robot_y = a.robot_yaw = 0.0;
  a.clutter_seed = seed;
  a.obstacles = 8;
  World w;
  w.scene = paperArena(a);
  w.free_area = {{-2.1, -1.35}, {2.1, -1.35}, {2.1, 1.35}, {-2.1, 1.35}};
  return w;
}

TEST(ClosedLoop, AShortRunDrivesSeesAndMeasures) {
  const Config c = io::loadConfig(std::string(VSONAR_SOURCE_DIR) + "/config/robocup_aibo.yaml", {})
                       .value()
                       .config;
  const World world = arenaWorld(1);
  const ColorTable table = trainOnWorld(c, world).value();
  SimOptions o;
  o.seconds = 4.0;
  o.robot.odometry_noise = 0.0;  // exact odometry: belief equals truth
  auto loop = ClosedLoop::create(c, table, world, o).value();
  while (loop->step()) {
  }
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
  auto noisy = ClosedLoop::create(c, table, world, o).value();
  while (noisy->step()) {
  }
  EXPECT_GT(noisy->metrics().final_odometry_error_m, 1e-4);
}

TEST(ClosedLoop, AStartOnAnObstacleIsAnError) {
  const Config c = io::loadConfig(std::string(VSONAR_SOURCE_DIR) + "/config/robocup_aibo.yaml", {})
                       .value()
                       .config;
  World world = arenaWorld(1);
  world.start = {2.3, 0.0, 0.0};  // inside the cyan goal
  const ColorTable table = trainOnWorld(c, arenaWorld(1)).value();
  const auto loop = ClosedLoop::create(c, table, world, {});
  ASSERT_FALSE(loop.ok());
  EXPECT_NE(loop.error().find("overlaps a cyan_goal"), std::string::npos) << loop.error();
}

}  // namespace
}  // namespace vsonar::sim
