// Camera model (SPEC §2.3): intrinsics as ROS camera_info gives them, the pose
// robot_T_camera (URDF xyz + fixed-axis rpy of the camera body frame), and the
// two maps the pipeline needs: pixel → ground point and ground point → pixel.
//
// Pixel coordinates follow ROS/OpenCV: (u, v) = (column, row), the centre of
// pixel (i, j) is at (i, j), the image spans [-0.5, W - 0.5] × [-0.5, H - 0.5].
//
// Distortion models (K = [fx s cx; 0 fy cy; 0 0 1]):
//   none         u = K · (x/z, y/z, 1)
//   plumb_bob    OpenCV radial-tangential, D = (k1, k2, p1, p2, k3)
//   equidistant  OpenCV fisheye, D = (k1, k2, k3, k4): θd = θ (1 + k1θ² + k2θ⁴ + k3θ⁶ + k4θ⁸),
//                rays up to and beyond 90° off the axis
// Each model is used only where its distortion function is one-to-one (up to the
// first turning point of the radial function), so pixelToRay and rayToPixel are
// exact inverses wherever both are defined.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "vsonar/result.hpp"

namespace vsonar {

enum class DistortionModel { kNone, kPlumbBob, kEquidistant };

struct CameraIntrinsics {
  int width = 0;
  int height = 0;
  double fx = 0.0;
  double fy = 0.0;
  double cx = 0.0;
  double cy = 0.0;
  double skew = 0.0;
  DistortionModel distortion = DistortionModel::kNone;
  std::vector<double> coefficients;  // 0 (none), 5 (plumb_bob) or 4 (equidistant)
};

// An ideal pinhole camera of `width` x `height` pixels with `hfov_deg` degrees of
// horizontal field of view, square pixels and the principal point in the centre.
CameraIntrinsics pinholeIntrinsics(int width, int height, double hfov_deg);

// The same camera at another image size (a camera's other resolution): the same
// horizontal field of view and distortion, pixels as square as they were, the
// principal point where it was relative to the image (pixel centres at integers).
CameraIntrinsics scaledIntrinsics(const CameraIntrinsics& intrinsics, int width, int height);

class CameraModel {
 public:
  // Checks sizes, focal lengths and the coefficient count of the model.
  static Result<CameraModel> create(const CameraIntrinsics& intrinsics);

  const CameraIntrinsics& intrinsics() const { return k_; }
  int width() const { return k_.width; }
  int height() const { return k_.height; }

  // Direction (optical frame: z forward, x right, y down; not normalised to
  // unit length for pinhole models) of the ray through pixel `uv`, or nullopt
  // where the distortion model is not invertible.
  std::optional<Eigen::Vector3d> pixelToRay(const Eigen::Vector2d& uv) const;
  // Pixel of a direction in the optical frame, or nullopt when the direction
  // is behind the camera or outside the model's valid field of view. The
  // pixel may lie outside the image.
  std::optional<Eigen::Vector2d> rayToPixel(const Eigen::Vector3d& dir) const;

  // Largest angle (rad) between the optical axis and a ray the model maps.
  double maxRayAngle() const { return max_angle_; }

  bool isPinhole() const { return k_.distortion == DistortionModel::kNone; }

 private:
  explicit CameraModel(const CameraIntrinsics& k) : k_(k) {}
  Eigen::Vector2d distortNormalised(const Eigen::Vector2d& xy) const;  // plumb_bob

  CameraIntrinsics k_;
  double max_angle_ = 0.0;    // rad from the optical axis
  double max_tan2_ = 0.0;     // pinhole models: tan² of max_angle_
  double max_radius_ = 0.0;   // plumb_bob: undistorted normalised radius limit
  double max_theta_d_ = 0.0;  // equidistant: distorted angle limit
};

// robot_T_camera from URDF xyz (m) and fixed-axis roll, pitch, yaw (rad):
// R = Rz(yaw) Ry(pitch) Rx(roll). Fails on non-finite values.
Result<Eigen::Isometry3d> poseFromXyzRpy(const std::array<double, 3>& xyz,
                                         const std::array<double, 3>& rpy);

// The xyz and rpy of a pose (the inverse of poseFromXyzRpy; pitch in [-π/2, π/2]).
void xyzRpyOfPose(const Eigen::Isometry3d& pose, std::array<double, 3>& xyz,
                  std::array<double, 3>& rpy);

// robot_T_optical = robot_T_camera · camera_T_optical (z forward, x right, y down).
Eigen::Isometry3d robotTOptical(const Eigen::Isometry3d& robot_T_camera);

// A camera placed for projection: model + robot_T_optical, with the checks
// the pipeline relies on (finite pose, camera above the floor).
class PlacedCamera {
 public:
  PlacedCamera() = default;  // placed nowhere: every query returns nullopt
  // Keeps a pointer to `model`, which must outlive the PlacedCamera.
  static Result<PlacedCamera> create(const CameraModel& model,
                                     const Eigen::Isometry3d& robot_T_camera);

  const CameraModel& model() const { return *model_; }
  bool placed() const { return model_ != nullptr; }
  const Eigen::Isometry3d& robotTOptical() const { return robot_T_optical_; }
  const Eigen::Isometry3d& opticalTRobot() const { return optical_T_robot_; }
  Eigen::Vector3d position() const { return robot_T_optical_.translation(); }

  // The floor point (z = 0, robot frame) seen at pixel `uv`, or nullopt at or
  // above the horizon.
  std::optional<Eigen::Vector3d> pixelToGround(const Eigen::Vector2d& uv) const;
  // The floor point reached from the camera along robot-frame direction `d`
  // (any length), or nullopt at or above the horizon: pixelToGround's second half.
  std::optional<Eigen::Vector3d> groundAlong(const Eigen::Vector3d& d) const;
  // The pixel where the robot-frame point `p` appears, or nullopt when it is
  // behind the camera or outside the model's field of view.
  std::optional<Eigen::Vector2d> pointToPixel(const Eigen::Vector3d& p) const;

 private:
  PlacedCamera(const CameraModel& model, const Eigen::Isometry3d& robot_T_optical)
      : model_(&model),
        robot_T_optical_(robot_T_optical),
        optical_T_robot_(robot_T_optical.inverse()) {}
  const CameraModel* model_ = nullptr;
  Eigen::Isometry3d robot_T_optical_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d optical_T_robot_ = Eigen::Isometry3d::Identity();
};

}  // namespace vsonar
