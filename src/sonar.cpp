#include "vsonar/sonar.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

namespace vsonar {

namespace {

std::string secondsText(double t) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.6f", t);
  return buf;
}

}  // namespace

const char* kindName(SonarWarning::Kind kind) {
  switch (kind) {
    case SonarWarning::Kind::kOdometry:
      return "odometry";
    case SonarWarning::Kind::kFrameOrder:
      return "stamp";
    case SonarWarning::Kind::kFrameGap:
      return "gap";
    case SonarWarning::Kind::kVision:
      return "vision";
  }
  return "?";
}

WanderCommand slowForStaleness(const WanderCommand& command, double age_s, double interval_s,
                               const BehaviorOptions& options) {
  WanderCommand c = command;
  // A NaN age (a NaN clock) stops too.
  if (std::isnan(age_s) || (options.stale_stop_s > 0.0 && !(age_s <= options.stale_stop_s))) {
    c.forward_mps = 0.0;
    c.turn_rad_s = 0.0;
    c.backing_up = false;
    return c;
  }
  const double blind_s = std::max(0.0, age_s) + std::max(0.0, interval_s);
  if (options.max_blind_travel_m > 0.0 && blind_s > 0.0) {
    const double cap = options.max_blind_travel_m / blind_s;
    c.forward_mps = std::clamp(c.forward_mps, -cap, cap);
  }
  return c;
}

Result<VisualSonar> VisualSonar::create(const Config& config, const ColorTable& table,
                                        const SonarOptions& options) {
  if (!(options.max_frame_gap_s > 0.0)) return Error{"sonar: max_frame_gap_s must be > 0"};
  if (options.odometry_queue < 1) return Error{"sonar: odometry_queue must be >= 1"};
  Result<VisionPipeline> pipeline = VisionPipeline::create(config, table);
  if (!pipeline) return Error{pipeline.error()};
  VisualSonar sonar(config, std::make_unique<VisionPipeline>(std::move(pipeline).value()),
                    options);
  sonar.table_ = table;
  return sonar;
}

VisualSonar::VisualSonar(const Config& config, std::unique_ptr<VisionPipeline> pipeline,
                         const SonarOptions& options)
    : config_(config),
      options_(options),
      pipeline_(std::move(pipeline)),
      model_(config.model, config.scan.numAngles(), pipeline_->objects().numTypes()),
      tracker_(config.model),
      avoid_mask_(avoidTypeMask(config)),
      held_(static_cast<std::size_t>(options.odometry_queue)) {
  nearest_.reserve(static_cast<std::size_t>(model_.numAngles()));
  warnings_.reserve(16);
}

Status VisualSonar::setCameraInfo(const CameraInfo& info) {
  Config config = config_;
  config.camera.camera_info = info;
  if (Status s = validate(config); !s) return s;
  Result<VisionPipeline> pipeline = VisionPipeline::create(config, table_);
  if (!pipeline) return Error{pipeline.error()};
  *pipeline_ = std::move(pipeline).value();
  config_ = std::move(config);
  return okStatus();
}

void VisualSonar::warn(SonarWarning::Kind kind, double t, std::string text) {
  SonarWarning w;
  w.kind = kind;
  w.t = t;
  w.text = std::move(text);
  warnings_.push_back(std::move(w));
}

void VisualSonar::applyOdometry(const Sample& s) {
  const OdometryEvent e = feedOdometry(tracker_, model_, s.t, s.x, s.y, s.theta);
  // A jump (the robot carried, the model cleared): put down anew, perhaps on a mat.
  if (e == OdometryEvent::kJump || e == OdometryEvent::kFirst) standing_restart_ = true;
  if (e == OdometryEvent::kMoved || e == OdometryEvent::kFirst) return;
  SonarWarning w;
  w.kind = SonarWarning::Kind::kOdometry;
  w.t = s.t;
  w.event = e;
  w.id = s.id;
  w.text = "odometry at t = " + secondsText(s.t) + " s: " + describe(e);
  warnings_.push_back(std::move(w));
}

void VisualSonar::addOdometry(double t, double x, double y, double theta, long id) {
  const Sample s{t, x, y, theta, id};
  // Not after the last frame, or not a time at all: no frame to wait for (it
  // is older than every held sample, so the tracker still sees them in order).
  if (!std::isfinite(t) || (have_frame_ && !(t > last_frame_s_))) {
    applyOdometry(s);
    return;
  }
  if (held_count_ == held_.size()) {  // full: the oldest goes ahead of its frame
    applyOdometry(held_[held_first_]);
    held_first_ = (held_first_ + 1) % held_.size();
    --held_count_;
  }
  held_[(held_first_ + held_count_) % held_.size()] = s;
  ++held_count_;
}

bool VisualSonar::beginFrame(double t) {
  last_had_vision_ = false;  // also for a frame skipped here: no vision of its own
  if (!std::isfinite(t) || (have_frame_ && !(t > last_frame_s_))) {
    warn(SonarWarning::Kind::kFrameOrder, t,
         "frame at " + secondsText(t) + " s is not after the previous one at " +
             secondsText(last_frame_s_) + " s (out of order): skipped");
    return false;
  }
  interval_known_ = !expect_gap_;  // a deliberate gap is no frame interval
  if (have_frame_ && !expect_gap_ && t - last_frame_s_ > options_.max_frame_gap_s) {
    warn(SonarWarning::Kind::kFrameGap, t,
         secondsText(t - last_frame_s_) +
             " s since the previous image (frames dropped?): the model aged meanwhile");
  }
  expect_gap_ = false;
  // The odometry up to this frame's stamp, in order (a sample whose stamp is
  // not a time is passed on for the tracker to refuse).
  while (held_count_ > 0 && !(held_[held_first_].t > t)) {
    applyOdometry(held_[held_first_]);
    held_first_ = (held_first_ + 1) % held_.size();
    --held_count_;
  }
  // Without odometry the robot stands still: the motion update only ages
  // (model.keep_near_m needs odometry: without it, near points age too).
  if (!tracker_.started()) model_.ageUpdate(t);
  have_frame_ = true;
  last_frame_s_ = t;
  last_had_vision_ = false;
  return true;
}

void VisualSonar::endFrame(double) {
  model_.nearestRanges(avoid_mask_, nearest_);
  command_ = wander(nearest_, config_.behavior, wander_state_);
}

bool VisualSonar::addFrame(double t, const ImageView& image,
                           const Eigen::Isometry3d& robot_T_camera) {
  if (!beginFrame(t)) return false;
  pipeline_->setNearGroundAllowed(nearGroundAllowed());
  if (Status s = pipeline_->process(image, robot_T_camera, scratch_vision_); !s) {
    warn(SonarWarning::Kind::kVision, t, "image at " + secondsText(t) + " s: " + s.error());
  } else if (Status u = model_.visionUpdate(scratch_vision_, t); !u) {
    warn(SonarWarning::Kind::kVision, t, "image at " + secondsText(t) + " s: " + u.error());
  } else {
    // What the robot stands on changes only as it travels: the frame's share
    // weighs by the distance since the last update (none while it turns, none
    // without odometry; a frame with no ray in view says nothing). The first
    // pose, and one after an odometry jump, is where it was put down: 1.
    if (const double memory_m = config_.objects.near_ground_memory_m;
        memory_m > 0.0 && tracker_.started()) {
      const Eigen::Vector2d at = tracker_.pose().translation();
      const double share = scratch_vision_.nearGroundShare();
      if (standing_restart_) {
        standing_share_ = 1.0;
        standing_at_ = at;
        standing_restart_ = false;
      } else if (std::isfinite(share)) {
        const double w = std::min(1.0, (at - standing_at_).norm() / memory_m);
        standing_share_ += w * (share - standing_share_);
        standing_at_ = at;
      }
    }
    std::swap(vision_, scratch_vision_);
    if (have_vision_ && interval_known_) vision_interval_s_ = t - last_vision_s_;
    have_vision_ = true;
    last_had_vision_ = true;
    last_vision_s_ = t;
  }
  endFrame(t);
  return true;
}

bool VisualSonar::addFrameWithoutVision(double t) {
  if (!beginFrame(t)) return false;
  endFrame(t);
  return true;
}

void VisualSonar::scan(std::uint32_t type_mask, std::vector<double>& out) const {
  model_.scan(type_mask, last_frame_s_, out);
}

WanderCommand VisualSonar::command(double now_s) const {
  if (!have_vision_) {  // nothing seen yet: stand still, whatever the options
    WanderCommand still;
    still.speed_fraction = command_.speed_fraction;
    return still;
  }
  return slowForStaleness(command_, now_s - last_vision_s_, vision_interval_s_, config_.behavior);
}

}  // namespace vsonar
