// The sonar loop (SPEC §2): the one place where a frame becomes a scan and a
// command. It owns the vision pipeline, the odometry tracker, the radial model
// and the wander behaviour, and runs them in the order the paper gives:
//
//   addOdometry(t, pose)   held until the frame it comes before, then the
//                          motion update (Figure 4); a jump clears the model
//   addFrame(t, image)     the held odometry up to t, vision (Figure 2), the
//                          vision update (Figure 3), the behaviour (section IV)
//   scan(), command(now)   what the frame left: the REP-117 scan at its stamp,
//                          the command, slowed by how old what it saw is
//
// Frames and odometry come in any interleaving: odometry newer than the last
// frame waits in a fixed queue (a late frame still meets the odometry of its
// own time); odometry older than it is applied at once. What goes wrong
// (odometry that jumps or goes back, a frame out of order, a gap between
// frames, an image vision refuses) is reported as a value in warnings(),
// never printed: `vsonar run`, the simulator and the ROS node each say it
// their way. No heap allocation per frame once set up (a warning's text is
// the exception). docs/algorithm.md §12 states the decisions.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "vsonar/behavior.hpp"
#include "vsonar/color_table.hpp"
#include "vsonar/config.hpp"
#include "vsonar/odometry.hpp"
#include "vsonar/radial_model.hpp"
#include "vsonar/result.hpp"
#include "vsonar/vision.hpp"

namespace vsonar {

struct SonarWarning {
  enum class Kind {
    kOdometry,    // a sample skipped (back in time, not finite) or a jump (the model cleared)
    kFrameOrder,  // a frame not after the previous one: skipped
    kFrameGap,    // longer than max_frame_gap_s since the previous frame (frames dropped?)
    kVision,      // the image or its pose refused by vision: the frame without vision
  };
  Kind kind = Kind::kOdometry;
  double t = 0.0;  // the stamp it is about (the sample's or the frame's)
  OdometryEvent event = OdometryEvent::kMoved;  // kOdometry: what the tracker said
  long id = -1;      // kOdometry: the caller's id of the sample (e.g. its line in a file)
  std::string text;  // one line for people: what happened and what was done
};

// "odometry", "stamp", "gap", "vision": a short name for throttling and counting.
const char* kindName(SonarWarning::Kind kind);

struct SonarOptions {
  // A longer gap between two frames warns (frames dropped?); the model ages over it.
  double max_frame_gap_s = 0.5;
  // Odometry samples held for frames still to come; when full, the oldest is applied.
  int odometry_queue = 256;
};

class VisualSonar {
 public:
  // The pipeline from config.camera (the table must hold only the config's class
  // ids), a model of config.scan's slices, the behaviour of config.behavior.
  static Result<VisualSonar> create(const Config& config, const ColorTable& table,
                                    const SonarOptions& options = {});

  // A camera as a driver reports it (a ROS camera_info): a new pipeline when it
  // differs from the current one; the model and the rest stay.
  Status setCameraInfo(const CameraInfo& info);

  // One odometry sample: the robot's pose (x, y, theta) in the odometry frame
  // at `t`. `id` comes back in the warnings about it.
  void addOdometry(double t, double x, double y, double theta, long id = -1);

  // A frame taken at `t` from `robot_T_camera` (the camera body in
  // base_footprint). False when it was skipped (not after the previous frame);
  // an image or pose that vision refuses gives a kVision warning and the frame
  // goes on without vision (as addFrameWithoutVision).
  bool addFrame(double t, const ImageView& image, const Eigen::Isometry3d& robot_T_camera);
  // A frame without a usable image or pose (a bad frame, no pose for its
  // stamp): the model moves and ages to `t`, the behaviour runs again.
  bool addFrameWithoutVision(double t);
  // The next frame's gap is no dropped frame (the camera was off on purpose).
  void expectGap() { expect_gap_ = true; }

  // What the last frame left.
  bool hasFrame() const { return have_frame_; }
  double time() const { return last_frame_s_; }  // its stamp
  bool lastFrameHadVision() const { return last_had_vision_; }
  const VisionFrame& vision() const { return vision_; }  // of the last frame with vision
  bool hasVision() const { return have_vision_; }
  // The REP-117 scan of the types in `type_mask` at the last frame's stamp
  // (RadialModel::scan: +inf only where seen clear within too_old_s).
  void scan(std::uint32_t type_mask, std::vector<double>& out) const;
  std::uint32_t avoidMask() const { return avoid_mask_; }
  // The behaviour's command for time `now_s` (the frames' clock), slowed by
  // staleness: the forward speed is at most behavior.max_blind_travel_m /
  // (age + frame interval), age = now − the last frame with vision, and the
  // robot stands still when that age exceeds behavior.stale_stop_s or no frame
  // had vision yet. The command as wander gave it: lastCommand().
  WanderCommand command(double now_s) const;
  const WanderCommand& lastCommand() const { return command_; }
  // The interval between the last two frames with vision (0 before the second).
  double frameInterval() const { return vision_interval_s_; }

  // Warnings since the last clearWarnings(), oldest first.
  const std::vector<SonarWarning>& warnings() const { return warnings_; }
  void clearWarnings() { warnings_.clear(); }

  const Config& config() const { return config_; }
  const VisionPipeline& pipeline() const { return *pipeline_; }
  VisionPipeline& pipeline() { return *pipeline_; }
  const RadialModel& model() const { return model_; }
  const OdometryTracker& odometry() const { return tracker_; }
  // ObjectOptions::near_ground_memory_m: the share of rays that showed ground
  // the robot may stand on, averaged over its last metres of travel (1 at the
  // start), and whether the rule holds for the next frame.
  double standingShare() const { return standing_share_; }
  bool nearGroundAllowed() const {
    return config_.objects.near_ground_memory_m <= 0.0 ||
           standing_share_ >= config_.objects.near_ground_share;
  }

 private:
  struct Sample {
    double t, x, y, theta;
    long id;
  };
  VisualSonar(const Config& config, std::unique_ptr<VisionPipeline> pipeline,
              const SonarOptions& options);
  bool beginFrame(double t);  // order and gap checks, the held odometry up to t
  void applyOdometry(const Sample& s);
  void endFrame(double t);  // the behaviour
  void warn(SonarWarning::Kind kind, double t, std::string text);

  Config config_;
  SonarOptions options_;
  ColorTable table_;  // for a new pipeline when the camera changes
  std::unique_ptr<VisionPipeline> pipeline_;
  RadialModel model_;
  OdometryTracker tracker_;
  WanderState wander_state_;
  WanderCommand command_;
  std::uint32_t avoid_mask_ = 0;

  std::vector<Sample> held_;  // ring buffer of odometry newer than the last frame
  std::size_t held_first_ = 0, held_count_ = 0;

  double standing_share_ = 1.0;            // near_ground_memory_m's average
  Eigen::Vector2d standing_at_{0.0, 0.0};  // where it was last updated (odometry frame)
  bool standing_restart_ = true;           // the first odometry, or a jump: put down anew
  bool have_frame_ = false, have_vision_ = false, last_had_vision_ = false;
  bool expect_gap_ = false, interval_known_ = true;
  double last_frame_s_ = 0.0, last_vision_s_ = 0.0, vision_interval_s_ = 0.0;
  VisionFrame vision_, scratch_vision_;
  std::vector<double> nearest_;
  std::vector<SonarWarning> warnings_;
};

// The command `command` slowed for walking on knowledge `blind_s` seconds old
// (the age of the last vision plus the interval to the next): forward speed
// at most max_blind_travel_m / blind_s; standing still when the age exceeds
// stale_stop_s (either 0: off). The turn is kept.
WanderCommand slowForStaleness(const WanderCommand& command, double age_s, double interval_s,
                               const BehaviorOptions& options);

}  // namespace vsonar
