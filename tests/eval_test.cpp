// The instrument itself (issue 12): the exact truth of hand-built scenes with
// known answers (a hidden object, a line along the ray, a tape, a shadow), and
// the scoring of the real pipeline on them.
#include <gtest/gtest.h>

#include "sim_fixture.hpp"
#include "vsonar/evaluation.hpp"
#include "vsonar/sim/hard_scene.hpp"
#include "vsonar/sim/render.hpp"
#include "vsonar/vision.hpp"

namespace vsonar::sim {
namespace {

const Eigen::Vector3d kCamera(0.0, 0.0, 0.2);  // the camera, above the ray's origin

Scene field() {
  Scene s;
  s.floor = Surface({60, 140, 70}, "floor_green", "");
  s.floor_extent = {{-1, -3}, {6, -3}, {6, 3}, {-1, 3}};
  return s;
}

Box box(double x0, double x1, double half_width, double height, const char* type,
        const char* cls = "unknown") {
  Box b;
  b.centre = {0.5 * (x0 + x1), 0.0};
  b.size = {x1 - x0, 2 * half_width, height};
  b.surface = Surface({120, 82, 52}, cls, type);
  return b;
}

const TruthObject* find(const RayTruth& r, const std::string& type) {
  for (const TruthObject& t : r.objects)
    if (t.type == type) return &t;
  return nullptr;
}
// The pointer points into r: a temporary RayTruth would leave it dangling.
const TruthObject* find(RayTruth&&, const std::string&) = delete;

TEST(RayTruth, TheBoundaryOfAnObjectStraightAhead) {
  Scene s = field();
  s.boxes.push_back(box(1.0, 1.2, 0.1, 0.3, "unknown_obstacle"));
  const RayTruth r = rayTruth(s, kCamera, {0, 0}, 0.0, 0.3, 5.0);
  ASSERT_TRUE(r.in_view);
  const TruthObject* t = find(r, "unknown_obstacle");
  ASSERT_NE(t, nullptr);
  EXPECT_NEAR(t->range_m, 1.0, 2e-4);
  EXPECT_TRUE(t->seen);
  EXPECT_FALSE(t->near_edge);
  EXPECT_EQ(t->kind, TruthKind::kObstacle);
  EXPECT_EQ(t->color_class, "unknown");
  EXPECT_NEAR(r.visible_end_m, 1.0, 2e-4);
  // Beside the ray it is not on it.
  const RayTruth beside = rayTruth(s, kCamera, {0, 0}, 30 * kDeg, 0.3, 5.0);
  EXPECT_EQ(find(beside, "unknown_obstacle"), nullptr);
}

TEST(RayTruth, AnObjectWhoseBoundaryIsHiddenIsNotSeen) {
  Scene s = field();
  // A low box from 1.0 m hides the floor up to 1.1 · 0.2 / 0.15 = 1.467 m; a
  // tall wall from 1.15 m stands in that hidden floor: the camera sees its
  // face above the box but never where it meets the floor.
  s.boxes.push_back(box(1.0, 1.1, 0.1, 0.05, "unknown_obstacle"));
  s.boxes.push_back(box(1.15, 1.3, 0.1, 0.3, "wall", "white"));
  const RayTruth r = rayTruth(s, kCamera, {0, 0}, 0.0, 0.3, 5.0);
  const TruthObject* low = find(r, "unknown_obstacle");
  const TruthObject* wall = find(r, "wall");
  ASSERT_NE(low, nullptr);
  ASSERT_NE(wall, nullptr);
  EXPECT_NEAR(low->range_m, 1.0, 2e-4);
  EXPECT_TRUE(low->seen);
  EXPECT_FALSE(wall->seen);
  EXPECT_NEAR(wall->range_m, 1.1 * 0.2 / 0.15, 2e-3);  // where it starts to hide floor
  EXPECT_EQ(wall->kind, TruthKind::kWall);
  // A wall far behind the low box, beyond the floor it hides: seen.
  Scene t = field();
  t.boxes.push_back(box(1.0, 1.1, 0.1, 0.05, "unknown_obstacle"));
  t.boxes.push_back(box(2.5, 2.6, 0.1, 0.3, "wall", "white"));
  const RayTruth behind = rayTruth(t, kCamera, {0, 0}, 0.0, 0.3, 5.0);
  const TruthObject* far = find(behind, "wall");
  ASSERT_NE(far, nullptr);
  EXPECT_TRUE(far->seen);
  EXPECT_NEAR(far->range_m, 2.5, 2e-4);
}

TEST(RayTruth, ALineAlongTheRayAndATapeAcrossIt) {
  Scene s = field();
  FloorRegion line;  // 5 cm wide, along the ray from 0.5 m to 2.5 m
  line.polygon = {{0.5, -0.025}, {2.5, -0.025}, {2.5, 0.025}, {0.5, 0.025}};
  line.surface = Surface({236, 236, 236}, "white", "stripe");
  s.regions.push_back(line);
  FloorRegion tape;  // across the ray at 3.0 m, 4 cm wide
  tape.polygon = {{3.0, -0.5}, {3.04, -0.5}, {3.04, 0.5}, {3.0, 0.5}};
  tape.surface = Surface({40, 40, 44}, "unknown", "tape");
  s.regions.push_back(tape);
  const RayTruth r = rayTruth(s, kCamera, {0, 0}, 0.0, 0.3, 5.0);
  const TruthObject* l = find(r, "stripe");
  const TruthObject* t = find(r, "tape");
  ASSERT_NE(l, nullptr);
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(l->kind, TruthKind::kLine);
  EXPECT_NEAR(l->range_m, 0.5, 2e-4);
  EXPECT_EQ(t->kind, TruthKind::kTape);
  EXPECT_NEAR(t->range_m, 3.0, 2e-4);
  EXPECT_TRUE(t->seen);                    // a line covers the floor, it does not hide it
  EXPECT_DOUBLE_EQ(r.visible_end_m, 5.0);  // flat things end nothing
  // Starting on the line: at the near edge.
  const RayTruth on = rayTruth(s, kCamera, {0, 0}, 0.0, 0.6, 5.0);
  ASSERT_NE(find(on, "stripe"), nullptr);
  EXPECT_TRUE(find(on, "stripe")->near_edge);
  EXPECT_DOUBLE_EQ(find(on, "stripe")->range_m, 0.6);
}

// The shadow of a box beside the ray: the truth has nothing on the ray (a
// shadow is free floor); a table trained only on the lit floor reports an
// obstacle there, which the scorer calls a false obstacle of the floor. With
// the shadow switched off, the same pipeline reports nothing.
TEST(Instrument, AShadowIsFreeFloorAndTheScorerCatchesAFalseObstacleInIt) {
  Config c = testing::robocupConfig(176, 144, 55.0);
  c.camera.pose.xyz = {0, 0, 0.2};
  c.camera.pose.rpy = {0, 20 * kDeg, 0};
  c.scan.max_range_m = 3.0;
  // The scorer and the colour table are what this checks: without the rule for
  // darker floor-coloured sets, which reads the tall box's shaded side beside a
  // ray grazing its corner (its truth: nothing) as an obstacle.
  c.objects.darker_type.clear();
  const CameraModel model = CameraModel::create(toIntrinsics(c.camera.camera_info).value()).value();
  Scene s = field();
  Box tall = box(1.1, 1.3, 0.1, 0.9, "unknown_obstacle");
  tall.centre = {1.2, 0.45};  // beside the straight-ahead ray
  tall.surface.rgb = {150, 70, 170};
  s.boxes.push_back(tall);
  AreaLight light;  // up and to the left: the shadow falls across the rays ahead
  light.centre = {0.8, 1.2, 2.0};
  light.radius_m = 0.15;
  light.intensity = 1.0;
  s.lighting.lights = {light};
  s.lighting.ambient = 0.08;
  const Eigen::Isometry3d pose = poseFromXyzRpy(c.camera.pose.xyz, c.camera.pose.rpy).value();
  const PlacedCamera cam = PlacedCamera::create(model, pose).value();

  // The truth of the straight-ahead ray: nothing, up to the far end.
  const RayTruth truth0 = rayTruth(s, cam.position(), {0, 0}, 0.0, 0.3, 3.0);
  EXPECT_TRUE(truth0.objects.empty());
  // The floor on that ray under the shadow gets a fraction of its light.
  RenderOptions no_shadow;
  no_shadow.shadows = false;
  Eigen::Vector3f in_shadow, open;
  ASSERT_TRUE(FloorLighting::build(s, RenderOptions{}).lookup({1.5, 0.0}, in_shadow));
  ASSERT_TRUE(FloorLighting::build(s, no_shadow).lookup({1.5, 0.0}, open));
  EXPECT_LT(in_shadow.y(), 0.3 * open.y());

  // A table that knows only the floor in full light.
  std::vector<std::string> names = testing::classNames(c);
  Renderer renderer(model);
  RenderOptions flat = RenderOptions::plain();
  flat.shadows = false;
  std::vector<std::uint8_t> rgb, labels;
  ColorExamples ex(static_cast<int>(names.size()));
  for (double yaw : {-20.0, 0.0, 20.0}) {
    const PlacedCamera view =
        PlacedCamera::create(model,
                             poseFromXyzRpy(c.camera.pose.xyz, {0, 20 * kDeg, yaw * kDeg}).value())
            .value();
    renderer.render(s, view, flat, rgb, &labels, names, nullptr);
    const std::vector<std::uint8_t> yuyv = rgbToYuyv(rgb, model.width(), model.height());
    ASSERT_TRUE(ex.addLabelled(ImageView{yuyv.data(), model.width(), model.height(),
                                         2 * model.width(), PixelFormat::kYuyv},
                               labels.data(), model.width())
                    .ok());
  }
  const ColorTable table = trainColorTable(ex, c.colors).value();
  VisionPipeline pipeline = VisionPipeline::create(c, table).value();
  const Scorer scorer = Scorer::create(c).value();

  auto scoreFrame = [&](bool shadows) {
    RenderOptions ro = RenderOptions::plain();
    ro.shadows = shadows;
    renderer.render(s, cam, ro, rgb, nullptr, {}, nullptr);
    const std::vector<std::uint8_t> yuyv = rgbToYuyv(rgb, model.width(), model.height());
    VisionFrame frame;
    EXPECT_TRUE(pipeline
                    .process(ImageView{yuyv.data(), model.width(), model.height(),
                                       2 * model.width(), PixelFormat::kYuyv},
                             pose, frame)
                    .ok());
    SceneTruth truth;
    for (const ScanRay& ray : pipeline.geometry().rays()) {
      RayTruth rt;
      if (ray.in_view)
        rt = rayTruth(s, cam.position(), {0, 0}, ray.angle_rad, ray.near_m, ray.far_m);
      rt.angle_rad = ray.angle_rad;
      truth.rays.push_back(rt);
    }
    return scorer.score("shadow", pipeline.geometry(), frame, truth);
  };
  const SceneScore with = scoreFrame(true);
  const SceneScore without = scoreFrame(false);
  EXPECT_GE(with.false_obstacle_rays, 2);
  EXPECT_GT(with.confusion.count("floor"), 0u);
  EXPECT_EQ(without.false_obstacle_rays, 0);
  EXPECT_GT(without.objects, 0);  // the box itself, on the rays that cross it
  EXPECT_EQ(without.found, without.objects);
}

}  // namespace
}  // namespace vsonar::sim
