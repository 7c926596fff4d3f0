#include "vsonar/camera.hpp"

#include <gtest/gtest.h>

#include "vsonar/image.hpp"

#include <cmath>

#include "vsonar/angles.hpp"

namespace vsonar {
namespace {

CameraIntrinsics pinhole(int w = 320, int h = 240, double hfov_deg = 60.0) {
  return pinholeIntrinsics(w, h, hfov_deg);
}

CameraIntrinsics plumbBob() {
  CameraIntrinsics k = pinhole(640, 480, 70.0);
  k.distortion = DistortionModel::kPlumbBob;
  k.coefficients = {-0.28, 0.07, 0.001, -0.0005, 0.0};
  return k;
}

CameraIntrinsics fisheye() {
  CameraIntrinsics k;
  k.width = 800;
  k.height = 608;
  k.fx = k.fy = 220.0;  // ~190 degree diagonal
  k.cx = 399.5;
  k.cy = 303.5;
  k.distortion = DistortionModel::kEquidistant;
  k.coefficients = {0.02, -0.005, 0.0008, -0.0001};
  return k;
}

Eigen::Isometry3d pose(double height, double pitch_deg, double yaw_deg = 0, double roll_deg = 0) {
  return poseFromXyzRpy({0.0, 0.0, height}, {roll_deg * kDeg, pitch_deg * kDeg, yaw_deg * kDeg})
      .value();
}

TEST(CameraPose, PitchDownLooksAtTheFloorInFront) {
  const Eigen::Isometry3d t = robotTOptical(pose(0.3, 30));
  const Eigen::Vector3d forward = t.linear() * Eigen::Vector3d::UnitZ();  // optical axis
  EXPECT_NEAR(forward.x(), std::cos(30 * kDeg), 1e-12);
  EXPECT_NEAR(forward.z(), -std::sin(30 * kDeg), 1e-12);
  const Eigen::Vector3d right = t.linear() * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(right.y(), -1.0, 1e-12);  // optical x is the robot's right
  // Yaw turns the view left.
  const Eigen::Vector3d left = robotTOptical(pose(0.3, 0, 90)).linear() * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(left.y(), 1.0, 1e-12);
  EXPECT_FALSE(poseFromXyzRpy({0, 0, NAN}, {0, 0, 0}).ok());
}

TEST(CameraPose, XyzRpyRoundTrips) {
  // Every octant of angles within the pitch range, and the translation.
  for (double roll : {-170.0, -30.0, 0.0, 45.0, 179.0}) {
    for (double pitch : {-80.0, -10.0, 0.0, 35.0, 89.0}) {
      for (double yaw : {-135.0, 0.0, 60.0, 180.0}) {
        const Eigen::Isometry3d p =
            poseFromXyzRpy({0.1, -0.2, 0.3}, {roll * kDeg, pitch * kDeg, yaw * kDeg}).value();
        std::array<double, 3> xyz{}, rpy{};
        xyzRpyOfPose(p, xyz, rpy);
        const Eigen::Isometry3d q = poseFromXyzRpy(xyz, rpy).value();
        EXPECT_TRUE(q.isApprox(p, 1e-12)) << roll << " " << pitch << " " << yaw;
        EXPECT_NEAR(rpy[1], pitch * kDeg, 1e-12);
        EXPECT_DOUBLE_EQ(xyz[2], 0.3);
      }
    }
  }
}

TEST(CameraModel, RejectsBadIntrinsics) {
  CameraIntrinsics k = pinhole();
  k.coefficients = {0.1};
  EXPECT_FALSE(CameraModel::create(k).ok());  // non-zero D with model none
  k = plumbBob();
  k.coefficients.pop_back();
  const Result<CameraModel> four = CameraModel::create(k);
  ASSERT_FALSE(four.ok());
  EXPECT_NE(four.error().find("5 distortion coefficients"), std::string::npos) << four.error();
  k = fisheye();
  k.coefficients.push_back(0);
  EXPECT_FALSE(CameraModel::create(k).ok());
  k = pinhole();
  k.fx = 0;
  EXPECT_FALSE(CameraModel::create(k).ok());
  k = pinhole();
  k.width = 0;
  EXPECT_FALSE(CameraModel::create(k).ok());
}

// Issue 15: a camera matrix at absurd values is refused at load (a skew of
// -1e308 once made the scan read past the image), and so is an image size
// that would allocate without bound.
TEST(CameraModel, RejectsAbsurdMatricesAndSizes) {
  auto error = [](const CameraIntrinsics& k) {
    const Result<CameraModel> m = CameraModel::create(k);
    return m.ok() ? std::string() : m.error();
  };
  CameraIntrinsics k = pinhole();
  EXPECT_EQ(error(k), "");
  k.skew = -1e308;
  EXPECT_NE(error(k).find("out of range"), std::string::npos) << error(k);
  k.skew = k.fx;  // the largest skew taken
  EXPECT_EQ(error(k), "");
  k = pinhole();
  k.fx = k.fy = 1001.0 * k.width;
  EXPECT_NE(error(k).find("out of range"), std::string::npos);
  k = pinhole();
  k.cx = 2.5 * k.width;
  EXPECT_NE(error(k).find("out of range"), std::string::npos);
  k = pinhole();
  k.cy = -1.5 * k.height;
  EXPECT_NE(error(k).find("out of range"), std::string::npos);
  k = pinholeIntrinsics(kMaxImageSide, 64, 60.0);
  EXPECT_EQ(error(k), "");
  k = pinholeIntrinsics(kMaxImageSide + 2, 64, 60.0);
  EXPECT_NE(error(k).find("over the limit"), std::string::npos) << error(k);
  k = pinholeIntrinsics(8000, 8000, 60.0);  // each side fits, the pixels do not
  EXPECT_NE(error(k).find("over the limit"), std::string::npos) << error(k);
}

// pixel → ray → pixel over a grid covering the whole image, for every model.
TEST(CameraModel, PixelToRayAndBackAreExactInverses) {
  for (const CameraIntrinsics& k : {pinhole(), plumbBob(), fisheye()}) {
    const CameraModel m = CameraModel::create(k).value();
    int checked = 0;
    for (double v = -0.5; v <= k.height - 0.5; v += k.height / 23.0) {
      for (double u = -0.5; u <= k.width - 0.5; u += k.width / 31.0) {
        const std::optional<Eigen::Vector3d> ray = m.pixelToRay({u, v});
        if (!ray) continue;
        const std::optional<Eigen::Vector2d> back = m.rayToPixel(*ray);
        ASSERT_TRUE(back.has_value()) << u << "," << v;
        EXPECT_NEAR(back->x(), u, 1e-6);
        EXPECT_NEAR(back->y(), v, 1e-6);
        ++checked;
      }
    }
    EXPECT_GT(checked, 0.9 * 24 * 32) << "most of the image is invertible";
  }
}

// ROS drivers send plumb_bob with five zeros for a camera without distortion:
// the same camera as distortion_model none, ray for ray, to the last bit (the
// ROS node and vsonar run must see one camera, not two that differ by 1e-5).
TEST(CameraModel, PlumbBobWithZeroCoefficientsIsExactlyThePinhole) {
  CameraIntrinsics zero = pinhole(176, 144, 55.0);
  zero.distortion = DistortionModel::kPlumbBob;
  zero.coefficients.assign(5, 0.0);
  const CameraModel a = CameraModel::create(pinhole(176, 144, 55.0)).value();
  const CameraModel b = CameraModel::create(zero).value();
  for (double v = -0.5; v <= 143.5; v += 7.25) {
    for (double u = -0.5; u <= 175.5; u += 5.5) {
      const std::optional<Eigen::Vector3d> ra = a.pixelToRay({u, v}), rb = b.pixelToRay({u, v});
      ASSERT_EQ(ra.has_value(), rb.has_value());
      if (ra) {
        EXPECT_EQ(*ra, *rb) << u << "," << v;
      }
    }
  }
  // A camera with distortion stays one.
  const CameraModel c = CameraModel::create(plumbBob()).value();
  const CameraModel d = CameraModel::create(pinhole(640, 480, 70.0)).value();
  EXPECT_GT((*c.pixelToRay({10, 10}) - *d.pixelToRay({10, 10})).norm(), 1e-3);
}

TEST(CameraModel, FisheyeSeesBeyondNinetyDegrees) {
  const CameraModel m = CameraModel::create(fisheye()).value();
  EXPECT_GT(m.maxRayAngle(), 95 * kDeg);
  const Eigen::Vector3d side(std::sin(95 * kDeg), 0.0,
                             std::cos(95 * kDeg));  // behind the image plane
  const std::optional<Eigen::Vector2d> p = m.rayToPixel(side);
  ASSERT_TRUE(p.has_value());
  const std::optional<Eigen::Vector3d> back = m.pixelToRay(*p);
  ASSERT_TRUE(back.has_value());
  EXPECT_NEAR(back->normalized().dot(side), 1.0, 1e-10);
  // A pinhole camera never maps a ray behind it.
  const CameraModel pin = CameraModel::create(pinhole()).value();
  EXPECT_FALSE(pin.rayToPixel(side).has_value());
  EXPECT_FALSE(pin.rayToPixel({0, 0, -1}).has_value());
}

// pixel → ground → pixel and ground → pixel → ground, on grids, under tilt, pan
// and roll, for every model.
TEST(PlacedCamera, PixelToGroundAndBackAreExactInverses) {
  for (const CameraIntrinsics& k : {pinhole(), plumbBob(), fisheye()}) {
    const CameraModel m = CameraModel::create(k).value();
    const PlacedCamera cam = PlacedCamera::create(m, pose(0.25, 25, 20, 3)).value();
    int pixels = 0, points = 0;
    for (double v = 0; v < k.height; v += k.height / 17.0) {
      for (double u = 0; u < k.width; u += k.width / 19.0) {
        const std::optional<Eigen::Vector3d> g = cam.pixelToGround({u, v});
        if (!g) continue;
        EXPECT_NEAR(g->z(), 0.0, 1e-12);
        const std::optional<Eigen::Vector2d> p = cam.pointToPixel(*g);
        ASSERT_TRUE(p.has_value());
        EXPECT_NEAR(p->x(), u, 1e-6) << "v " << v;
        EXPECT_NEAR(p->y(), v, 1e-6);
        ++pixels;
      }
    }
    for (double x = -2.0; x <= 3.0; x += 0.25) {
      for (double y = -2.0; y <= 2.0; y += 0.25) {
        const Eigen::Vector3d g(x, y, 0.0);
        const std::optional<Eigen::Vector2d> p = cam.pointToPixel(g);
        if (!p || p->x() < 0 || p->y() < 0 || p->x() > k.width - 1 || p->y() > k.height - 1) {
          continue;
        }
        const std::optional<Eigen::Vector3d> back = cam.pixelToGround(*p);
        ASSERT_TRUE(back.has_value()) << x << "," << y;
        EXPECT_NEAR((*back - g).norm(), 0.0, 1e-6 * (1 + g.norm()));
        ++points;
      }
    }
    EXPECT_GT(pixels, 50);
    EXPECT_GT(points, 10);
  }
}

TEST(PlacedCamera, BadPosesAndTheSky) {
  const CameraModel m = CameraModel::create(pinhole()).value();
  EXPECT_FALSE(PlacedCamera::create(m, pose(-0.1, 20)).ok());  // below the floor
  EXPECT_FALSE(PlacedCamera::create(m, pose(0.0, 20)).ok());
  Eigen::Isometry3d nan = pose(0.3, 20);
  nan(0, 0) = NAN;
  EXPECT_FALSE(PlacedCamera::create(m, nan).ok());
  // Looking 40 degrees up with a 45 degree vertical view: no pixel sees floor.
  const PlacedCamera sky = PlacedCamera::create(m, pose(0.3, -40)).value();
  for (int v = 0; v < 240; v += 10) {
    for (int u = 0; u < 320; u += 10) EXPECT_FALSE(sky.pixelToGround({u, v}).has_value());
  }
}

TEST(CameraModel, ScaledIntrinsicsKeepTheViewAtAnotherSize) {
  const CameraIntrinsics small = pinholeIntrinsics(176, 144, 55.0);
  const CameraIntrinsics big = scaledIntrinsics(small, 640, 480);
  EXPECT_EQ(big.width, 640);
  EXPECT_EQ(big.height, 480);
  // The image edges see the same directions: the horizontal field of view is kept.
  const CameraModel a = CameraModel::create(small).value(), b = CameraModel::create(big).value();
  const Eigen::Vector3d ra = a.pixelToRay({-0.5, 71.5}).value().normalized();
  const Eigen::Vector3d rb = b.pixelToRay({-0.5, 239.5}).value().normalized();
  EXPECT_NEAR((ra - rb).norm(), 0.0, 1e-9);
  EXPECT_NEAR(big.fx, big.fy, 1e-9);           // square pixels
  EXPECT_NEAR(big.cx, 0.5 * (640 - 1), 1e-9);  // the centre stays the centre
  EXPECT_NEAR(big.cy, 0.5 * (480 - 1), 1e-9);
  const CameraIntrinsics same = scaledIntrinsics(small, 176, 144);
  EXPECT_DOUBLE_EQ(same.fx, small.fx);
  EXPECT_DOUBLE_EQ(same.cy, small.cy);
}

}  // namespace
}  // namespace vsonar
