// The vision pipeline end to end on analytic scenes with known truth: ranges
// of every in-view obstacle under tilt, pan and roll within the ground distance
// of one pixel; stripes never walls or obstacles; nothing on bare floor.
#include <gtest/gtest.h>

#include <map>

#include "sim_fixture.hpp"
#include "vsonar/vision.hpp"

namespace vsonar {
namespace {

using testing::arena;

using testing::render;
using testing::robocupConfig;

// Ground distance of one pixel step around pixel i of the ray.
double pixelSpacing(const ScanGeometry& g, const ScanRay& ray, std::uint32_t i) {
  double d = 0;
  if (i > 0) d = std::max(d, std::abs(g.rangeAt(ray, i) - g.rangeAt(ray, i - 1)));
  if (i + 1 < ray.num_pixels) d = std::max(d, std::abs(g.rangeAt(ray, i + 1) - g.rangeAt(ray, i)));
  return d;
}

// First scan pixel at or beyond range s.
std::uint32_t pixelAtRange(const ScanGeometry& g, const ScanRay& ray, double s) {
  std::uint32_t i = 0;
  while (i + 1 < ray.num_pixels && g.rangeAt(ray, i) < s) ++i;
  return i;
}

int classIdOf(const std::vector<std::string>& names, const std::string& n) {
  return static_cast<int>(std::find(names.begin(), names.end(), n) - names.begin());
}

// The true range of `type` on rays within 1.5 pixels (at range `r`) of `ray`:
// scan pixels lie within half a pixel of the exact ray, and YUYV shares chroma
// between pixel pairs, so an object one pixel beside the ray may be seen on it.
std::optional<std::pair<double, double>> truthBand(const sim::Scene& scene, const PlacedCamera& cam,
                                                   const ScanRay& ray, const std::string& type,
                                                   double r) {
  const auto at = [&](double a) {
    return cam.pointToPixel(Eigen::Vector3d(r * std::cos(a), r * std::sin(a), 0.0));
  };
  const std::optional<Eigen::Vector2d> p0 = at(ray.angle_rad), p1 = at(ray.angle_rad + 1e-4);
  double delta = 0.0;
  if (p0 && p1) delta = 1.5 * 1e-4 / std::max(1e-9, (*p1 - *p0).norm());
  std::optional<std::pair<double, double>> band;
  for (double f : {-1.0, -0.5, 0.0, 0.5, 1.0}) {
    const std::optional<double> t =
        sim::trueRange(scene, cam.position(), ray.angle_rad + f * delta, type, ray.far_m + 0.05);
    if (!t) continue;
    band = band ? std::make_pair(std::min(band->first, *t), std::max(band->second, *t))
                : std::make_pair(*t, *t);
  }
  return band;
}

struct Counts {
  int detections = 0, truths = 0, rays = 0;
};

Counts checkPose(const Config& config, VisionPipeline& pipeline, const sim::Scene& scene,
                 const Eigen::Isometry3d& pose, unsigned seed) {
  const testing::Frame f = render(scene, pipeline.camera(), pose, config, seed);
  VisionFrame out;
  const Status s =
      pipeline.process(f.view(pipeline.camera().width(), pipeline.camera().height()), pose, out);
  EXPECT_TRUE(s.ok()) << s.error();
  const ScanGeometry& g = pipeline.geometry();
  const Eigen::Vector3d cam = robotTOptical(pose).translation();
  const std::vector<std::string> classes = testing::classNames(config);
  // Obstacle types and the colour class their surfaces carry.
  const std::map<std::string, std::string> types{{"unknown_obstacle", "unknown"},
                                                 {"wall", "white"},
                                                 {"red_robot", "red"},
                                                 {"blue_robot", "blue"},
                                                 {"ball", "orange"}};
  Counts c;
  const int w = pipeline.camera().width();
  for (int k = 0; k < out.numRays(); ++k) {
    const ScanRay& ray = g.rays()[static_cast<std::size_t>(k)];
    if (!ray.in_view) continue;
    ++c.rays;
    for (const auto& [type, colour] : types) {
      const int t = objectTypeId(config.objects, type);
      const Detection& d = out.at(k, t);
      const std::optional<double> truth =
          sim::trueRange(scene, cam, ray.angle_rad, type, ray.far_m + 0.05);
      const std::string where = "pose z=" + std::to_string(pose.translation().z()) + " ray " +
                                std::to_string(ray.angle_rad / kDeg) + " deg, " + type;
      if (d.valid) {
        ++c.detections;
        // An unknown obstacle is whatever hides the floor: at a silhouette's edge
        // mixed colours may be unknown, so it may match any solid's truth.
        std::optional<std::pair<double, double>> band =
            truthBand(scene, g.camera(), ray, type, d.range_m);
        double slack = 1.0;  // pixels
        if (type == "unknown_obstacle" && !band) {
          for (const auto& [other, unused] : types) {
            const auto b = truthBand(scene, g.camera(), ray, other, d.range_m);
            if (b && (!band || b->first < band->first)) band = b;
          }
          slack = 1.5;  // the mixed pixel pair lies beside the silhouette
        }
        EXPECT_TRUE(band.has_value()) << where << ": reported at " << d.range_m << " m, truth none";
        if (!band) {
          if (std::getenv("VSONAR_DEBUG") != nullptr) {
            const Run* r = pipeline.runs().runs(k);
            for (std::uint32_t j = 0; j < pipeline.runs().numRuns(k); ++j) {
              std::cerr << "  run " << classes[r[j].class_id] << " x" << r[j].count << " from "
                        << g.rangeBefore(ray, r[j].first) << " label "
                        << int(f.labels[r[j].v0 * w + r[j].u0]) << " rgb "
                        << int(f.rgb[3 * (r[j].v0 * w + r[j].u0)]) << ","
                        << int(f.rgb[3 * (r[j].v0 * w + r[j].u0) + 1]) << ","
                        << int(f.rgb[3 * (r[j].v0 * w + r[j].u0) + 2]) << "\n";
            }
          }
          continue;
        }
        const double tol = slack * pixelSpacing(g, ray, d.first_pixel) + 1e-3;
        if (!d.at_near_edge) {
          EXPECT_GE(d.range_m, band->first - tol) << where << " truth " << band->first;
          EXPECT_LE(d.range_m, band->second + tol) << where << " truth " << band->second;
        } else {
          EXPECT_LE(band->first, d.range_m + tol) << where << " (object reaches the near edge)";
        }
      }
      if (truth && *truth >= ray.near_m && *truth < ray.far_m) {
        // Must be found when its colour covers k + 3 scan pixels from the truth on
        // (thinner crossings may fall under the k test) and nothing nearer of its
        // kind hides it.
        const std::uint32_t i0 = pixelAtRange(g, ray, *truth);
        const int want = classIdOf(classes, colour);
        std::uint32_t run = 0;
        for (std::uint32_t i = i0; i < ray.num_pixels; ++i) {
          const ScanPixel& p = g.pixels(ray)[i];
          if (f.labels[static_cast<std::size_t>(p.v) * w + p.u] != want) break;
          ++run;
        }
        if (run >= 5u + 3u) {
          ++c.truths;
          EXPECT_TRUE(d.valid) << where << ": missed, truth " << *truth << " m";
        }
      }
    }
    // Stripes never reported as walls or obstacles: a stripe has no truth above,
    // so any report at its range would have failed; check visibility too.
    EXPECT_LE(out.ray(k).visible_end_m, ray.far_m + 1e-9);
    EXPECT_GE(out.ray(k).visible_end_m, out.ray(k).visible_start_m - 1e-9);
  }
  return c;
}

class VisionAccuracy : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    config_ = new Config(robocupConfig(320, 240, 60.0));
    table_ = new ColorTable(testing::trainOnArena(*config_));
  }
  static void TearDownTestSuite() {
    delete config_;
    delete table_;
  }
  static Config* config_;
  static ColorTable* table_;
};
Config* VisionAccuracy::config_ = nullptr;
ColorTable* VisionAccuracy::table_ = nullptr;

TEST_F(VisionAccuracy, RangesUnderTiltPanAndRollWithinOnePixel) {
  VisionPipeline pipeline = VisionPipeline::create(*config_, *table_).value();
  const sim::Scene scene = arena();
  Counts total;
  unsigned seed = 1;
  for (double z : {0.1, 0.25, 0.4}) {
    for (double tilt : {10.0, 25.0, 40.0}) {
      for (double pan : {-60.0, 0.0, 40.0}) {
        for (double roll : {-3.0, 3.0}) {
          const Eigen::Isometry3d pose =
              poseFromXyzRpy({0.0, 0.0, z}, {roll * kDeg, tilt * kDeg, pan * kDeg}).value();
          const Counts c = checkPose(*config_, pipeline, scene, pose, seed++);
          total.detections += c.detections;
          total.truths += c.truths;
          total.rays += c.rays;
        }
      }
    }
  }
  std::cout << "rays " << total.rays << " detections " << total.detections << " truths checked "
            << total.truths << "\n";
  // The scene is seen: many rays, obstacles found and checked.
  EXPECT_GT(total.rays, 500);
  EXPECT_GT(total.detections, 300);
  EXPECT_GT(total.truths, 200);
}

// The renderer casts each pixel's ray through the camera model, distortion
// included, so frames are as a real lens would bend them; the pipeline undoes
// the same model. Ranges must still match the scene's truth.
TEST(DistortedLens, RangesOfARenderedBarrelLensMatchTheTruth) {
  Config c = robocupConfig(320, 240, 80.0);
  c.camera.camera_info.distortion_model = "plumb_bob";
  c.camera.camera_info.distortion_coefficients = {1, 5, {-0.28, 0.07, 0.0, 0.0, 0.0}};
  const ColorTable table = testing::trainOnArena(c);
  VisionPipeline pipeline = VisionPipeline::create(c, table).value();
  ASSERT_FALSE(pipeline.camera().isPinhole());
  // The lens bends: a straight wall's image is curved (its rows differ from a
  // pinhole's by several pixels at the image corners).
  const CameraModel pinhole =
      CameraModel::create(toIntrinsics(robocupConfig(320, 240, 80.0).camera.camera_info).value())
          .value();
  const Eigen::Vector3d corner_ray = pinhole.pixelToRay({5.0, 5.0}).value();
  const Eigen::Vector2d bent = pipeline.camera().rayToPixel(corner_ray).value();
  EXPECT_GT((bent - Eigen::Vector2d(5.0, 5.0)).norm(), 5.0);
  const sim::Scene scene = arena();
  Counts total;
  unsigned seed = 500;
  for (double tilt : {15.0, 30.0}) {
    for (double pan : {-40.0, 0.0, 30.0}) {
      const Eigen::Isometry3d pose =
          poseFromXyzRpy({0.0, 0.0, 0.25}, {0.0, tilt * kDeg, pan * kDeg}).value();
      const Counts k = checkPose(c, pipeline, scene, pose, seed++);
      total.detections += k.detections;
      total.truths += k.truths;
      total.rays += k.rays;
    }
  }
  EXPECT_GT(total.detections, 40);
  EXPECT_GT(total.truths, 30);
}

TEST_F(VisionAccuracy, NothingOnBareFloor) {
  VisionPipeline pipeline = VisionPipeline::create(*config_, *table_).value();
  sim::Scene bare;  // infinite green floor
  for (double tilt : {10.0, 30.0, 60.0, 90.0}) {
    for (double pan : {-90.0, 0.0, 120.0}) {
      const Eigen::Isometry3d pose =
          poseFromXyzRpy({0.1, 0.0, 0.3}, {0.0, tilt * kDeg, pan * kDeg}).value();
      const testing::Frame f = render(bare, pipeline.camera(), pose, *config_, 7);
      VisionFrame out;
      ASSERT_TRUE(pipeline.process(f.view(320, 240), pose, out).ok());
      int in_view = 0;
      for (int k = 0; k < out.numRays(); ++k) {
        if (!out.ray(k).in_view) continue;
        ++in_view;
        for (int t = 0; t < out.numTypes(); ++t) {
          EXPECT_FALSE(out.at(k, t).valid) << "tilt " << tilt << " pan " << pan << " ray " << k
                                           << " type " << pipeline.objects().typeName(t);
        }
        EXPECT_DOUBLE_EQ(out.ray(k).visible_end_m, pipeline.geometry().rays()[k].far_m);
      }
      EXPECT_GT(in_view, 5);
    }
  }
}

// Stripes (flat white lines on the carpet) are stripes: never walls, never
// obstacles, and they do not end the visible part of a ray.
TEST_F(VisionAccuracy, StripesAreNeverWallsOrObstacles) {
  VisionPipeline pipeline = VisionPipeline::create(*config_, *table_).value();
  sim::Scene s;  // infinite carpet with three stripes crossing the view
  for (double x : {0.5, 0.9, 1.5}) {
    sim::FloorRegion stripe;
    stripe.polygon = {{x, -3}, {x + 0.025, -3}, {x + 0.025, 3}, {x, 3}};
    stripe.surface = testing::surface({236, 236, 236}, "white", "stripe");
    s.regions.push_back(stripe);
  }
  const int wall = objectTypeId(config_->objects, "wall");
  const int stripe = objectTypeId(config_->objects, "stripe");
  const int unknown = objectTypeId(config_->objects, "unknown_obstacle");
  int stripes = 0;
  for (double pan : {-30.0, 0.0, 35.0}) {
    const Eigen::Isometry3d pose =
        poseFromXyzRpy({0, 0, 0.25}, {0.02, 25 * kDeg, pan * kDeg}).value();
    const testing::Frame f = render(s, pipeline.camera(), pose, *config_, 3);
    VisionFrame out;
    ASSERT_TRUE(pipeline.process(f.view(320, 240), pose, out).ok());
    for (int k = 0; k < out.numRays(); ++k) {
      if (!out.ray(k).in_view) continue;
      EXPECT_FALSE(out.at(k, wall).valid) << "ray " << k;
      EXPECT_FALSE(out.at(k, unknown).valid) << "ray " << k;
      stripes += out.at(k, stripe).valid;
      EXPECT_DOUBLE_EQ(out.ray(k).visible_end_m, pipeline.geometry().rays()[k].far_m);
    }
  }
  EXPECT_GT(stripes, 10);
}

// The depth_nav_tools trap: under tilt and pan a ground ray's image is not an
// image column. A box off to the side of a tilted, panned camera is found at
// its true range on the right ray.
TEST_F(VisionAccuracy, OffCentreObstaclesUnderTiltAndPan) {
  VisionPipeline pipeline = VisionPipeline::create(*config_, *table_).value();
  sim::Scene s;
  sim::Box box;
  box.centre = {0.8, 0.55};  // 34 degrees left
  box.size = {0.12, 0.12, 0.2};
  box.surface = testing::surface({120, 82, 52}, "unknown", "unknown_obstacle");
  s.boxes.push_back(box);
  const Eigen::Isometry3d pose = poseFromXyzRpy({0, 0, 0.3}, {0.05, 35 * kDeg, 15 * kDeg}).value();
  const testing::Frame f = render(s, pipeline.camera(), pose, *config_, 5);
  VisionFrame out;
  ASSERT_TRUE(pipeline.process(f.view(320, 240), pose, out).ok());
  const ScanGeometry& g = pipeline.geometry();
  int slanted = 0, found = 0;
  const int t = objectTypeId(config_->objects, "unknown_obstacle");
  for (int k = 0; k < out.numRays(); ++k) {
    const ScanRay& ray = g.rays()[static_cast<std::size_t>(k)];
    if (!ray.in_view) continue;
    const ScanPixel* px = g.pixels(ray);
    slanted += std::abs(px[0].u - px[ray.num_pixels - 1].u) > 20;
    const std::optional<double> truth = sim::trueRange(
        s, robotTOptical(pose).translation(), ray.angle_rad, "unknown_obstacle", ray.far_m);
    if (out.at(k, t).valid) {
      ASSERT_TRUE(truth.has_value()) << "ray " << ray.angle_rad / kDeg;
      EXPECT_NEAR(out.at(k, t).range_m, *truth,
                  pixelSpacing(g, ray, out.at(k, t).first_pixel) + 1e-3);
      EXPECT_GT(ray.angle_rad, 20 * kDeg);
      ++found;
    }
  }
  EXPECT_GT(slanted, 3) << "scan lines should not be image columns here";
  EXPECT_GE(found, 2);
}

}  // namespace
}  // namespace vsonar

namespace vsonar {
namespace {

// The generic indoor preset: a two-colour floor, tape that may be driven over,
// everything else an obstacle. Obstacles are found at their true range; the
// tape and the floor's second colour never are.
TEST(GenericPreset, TwoColourFloorWithTape) {
  Config c = io::loadConfig(std::string(VSONAR_SOURCE_DIR) + "/config/generic_indoor.yaml", {})
                 .value()
                 .config;
  const CameraModel model = CameraModel::create(toIntrinsics(c.camera.camera_info).value()).value();
  const Eigen::Isometry3d pose = poseFromXyzRpy(c.camera.pose.xyz, c.camera.pose.rpy).value();
  sim::Scene s;
  s.floor = testing::surface({96, 96, 100}, "floor_grey", "");
  sim::FloorRegion rug;
  rug.polygon = {{0.6, -0.6}, {1.6, -0.6}, {1.6, 0.2}, {0.6, 0.2}};
  rug.surface = testing::surface({200, 180, 140}, "floor_beige", "");
  s.regions.push_back(rug);
  sim::FloorRegion tape;
  tape.polygon = {{0.4, -2}, {0.45, -2}, {0.45, 2}, {0.4, 2}};
  tape.surface = testing::surface({240, 220, 30}, "tape", "");
  s.regions.push_back(tape);
  sim::Box chair;
  chair.centre = {1.9, 0.4};
  chair.size = {0.4, 0.4, 0.45};
  chair.surface = testing::surface({150, 40, 40}, "obstacle", "obstacle");
  s.boxes.push_back(chair);
  sim::Cylinder bin;
  bin.centre = {1.2, -0.4};
  bin.radius = 0.12;
  bin.height = 0.4;
  bin.surface = testing::surface({40, 90, 160}, "obstacle", "obstacle");
  s.cylinders.push_back(bin);
  s.sky = testing::surface({230, 230, 225}, "obstacle", "");  // the room's walls

  // Train on the scene's own labels, as from labelled frames.
  ColorExamples ex(static_cast<int>(c.colors.classes.size()));
  std::vector<testing::Frame> frames;
  for (unsigned seed : {1u, 2u}) {
    frames.push_back(testing::render(s, model, pose, c, seed));
    ASSERT_TRUE(
        ex.addLabelled(frames.back().view(640, 480), frames.back().labels.data(), 640).ok());
  }
  const ColorTable table = trainColorTable(ex, c.colors).value();
  VisionPipeline pipeline = VisionPipeline::create(c, table).value();
  VisionFrame out;
  ASSERT_TRUE(pipeline.process(frames[1].view(640, 480), out).ok());

  const int obstacle = objectTypeId(c.objects, "obstacle");
  int found = 0;
  for (int k = 0; k < out.numRays(); ++k) {
    const ScanRay& ray = pipeline.geometry().rays()[static_cast<std::size_t>(k)];
    if (!ray.in_view) continue;
    const Detection& d = out.at(k, obstacle);
    const std::optional<double> truth =
        sim::trueRange(s, robotTOptical(pose).translation(), ray.angle_rad, "obstacle", ray.far_m);
    if (!d.valid) {
      // Missed only if the obstacle covers k + 3 scan pixels from its truth on.
      if (truth && *truth < ray.far_m) {
        const int want = classId(c.colors, "obstacle");
        std::uint32_t run = 0;
        for (std::uint32_t i = pixelAtRange(pipeline.geometry(), ray, *truth); i < ray.num_pixels;
             ++i) {
          const ScanPixel& p = pipeline.geometry().pixels(ray)[i];
          if (frames[1].labels[static_cast<std::size_t>(p.v) * 640 + p.u] != want) break;
          ++run;
        }
        EXPECT_LT(run, 8u) << "missed at " << ray.angle_rad / kDeg << " deg, truth " << *truth;
      }
      continue;
    }
    ++found;
    // As in checkPose: the truth on rays within 1.5 px, within one pixel (1.5 at silhouettes).
    const auto band = truthBand(s, pipeline.geometry().camera(), ray, "obstacle", d.range_m);
    ASSERT_TRUE(band.has_value()) << "false obstacle at " << ray.angle_rad / kDeg << " deg, "
                                  << d.range_m << " m (tape at 0.4 m, rug at 0.6 m)";
    const double tol = 1.5 * pixelSpacing(pipeline.geometry(), ray, d.first_pixel) + 1e-3;
    EXPECT_GE(d.range_m, band->first - tol) << ray.angle_rad / kDeg;
    EXPECT_LE(d.range_m, band->second + tol) << ray.angle_rad / kDeg;
  }
  EXPECT_GE(found, 3);
}

}  // namespace
}  // namespace vsonar

namespace vsonar {
namespace {

// Bad input to the pipeline: a clear error or an honest all-NaN result.
TEST(VisionPipelineInput, BadFramesAndPosesAreErrorsAndTheSkyIsEmpty) {
  const Config c = testing::robocupConfig(320, 240, 60.0);
  VisionPipeline pipeline = VisionPipeline::create(c, ColorTable(1)).value();
  std::vector<std::uint8_t> frame(640 * 480 * 2, 128);
  VisionFrame out;
  const Eigen::Isometry3d pose = poseFromXyzRpy({0, 0, 0.25}, {0, 0.4, 0}).value();
  // Wrong size for the camera.
  Status s =
      pipeline.process(ImageView{frame.data(), 640, 480, 1280, PixelFormat::kYuyv}, pose, out);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().find("camera_info is for 320x240"), std::string::npos) << s.error();
  // Stride too small.
  s = pipeline.process(ImageView{frame.data(), 320, 240, 600, PixelFormat::kYuyv}, pose, out);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().find("stride"), std::string::npos) << s.error();
  const ImageView good{frame.data(), 320, 240, 640, PixelFormat::kYuyv};
  // NaN pose, camera below the floor.
  Eigen::Isometry3d nan = pose;
  nan.translation().x() = std::nan("");
  EXPECT_FALSE(pipeline.process(good, nan, out).ok());
  const Eigen::Isometry3d below = poseFromXyzRpy({0, 0, -0.05}, {0, 0.4, 0}).value();
  s = pipeline.process(good, below, out);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().find("below the floor"), std::string::npos);
  // Looking at the sky: no error, every ray out of view, ranges NaN.
  const Eigen::Isometry3d sky = poseFromXyzRpy({0, 0, 0.25}, {0, -0.8, 0}).value();
  ASSERT_TRUE(pipeline.process(good, sky, out).ok());
  for (int k = 0; k < out.numRays(); ++k) {
    EXPECT_FALSE(out.ray(k).in_view);
    EXPECT_TRUE(std::isnan(out.ray(k).visible_start_m));
    EXPECT_TRUE(std::isnan(out.ray(k).visible_end_m));
    for (int t = 0; t < out.numTypes(); ++t) EXPECT_FALSE(out.at(k, t).valid);
  }
  // A table with class ids the config does not define is refused up front.
  EXPECT_FALSE(VisionPipeline::create(c, ColorTable(200)).ok());
}

}  // namespace
}  // namespace vsonar
