// What `vsonar run` reads (SPEC §4): a stream of frames from a video file, an
// image folder or a live camera, per-frame camera poses (JSON lines) and
// odometry (CSV). Files that cannot be parsed are errors naming the line;
// values that parse but are not usable (NaN, time going back) are passed on
// for the stream to skip with a warning (OdometryTracker, usablePoses).
#pragma once

#include <Eigen/Geometry>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vsonar/io/image_io.hpp"
#include "vsonar/result.hpp"

namespace vsonar::io {

// ---- odometry: CSV "t,x,y,theta" ---------------------------------------------
// The robot's pose (m, m, rad) in its odometry frame at t (s). An optional
// header line naming the columns, blank lines and lines starting with '#' are
// skipped. "nan" / "inf" parse (the tracker skips them with a warning).
struct OdometrySample {
  int line = 0;  // 1-based line in the file, for messages
  double t = 0.0, x = 0.0, y = 0.0, theta = 0.0;
};
Result<std::vector<OdometrySample>> readOdometryCsv(const std::string& path);

// ---- camera poses: JSON lines ---------------------------------------------------
//   {"t": 0.04, "xyz": [0.05, 0.0, 0.15], "rpy": [0.0, 0.35, 0.0]}
// robot_T_camera (the camera body frame in base_footprint, as camera.pose in
// the config) at stamp t. null stands for NaN (such a pose is skipped).
struct PoseSample {
  int line = 0;
  double t = 0.0;
  Eigen::Isometry3d robot_T_camera = Eigen::Isometry3d::Identity();
  bool finite = true;  // t, xyz and rpy all finite
};
Result<std::vector<PoseSample>> readPosesJsonl(const std::string& path);

// The poses that can be used: finite, each stamp after the previous usable
// one. Every other line is left out with a message in `skipped` (file:line: why).
std::vector<PoseSample> usablePoses(const std::vector<PoseSample>& poses, const std::string& path,
                                    std::vector<std::string>& skipped);

// The pose for a frame at `t` among usable poses: the one with the nearest
// stamp, if it is within `tolerance_s`; else nothing (the frame's stamp matches
// no pose: the caller skips the frame's vision update).
std::optional<Eigen::Isometry3d> poseAt(const std::vector<PoseSample>& usable, double t,
                                        double tolerance_s);

// ---- frames -------------------------------------------------------------------------
// The image files of a folder (by extension), sorted by name: a folder given as
// `run --input` or `detect --image`. An error when it cannot be listed or holds none.
Result<std::vector<std::string>> listImageFiles(const std::string& folder);

struct FrameSourceOptions {
  double fps = 0.0;  // stamps of folders (and videos without them): index / fps; 0 = 25
  ImageFileFormat format = ImageFileFormat::kAuto;  // images in a folder
  std::optional<ImageSize> size;                    // raw images in a folder
  // A FIFO with no writer yet: open() waits for one (and for its first bytes),
  // calling `waiting` once with a line for people and giving up when `stop`
  // returns true (a SIGINT, say). Either may be empty.
  std::function<void(const std::string&)> waiting;
  std::function<bool()> stop;
};

struct Frame {
  YuvImage image;
  double t = 0.0;    // s: container time, index / fps, or time since a live camera opened
  int index = 0;     // 0-based position in the stream
  std::string name;  // the file of a folder's frame, else "frame N"
};

enum class FrameRead {
  kFrame,     // `frame` holds the next frame
  kBadFrame,  // this frame could not be decoded (message says why); the stream goes on
  kEnd,       // the stream ended (message non-empty if it ended early, e.g. a truncated video)
  kLost,      // a live camera stopped delivering frames (message says so)
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // A folder (image files sorted by name), a character device such as
  // /dev/video0 (V4L2) or a FIFO (e.g. fed by ffmpeg: both live), else a video file.
  static Result<std::unique_ptr<FrameSource>> open(const std::string& input,
                                                   const FrameSourceOptions& options);

  virtual FrameRead next(Frame& frame, std::string& message) = 0;
  // Number of frames if known, else -1 (live cameras).
  virtual int frameCount() const = 0;
  virtual bool live() const = 0;
  virtual std::string description() const = 0;  // "video X.avi", "folder D", "camera /dev/video0"
};

}  // namespace vsonar::io
