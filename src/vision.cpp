#include "vsonar/vision.hpp"

namespace vsonar {

VisionPipeline::VisionPipeline(std::shared_ptr<const CameraModel> camera, ScanOptions scan,
                               ObjectIdentifier objects, ColorTable table, Eigen::Isometry3d pose)
    : camera_(std::move(camera)),
      scan_(std::move(scan)),
      objects_(std::move(objects)),
      table_(std::move(table)),
      configured_pose_(pose),
      mask_(scan_.body_mask, camera_->width(), camera_->height()) {
  geometry_.reserve(scan_.numAngles(), camera_->width(), camera_->height());
  runs_.reserve(geometry_);
}

Result<VisionPipeline> VisionPipeline::create(const Config& config, const ColorTable& table) {
  if (Status s = validate(config); !s) return Error{s.error()};
  Result<CameraIntrinsics> k = toIntrinsics(config.camera.camera_info);
  if (!k) return Error{k.error()};
  Result<CameraModel> model = CameraModel::create(*k);
  if (!model) return Error{model.error()};
  if (table.maxClassId() >= static_cast<int>(config.colors.classes.size())) {
    return Error{"colour table holds class id " + std::to_string(table.maxClassId()) +
                 " but the config defines " + std::to_string(config.colors.classes.size()) +
                 " classes"};
  }
  Result<ObjectIdentifier> objects = ObjectIdentifier::create(config.colors, config.objects);
  if (!objects) return Error{objects.error()};
  Result<Eigen::Isometry3d> pose = poseFromXyzRpy(config.camera.pose.xyz, config.camera.pose.rpy);
  if (!pose) return Error{pose.error()};
  return VisionPipeline(std::make_shared<const CameraModel>(std::move(model).value()), config.scan,
                        std::move(objects).value(), table, *pose);
}

Status VisionPipeline::process(const ImageView& image, VisionFrame& out) {
  return process(image, configured_pose_, out);
}

Status VisionPipeline::process(const ImageView& image, const Eigen::Isometry3d& robot_T_camera,
                               VisionFrame& out) {
  if (Status s = validate(image); !s) return s;
  const ImageLayout layout = ImageLayout::of(image);
  if (!have_geometry_ || !(layout == geometry_.layout()) ||
      !robot_T_camera.isApprox(geometry_pose_, 0.0)) {
    Result<PlacedCamera> placed = PlacedCamera::create(*camera_, robot_T_camera);
    if (!placed) return Error{placed.error()};
    if (Status s = computeScanGeometry(*placed, scan_, layout, mask_, geometry_,
                                       image.data);
        !s) {
      return s;
    }
    have_geometry_ = true;
    geometry_pose_ = robot_T_camera;
  }
  if (Status s = classifyScanLines(geometry_, table_, image, runs_, true, objects_.needsLuma(),
                                   objects_.needsBoxes());
      !s)
    return s;
  objects_.identify(geometry_, runs_, out, PixelClasses(geometry_, table_, image),
                    near_ground_allowed_);
  return okStatus();
}

}  // namespace vsonar
