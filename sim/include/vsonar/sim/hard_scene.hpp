// Random scenes as hard as the real world (issue 12): what made colour
// classification fail on real photos, drawn from a seed. A field of random
// size with walls and goals; a carpet of jittered colour with grain, darker and
// lighter patches and mats of other floor colours; white lines at every angle
// (one along the camera's view, border lines just in front of walls); tape of
// any colour; obstacles of every hue, some coloured like the floor, the walls
// or the ball; robots whose dark body carries a coloured uniform; 1–3 area
// lights of random colour temperature with soft shadows; a brightness of
// 0.5–1.5×; a camera with fixed or lagging automatic exposure and white balance,
// sensor noise and a head turned, tilted and rolled at random.
//
// Scenes are labelled in the config's colour classes (SceneRoles): the
// `vsonar dataset` images, their label masks and their exact truth.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

#include "vsonar/color_table.hpp"
#include "vsonar/config.hpp"
#include "vsonar/result.hpp"
#include "vsonar/sim/closed_loop.hpp"
#include "vsonar/sim/render.hpp"

namespace vsonar::sim {

// A rectangle (centre, length along yaw, width) as a polygon.
std::vector<Eigen::Vector2d> rectangle(const Eigen::Vector2d& centre, double length, double width,
                                       double yaw);
// The colours of the mats random scenes and the closed loop's arena lay on the
// carpet (each scaled by 0.85-1.15): grey, beige, blue-grey, dark green, brown,
// light grey — the room's, the obstacles' and the shadowed walls' colours too.
const std::array<Eigen::Vector3d, 6>& matColours();

// A colour class (what a labeller paints) and an object type (what the truth
// calls it) for one kind of surface.
struct SurfaceRole {
  std::string color_class;
  std::string object_type;
};

// What the config calls each thing a random scene holds, from its names:
// the floor classes; the unknown class and the type whose best class it is
// (unknown obstacles); `wall`, `stripe` (lines; without it, the first ignore
// class with type "line"), a class named `tape` (else the unknown class),
// `red_robot`, `blue_robot`, `ball`, `cyan_goal`, `yellow_goal` by type name,
// each with its type's best class (without the type: the unknown class and
// the type's name, so the truth still says what it is).
struct SceneRoles {
  std::vector<std::string> floor_classes;  // [0] the carpet, the others mats
  SurfaceRole obstacle, wall, line, tape, red_robot, blue_robot, ball, cyan_goal, yellow_goal;

  static Result<SceneRoles> fromConfig(const Config& config);
};

// Every effect can be switched off; the defaults are the hard ones.
struct HardSceneOptions {
  // The field: a rectangle of random size inside walls of random height.
  double min_length_m = 3.5, max_length_m = 6.0;
  double min_width_m = 2.5, max_width_m = 4.0;
  bool goals = true;
  // The floor.
  double floor_colour_jitter = 0.12;  // relative, per channel
  bool floor_texture = true;          // grain and darker / lighter patches
  int max_mats = 2;                   // rectangles of the other floor colours
  // Flat things.
  int min_lines = 2, max_lines = 6;  // white lines at random angles
  double ring_share = 0.5;           // scenes with a centre circle
  bool line_along_view = true;       // one line the camera looks along
  bool border_lines = true;          // a line 10–20 cm in front of a wall
  int max_tape = 3;                  // strips of any colour, 2–5 cm wide
  // Objects.
  int min_obstacles = 2, max_obstacles = 7;
  bool hard_colours = true;  // obstacles coloured like the floor, the walls, the ball
  int max_robots = 2;
  bool ball = true;
  // Light.
  int min_lights = 1, max_lights = 3;
  double min_brightness = 0.5, max_brightness = 1.5;
  double min_temperature_k = 3000, max_temperature_k = 7500;
  // Scenes where the sun shines in through windows beside the field: sharp,
  // bright patches on the floor (the wall and its frames shadow the rest).
  double sun_share = 0.35;
  // The camera.
  double auto_exposure_share = 0.5;  // the others have a fixed exposure and white balance
  double max_exposure_lag = 0.35;    // relative error of a lagging automatic exposure
  double max_white_balance_error = 0.10;
  double min_noise = 1.5, max_noise = 4.0;
  double max_head_pan_deg = 50.0, max_tilt_jitter_deg = 3.0, max_roll_jitter_deg = 2.0;

  // Everything off: the plain scene of the first simulator's kind (flat light,
  // no mats, lines, tape or hard colours).
  static HardSceneOptions easy();
};

// The hard effects by name, each of which can be switched off (`vsonar dataset
// --without shadows,mats`, `vsonar sim --without light-changes`): shadows,
// lights (area lights; without: the plain directional light), sun (through a
// window), brightness,
// colour (colour temperature, floor colour jitter), texture, mats, lines, tape,
// hard-colours, auto-camera (automatic exposure and white balance, and their
// lag), light-changes (during a run), antialias, blur, vignetting, gamma, noise
// (none at all). "all" switches every one off and renders as the first
// simulator did (RenderOptions::plain(): its read noise of σ 2 included).
struct Effects {
  bool shadows = true, lights = true, sun = true, brightness = true, colour = true, texture = true,
       mats = true, lines = true, tape = true, hard_colours = true, auto_camera = true,
       light_changes = true, antialias = true, blur = true, vignetting = true, gamma = true,
       noise = true;
  bool plain = false;  // "all": RenderOptions::plain()

  // Every effect but those named; an unknown name is an error that lists the known ones.
  static Result<Effects> without(const std::vector<std::string>& names);
  static const std::vector<std::string>& names();
  void apply(HardSceneOptions& options) const;
  void apply(RenderOptions& options) const;
};

// How one scene was made, for the dataset's JSON.
struct SceneConditions {
  double brightness = 1.0;
  std::vector<double> light_temperatures_k;
  double ambient = 0.0;
  bool auto_exposure = false;
  double exposure = 1.0;
  Eigen::Vector3d white_balance{1, 1, 1};
  double noise_sigma = 0.0;
  int mats = 0, lines = 0, tape = 0, obstacles = 0, robots = 0;
};

struct HardScene {
  World world;  // the robot stands at world.start
  Eigen::Isometry3d robot_T_camera = Eigen::Isometry3d::Identity();
  RenderOptions render;        // noise, exposure and white balance of this view
  bool auto_exposure = false;  // render() sets the exposure from the frame
  SceneConditions conditions;
};

// One random scene from `seed`; `mount` is the camera's pose on the robot
// (config camera.pose) before the head's random turn.
HardScene randomHardScene(const SceneRoles& roles, const Eigen::Isometry3d& mount, unsigned seed,
                          const HardSceneOptions& options = {});

// A random view of a given world (`vsonar dataset --world`): its lights (1–3
// random ones, a brightness and a floor texture when the world has none), the
// robot somewhere on its free area at least 0.25 m from anything solid, facing
// anywhere, and the camera as in randomHardScene.
HardScene randomView(const World& world, const Eigen::Isometry3d& mount, unsigned seed,
                     const HardSceneOptions& options = {});

// Area lights, brightness, ambient light and a floor texture for a scene that
// has none (the worlds of `vsonar sim`), from `seed`.
void addRandomLighting(Scene& scene, unsigned seed, const HardSceneOptions& options = {});

// Renders a scene's view: RGB and labels (class ids of `class_names`). An
// automatic camera is rendered twice, the second time exposed for the first's
// light, off by its lag.
void renderHardScene(const HardScene& scene, const CameraModel& model,
                     const std::vector<std::string>& class_names, std::vector<std::uint8_t>& rgb,
                     std::vector<std::uint8_t>& labels, SceneConditions* conditions = nullptr);

// The exact truth of every ray of `scan` for the scene's view: ray k at
// scan.angleRad(k) in the robot frame, in view where its ground ray is in the
// image (up to 30 m, ignoring scan.max_range_m and the body mask).
Result<SceneTruth> hardSceneTruth(const HardScene& scene, const CameraModel& model,
                                  const ScanOptions& scan);

// A colour table trained on `scenes` random hard scenes from `seed` (their
// exact labels), as a user calibrates once, in other rooms and other light,
// with a handful of labelled frames: what `vsonar sim` drives with.
Result<ColorTable> trainOnHardScenes(const Config& config, unsigned seed, int scenes,
                                     const HardSceneOptions& options = {});

}  // namespace vsonar::sim
