// The hard renderer (issue 12): light, shadows, the camera, and the random hard
// scenes, each effect checked against what it should do to the pixels.
#include "vsonar/sim/render.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "sim_fixture.hpp"
#include "vsonar/sim/arena.hpp"
#include "vsonar/sim/closed_loop.hpp"
#include "vsonar/sim/hard_scene.hpp"

namespace vsonar::sim {
namespace {

// A grey floor lit by one area light 2 m above the origin, a box beside it.
Scene litRoom(bool with_box = true) {
  Scene s;
  s.floor = Surface({128, 128, 128}, "floor_green", "");
  s.floor_extent = {{-3, -3}, {3, -3}, {3, 3}, {-3, 3}};
  AreaLight light;
  light.centre = {0, 0, 2.0};
  light.radius_m = 0.3;
  light.intensity = 0.8;
  s.lighting.lights = {light};
  s.lighting.ambient = 0.2;
  if (with_box) {
    Box b;
    b.centre = {1.0, 0.0};
    b.size = {0.2, 0.2, 0.3};
    b.surface = Surface({200, 60, 60}, "unknown", "unknown_obstacle");
    s.boxes.push_back(b);
  }
  return s;
}

double luminance(const Eigen::Vector3f& e) {
  return 0.2126 * e.x() + 0.7152 * e.y() + 0.0722 * e.z();
}

TEST(FloorLighting, ABoxShadowsTheFloorAwayFromTheLightSoftly) {
  const Scene scene = litRoom();
  const FloorLighting lit = FloorLighting::build(scene, RenderOptions{});
  ASSERT_FALSE(lit.empty());
  EXPECT_NEAR(lit.cellSize(), 0.01, 1e-12);
  Eigen::Vector3f under, shadow, beside, before;
  ASSERT_TRUE(lit.lookup({0, 0}, under));
  ASSERT_TRUE(lit.lookup({1.18, 0}, shadow));      // behind the box, seen from the light
  ASSERT_TRUE(lit.lookup({1.18, 0.5}, beside));    // as far from the light, in the open
  ASSERT_TRUE(lit.lookup({0.88, 0}, before));      // the lit side of the box
  EXPECT_NEAR(luminance(under), 0.2 + 0.8, 0.02);  // ambient + the light, right under it
  EXPECT_LT(luminance(shadow), 0.6 * luminance(beside));
  EXPECT_GT(luminance(shadow), 0.19);  // the ambient light still reaches it
  EXPECT_GT(luminance(before), 0.9 * luminance(beside));
  // Soft: across the shadow's edge (y from 0 to 0.3 m behind the box) the light
  // rises through values between the umbra and the open floor, monotonically.
  std::vector<double> edge;
  for (double y = 0.0; y <= 0.3; y += 0.01) {
    Eigen::Vector3f e;
    ASSERT_TRUE(lit.lookup({1.18, y}, e));
    edge.push_back(luminance(e));
  }
  const int between = static_cast<int>(std::count_if(edge.begin(), edge.end(), [&](double v) {
    return v > luminance(shadow) * 1.1 && v < luminance(beside) * 0.95;
  }));
  EXPECT_GE(between, 3);
  for (std::size_t i = 1; i < edge.size(); ++i) EXPECT_GE(edge[i], edge[i - 1] - 0.02) << i;
  // Without shadows, the same light, nothing blocked.
  RenderOptions off;
  off.shadows = false;
  const FloorLighting open = FloorLighting::build(scene, off);
  Eigen::Vector3f unshadowed;
  ASSERT_TRUE(open.lookup({1.18, 0}, unshadowed));
  EXPECT_GT(luminance(unshadowed), 0.95 * luminance(beside));
}

TEST(FloorLighting, ADynamicBoxShadowsPerFrameNotInTheMap) {
  Scene scene = litRoom();
  const FloorLighting map = FloorLighting::build(scene, RenderOptions{}, {0});
  Eigen::Vector3f behind;
  ASSERT_TRUE(map.lookup({1.18, 0}, behind));
  EXPECT_GT(luminance(behind), 0.5);  // the mover is not in the map
  // Rendered, the floor behind it is dark: straight down from above the floor.
  const CameraModel model = CameraModel::create(pinholeIntrinsics(64, 48, 40.0)).value();
  const PlacedCamera cam =
      PlacedCamera::create(model, poseFromXyzRpy({1.18, 0, 1.0}, {0, 90 * kDeg, 0}).value())
          .value();
  RenderOptions ro = RenderOptions::plain();
  ro.noise_sigma = 0;
  Renderer r(model);
  std::vector<std::uint8_t> with, without;
  r.render(scene, cam, ro, with, nullptr, {}, &map);
  scene.boxes[0].centre = {-1.0, 0.0};  // walked away
  r.render(scene, cam, ro, without, nullptr, {}, &map);
  const std::size_t centre = 3 * (24 * 64 + 32);
  EXPECT_LT(with[centre], 0.7 * without[centre]);
}

TEST(Renderer, ThePlainOptionsRenderTheFlatModelOfTheFirstSimulator) {
  Scene s;  // no area lights: a directional light and the lamp's fall-off
  s.floor = Surface({100, 140, 80}, "floor_green", "");
  const CameraModel model = CameraModel::create(pinholeIntrinsics(40, 30, 60.0)).value();
  const PlacedCamera cam =
      PlacedCamera::create(model, poseFromXyzRpy({0, 0, 0.3}, {0, 40 * kDeg, 0}).value()).value();
  RenderOptions ro = RenderOptions::plain();
  ro.noise_sigma = 0;
  std::vector<std::uint8_t> rgb;
  renderRgb(s, cam, ro, rgb);
  for (int v = 0; v < 30; v += 7) {
    for (int u = 0; u < 40; u += 9) {
      const Eigen::Vector3d p = *cam.pixelToGround({u, v});
      const double shade = (ro.ambient + ro.diffuse * (-s.light_dir.normalized()).z()) *
                           (1 - s.lamp_falloff * p.head<2>().squaredNorm());
      const std::size_t i = 3 * (static_cast<std::size_t>(v) * 40 + u);
      EXPECT_NEAR(rgb[i], 100 * shade, 0.6) << u << "," << v;
      EXPECT_NEAR(rgb[i + 1], 140 * shade, 0.6);
      EXPECT_NEAR(rgb[i + 2], 80 * shade, 0.6);
    }
  }
}

// A bare floor straight below the camera, no noise, blur or vignetting.
std::vector<std::uint8_t> floorPixels(const Scene& s, RenderOptions ro) {
  const CameraModel model = CameraModel::create(pinholeIntrinsics(32, 24, 20.0)).value();
  const PlacedCamera cam =
      PlacedCamera::create(model, poseFromXyzRpy({0, 0, 1.0}, {0, 90 * kDeg, 0}).value()).value();
  ro.noise_sigma = ro.shot_noise = 0;
  ro.blur = ro.vignetting = 0;
  std::vector<std::uint8_t> rgb;
  renderRgb(s, cam, ro, rgb);
  return rgb;
}

TEST(Renderer, BrightnessScalesTheLightAndGammaEncodesIt) {
  Scene s = litRoom(false);
  RenderOptions linear;
  linear.gamma = 1.0;
  const std::vector<std::uint8_t> full = floorPixels(s, linear);
  s.lighting.brightness = 0.5;
  const std::vector<std::uint8_t> half = floorPixels(s, linear);
  const std::size_t c = 3 * (12 * 32 + 16);
  EXPECT_NEAR(half[c], 0.5 * full[c], 1.0);
  // Encoded with gamma 2.2 the same light is brighter than linear, and half
  // the light is 2^(-1/2.2) = 73 % of the value, not 50 %.
  RenderOptions encoded;
  const std::vector<std::uint8_t> g_half = floorPixels(s, encoded);
  s.lighting.brightness = 1.0;
  const std::vector<std::uint8_t> g_full = floorPixels(s, encoded);
  EXPECT_NEAR(g_half[c] / static_cast<double>(g_full[c]), std::pow(0.5, 1 / 2.2), 0.02);
}

TEST(Renderer, APartialFrameIsTheFullFrameOnItsPixels) {
  Scene s = litRoom();
  FloorRegion stripe;
  stripe.polygon = {{0.6, -1}, {0.64, -1}, {0.64, 1}, {0.6, 1}};
  stripe.surface = Surface({240, 240, 240}, "white", "stripe");
  s.regions.push_back(stripe);
  const CameraModel model = CameraModel::create(pinholeIntrinsics(88, 72, 60.0)).value();
  const PlacedCamera cam =
      PlacedCamera::create(model, poseFromXyzRpy({0, 0, 0.25}, {0, 25 * kDeg, 0}).value()).value();
  Renderer r(model);
  const RenderOptions ro;  // every effect: anti-aliasing and blur read neighbours
  std::vector<std::uint8_t> full, part(88 * 72 * 3, 7);
  RenderStats full_stats, part_stats;
  r.render(s, cam, ro, full, nullptr, {}, nullptr, &full_stats);
  std::vector<std::uint8_t> only(88 * 72, 0);
  for (int v = 10; v < 72; v += 3)
    for (int u = (v * 7) % 88; u < 88; u += 11) only[static_cast<std::size_t>(v) * 88 + u] = 1;
  r.render(s, cam, ro, part, nullptr, {}, nullptr, &part_stats, &only);
  int checked = 0, untouched = 0;
  for (std::size_t i = 0; i < only.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      if (only[i]) {
        ASSERT_EQ(part[3 * i + c], full[3 * i + c]) << "pixel " << i;
        ++checked;
      } else {
        untouched += part[3 * i + c] == 7;
      }
    }
  }
  EXPECT_GT(checked, 200);
  EXPECT_GT(untouched, 88 * 72 * 3 / 2);  // the rest is not rendered
  EXPECT_DOUBLE_EQ(part_stats.mean_luminance, full_stats.mean_luminance);  // the same metering
}

TEST(Renderer, ColourTemperatureTintsTheLight) {
  const Eigen::Vector3d warm = lightColour(3000), cool = lightColour(9000), day = lightColour(6500);
  EXPECT_GT(warm.x(), 1.3 * warm.z());
  EXPECT_GT(cool.z(), 1.1 * cool.x());
  EXPECT_NEAR((day - Eigen::Vector3d(1, 1, 1)).norm(), 0.0, 1e-9);
  for (const Eigen::Vector3d& c : {warm, cool})
    EXPECT_NEAR(0.2126 * c.x() + 0.7152 * c.y() + 0.0722 * c.z(), 1.0, 1e-9);
  Scene s = litRoom(false);
  s.lighting.lights[0].rgb = warm;
  s.lighting.ambient_rgb = warm;
  const std::vector<std::uint8_t> px = floorPixels(s, RenderOptions{});
  const std::size_t c = 3 * (12 * 32 + 16);
  EXPECT_GT(px[c], px[c + 2] + 20);  // a grey floor turns orange
}

TEST(Renderer, AntialiasingMixesThePixelsOfEdges) {
  Scene s;  // one uniform light: the floor one value, the stripe another
  s.lamp_falloff = 0.0;
  FloorRegion stripe;
  stripe.polygon = {{-0.033, -1}, {0.041, -1}, {0.041, 1}, {-0.033, 1}};  // across the view
  stripe.surface = Surface({240, 240, 240}, "white", "stripe");
  s.regions.push_back(stripe);
  auto distinct = [](const std::vector<std::uint8_t>& rgb) {
    std::set<int> values;
    for (std::size_t i = 0; i < rgb.size(); i += 3) values.insert(rgb[i]);
    return values;
  };
  RenderOptions sharp;
  sharp.antialias = false;
  sharp.floor_texture = false;
  RenderOptions smooth = sharp;
  smooth.antialias = true;
  const std::set<int> hard_edges = distinct(floorPixels(s, sharp));
  ASSERT_EQ(hard_edges.size(), 2u);  // floor and stripe
  // Anti-aliased: pixels part floor, part stripe along both edges (24 rows each).
  const std::vector<std::uint8_t> soft = floorPixels(s, smooth);
  int mixed = 0;
  for (std::size_t i = 0; i < soft.size(); i += 3)
    mixed += soft[i] > *hard_edges.begin() && soft[i] < *hard_edges.rbegin();
  EXPECT_GE(mixed, 24);
}

TEST(Renderer, TheFloorTextureVariesTheFloorAroundItsColour) {
  Scene s = litRoom(false);
  s.floor_texture.fine = 0.08;
  s.floor_texture.patches = 0.2;
  const FloorLighting textured = FloorLighting::build(s, RenderOptions{});
  RenderOptions off;
  off.floor_texture = false;
  const FloorLighting flat = FloorLighting::build(s, off);
  double sum = 0, sum2 = 0;
  int n = 0;
  for (double x = -1.0; x < 1.0; x += 0.013) {
    for (double y = -1.0; y < 1.0; y += 0.017) {
      Eigen::Vector3f a, b;
      ASSERT_TRUE(textured.lookup({x, y}, a) && flat.lookup({x, y}, b));
      const double r = luminance(a) / luminance(b);
      sum += r;
      sum2 += r * r;
      ++n;
    }
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 1.0, 0.06);
  EXPECT_GT(sd, 0.05);  // patches of darker and lighter floor
}

TEST(CameraResponse, ExposureFollowsALightChangeWithALag) {
  CameraResponseOptions o;
  o.auto_white_balance = false;
  CameraResponse camera(o);
  RenderStats bright;
  bright.mean_luminance = 0.36;
  bright.mean_rgb = {0.36, 0.36, 0.36};
  camera.update(bright, 0.0);  // the first frame: converged at once
  EXPECT_NEAR(camera.exposure(), 0.5, 1e-12);
  RenderStats dim = bright;  // the light halves
  dim.mean_luminance = 0.18;
  dim.mean_rgb = {0.18, 0.18, 0.18};
  camera.update(dim, 0.04);  // one 25 Hz frame later: moved 1 - exp(-0.04 / 0.8) of the way (log)
  const double k = 1 - std::exp(-0.04 / o.exposure_time_constant_s);
  EXPECT_NEAR(std::log(camera.exposure()), std::log(0.5) + k * (std::log(1.0) - std::log(0.5)),
              1e-9);
  for (int i = 0; i < 125; ++i) camera.update(dim, 0.04);  // 5 s: settled
  EXPECT_NEAR(camera.exposure(), 1.0, 0.01);
  RenderOptions ro;
  camera.apply(ro);
  EXPECT_NEAR(ro.exposure, camera.exposure(), 1e-12);
  EXPECT_EQ(ro.white_balance, Eigen::Vector3d(1, 1, 1));  // not automatic here
  // White balance: a warm frame gets blue gain; never a green/magenta shift.
  CameraResponse wb{CameraResponseOptions{}};
  RenderStats warm;
  warm.mean_rgb = {0.3, 0.2, 0.1};
  warm.mean_luminance = 0.2126 * 0.3 + 0.7152 * 0.2 + 0.0722 * 0.1;
  wb.update(warm, 0.0);
  EXPECT_GT(wb.whiteBalance().z(), wb.whiteBalance().x());
  EXPECT_NEAR(wb.whiteBalance().x() * wb.whiteBalance().z(),
              wb.whiteBalance().y() * wb.whiteBalance().y(), 1e-9);
}

TEST(LightSchedule, StepsBetweenLevelsSmoothlyWithinItsRange) {
  LightChangeOptions o;
  o.min_interval_s = 2.0;
  o.max_interval_s = 4.0;
  const LightSchedule s(o, 7, 60.0);
  EXPECT_DOUBLE_EQ(s.factor(0.0), 1.0);
  double lo = 10, hi = 0, prev = s.factor(0.0), biggest_step = 0;
  for (double t = 0.04; t < 60; t += 0.04) {
    const double f = s.factor(t);
    lo = std::min(lo, f);
    hi = std::max(hi, f);
    biggest_step = std::max(biggest_step, std::abs(f - prev));
    prev = f;
  }
  EXPECT_GE(lo, o.min_factor - 1e-9);
  EXPECT_LE(hi, o.max_factor + 1e-9);
  EXPECT_GT(hi - lo, 0.2);                                            // it does change
  EXPECT_LT(biggest_step, 0.8 * 0.04 / o.transition_s * 1.5 + 1e-9);  // over ~1 s, not a jump
  o.enabled = false;
  EXPECT_DOUBLE_EQ(LightSchedule(o, 7, 60.0).factor(30.0), 1.0);
  o.enabled = true;
  o.max_factor = 0.1;  // below the minimum
  EXPECT_FALSE(o.validate().ok());
}

Config robocupConfig() { return testing::robocupConfig(176, 144, 55.0); }

// The paper's arena with 4 random obstacles, the robot at its centre.
World smallArena() {
  ArenaOptions a;
  a.robot_x = a.robot_y = a.robot_yaw = 0.0;
  a.obstacles = 4;
  return paperWorld(a);
}

TEST(HardScenes, AreDeterministicPerSeedAndHoldEveryEffect) {
  const Config c = robocupConfig();
  const SceneRoles roles = SceneRoles::fromConfig(c).value();
  EXPECT_EQ(roles.wall.color_class, "white");
  EXPECT_EQ(roles.line.object_type, "stripe");
  EXPECT_EQ(roles.tape.color_class, "unknown");  // the preset has no tape class
  EXPECT_EQ(roles.obstacle.object_type, "unknown_obstacle");
  const Eigen::Isometry3d mount = poseFromXyzRpy(c.camera.pose.xyz, c.camera.pose.rpy).value();
  const CameraModel model = CameraModel::create(toIntrinsics(c.camera.camera_info).value()).value();
  const std::vector<std::string> names = testing::classNames(c);
  std::vector<std::uint8_t> a, b, la, lb;
  const HardScene one = randomHardScene(roles, mount, 42);
  renderHardScene(one, model, names, a, la);
  renderHardScene(randomHardScene(roles, mount, 42), model, names, b, lb);
  EXPECT_EQ(a, b);
  EXPECT_EQ(la, lb);
  renderHardScene(randomHardScene(roles, mount, 43), model, names, b, lb);
  EXPECT_NE(a, b);
  // Over a few seeds: 1-3 lights, brightness 0.5-1.5, lines, mats, tape, obstacles.
  int mats = 0, lines = 0, tape = 0, lights = 0, automatic = 0, suns = 0;
  for (unsigned seed = 1; seed <= 12; ++seed) {
    const HardScene hs = randomHardScene(roles, mount, seed);
    const Lighting& l = hs.world.scene.lighting;
    const bool sun = !hs.world.scene.shadow_casters.empty();  // and its window wall
    suns += sun;
    EXPECT_GE(l.lights.size(), 1u);
    EXPECT_LE(l.lights.size(), sun ? 4u : 3u);
    EXPECT_GE(l.brightness, 0.5);
    EXPECT_LE(l.brightness, 1.5);
    lights += static_cast<int>(l.lights.size());
    mats += hs.conditions.mats;
    lines += hs.conditions.lines;
    tape += hs.conditions.tape;
    automatic += hs.auto_exposure;
    EXPECT_GT(hs.conditions.obstacles, 0);
  }
  EXPECT_GT(mats, 0);
  EXPECT_GE(lines, 24);
  EXPECT_GT(tape, 0);
  EXPECT_GT(lights, 12);
  EXPECT_GT(automatic, 0);
  EXPECT_LT(automatic, 12);
  EXPECT_GT(suns, 0);
  EXPECT_LT(suns, 12);
  // Every effect off: one flat light, nothing on the floor.
  HardSceneOptions easy;
  Effects::without({"all"}).value().apply(easy);
  const HardScene plain = randomHardScene(roles, mount, 42, easy);
  EXPECT_TRUE(plain.world.scene.lighting.lights.empty());
  EXPECT_EQ(plain.conditions.mats + plain.conditions.lines + plain.conditions.tape, 0);
  // One effect off leaves the rest of the scene as it was (each part of a
  // scene draws from its own stream): the same field, objects, light and view.
  for (const char* effect : {"mats", "lines", "tape", "hard-colours"}) {
    HardSceneOptions without;
    Effects::without({effect}).value().apply(without);
    const HardScene other = randomHardScene(roles, mount, 42, without);
    EXPECT_TRUE(other.world.start.isApprox(one.world.start)) << effect;
    EXPECT_TRUE(other.robot_T_camera.isApprox(one.robot_T_camera)) << effect;
    ASSERT_EQ(other.world.scene.boxes.size(), one.world.scene.boxes.size()) << effect;
    for (std::size_t i = 0; i < one.world.scene.boxes.size(); ++i)
      EXPECT_TRUE(other.world.scene.boxes[i].centre.isApprox(one.world.scene.boxes[i].centre))
          << effect << " box " << i;
    EXPECT_EQ(other.world.scene.lighting.lights.size(), one.world.scene.lighting.lights.size());
    EXPECT_LE(other.world.scene.regions.size(), one.world.scene.regions.size()) << effect;
  }
  const Result<Effects> bad = Effects::without({"shadows", "glare"});
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().find("unknown effect 'glare'"), std::string::npos) << bad.error();
  EXPECT_NE(bad.error().find("light-changes"), std::string::npos) << bad.error();
}

TEST(HardScenes, TheSunThroughWindowsLightsBrightPatchesWithSharpEdges) {
  Scene s = litRoom(false);
  s.lighting = Lighting{};
  HardSceneOptions sunny;
  sunny.sun_share = 1.0;
  addRandomLighting(s, 3, sunny);  // 1-3 lamps, and the sun comes in through windows
  ASSERT_FALSE(s.shadow_casters.empty());
  ASSERT_GE(s.lighting.lights.size(), 2u);
  const AreaLight& sun = s.lighting.lights.back();
  EXPECT_EQ(sun.shadow_samples, 4);
  EXPECT_LT(sun.object_share, 1.0);
  EXPECT_GT(sun.centre.norm(), 30.0);
  auto spread = [&](const RenderOptions& ro) {
    const FloorLighting map = FloorLighting::build(s, ro);
    std::vector<double> v;
    for (double x = -2.5; x < 2.5; x += 0.05)
      for (double y = -2.5; y < 2.5; y += 0.05) {
        Eigen::Vector3f e;
        if (map.lookup({x, y}, e)) v.push_back(luminance(e));
      }
    std::sort(v.begin(), v.end());
    return v[v.size() * 95 / 100] / v[v.size() * 5 / 100];
  };
  RenderOptions no_shadows;
  no_shadows.shadows = false;
  // Sunlit patches beside the wall's shade: a far wider range than the lights alone give.
  EXPECT_GT(spread(RenderOptions{}), 2.0 * spread(no_shadows));
}

TEST(HardScenes, TheLoopRendersWhatVisionReadsAsAWholeFrameWouldBe) {
  const Config c = robocupConfig();
  World world = smallArena();
  addRandomLighting(world.scene, 8);
  SimOptions o;
  o.seconds = 3.0;
  const ColorTable table = trainOnWorld(c, world, o).value();
  SimOptions whole = o;
  whole.render_what_vision_reads = false;
  auto a = ClosedLoop::create(c, table, world, o).value();
  auto b = ClosedLoop::create(c, table, world, whole).value();
  while (a->step() && b->step()) {
  }
  const RunMetrics ma = a->metrics(), mb = b->metrics();
  EXPECT_EQ(ma.frames, mb.frames);
  EXPECT_EQ(ma.range_samples, mb.range_samples);
  EXPECT_DOUBLE_EQ(ma.range_error_median_m, mb.range_error_median_m);
  EXPECT_DOUBLE_EQ(ma.distance_m, mb.distance_m);
  EXPECT_TRUE(a->truePose().isApprox(b->truePose()));
  EXPECT_DOUBLE_EQ(a->lastExposure(), b->lastExposure());
  // The whole last frame on request: the same as the loop that rendered every pixel.
  a->renderFullFrame();
  EXPECT_EQ(a->lastRgb(), b->lastRgb());
}

TEST(HardScenes, TheLoopRendersThemWithALaggingCameraInChangingLight) {
  const Config c = robocupConfig();
  World world = smallArena();
  addRandomLighting(world.scene, 5);
  ASSERT_FALSE(world.scene.lighting.lights.empty());
  SimOptions o;
  o.seconds = 6.0;
  o.light_changes.min_interval_s = 1.5;
  o.light_changes.max_interval_s = 2.0;
  o.light_changes.min_factor = 0.5;
  o.light_changes.max_factor = 0.6;  // it dims: the exposure must rise after it
  const ColorTable table = trainOnWorld(c, world, o).value();
  auto loop = ClosedLoop::create(c, table, world, o).value();
  double exposure_before = 0, light_before = 0;
  std::vector<double> exposures;
  while (loop->step()) {
    if (loop->time() < 1.4) {
      exposure_before = loop->lastExposure();
      light_before = loop->lightFactor();
    }
    exposures.push_back(loop->lastExposure());
  }
  EXPECT_DOUBLE_EQ(light_before, 1.0);
  EXPECT_LT(loop->lightFactor(), 0.61);
  // Dimmer light, a longer exposure, reached gradually (not in one frame).
  EXPECT_GT(loop->lastExposure(), 1.3 * exposure_before);
  double biggest = 0;
  for (std::size_t i = 1; i < exposures.size(); ++i)
    biggest = std::max(biggest, std::abs(std::log(exposures[i] / exposures[i - 1])));
  EXPECT_LT(biggest, 0.1);
  const RunMetrics m = loop->metrics();
  EXPECT_EQ(m.frames, 151);
  EXPECT_GT(m.range_samples, 10);
  EXPECT_LT(m.range_error_median_m, 0.05);
}

}  // namespace
}  // namespace vsonar::sim
