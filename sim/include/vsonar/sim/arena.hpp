// The paper's arena (Figure 7): a 4.2 m x 2.7 m green carpet with white walls
// around it, a white centre stripe, cyan and yellow goals on the short walls,
// an orange ball, a red and a blue robot and a few unknown obstacles placed
// from a seed; grey floor outside. Built in the frame of a robot standing at
// (x, y, yaw) in the arena (arena origin at its centre, x along its length).
#pragma once

#include "vsonar/sim/closed_loop.hpp"
#include "vsonar/sim/scene.hpp"

namespace vsonar::sim {

// The most clutter an arena takes (vsonar sim --obstacles / --moving-robots /
// --mats, a world's clutter, sim_node's ~obstacles / ~moving_robots / ~mats):
// it holds no more obstacles clear of each other and of the start, walkers on
// lines clear of the rest, mats with carpet between them.
inline constexpr int kMaxObstacles = 40;
inline constexpr int kMaxMovingRobots = 20;
inline constexpr int kMaxMats = 10;

struct ArenaOptions {
  double robot_x = -1.2;
  double robot_y = 0.0;
  double robot_yaw = 0.0;
  unsigned clutter_seed = 1;
  // Random unknown obstacles: the one default of vsonar sim --obstacles, the
  // ROS sim_node's ~obstacles and vsonar.launch's obstacles.
  int obstacles = 8;
  bool robots_and_ball = true;  // the red and the blue robot standing, the ball
  // Robots (red, blue, ...) walking to and fro on lines clear of the rest
  // (paperWorld only: a Scene cannot move).
  int moving_robots = 0;
  // Mats of other floor colours (matColours(): flat rectangles 0.5-1.6 m by
  // 0.4-1.2 m, anywhere on the carpet, under the robot's start too), which a
  // table may read as obstacles or walls. Drawn from a stream of their own:
  // the rest of an arena is the same with or without them.
  int mats = 0;  // at most kMaxMats
  // Circles (x, y, radius in the arena's frame) that random objects' centres
  // and walking robots' lines keep out of.
  std::vector<Eigen::Vector3d> keep_clear;
  // false: walls, goals and the stripe only (place your own objects).
  bool clutter = true;
  // Place the robots, the ball and the obstacles in the sector in front of the
  // robot (|angle| <= in_view_half_angle_rad, in_view_min_m..in_view_max_m),
  // e.g. for pictures; otherwise anywhere in the arena.
  bool in_view = false;
  double in_view_half_angle_rad = 0.45;
  double in_view_min_m = 0.5;
  double in_view_max_m = 2.0;
};

Scene paperArena(const ArenaOptions& options);

// The arena as a world for the closed loop: the robot starts at the origin of
// the frame (robot_x, robot_y, robot_yaw of the arena), free area = the carpet,
// and the moving robots.
World paperWorld(const ArenaOptions& options);

// The simulator's default world (`vsonar sim` without --world, the ROS
// sim_node without ~world): the paper's arena, the robot starting at its
// centre facing along it, `obstacles` random objects, `moving_robots`
// walkers and `mats` mats placed from `seed`.
World defaultWorld(unsigned seed, int obstacles, int moving_robots, int mats = 0);

}  // namespace vsonar::sim
