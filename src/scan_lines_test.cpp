#include "vsonar/scan_lines.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>

#include "vsonar/angles.hpp"

namespace vsonar {
namespace {

CameraIntrinsics pinhole(int w = 320, int h = 240, double hfov_deg = 60.0) {
  return pinholeIntrinsics(w, h, hfov_deg);
}

Eigen::Isometry3d pose(double z, double pitch_deg, double yaw_deg = 0, double roll_deg = 0,
                       double x = 0) {
  return poseFromXyzRpy({x, 0, z}, {roll_deg * kDeg, pitch_deg * kDeg, yaw_deg * kDeg}).value();
}

ImageLayout layoutOf(const CameraModel& m) {
  ImageLayout l;
  l.width = m.width();
  l.height = m.height();
  l.stride_bytes = 2 * m.width();
  l.format = PixelFormat::kYuyv;
  return l;
}

ScanGeometry geometryFor(const CameraModel& m, const Eigen::Isometry3d& p, ScanOptions o = {},
                         const BodyMask& mask = {}) {
  const PlacedCamera cam = PlacedCamera::create(m, p).value();
  ScanGeometry g;
  const Status s = computeScanGeometry(cam, o, layoutOf(m), mask, g);
  EXPECT_TRUE(s.ok()) << s.error();
  return g;
}

// Every scanned pixel lies on the image of its ground ray (within rounding),
// inside the image, in front of the camera, within the range limits, and the
// pixels run from near to far.
void expectRaysAreTheImagesOfGroundRays(const ScanGeometry& g, const ScanOptions& o,
                                        double tol_px) {
  const PlacedCamera& cam = g.camera();
  const int w = cam.model().width(), h = cam.model().height();
  for (const ScanRay& ray : g.rays()) {
    if (!ray.in_view) continue;
    double last = -1;
    for (std::uint32_t i = 0; i < ray.num_pixels; ++i) {
      const ScanPixel& p = g.pixels(ray)[i];
      ASSERT_LT(p.u, w);
      ASSERT_LT(p.v, h);
      const std::optional<Eigen::Vector3d> gp = cam.pixelToGround({p.u, p.v});
      ASSERT_TRUE(gp.has_value()) << "a scanned pixel above the horizon";
      const double s = gp->x() * ray.cos + gp->y() * ray.sin;  // along the ray
      // Image distance from the pixel to the image of the ground ray (minimised
      // over the ray near s by golden-section search): within tol.
      auto dist = [&](double t) {
        const std::optional<Eigen::Vector2d> q =
            cam.pointToPixel(Eigen::Vector3d(t * ray.cos, t * ray.sin, 0.0));
        return q ? (*q - Eigen::Vector2d(p.u, p.v)).norm() : 1e9;
      };
      double a = 0.7 * s, b = 1.4 * s;
      for (int it = 0; it < 60; ++it) {
        const double m1 = b - 0.618 * (b - a), m2 = a + 0.618 * (b - a);
        (dist(m1) < dist(m2) ? b : a) = dist(m1) < dist(m2) ? m2 : m1;
      }
      EXPECT_LT(dist(0.5 * (a + b)), tol_px) << "ray " << ray.angle_rad / kDeg << " pixel " << i;
      // Within the range limits, up to the rounding of one pixel.
      const double step = i > 0 ? std::abs(g.rangeAt(ray, i) - g.rangeAt(ray, i - 1)) : 0.0;
      EXPECT_GE(s, o.min_range_m - step - 0.01);
      EXPECT_LE(s, o.max_range_m + step + 0.01);
      EXPECT_GE(g.rangeAt(ray, i), last - std::max(1e-3, 0.02 * last)) << "near to far";
      last = std::max(last, g.rangeAt(ray, i));
      continue;
      last = g.rangeAt(ray, i);
    }
  }
}

TEST(ScanGeometry, PinholeRaysFollowTheirGroundRaysUnderTiltPanAndRoll) {
  const CameraModel m = CameraModel::create(pinhole()).value();
  const ScanOptions o;
  for (double yaw : {0.0, 35.0, -90.0, 100.0, 180.0}) {
    for (double pitch : {10.0, 30.0, 60.0}) {
      const ScanGeometry g = geometryFor(m, pose(0.25, pitch, yaw, 4.0), o);
      EXPECT_GT(g.raysInView(), 5) << yaw << " " << pitch;
      expectRaysAreTheImagesOfGroundRays(g, o, 0.75);
    }
  }
}

TEST(ScanGeometry, DistortedRaysAreCurvesThatFollowTheirGroundRays) {
  CameraIntrinsics k = pinhole(640, 480, 90.0);
  k.distortion = DistortionModel::kPlumbBob;
  k.coefficients = {-0.3, 0.08, 0.0, 0.0, 0.0};
  const CameraModel m = CameraModel::create(k).value();
  const ScanOptions o;
  const ScanGeometry g = geometryFor(m, pose(0.3, 30, 20, 2), o);
  EXPECT_GT(g.raysInView(), 10);
  expectRaysAreTheImagesOfGroundRays(g, o, 0.8);
}

TEST(ScanGeometry, FisheyeScansWideButNeverBehindTheCamera) {
  CameraIntrinsics k;
  k.width = 800;
  k.height = 608;
  k.fx = k.fy = 230;
  k.cx = 399.5;
  k.cy = 303.5;
  k.distortion = DistortionModel::kEquidistant;
  k.coefficients = {0.01, -0.002, 0.0, 0.0};
  const CameraModel m = CameraModel::create(k).value();
  const ScanOptions o;
  const ScanGeometry g = geometryFor(m, pose(0.6, 40), o);
  // A ~180 degree fisheye pitched down sees the floor over far more than 90 degrees.
  int in_view = 0;
  for (const ScanRay& r : g.rays()) in_view += r.in_view;
  EXPECT_GT(in_view, 36);
  expectRaysAreTheImagesOfGroundRays(g, o, 0.8);
  // Every scanned pixel is in front of the camera (positive depth).
  for (const ScanRay& r : g.rays()) {
    for (std::uint32_t i = 0; r.in_view && i < r.num_pixels; ++i) {
      const std::optional<Eigen::Vector3d> ray = m.pixelToRay({g.pixels(r)[i].u, g.pixels(r)[i].v});
      ASSERT_TRUE(ray.has_value());
    }
  }
}

// across_inside holds exactly when every pixel's smooth_px neighbours across
// the line lie in the image: from the ends of a pinhole's straight line, from
// every pixel of another camera's curve, after a body mask's trimming too.
TEST(ScanGeometry, AcrossInsideSaysEveryNeighbourAcrossLiesInTheImage) {
  CameraIntrinsics plumb = pinhole();
  plumb.distortion = DistortionModel::kPlumbBob;
  plumb.coefficients = {-0.3, 0.1, 0, 0, 0};
  CameraIntrinsics fish = pinhole(800, 608, 60);
  fish.fx = fish.fy = 230;
  fish.distortion = DistortionModel::kEquidistant;
  fish.coefficients = {0.01, -0.002, 0.0, 0.0};
  const BodyMask bumper({{0, 239}, {319, 239}, {319, 200}, {0, 225}}, 320, 240);
  int inside = 0, outside = 0;
  for (const CameraIntrinsics& k : {pinhole(), plumb, fish}) {
    const CameraModel m = CameraModel::create(k).value();
    for (const int smooth : {1, 3}) {
      for (const double roll : {0.0, 80.0}) {
        for (const bool masked : {false, true}) {
          if (masked && k.width != 320) continue;
          ScanOptions o;
          o.smooth_px = smooth;
          o.angle_increment_deg = 2;
          ScanGeometry g;
          ASSERT_TRUE(
              computeScanGeometry(
                  PlacedCamera::create(m, pose(0.3, 35, 10, roll)).value(), o,
                  ImageLayout::of({nullptr, k.width, k.height, k.width * 2, PixelFormat::kYuyv}),
                  masked ? bumper : BodyMask{}, g)
                  .ok());
          for (const ScanRay& r : g.rays()) {
            if (!r.in_view) continue;
            bool all = true;
            for (std::uint32_t i = 0; i < r.num_pixels; ++i) {
              const ScanPixel& p = g.pixels(r)[i];
              const int c = r.across_u != 0 ? p.u : p.v;
              const int size = r.across_u != 0 ? k.width : k.height;
              all = all && c >= smooth && c < size - smooth;
            }
            ASSERT_EQ(r.across_inside, all) << k.width << " smooth " << smooth << " roll " << roll;
            (all ? inside : outside) += 1;
          }
        }
      }
    }
  }
  EXPECT_GT(inside, 50);
  EXPECT_GT(outside, 20);
}

// A pinhole ray's ground ranges come from its direction, linear along its
// image segment: the same as the camera's pixelToGround of the point on the
// segment, up to rounding.
TEST(ScanGeometry, GroundRangesAlongTheSegmentAreTheCamerasOwn) {
  const CameraModel m = CameraModel::create(pinhole()).value();
  int compared = 0;
  for (const Eigen::Isometry3d& p :
       {pose(0.25, 30), pose(0.3, 12, 20, 3), pose(0.5, 8, -35, -10), pose(0.2, 40, 0, 80)}) {
    ScanOptions o;
    o.max_range_m = 50;
    const ScanGeometry g = geometryFor(m, p, o);
    const PlacedCamera& cam = g.camera();
    for (const ScanRay& r : g.rays()) {
      if (!r.in_view) continue;
      ASSERT_TRUE(r.has_dirs);
      const double du = r.u_far - r.u_near, dv = r.v_far - r.v_near;
      for (std::uint32_t i = 1; i < r.num_pixels; i += 3) {
        const ScanPixel &a = g.pixels(r)[i - 1], &b = g.pixels(r)[i];
        const double u = 0.5 * (a.u + b.u), v = 0.5 * (a.v + b.v);
        const double t = ((u - r.u_near) * du + (v - r.v_near) * dv) / (du * du + dv * dv);
        const std::optional<Eigen::Vector3d> gp =
            cam.pixelToGround({r.u_near + t * du, r.v_near + t * dv});
        const double want = gp ? gp->x() * r.cos + gp->y() * r.sin : r.far_m;
        ASSERT_NEAR(g.rangeBefore(r, i), want, 1e-9 * std::max(1.0, want)) << "pixel " << i;
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 500);
}

// The closed form for pinhole cameras and the sampled polyline agree.
TEST(ScanGeometry, ClosedFormEqualsTheGeneralPath) {
  CameraIntrinsics plain = pinhole();
  CameraIntrinsics zero = plain;
  zero.distortion = DistortionModel::kPlumbBob;  // zero coefficients: same camera, general path
  zero.coefficients = {0, 0, 0, 0, 0};
  const CameraModel a = CameraModel::create(plain).value(), b = CameraModel::create(zero).value();
  for (double yaw : {0.0, 40.0}) {
    const ScanGeometry ga = geometryFor(a, pose(0.25, 25, yaw, 3));
    const ScanGeometry gb = geometryFor(b, pose(0.25, 25, yaw, 3));
    ASSERT_EQ(ga.rays().size(), gb.rays().size());
    for (std::size_t k = 0; k < ga.rays().size(); ++k) {
      const ScanRay& ra = ga.rays()[k];
      const ScanRay& rb = gb.rays()[k];
      EXPECT_EQ(ra.in_view, rb.in_view) << k;
      if (!ra.in_view || !rb.in_view) continue;
      EXPECT_NEAR(ra.num_pixels, rb.num_pixels, std::max(3.0, 0.03 * ra.num_pixels)) << k;
      EXPECT_NEAR(ra.near_m, rb.near_m, 0.01) << k;
      EXPECT_NEAR(ra.far_m, rb.far_m, 0.05) << k;
    }
  }
}

TEST(ScanGeometry, StraightDownSeesEveryDirection) {
  const CameraModel m = CameraModel::create(pinhole()).value();
  const ScanGeometry g = geometryFor(m, pose(0.5, 90));
  EXPECT_EQ(g.raysInView(), 72);  // the robot's origin is in the image centre
  ScanOptions o;
  expectRaysAreTheImagesOfGroundRays(g, o, 0.75);
  // Ahead of the camera's position: looking down from x = 1 m, the rays start out of view.
  const ScanGeometry ahead = geometryFor(m, pose(0.5, 90, 0, 0, 1.0));
  EXPECT_LT(ahead.raysInView(), 10);
  EXPECT_GT(ahead.raysInView(), 0);
}

TEST(ScanGeometry, PanTurnsTheRaysInView) {
  const CameraModel m = CameraModel::create(pinhole()).value();
  const ScanOptions o;
  for (double yaw : {90.0, -90.0, 150.0}) {
    const ScanGeometry g = geometryFor(m, pose(0.25, 30, yaw), o);
    for (const ScanRay& r : g.rays()) {
      double diff = std::remainder(r.angle_rad - yaw * kDeg, 2 * kPi);
      if (std::abs(diff) > 60 * kDeg) {
        EXPECT_FALSE(r.in_view) << yaw << " " << r.angle_rad / kDeg;
      }
      if (std::abs(diff) < 20 * kDeg) {
        EXPECT_TRUE(r.in_view) << yaw << " " << r.angle_rad / kDeg;
      }
    }
  }
}

TEST(ScanGeometry, HorizonInViewAndTheSky) {
  const CameraModel m = CameraModel::create(pinhole()).value();
  ScanOptions o;
  o.max_range_m = 50.0;  // scan up to just below the horizon
  const ScanGeometry level = geometryFor(m, pose(0.25, 5), o);
  EXPECT_GT(level.raysInView(), 5);
  expectRaysAreTheImagesOfGroundRays(level, o, 0.75);
  const double horizon_v = m.intrinsics().cy - m.intrinsics().fy * std::tan(5 * kDeg);
  for (const ScanRay& r : level.rays()) {
    for (std::uint32_t i = 0; r.in_view && i < r.num_pixels; ++i) {
      EXPECT_GT(level.pixels(r)[i].v, horizon_v) << "at or above the horizon";
    }
  }
  // Looking up: no floor in view, every ray out of view, no error.
  const ScanGeometry sky = geometryFor(m, pose(0.25, -40), o);
  EXPECT_EQ(sky.raysInView(), 0);
}

TEST(ScanGeometry, BodyMaskIsNeverScanned) {
  const CameraModel m = CameraModel::create(pinhole()).value();
  ScanOptions o;
  o.body_mask = {{100, 200}, {220, 200}, {240, 250}, {80, 250}};  // the nose, past the border
  const BodyMask mask(o.body_mask, 320, 240);
  const ScanGeometry g = geometryFor(m, pose(0.25, 45), o, mask);
  int pixels = 0;
  for (const ScanRay& r : g.rays()) {
    for (std::uint32_t i = 0; r.in_view && i < r.num_pixels; ++i) {
      EXPECT_FALSE(mask.contains(g.pixels(r)[i].u, g.pixels(r)[i].v));
      ++pixels;
    }
  }
  EXPECT_GT(pixels, 500);
  EXPECT_TRUE(mask.contains(160, 230));
  const ScanGeometry free = geometryFor(m, pose(0.25, 45), ScanOptions{});
  EXPECT_LT(g.rays()[0].num_pixels, free.rays()[0].num_pixels);  // straight ahead starts later
  EXPECT_GT(g.rays()[0].near_m, free.rays()[0].near_m);
}

// Issue 15: whatever camera validate() takes and wherever it is put, every
// scanned pixel lies in the image (the scan reads the frame at these offsets).
// Random cameras at the limits: skew up to fx, the principal point up to an
// image size off, any orientation, 0.1-degree rays. (The out-of-image read
// the fuzzer found needed a skew of -1e308, which CameraModel now refuses:
// CameraModel.RejectsAbsurdMatricesAndSizes; this keeps the limits' inside safe.)
TEST(ScanGeometry, EveryScannedPixelLiesInTheImageForAnyValidCamera) {
  std::mt19937 rng(15);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  ScanOptions o;
  o.angle_increment_deg = 0.1;
  o.max_range_m = 1e4;
  int in_view = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int w = 2 * (8 + static_cast<int>(unit(rng) * 200)), h = 8 + static_cast<int>(unit(rng) * 200);
    // Views from 0.06 degrees (fx = 1000 image sides, the limit) to 171.
    CameraIntrinsics k = pinholeIntrinsics(w, h, 0.06 * std::pow(171.0 / 0.06, unit(rng)));
    k.skew = (2 * unit(rng) - 1) * std::max(k.fx, k.fy);
    k.cx = -w + 3.0 * w * unit(rng);
    k.cy = -h + 3.0 * h * unit(rng);
    const Result<CameraModel> m = CameraModel::create(k);
    ASSERT_TRUE(m.ok()) << m.error();
    const Eigen::Isometry3d p =
        poseFromXyzRpy({2 * unit(rng) - 1, 2 * unit(rng) - 1, 0.01 + 2 * unit(rng)},
                       {7.0 * unit(rng), 7.0 * unit(rng), 7.0 * unit(rng)})
            .value();
    const PlacedCamera cam = PlacedCamera::create(*m, p).value();
    ScanGeometry g;
    const Status s = computeScanGeometry(cam, o, layoutOf(*m), BodyMask{}, g);
    ASSERT_TRUE(s.ok()) << s.error();
    for (const ScanRay& ray : g.rays()) {
      if (!ray.in_view) continue;
      ++in_view;
      for (std::uint32_t i = 0; i < ray.num_pixels; ++i) {
        const ScanPixel& q = g.pixels(ray)[i];
        ASSERT_LT(q.u, w) << "trial " << trial;
        ASSERT_LT(q.v, h) << "trial " << trial;
        ASSERT_LT(q.offset, static_cast<std::uint32_t>(2 * w * h)) << "trial " << trial;
      }
    }
  }
  EXPECT_GT(in_view, 1000);  // the trials did look at the floor
}

TEST(ScanGeometry, BadInputIsAnError) {
  const CameraModel m = CameraModel::create(pinhole()).value();
  const PlacedCamera cam = PlacedCamera::create(m, pose(0.25, 30)).value();
  ScanGeometry g;
  ImageLayout l = layoutOf(m);
  l.width = 640;
  const Status size = computeScanGeometry(cam, {}, l, {}, g);
  ASSERT_FALSE(size.ok());
  EXPECT_NE(size.error().find("camera_info is for 320x240"), std::string::npos) << size.error();
  ScanOptions o;
  o.angle_increment_deg = 7;  // does not divide 360
  EXPECT_FALSE(computeScanGeometry(cam, o, layoutOf(m), {}, g).ok());
  o = {};
  o.max_range_m = 0;
  EXPECT_FALSE(computeScanGeometry(cam, o, layoutOf(m), {}, g).ok());
}

TEST(ScanRuns, LazyClassificationRunLengthEncodesEachRay) {
  const CameraModel m = CameraModel::create(pinhole()).value();
  const ScanGeometry g = geometryFor(m, pose(0.25, 30));
  // A YUYV frame: Y = 40 in the left half, 200 in the right; table maps Y bins to ids.
  std::vector<std::uint8_t> frame(320 * 240 * 2, 128);
  for (int v = 0; v < 240; ++v) {
    for (int u = 0; u < 320; ++u) frame[(v * 320 + u) * 2] = u < 160 ? 40 : 200;
  }
  ColorTable t(0);
  for (int ub = 0; ub < 64; ++ub) {
    for (int vb = 0; vb < 64; ++vb) t.setBox(200 >> 4, ub, vb, 1);
  }
  const ImageView view{frame.data(), 320, 240, 640, PixelFormat::kYuyv};
  ScanRuns runs;
  runs.reserve(g);
  ASSERT_TRUE(classifyScanLines(g, t, view, runs).ok());
  ScanRuns plain;
  ASSERT_TRUE(classifyScanLines(g, t, view, plain, false).ok());
  for (std::size_t k = 0; k < g.rays().size(); ++k) {
    const ScanRay& r = g.rays()[k];
    ASSERT_EQ(runs.numRuns(static_cast<int>(k)), plain.numRuns(static_cast<int>(k)));
    if (!r.in_view) {
      EXPECT_EQ(runs.numRuns(static_cast<int>(k)), 0u);
      continue;
    }
    std::uint32_t covered = 0;
    for (std::uint32_t j = 0; j < runs.numRuns(static_cast<int>(k)); ++j) {
      const vsonar::Run& run = runs.runs(static_cast<int>(k))[j];
      EXPECT_EQ(run.first, covered);
      covered += run.count;
      for (std::uint32_t i = run.first; i < run.first + run.count; ++i) {
        EXPECT_EQ(g.pixels(r)[i].u < 160 ? 0 : 1, run.class_id);
      }
      EXPECT_EQ(run.u0, g.pixels(r)[run.first].u);
      EXPECT_EQ(run.v1, g.pixels(r)[run.first + run.count - 1].v);
      if (j > 0) {
        EXPECT_NE(run.class_id, runs.runs(static_cast<int>(k))[j - 1].class_id);
      }
    }
    EXPECT_EQ(covered, r.num_pixels);
  }
  // The same runs from the fully classified image.
  std::vector<std::uint8_t> labels(320 * 240);
  ASSERT_TRUE(classifyImage(t, view, labels.data(), 320).ok());
  ScanRuns from_labels;
  ASSERT_TRUE(runLengthEncodeLabels(g, labels.data(), 320, from_labels).ok());
  for (std::size_t k = 0; k < g.rays().size(); ++k) {
    const int ki = static_cast<int>(k);
    ASSERT_EQ(from_labels.numRuns(ki), runs.numRuns(ki));
    for (std::uint32_t j = 0; j < runs.numRuns(ki); ++j) {
      EXPECT_EQ(from_labels.runs(ki)[j].class_id, runs.runs(ki)[j].class_id);
      EXPECT_EQ(from_labels.runs(ki)[j].count, runs.runs(ki)[j].count);
    }
  }
  EXPECT_FALSE(runLengthEncodeLabels(g, labels.data(), 100, from_labels).ok());  // stride < width
  // A frame whose stride differs from the geometry's layout is refused.
  const ImageView padded{frame.data(), 320, 200, 644, PixelFormat::kYuyv};
  EXPECT_FALSE(classifyScanLines(g, t, padded, runs).ok());
}

// scan.smooth_px: each scan pixel is classified from its mean across the line.
// A YUV 4:4:4 frame (any format would do) of two bands, Y 40 above row 120 and
// 200 below it, with sensor noise on every third column: pixels of Y 0 in the
// bright band (Y 100; the mean with its neighbours is 166). The table says 1
// for Y >= 144, else 0.
struct NoisyBands {
  std::vector<std::uint8_t> frame = std::vector<std::uint8_t>(320 * 240 * 3, 128);
  ColorTable table{0};
  NoisyBands() {
    for (int v = 0; v < 240; ++v) {
      for (int u = 0; u < 320; ++u) {
        const bool noise = v >= 120 && u % 3 == 2;
        frame[(v * 320 + u) * 3] = v < 120 ? 40 : (noise ? 100 : 200);
      }
    }
    for (int yb = 144 >> 4; yb < 16; ++yb) {
      for (int ub = 0; ub < 64; ++ub) {
        for (int vb = 0; vb < 64; ++vb) table.setBox(yb, ub, vb, 1);
      }
    }
  }
  ImageView view() const { return {frame.data(), 320, 240, 960, PixelFormat::kYuv444}; }
};

ScanGeometry geometry444(const CameraModel& m, int smooth_px,
                         PixelFormat format = PixelFormat::kYuv444) {
  ScanOptions o;
  o.smooth_px = smooth_px;
  ImageLayout l = layoutOf(m);
  l.format = format;
  l.stride_bytes = 3 * m.width();
  ScanGeometry g;
  EXPECT_TRUE(computeScanGeometry(PlacedCamera::create(m, pose(0.25, 30)).value(), o, l,
                                  BodyMask{}, g)
                  .ok());
  return g;
}

// kRgb (numpy's and PIL's frames, read in place) scans as its kYuv444
// conversion does, pixel by pixel through rgbToYuv: the same runs, with and
// without smoothing (which averages the converted neighbours).
TEST(ScanLines, RgbFramesScanAsTheirYuvConversion) {
  const CameraModel m = CameraModel::create(pinhole()).value();
  std::mt19937 rng(5);
  ColorTable table;
  for (int i = 0; i < ColorTable::kSize; ++i) table.data()[i] = static_cast<std::uint8_t>(rng() % 5);
  std::vector<std::uint8_t> rgb(320 * 240 * 3), yuv(rgb.size());
  for (std::size_t i = 0; i < rgb.size(); i += 3) {
    for (int c = 0; c < 3; ++c) rgb[i + c] = static_cast<std::uint8_t>(rng());
    const Yuv p = rgbToYuv(rgb[i], rgb[i + 1], rgb[i + 2]);
    yuv[i] = p.y, yuv[i + 1] = p.u, yuv[i + 2] = p.v;
  }
  const ImageView rgb_view{rgb.data(), 320, 240, 960, PixelFormat::kRgb};
  const ImageView yuv_view{yuv.data(), 320, 240, 960, PixelFormat::kYuv444};
  for (int smooth : {0, 1}) {
    const ScanGeometry g_rgb = geometry444(m, smooth, PixelFormat::kRgb);
    const ScanGeometry g_yuv = geometry444(m, smooth);
    ScanRuns a, b;
    ASSERT_TRUE(classifyScanLines(g_rgb, table, rgb_view, a).ok());
    ASSERT_TRUE(classifyScanLines(g_yuv, table, yuv_view, b).ok());
    int runs = 0;
    for (int k = 0; k < static_cast<int>(g_rgb.rays().size()); ++k) {
      ASSERT_EQ(a.numRuns(k), b.numRuns(k)) << "smooth " << smooth << ", ray " << k;
      for (std::uint32_t i = 0; i < a.numRuns(k); ++i, ++runs) {
        EXPECT_EQ(a.runs(k)[i].class_id, b.runs(k)[i].class_id);
        EXPECT_EQ(a.runs(k)[i].count, b.runs(k)[i].count);
      }
    }
    EXPECT_GT(runs, 100) << "random pixels of 5 classes: many runs";
  }
}

TEST(ScanSmoothing, NoiseAcrossTheLineIsAveragedAwayAndTheBoundaryStays) {
  const CameraModel m = CameraModel::create(pinhole()).value();
  const NoisyBands b;
  const ScanGeometry plain = geometry444(m, 0), smooth = geometry444(m, 1);
  ScanRuns runs0, runs1;
  ASSERT_TRUE(classifyScanLines(plain, b.table, b.view(), runs0).ok());
  ASSERT_TRUE(classifyScanLines(smooth, b.table, b.view(), runs1).ok());
  const PixelClasses pixels(smooth, b.table, b.view());
  int noisy_rays = 0, rays = 0;
  for (std::size_t k = 0; k < plain.rays().size(); ++k) {
    const int ki = static_cast<int>(k);
    const ScanRay& r = smooth.rays()[k];
    if (!r.in_view) continue;
    ++rays;
    // A steep line looks left and right.
    EXPECT_EQ(r.across_u, 1);
    EXPECT_EQ(r.across_v, 0);
    noisy_rays += runs0.numRuns(ki) > 2 ? 1 : 0;
    // Smoothed: the bright band near the robot, then the dark band, and the
    // boundary at the same pixel as the noise-free image's (row 120).
    bool crosses = false;
    for (std::uint32_t i = 0; i < r.num_pixels; ++i) crosses = crosses || smooth.pixels(r)[i].v < 120;
    ASSERT_EQ(runs1.numRuns(ki), crosses ? 2u : 1u) << "ray " << k;
    const vsonar::Run& bright = runs1.runs(ki)[0];
    EXPECT_EQ(bright.class_id, 1);
    EXPECT_GE(bright.v1, 120);
    if (crosses) {
      EXPECT_EQ(runs1.runs(ki)[1].class_id, 0);
      EXPECT_LT(smooth.pixels(r)[bright.first + bright.count].v, 120);
    }
    // Off the line, PixelClasses classifies alike.
    for (std::uint32_t i = 0; i < r.num_pixels; ++i) {
      const ScanPixel& p = smooth.pixels(r)[i];
      EXPECT_EQ(pixels.classOf(p.u, p.v, r.across_u, r.across_v), p.v >= 120 ? 1 : 0);
    }
  }
  EXPECT_GT(rays, 5);
  EXPECT_GT(noisy_rays, rays / 4) << "the noise must split runs without smoothing";
  ScanOptions bad;
  bad.smooth_px = 4;
  EXPECT_FALSE(bad.validate().ok());
  bad.smooth_px = -1;
  EXPECT_FALSE(bad.validate().ok());
}

// The smoothed scan (one loop per pixel format, with prefetches) classifies
// every scan pixel as PixelClasses does, which the rules use beside the line:
// the same class, luminance and colour-table box, in every format, for steep
// and flat lines (neighbours left and right, above and below) that reach the
// image's borders (clamped neighbours), at every smoothing width; and both
// as the mean of pixelAt's pixels, divided and rounded. Whether luminance and
// boxes are kept changes nothing else.
TEST(ScanSmoothing, EveryFormatScansAsPixelClassesClassifies) {
  const CameraModel m = CameraModel::create(pinhole()).value();
  std::mt19937 rng(17);
  ColorTable table;
  for (int i = 0; i < ColorTable::kSize; ++i)
    table.data()[i] = static_cast<std::uint8_t>(rng() % 4);
  std::vector<std::uint8_t> bytes(320 * 240 * 3);
  for (std::uint8_t& b : bytes) b = static_cast<std::uint8_t>(rng());
  const ImageView views[] = {{bytes.data(), 320, 240, 640, PixelFormat::kYuyv},
                             {bytes.data(), 320, 240, 640, PixelFormat::kUyvy},
                             {bytes.data(), 320, 240, 320, PixelFormat::kNv12},
                             {bytes.data(), 320, 240, 960, PixelFormat::kYuv444},
                             {bytes.data(), 320, 240, 960, PixelFormat::kRgb}};
  for (const ImageView& view : views) {
    for (int smooth = 1; smooth <= 3; ++smooth) {
      for (const double roll : {0.0, 80.0}) {
        ScanOptions o;
        o.smooth_px = smooth;
        ScanGeometry g;
        ASSERT_TRUE(computeScanGeometry(PlacedCamera::create(m, pose(0.25, 30, 0, roll)).value(), o,
                                        ImageLayout::of(view), BodyMask{}, g)
                        .ok());
        const PixelClasses pixels(g, table, view);
        // Off the scan lines too (the walks across read there): anywhere in
        // the image, the border included, in both directions across.
        // The first 32 lie on the border and beside it (u 0, 1, 318, 319 and
        // v 0, 1, 238, 239), the rest anywhere.
        constexpr int kEdgeU[] = {0, 1, 318, 319}, kEdgeV[] = {0, 1, 238, 239};
        for (int q = 0; q < 2000; ++q) {
          int u = static_cast<int>(rng() % 320), v = static_cast<int>(rng() % 240);
          if (q < 16) u = kEdgeU[q % 4];
          if (q >= 16 && q < 32) v = kEdgeV[q % 4];
          const bool steep = q % 2 == 0;
          int sy = 0, su = 0, sv = 0;
          for (int t = -smooth; t <= smooth; ++t) {
            const Yuv c = pixelAt(view, std::clamp(u + (steep ? t : 0), 0, 319),
                                  std::clamp(v + (steep ? 0 : t), 0, 239));
            sy += c.y, su += c.u, sv += c.v;
          }
          const int n = 2 * smooth + 1;
          const auto mean = [n](int x) { return static_cast<std::uint8_t>((x + n / 2) / n); };
          std::uint8_t luma = 0;
          std::uint16_t box = 0;
          const std::uint16_t want = ColorTable::index(mean(sy), mean(su), mean(sv));
          ASSERT_EQ(pixels.classOf(u, v, steep ? 1 : 0, steep ? 0 : 1, luma, box),
                    table.data()[want])
              << "format " << static_cast<int>(view.format) << " at " << u << ", " << v;
          ASSERT_EQ(box, want);
          ASSERT_EQ(luma, mean(sy));
        }
        for (const bool prefetch : {true, false}) {
          ScanRuns runs;
          ASSERT_TRUE(classifyScanLines(g, table, view, runs, prefetch, true, true).ok());
          int checked = 0, borders = 0, even_odd[2] = {0, 0};
          for (std::size_t k = 0; k < g.rays().size(); ++k) {
            const ScanRay& r = g.rays()[k];
            if (!r.in_view) continue;
            const vsonar::Run* run = runs.runs(static_cast<int>(k));
            for (std::uint32_t i = 0; i < r.num_pixels; ++i, ++checked) {
              while (run->first + run->count <= i) ++run;
              const ScanPixel& p = g.pixels(r)[i];
              // The mean by pixelAt, clamped to the image, divided and rounded.
              int sy = 0, su = 0, sv = 0;
              for (int t = -smooth; t <= smooth; ++t) {
                const Yuv q = pixelAt(view, std::clamp(p.u + t * r.across_u, 0, 319),
                                      std::clamp(p.v + t * r.across_v, 0, 239));
                sy += q.y, su += q.u, sv += q.v;
              }
              const int n = 2 * smooth + 1;
              const auto mean = [n](int x) { return static_cast<std::uint8_t>((x + n / 2) / n); };
              const std::uint16_t box = ColorTable::index(mean(sy), mean(su), mean(sv));
              ASSERT_EQ(run->class_id, table.data()[box])
                  << "format " << static_cast<int>(view.format) << ", smooth " << smooth
                  << ", roll " << roll;
              ASSERT_EQ(runs.luma(r)[i], mean(sy));
              ASSERT_EQ(runs.boxes(r)[i], box);
              std::uint8_t luma = 0;
              std::uint16_t pixel_box = 0;
              ASSERT_EQ(pixels.classOf(p.u, p.v, r.across_u, r.across_v, luma, pixel_box),
                        table.data()[box]);
              ASSERT_EQ(luma, mean(sy));
              ASSERT_EQ(pixel_box, box);
              // A neighbour across the line is clamped: the general mean's case.
              const bool clamped = r.across_u != 0 ? p.u < smooth || p.u >= 320 - smooth
                                                   : p.v < smooth || p.v >= 240 - smooth;
              borders += clamped;
              even_odd[p.u & 1] += !clamped;
            }
          }
          EXPECT_GT(checked, 1000);
          EXPECT_GT(borders, 0) << "no neighbour clamped at the border: not tested, roll " << roll;
          EXPECT_GT(even_odd[0], 0);
          EXPECT_GT(even_odd[1], 0);
          // Keeping the luminance, the boxes, one or neither (a loop of its own
          // each) gives the same runs, and what was kept is what was computed.
          for (const auto& [keep_luma, keep_boxes] :
               {std::pair{true, false}, std::pair{false, true}, std::pair{false, false}}) {
            ScanRuns other;
            ASSERT_TRUE(
                classifyScanLines(g, table, view, other, prefetch, keep_luma, keep_boxes).ok());
            for (std::size_t k = 0; k < g.rays().size(); ++k) {
              const ScanRay& r = g.rays()[k];
              if (!r.in_view) continue;
              const int ki = static_cast<int>(k);
              ASSERT_EQ(other.numRuns(ki), runs.numRuns(ki));
              for (std::uint32_t j = 0; j < runs.numRuns(ki); ++j) {
                const vsonar::Run &a = other.runs(ki)[j], &b = runs.runs(ki)[j];
                ASSERT_TRUE(a.class_id == b.class_id && a.first == b.first && a.count == b.count &&
                            a.u0 == b.u0 && a.v0 == b.v0 && a.u1 == b.u1 && a.v1 == b.v1)
                    << "ray " << k << ", run " << j;
              }
              ASSERT_EQ(other.luma(r) != nullptr, keep_luma);
              ASSERT_EQ(other.boxes(r) != nullptr, keep_boxes);
              for (std::uint32_t i = 0; i < r.num_pixels; ++i) {
                if (keep_luma) {
                  ASSERT_EQ(other.luma(r)[i], runs.luma(r)[i]);
                }
                if (keep_boxes) {
                  ASSERT_EQ(other.boxes(r)[i], runs.boxes(r)[i]);
                }
              }
            }
          }
        }
      }
    }
  }
}

TEST(ScanSmoothing, AFlatScanLineLooksAboveAndBelow) {
  // Rolled 80 degrees, the ground rays' images run nearly along the rows.
  const CameraModel m = CameraModel::create(pinhole()).value();
  ScanOptions o;
  o.smooth_px = 1;
  const ScanGeometry g = geometryFor(m, pose(0.25, 30, 0, 80), o);
  int flat = 0;
  for (const ScanRay& r : g.rays()) {
    if (!r.in_view || r.num_pixels < 10) continue;
    const ScanPixel& a = g.pixels(r)[0];
    const ScanPixel& b = g.pixels(r)[r.num_pixels - 1];
    const bool steep = std::abs(b.v - a.v) >= std::abs(b.u - a.u);
    EXPECT_EQ(r.across_u, steep ? 1 : 0);
    EXPECT_EQ(r.across_v, steep ? 0 : 1);
    flat += steep ? 0 : 1;
  }
  EXPECT_GT(flat, 0);
}

}  // namespace
}  // namespace vsonar
