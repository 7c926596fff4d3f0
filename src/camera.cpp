#include "vsonar/camera.hpp"

#include <algorithm>
#include <cmath>

#include "vsonar/angles.hpp"
#include "vsonar/image.hpp"

namespace vsonar {
namespace {

// r · (1 + k1 r² + k2 r⁴ + k3 r⁶): plumb_bob's radial map of the undistorted radius.
double radialPlumbBob(const std::vector<double>& d, double r) {
  const double r2 = r * r;
  return r * (1.0 + r2 * (d[0] + r2 * (d[1] + r2 * d[4])));
}

// θ (1 + k1 θ² + k2 θ⁴ + k3 θ⁶ + k4 θ⁸): equidistant's distorted angle.
double thetaDistorted(const std::vector<double>& d, double t) {
  const double t2 = t * t;
  return t * (1.0 + t2 * (d[0] + t2 * (d[1] + t2 * (d[2] + t2 * d[3]))));
}

// The first turning point of an increasing f on (0, limit], or limit. Scanned
// finely, then refined by bisection on the sign of the slope.
template <class F>
double monotonicLimit(F f, double limit) {
  constexpr int kSteps = 4000;
  const double h = limit / kSteps;
  double prev = f(0.0);
  for (int i = 1; i <= kSteps; ++i) {
    const double x = i * h;
    const double y = f(x);
    if (!(y > prev)) {
      double lo = x - h, hi = x;
      for (int k = 0; k < 60; ++k) {
        const double mid = 0.5 * (lo + hi);
        (f(mid + 1e-9 * limit) > f(mid) ? lo : hi) = mid;
      }
      return 0.98 * lo;  // stay clear of the fold
    }
    prev = y;
  }
  return limit;
}

}  // namespace

CameraIntrinsics pinholeIntrinsics(int width, int height, double hfov_deg) {
  CameraIntrinsics k;
  k.width = width;
  k.height = height;
  k.fx = k.fy = 0.5 * width / std::tan(degToRad(0.5 * hfov_deg));
  k.cx = 0.5 * (width - 1);
  k.cy = 0.5 * (height - 1);
  return k;
}

CameraIntrinsics scaledIntrinsics(const CameraIntrinsics& k, int width, int height) {
  CameraIntrinsics out = k;
  const double sx = static_cast<double>(width) / k.width;
  const double sy = static_cast<double>(height) / k.height;
  out.width = width;
  out.height = height;
  out.fx = k.fx * sx;
  out.fy = k.fy * sx;  // square pixels stay square: the vertical view follows the aspect
  out.skew = k.skew * sx;
  out.cx = (k.cx + 0.5) * sx - 0.5;
  out.cy = (k.cy + 0.5) * sy - 0.5;
  return out;
}

namespace {
// fx, fy at most this many times the image's longer side (a view of 0.06
// degrees): every lens fits, and no product of the matrix overflows.
constexpr double kMaxFocalSides = 1000.0;
}  // namespace

Result<CameraModel> CameraModel::create(const CameraIntrinsics& k) {
  if (std::string problem = imageSizeProblem(k.width, k.height); !problem.empty()) {
    return Error{"camera: " + problem};
  }
  if (!(k.fx > 0.0) || !(k.fy > 0.0) || !std::isfinite(k.fx) || !std::isfinite(k.fy) ||
      !std::isfinite(k.cx) || !std::isfinite(k.cy) || !std::isfinite(k.skew)) {
    return Error{"camera: camera_matrix needs finite values and fx, fy > 0"};
  }
  // A camera's bounds, wide enough for any lens (a view of 0.001 degrees to a
  // fisheye's), so that no product of them overflows in the projections.
  const double side = std::max(k.width, k.height);
  if (k.fx > kMaxFocalSides * side || k.fy > kMaxFocalSides * side ||
      std::abs(k.skew) > std::max(k.fx, k.fy) || k.cx < -k.width || k.cx > 2.0 * k.width ||
      k.cy < -k.height || k.cy > 2.0 * k.height) {
    return Error{"camera: camera_matrix out of range: need fx, fy <= " +
                 std::to_string(static_cast<int>(kMaxFocalSides)) +
                 " x the image's longer side, |skew| <= max(fx, fy) and the principal point "
                 "within one image size of the image"};
  }
  for (double c : k.coefficients) {
    if (!std::isfinite(c)) return Error{"camera: distortion coefficients must be finite"};
  }
  // plumb_bob with all five coefficients 0 (what ROS drivers publish for a
  // camera without distortion) is the pinhole camera: taken as such, exactly,
  // rather than through the numerical inverse of a distortion that is not there.
  CameraIntrinsics pinhole = k;
  if (k.distortion == DistortionModel::kPlumbBob && k.coefficients.size() == 5 &&
      std::all_of(k.coefficients.begin(), k.coefficients.end(), [](double c) { return c == 0.0; }))
    pinhole.distortion = DistortionModel::kNone;
  CameraModel m(pinhole);
  switch (pinhole.distortion) {
    case DistortionModel::kNone:
      for (double c : k.coefficients) {
        if (c != 0.0) {
          return Error{"camera: distortion_model none with non-zero distortion coefficients"};
        }
      }
      m.max_angle_ = 0.5 * kPi * 0.999;
      break;
    case DistortionModel::kPlumbBob: {
      if (k.coefficients.size() != 5) {
        return Error{"camera: plumb_bob needs 5 distortion coefficients (k1 k2 p1 p2 k3), got " +
                     std::to_string(k.coefficients.size())};
      }
      m.max_radius_ =
          monotonicLimit([&](double r) { return radialPlumbBob(k.coefficients, r); }, 20.0);
      m.max_angle_ = std::atan(m.max_radius_);
      break;
    }
    case DistortionModel::kEquidistant: {
      if (k.coefficients.size() != 4) {
        return Error{"camera: equidistant needs 4 distortion coefficients (k1 k2 k3 k4), got " +
                     std::to_string(k.coefficients.size())};
      }
      m.max_angle_ =
          monotonicLimit([&](double t) { return thetaDistorted(k.coefficients, t); }, kPi * 0.999);
      m.max_theta_d_ = thetaDistorted(k.coefficients, m.max_angle_);
      break;
    }
  }
  const double t = std::tan(std::min(m.max_angle_, 0.5 * kPi * 0.999));
  m.max_tan2_ = t * t;
  return m;
}

Eigen::Vector2d CameraModel::distortNormalised(const Eigen::Vector2d& p) const {
  const std::vector<double>& d = k_.coefficients;
  const double x = p.x(), y = p.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (d[0] + r2 * (d[1] + r2 * d[4]));
  return {x * radial + 2.0 * d[2] * x * y + d[3] * (r2 + 2.0 * x * x),
          y * radial + d[2] * (r2 + 2.0 * y * y) + 2.0 * d[3] * x * y};
}

std::optional<Eigen::Vector2d> CameraModel::rayToPixel(const Eigen::Vector3d& dir) const {
  Eigen::Vector2d xd = Eigen::Vector2d::Zero();
  switch (k_.distortion) {
    case DistortionModel::kNone:
    case DistortionModel::kPlumbBob: {
      if (!(dir.z() > 1e-12 * dir.norm())) return std::nullopt;
      const Eigen::Vector2d xy(dir.x() / dir.z(), dir.y() / dir.z());
      if (k_.distortion == DistortionModel::kNone) {
        if (xy.squaredNorm() > max_tan2_) return std::nullopt;
        xd = xy;
      } else {
        if (xy.norm() > max_radius_) return std::nullopt;
        xd = distortNormalised(xy);
      }
      break;
    }
    case DistortionModel::kEquidistant: {
      const double r = std::hypot(dir.x(), dir.y());
      const double theta = std::atan2(r, dir.z());
      if (theta > max_angle_) return std::nullopt;
      if (r == 0.0) {
        xd = {0.0, 0.0};
      } else {
        const double s = thetaDistorted(k_.coefficients, theta) / r;
        xd = {dir.x() * s, dir.y() * s};
      }
      break;
    }
  }
  return Eigen::Vector2d(k_.fx * xd.x() + k_.skew * xd.y() + k_.cx, k_.fy * xd.y() + k_.cy);
}

std::optional<Eigen::Vector3d> CameraModel::pixelToRay(const Eigen::Vector2d& uv) const {
  const double yd = (uv.y() - k_.cy) / k_.fy;
  const double xd = (uv.x() - k_.cx - k_.skew * yd) / k_.fx;
  switch (k_.distortion) {
    case DistortionModel::kNone:
      if (xd * xd + yd * yd > max_tan2_) return std::nullopt;
      return Eigen::Vector3d(xd, yd, 1.0);
    case DistortionModel::kPlumbBob: {
      // Newton on distort(p) = (xd, yd), from p = (xd, yd).
      const Eigen::Vector2d target(xd, yd);
      Eigen::Vector2d p = target;
      const std::vector<double>& d = k_.coefficients;
      for (int it = 0; it < 50; ++it) {
        const Eigen::Vector2d f = distortNormalised(p) - target;
        if (f.norm() < 1e-14) break;
        const double x = p.x(), y = p.y(), r2 = x * x + y * y;
        const double radial = 1.0 + r2 * (d[0] + r2 * (d[1] + r2 * d[4]));
        const double dradial = 2.0 * (d[0] + r2 * (2.0 * d[1] + 3.0 * r2 * d[4]));  // per r2
        Eigen::Matrix2d j;
        j(0, 0) = radial + x * dradial * x + 2.0 * d[2] * y + 6.0 * d[3] * x;
        j(0, 1) = x * dradial * y + 2.0 * d[2] * x + 2.0 * d[3] * y;
        j(1, 0) = y * dradial * x + 2.0 * d[2] * x + 2.0 * d[3] * y;
        j(1, 1) = radial + y * dradial * y + 6.0 * d[2] * y + 2.0 * d[3] * x;
        p -= j.inverse() * f;
        if (!p.allFinite()) return std::nullopt;
      }
      if (p.norm() > max_radius_ || (distortNormalised(p) - target).norm() > 1e-9) {
        return std::nullopt;
      }
      return Eigen::Vector3d(p.x(), p.y(), 1.0);
    }
    case DistortionModel::kEquidistant: {
      const double theta_d = std::hypot(xd, yd);
      if (theta_d > max_theta_d_) return std::nullopt;
      if (theta_d == 0.0) return Eigen::Vector3d(0.0, 0.0, 1.0);
      double t = theta_d;  // Newton on thetaDistorted(t) = theta_d
      const std::vector<double>& d = k_.coefficients;
      for (int it = 0; it < 50; ++it) {
        const double t2 = t * t;
        const double f = thetaDistorted(d, t) - theta_d;
        const double df =
            1.0 + t2 * (3.0 * d[0] + t2 * (5.0 * d[1] + t2 * (7.0 * d[2] + t2 * 9.0 * d[3])));
        const double step = f / df;
        t -= step;
        if (std::abs(step) < 1e-15) break;
      }
      if (!(t >= 0.0) || t > max_angle_) return std::nullopt;
      const double s = std::sin(t) / theta_d;
      return Eigen::Vector3d(xd * s, yd * s, std::cos(t));
    }
  }
  return std::nullopt;
}

Result<Eigen::Isometry3d> poseFromXyzRpy(const std::array<double, 3>& xyz,
                                         const std::array<double, 3>& rpy) {
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(xyz[i]) || !std::isfinite(rpy[i])) {
      return Error{"camera pose: xyz and rpy must be finite"};
    }
  }
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = (Eigen::AngleAxisd(rpy[2], Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(rpy[1], Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rpy[0], Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  t.translation() = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
  return t;
}

void xyzRpyOfPose(const Eigen::Isometry3d& pose, std::array<double, 3>& xyz,
                  std::array<double, 3>& rpy) {
  const Eigen::Matrix3d& r = pose.linear();
  const Eigen::Vector3d& p = pose.translation();
  xyz = {p.x(), p.y(), p.z()};
  // R = Rz(yaw) Ry(pitch) Rx(roll): R(2,0) = -sin(pitch).
  rpy[1] = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  rpy[0] = std::atan2(r(2, 1), r(2, 2));
  rpy[2] = std::atan2(r(1, 0), r(0, 0));
}

Eigen::Isometry3d robotTOptical(const Eigen::Isometry3d& robot_T_camera) {
  Eigen::Matrix3d camera_R_optical;
  camera_R_optical << 0, 0, 1,  //
      -1, 0, 0,                 //
      0, -1, 0;
  Eigen::Isometry3d t = robot_T_camera;
  t.linear() = robot_T_camera.linear() * camera_R_optical;
  return t;
}

Result<PlacedCamera> PlacedCamera::create(const CameraModel& model,
                                          const Eigen::Isometry3d& robot_T_camera) {
  if (!robot_T_camera.matrix().allFinite()) return Error{"camera pose is not finite"};
  if (!(robot_T_camera.translation().z() > 0.0)) {
    return Error{"camera pose: the camera is at or below the floor (z = " +
                 std::to_string(robot_T_camera.translation().z()) + " m)"};
  }
  return PlacedCamera(model, vsonar::robotTOptical(robot_T_camera));
}

std::optional<Eigen::Vector3d> PlacedCamera::pixelToGround(const Eigen::Vector2d& uv) const {
  if (model_ == nullptr) return std::nullopt;
  const std::optional<Eigen::Vector3d> ray = model_->pixelToRay(uv);
  if (!ray) return std::nullopt;
  return groundAlong(robot_T_optical_.linear() * *ray);
}

std::optional<Eigen::Vector3d> PlacedCamera::groundAlong(const Eigen::Vector3d& d) const {
  const Eigen::Vector3d o = robot_T_optical_.translation();
  if (!(d.z() < -1e-12 * d.norm())) return std::nullopt;  // at or above the horizon
  const double t = -o.z() / d.z();
  Eigen::Vector3d p = o + t * d;
  p.z() = 0.0;
  return p;
}

std::optional<Eigen::Vector2d> PlacedCamera::pointToPixel(const Eigen::Vector3d& p) const {
  if (model_ == nullptr) return std::nullopt;
  return model_->rayToPixel(optical_T_robot_ * p);
}

}  // namespace vsonar
