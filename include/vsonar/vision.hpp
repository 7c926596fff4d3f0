// The per-frame vision pipeline (the paper's Figure 2): scan-line geometry for
// the camera's pose (recomputed only when the pose changes), lazy classification
// and run-length encoding of the scan lines, object identification. After the
// first frame of a given size, process() does not allocate.
//
//   image ─► scan lines (pose) ─► runs (colour table) ─► objects ─► VisionFrame
#pragma once

#include <Eigen/Geometry>
#include <memory>

#include "vsonar/camera.hpp"
#include "vsonar/color_table.hpp"
#include "vsonar/config.hpp"
#include "vsonar/objects.hpp"
#include "vsonar/scan_lines.hpp"

namespace vsonar {

class VisionPipeline {
 public:
  // Camera from config.camera.camera_info, scan options, classes and object rules;
  // `table` must hold only class ids the config defines.
  static Result<VisionPipeline> create(const Config& config, const ColorTable& table);

  // One frame seen from `robot_T_camera` (camera body frame in base_footprint).
  // Errors: an image whose size differs from camera_info, a bad view, a pose
  // that is not finite or puts the camera at or below the floor. A pose that
  // sees no floor is not an error: every ray is out of view.
  Status process(const ImageView& image, const Eigen::Isometry3d& robot_T_camera, VisionFrame& out);
  // The same, from the configured camera.pose.
  Status process(const ImageView& image, VisionFrame& out);
  // Whether ground the robot stands on applies to the next frames (the sonar
  // loop's ObjectOptions::near_ground_memory_m; true: the rule as configured).
  void setNearGroundAllowed(bool allowed) { near_ground_allowed_ = allowed; }
  bool nearGroundAllowed() const { return near_ground_allowed_; }

  const CameraModel& camera() const { return *camera_; }
  const ScanOptions& scanOptions() const { return scan_; }
  const ObjectIdentifier& objects() const { return objects_; }
  const ColorTable& table() const { return table_; }
  const ScanGeometry& geometry() const { return geometry_; }
  const ScanRuns& runs() const { return runs_; }
  const Eigen::Isometry3d& configuredPose() const { return configured_pose_; }

 private:
  VisionPipeline(std::shared_ptr<const CameraModel> camera, ScanOptions scan,
                 ObjectIdentifier objects, ColorTable table, Eigen::Isometry3d pose);

  std::shared_ptr<const CameraModel> camera_;  // stable address: PlacedCamera points to it
  ScanOptions scan_;
  ObjectIdentifier objects_;
  ColorTable table_;
  Eigen::Isometry3d configured_pose_;
  BodyMask mask_;
  ScanGeometry geometry_;
  ScanRuns runs_;
  bool have_geometry_ = false;
  Eigen::Isometry3d geometry_pose_ = Eigen::Isometry3d::Identity();
  bool near_ground_allowed_ = true;
};

}  // namespace vsonar
