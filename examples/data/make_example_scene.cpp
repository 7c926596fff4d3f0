// Makes the labelled example frames in examples/data with the simulator: the
// paper's arena seen by the camera of config/robocup_aibo.yaml (176x144, 20
// degrees down at 0.2 m), and label masks painted in the classes' display_rgb.
//
//   vsonar_example_scene OUT_DIR     writes field_train.png, field_train_labels.png,
//                                    field_test.png, field_test_labels.png
//
// The files are kept in git; rerun this only to change them.
#include <cstdio>
#include <string>

#include "vsonar/io/config_io.hpp"
#include "vsonar/io/image_io.hpp"
#include "vsonar/sim/arena.hpp"
#include "vsonar/sim/render.hpp"

int main(int argc, char** argv) {
  using namespace vsonar;
  if (argc != 2) {
    std::fprintf(stderr, "usage: vsonar_example_scene OUT_DIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  const Result<io::LoadedConfig> loaded =
      io::loadConfig(std::string(VSONAR_SOURCE_DIR) + "/config/robocup_aibo.yaml", {});
  if (!loaded) {
    std::fprintf(stderr, "vsonar_example_scene: %s\n", loaded.error().c_str());
    return 1;
  }
  const Config& config = loaded->config;
  const CameraModel model =
      CameraModel::create(toIntrinsics(config.camera.camera_info).value()).value();
  const Eigen::Isometry3d pose =
      poseFromXyzRpy(config.camera.pose.xyz, config.camera.pose.rpy).value();
  const PlacedCamera camera = PlacedCamera::create(model, pose).value();
  std::vector<std::string> names;
  for (const ColorClass& c : config.colors.classes) names.push_back(c.name);

  // The training frame: every colour class in view, placed by hand (robot frame).
  sim::ArenaOptions bare;
  bare.robot_x = -1.4;
  bare.robot_y = 0.1;
  bare.clutter = false;
  sim::Scene train = sim::paperArena(bare);
  auto add_box = [](sim::Scene& s, double x, double y, double lx, double ly, double h, double yaw,
                    sim::Surface sf) {
    sim::Box b;
    b.centre = {x, y};
    b.size = {lx, ly, h};
    b.yaw = yaw;
    b.surface = std::move(sf);
    s.boxes.push_back(b);
  };
  add_box(train, 1.2, 0.45, 0.28, 0.16, 0.22, 0.3, {{200, 30, 40}, "red", "red_robot"});
  add_box(train, 1.5, -0.55, 0.28, 0.16, 0.22, -0.6, {{40, 60, 180}, "blue", "blue_robot"});
  add_box(train, 0.9, -0.1, 0.15, 0.2, 0.12, 0.5, {{120, 82, 52}, "unknown", "unknown_obstacle"});
  sim::Cylinder can;
  can.centre = {1.9, 0.05};
  can.radius = 0.06;
  can.height = 0.3;
  can.surface = {{110, 60, 140}, "unknown", "unknown_obstacle"};
  train.cylinders.push_back(can);
  sim::Sphere ball;
  ball.centre = {0.6, 0.25, 0.04};
  ball.radius = 0.04;
  ball.surface = {{250, 120, 30}, "orange", "ball"};
  train.spheres.push_back(ball);
  // The test frame: elsewhere in the arena, random clutter in front.
  sim::ArenaOptions test;
  test.robot_x = -0.9;
  test.robot_y = -0.4;
  test.robot_yaw = 0.35;
  test.clutter_seed = 5;
  test.obstacles = 3;
  test.in_view = true;
  test.in_view_min_m = 0.6;

  struct Shot {
    const char* name;
    sim::Scene scene;
    unsigned seed;
  };
  const Shot shots[] = {{"field_train", train, 11}, {"field_test", sim::paperArena(test), 5}};
  for (const Shot& shot : shots) {
    const sim::Scene& scene = shot.scene;
    sim::RenderOptions ro = sim::RenderOptions::plain();  // as the committed files were made
    ro.seed = shot.seed;
    std::vector<std::uint8_t> rgb, labels;
    sim::renderRgb(scene, camera, ro, rgb, &labels, names);
    io::RgbImage image{model.width(), model.height(), rgb};
    io::RgbImage mask{model.width(), model.height(), std::vector<std::uint8_t>(rgb.size(), 0)};
    for (std::size_t i = 0; i < labels.size(); ++i) {
      if (labels[i] >= names.size()) continue;
      const auto& c = config.colors.classes[labels[i]].display_rgb;
      std::copy(c.begin(), c.end(), mask.rgb.begin() + 3 * i);
    }
    const std::string a = dir + "/" + shot.name + ".png", b = dir + "/" + shot.name + "_labels.png";
    if (!io::writePng(a, image) || !io::writePng(b, mask)) {
      std::fprintf(stderr, "vsonar_example_scene: cannot write into %s\n", dir.c_str());
      return 1;
    }
    std::printf("wrote %s and %s\n", a.c_str(), b.c_str());
  }
  return 0;
}
