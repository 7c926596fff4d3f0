// Shared by the end-to-end vision tests: the RoboCup preset with a camera of
// the test's choosing, analytic scenes from the simulator, and a colour table
// trained on the simulator's own per-pixel labels (as `vsonar train` would be).
#pragma once

#include <gtest/gtest.h>

#include <cmath>

#include "vsonar/angles.hpp"
#include "vsonar/config.hpp"
#include "vsonar/io/config_io.hpp"
#include "vsonar/sim/render.hpp"
#include "vsonar/sim/scene.hpp"
#include "vsonar/training.hpp"

namespace vsonar::testing {

inline Config robocupConfig(int width = 320, int height = 240, double hfov_deg = 60.0) {
  Config c = io::loadConfig(std::string(VSONAR_SOURCE_DIR) + "/config/robocup_aibo.yaml", {})
                 .value()
                 .config;
  c.camera.camera_info = toCameraInfo(pinholeIntrinsics(width, height, hfov_deg));
  // The plain renderer's lamp lights about 4 m of floor around it; beyond, the
  // floor of these open test scenes turns dark (not floor, rightly).
  c.scan.max_range_m = 3.0;
  return c;
}

inline std::vector<std::string> classNames(const Config& c) {
  std::vector<std::string> names;
  for (const ColorClass& k : c.colors.classes) names.push_back(k.name);
  return names;
}

inline sim::Surface surface(Eigen::Vector3d rgb, const char* color_class, const char* type) {
  return sim::Surface{std::move(rgb), color_class, type};
}

// A 4.2 m x 2.7 m green field (the paper's arena) from x = -1.6 to 2.6, with a
// white wall along its far edge, a stripe, a ball and obstacles; grey floor
// outside the field is an unknown obstacle too (as the room beyond the carpet).
inline sim::Scene arena() {
  sim::Scene s;
  s.floor_extent = {{-1.6, -1.35}, {2.6, -1.35}, {2.6, 1.35}, {-1.6, 1.35}};
  s.outside = surface({105, 98, 92}, "unknown", "unknown_obstacle");
  sim::Box wall;
  wall.centre = {2.575, 0.0};
  wall.size = {0.05, 2.7, 0.12};
  wall.surface = surface({238, 238, 232}, "white", "wall");
  s.boxes.push_back(wall);
  sim::FloorRegion stripe;
  stripe.polygon = {{1.2, -1.35}, {1.225, -1.35}, {1.225, 1.35}, {1.2, 1.35}};  // 25 mm
  stripe.surface = surface({236, 236, 236}, "white", "stripe");
  s.regions.push_back(stripe);
  sim::Box box;
  box.centre = {0.9, -0.1};
  box.size = {0.2, 0.25, 0.15};
  box.yaw = 0.4;
  box.surface = surface({120, 82, 52}, "unknown", "unknown_obstacle");
  s.boxes.push_back(box);
  sim::Cylinder can;
  can.centre = {1.6, -0.45};
  can.radius = 0.07;
  can.height = 0.25;
  can.surface = surface({110, 60, 140}, "unknown", "unknown_obstacle");
  s.cylinders.push_back(can);
  sim::Box robot;
  robot.centre = {2.0, 0.9};
  robot.size = {0.25, 0.15, 0.2};
  robot.surface = surface({200, 30, 40}, "red", "red_robot");
  s.boxes.push_back(robot);
  sim::Sphere ball;
  ball.centre = {0.7, -0.3, 0.04};
  ball.radius = 0.04;
  ball.surface = surface({250, 120, 30}, "orange", "ball");
  s.spheres.push_back(ball);
  sim::Box side;  // behind the robot: a blue robot half in view from some poses
  side.centre = {0.3, -0.9};
  side.size = {0.2, 0.12, 0.18};
  side.surface = surface({40, 60, 180}, "blue", "blue_robot");
  s.boxes.push_back(side);
  return s;
}

struct Frame {
  std::vector<std::uint8_t> rgb;
  std::vector<std::uint8_t> yuyv;
  std::vector<std::uint8_t> labels;
  ImageView view(int w, int h) const {
    return ImageView{yuyv.data(), w, h, 2 * w, PixelFormat::kYuyv};
  }
};

// Rendered with the plain renderer: these tests measure geometry (ranges against
// the exact truth), not colour classification in hard light; `vsonar eval` on
// hard scenes measures that (tests/eval_test.cpp).
inline Frame render(const sim::Scene& scene, const CameraModel& model,
                    const Eigen::Isometry3d& robot_T_camera, const Config& c, unsigned seed) {
  Frame f;
  sim::RenderOptions o = sim::RenderOptions::plain();
  o.seed = seed;
  const PlacedCamera cam = PlacedCamera::create(model, robot_T_camera).value();
  sim::renderRgb(scene, cam, o, f.rgb, &f.labels, classNames(c));
  f.yuyv = sim::rgbToYuyv(f.rgb, model.width(), model.height());
  return f;
}

// A table trained on rendered, labelled frames of the arena from a few poses.
inline ColorTable trainOnArena(const Config& c) {
  const CameraModel model = CameraModel::create(toIntrinsics(c.camera.camera_info).value()).value();
  ColorExamples ex(static_cast<int>(c.colors.classes.size()));
  const sim::Scene scene = arena();
  unsigned seed = 100;
  for (double pitch : {15.0, 30.0}) {
    for (double yaw : {-50.0, 0.0, 50.0}) {
      const Eigen::Isometry3d pose =
          poseFromXyzRpy({0, 0, 0.25}, {0, pitch * kDeg, yaw * kDeg}).value();
      const Frame f = render(scene, model, pose, c, seed++);
      EXPECT_TRUE(
          ex.addLabelled(f.view(model.width(), model.height()), f.labels.data(), model.width())
              .ok());
    }
  }
  return trainColorTable(ex, c.colors).value();
}

}  // namespace vsonar::testing
