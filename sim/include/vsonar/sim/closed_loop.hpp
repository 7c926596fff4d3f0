// The closed loop (SPEC §5, issue 5): a robot in a simulated world, driven by
// the library's own vision pipeline, radial model and wander behaviour, with
// odometry noise and a panning head, measured against the world's exact truth.
//
// Time is simulated: vision at vision_hz (25 Hz, the AIBO's camera), motion
// updates at motion_hz (31.25 Hz, its walking engine), events in time order.
// Depends on the core library only.
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "vsonar/color_table.hpp"
#include "vsonar/config.hpp"
#include "vsonar/odometry.hpp"
#include "vsonar/radial_model.hpp"
#include "vsonar/sim/render.hpp"
#include "vsonar/sim/scene.hpp"
#include "vsonar/sonar.hpp"
#include "vsonar/vision.hpp"

namespace vsonar::sim {

struct RobotOptions {
  double length_m = 0.20;  // the AIBO's body, its footprint for collisions
  double width_m = 0.15;
  double height_m = 0.25;  // objects lifted above this (a table top) do not collide
  // Odometry error: each motion step's translation and rotation are scaled by
  // (1 + N(0, sigma)); the robot's belief drifts from its true pose.
  double odometry_noise = 0.05;
  // The head pans sinusoidally about the vertical through the robot's origin:
  // pan(t) = amplitude · sin(2π t / period). 0 amplitude: looking ahead.
  double head_pan_amplitude_deg = 45.0;
  double head_pan_period_s = 3.0;
};

struct SimOptions {
  double seconds = 50.0;
  unsigned seed = 1;
  double vision_hz = 25.0;
  double motion_hz = 31.25;
  RobotOptions robot;
  // Range errors against the truth are measured on every n-th frame (the truth
  // is costly to find: a march along every ray).
  int truth_every_n_frames = 5;
  // The robot follows setCommand() (a ROS cmd_vel, say) instead of its own
  // vision and wander: step() renders the camera's frames and moves the robot
  // but runs no pipeline, so the range-error and timing metrics stay empty.
  bool external_drive = false;
  // How the camera's frames are made (render.hpp): the hard renderer, an
  // automatic camera that lags behind the light, and a light level that
  // changes during the run. The world's own Lighting says where the lights are.
  RenderOptions render;
  CameraResponseOptions camera;
  LightChangeOptions light_changes;
  // Render only the pixels the vision pipeline reads (its scan lines, their
  // YUYV pair partners and the ring anti-aliasing and blur need), ~5x less
  // work; lastRgb() then holds only those until renderFullFrame(). Under
  // external_drive every frame is rendered whole (someone else reads it).
  bool render_what_vision_reads = true;
  // Frame starvation (a busy CPU, a slow camera): the sonar gets one frame in
  // deliver_every_n_frames, each deliver_latency_s after it was taken (stamped
  // when it was taken; the odometry meanwhile waits in the sonar loop for it).
  int deliver_every_n_frames = 1;
  double deliver_latency_s = 0.0;

  // The closed loop of issue 5: the plain renderer, a fixed camera, steady light.
  static SimOptions plain();
};

// Another robot walking: scene.boxes[box] goes round its waypoints (back to
// the first after the last) at speed_mps, facing where it walks. It waits
// while its next step would bring it within 10 cm of the robot (robots in the
// paper's league stop short of each other, they do not walk into them).
struct Mover {
  int box = -1;
  std::vector<Eigen::Vector2d> waypoints;
  double speed_mps = 0.1;
};

// A world: the scene in its own frame (x, y on the floor), where the robot
// starts, the floor it may drive on (for coverage), who else walks there.
struct World {
  Scene scene;
  Eigen::Isometry2d start = Eigen::Isometry2d::Identity();  // the robot's pose in the world
  std::vector<Eigen::Vector2d> free_area;                   // polygon; empty: scene.floor_extent
  std::vector<Mover> movers;
};

struct RunMetrics {
  unsigned seed = 0;
  double seconds = 0.0;
  int collisions = 0;  // times the footprint came into contact
  // Of those, with a moving robot; and with one that was not in the camera's
  // view in the too_old_s before it came within reach (0.3 m of the body) on
  // this approach: it came from behind or the side, where a camera-only robot
  // cannot know of it.
  int collisions_moving = 0;
  int collisions_moving_unseen = 0;
  double time_to_first_collision_s = -1;  // -1: none
  double coverage = 0.0;                  // fraction of free 10 cm cells visited
  double distance_m = 0.0;
  double mean_speed_mps = 0.0;
  double min_clearance_m = 0.0;  // nearest any obstacle came to the footprint
  double range_error_median_m = 0.0;
  double range_error_p95_m = 0.0;
  int range_samples = 0;
  // Wall clock of this machine, per frame the sonar saw: its loop (vision, the
  // model's updates, the behaviour), and the motion steps' share (odometry
  // into the sonar, its command).
  double vision_us_per_frame = 0.0;
  double model_us_per_frame = 0.0;
  int frames = 0;          // frames the sonar saw with vision
  int frames_dropped = 0;  // frames taken but not given to the sonar (deliver_every_n_frames)
  int warnings = 0;        // the sonar loop's warnings (odometry jumps, refused frames, gaps)
  double final_odometry_error_m = 0.0;  // how far odometry drifted from the truth
};

// A planar pose (x, y in m, yaw in rad) as the core's type, its yaw, and the
// robot's frame in the world it stands for.
Eigen::Isometry2d makePose(double x, double y, double yaw);
double yawOf(const Eigen::Isometry2d& pose);
Eigen::Isometry3d worldTRobot(const Eigen::Isometry2d& pose);

// Footprints of what the robot must not touch: the avoid types of the config
// (a stripe or a ball does not count) standing lower than the robot's height.
struct Obstacle {
  enum class Shape { kBox, kCircle } shape = Shape::kBox;
  Eigen::Vector2d centre{0, 0};
  Eigen::Vector2d half{0, 0};  // box half sizes along its own axes
  double yaw = 0.0;
  double radius = 0.0;
  std::string type;
  int box = -1;  // its index in scene.boxes (-1: not a box)
};
std::vector<Obstacle> obstaclesOf(const Scene& scene, const std::vector<std::string>& avoid_types,
                                  double robot_height_m);

// Distance from the robot's footprint (length × width at `pose`) to the
// obstacle: > 0 apart, <= 0 touching or overlapping.
double clearance(const Obstacle& obstacle, const Eigen::Isometry2d& pose, double length_m,
                 double width_m);

// Distance between two obstacles' footprints: > 0 apart, <= 0 touching or overlapping.
double separation(const Obstacle& a, const Obstacle& b);

// Sees what the sonar loop receives and what it answers, as it happens
// (vsonar sim --record writes it down for vsonar run and the ROS node to replay).
class LoopObserver {
 public:
  virtual ~LoopObserver() = default;
  // An odometry sample as the sonar got it (odom frame: x, y, yaw).
  virtual void onOdometry(double t, double x, double y, double theta) = 0;
  // A frame just went through the sonar loop: its stamp, its pixels, the camera
  // on the robot; `sonar` holds the loop's answer (scan, command, warnings).
  virtual void onFrame(double t, const ImageView& image, const Eigen::Isometry3d& robot_T_camera,
                       const VisualSonar& sonar) = 0;
};

class ClosedLoop {
 public:
  // The table classifies the world's colours (e.g. trainOnWorld). Errors: a
  // bad config, a start pose that overlaps an obstacle.
  static Result<std::unique_ptr<ClosedLoop>> create(const Config& config, const ColorTable& table,
                                                    const World& world, const SimOptions& options);

  // Runs the next event (a frame or a motion step); false once `seconds` are
  // done. A frame and a motion step at the same time: the motion first (the
  // frame shows the robot where the step left it).
  bool step();
  // Told of every input of the sonar loop from the next step() on (null: none);
  // not owned. Set it before the first step() to see the whole run.
  void setObserver(LoopObserver* observer) { observer_ = observer; }
  double time() const { return t_; }
  double seconds() const { return options_.seconds; }
  const SimOptions& options() const { return options_; }

  // The world as it is: the true pose, the path so far.
  const Eigen::Isometry2d& truePose() const { return pose_; }
  const std::vector<Eigen::Isometry2d>& path() const { return path_; }
  const std::vector<Eigen::Vector2d>& collisionPoints() const { return collision_points_; }
  const World& world() const { return world_; }
  const std::vector<Obstacle>& obstacles() const { return obstacles_; }

  // What the robot knows: its model, the last frame and what vision made of it.
  const RadialModel& model() const { return sonar_->model(); }
  const VisionPipeline& pipeline() const { return sonar_->pipeline(); }
  const VisionFrame& lastVision() const { return sonar_->vision(); }
  // The sonar loop the robot runs (the same as vsonar run's and the ROS node's).
  const VisualSonar& sonar() const { return *sonar_; }
  // The first few of the sonar's warnings (metrics().warnings counts them all).
  const std::vector<std::string>& warningTexts() const { return warning_texts_; }
  const std::vector<std::uint8_t>& lastRgb() const { return rgb_; }  // the camera's frame
  // Renders the last frame whole (for pictures and video) with the last frame's
  // camera, exposure and lights, but the world as it is now: call it before
  // the next step() and that is the frame vision saw; after walkers moved it
  // shows them where they are now.
  void renderFullFrame();
  // Where the camera was for that frame (world frame).
  const Eigen::Isometry3d& lastWorldTCamera() const { return world_T_camera_; }
  bool hasFrame() const { return frames_ > 0; }
  int frames() const { return frames_; }
  const WanderCommand& command() const { return command_; }
  // The camera's exposure for the last frame and the light level (brightness
  // factor of the world's lighting) it was taken in.
  double lastExposure() const { return last_exposure_; }
  double lightFactor() const { return light_factor_; }
  // Under external_drive: the velocity the robot walks at from now on
  // (m/s forward, rad/s counter-clockwise); its own behaviour otherwise.
  void setCommand(double forward_mps, double turn_rad_s);
  // The odometry's belief of the pose (in the world; drifts from truePose()
  // by the odometry noise), as a robot's odom frame reports it.
  const Eigen::Isometry2d& odometryPose() const { return odom_; }
  // The camera's pose on the robot (the panning head) at the last frame, and
  // that frame's time.
  const Eigen::Isometry3d& lastRobotTCamera() const { return robot_T_camera_; }
  double lastFrameTime() const { return last_frame_s_; }
  // Ground truth of what the scan should hold now: per slice of the model's
  // grid (angle k · scan.angle_increment in the robot frame), the true range
  // of the nearest object of the avoid set as the last frame's camera would
  // measure it (trueRangeFrom), +inf where none lies within scan.max_range_m.
  void trueScan(std::vector<double>& out) const;
  const Config& config() const { return config_; }

  RunMetrics metrics() const;  // sorts the range errors: at the end of a run, not per frame
  // The cheap parts of it, for pictures drawn during a run.
  int collisions() const { return collisions_; }
  double distance() const { return distance_m_; }
  double coverage() const;

 private:
  ClosedLoop(const Config& config, const World& world, const SimOptions& options,
             VisualSonar sonar);
  void visionStep(double t);
  void deliverDue(double now);  // the frames in flight whose latency has passed
  void deliverFrame(double t, const Eigen::Isometry3d& robot_T_camera,
                    const std::vector<std::uint8_t>& yuyv, const Eigen::Isometry2d& pose,
                    const Eigen::Vector3d& camera_position);
  void motionStep(double t);
  void addOdometry(double t);  // the odometry's belief now, into the sonar
  Eigen::Isometry3d robotTCamera(double t) const;
  double clearanceAt(const Eigen::Isometry2d& pose) const;
  void markCoverage();
  void moveMovers(double dt);
  void markMoversSeen(const PlacedCamera& camera);

  Config config_;
  World world_;
  SimOptions options_;
  std::unique_ptr<VisualSonar> sonar_;
  LoopObserver* observer_ = nullptr;
  bool started_ = false;  // the first odometry sample went in
  Renderer renderer_;
  FloorLighting lighting_;  // the floor's light of the static world; movers shadow per frame
  CameraResponse camera_;
  LightSchedule light_schedule_;
  double base_brightness_ = 1.0, light_factor_ = 1.0, last_exposure_ = 1.0;
  std::uint32_t avoid_mask_ = 0;
  std::vector<Obstacle> obstacles_;
  std::mt19937 rng_;

  double t_ = 0.0;
  int next_frame_ = 0, next_motion_ = 1;
  Eigen::Isometry2d pose_ = Eigen::Isometry2d::Identity();  // true
  Eigen::Isometry2d odom_ = Eigen::Isometry2d::Identity();  // believed (noisy increments)
  WanderCommand command_;
  std::vector<std::uint8_t> rgb_, yuyv_;
  // Frames taken, on their way to the sonar (deliver_latency_s): a ring.
  struct InFlight {
    double t = 0.0;
    Eigen::Isometry3d robot_T_camera = Eigen::Isometry3d::Identity();
    Eigen::Isometry2d pose = Eigen::Isometry2d::Identity();
    Eigen::Vector3d camera_position{0, 0, 0};
    std::vector<std::uint8_t> yuyv;
  };
  std::vector<InFlight> in_flight_;
  std::size_t in_flight_first_ = 0, in_flight_count_ = 0;
  int frames_dropped_ = 0, warnings_ = 0;
  std::vector<std::string> warning_texts_;
  // What the last frame was rendered with, and the pixels vision reads.
  RenderOptions last_render_;
  PlacedCamera last_camera_;
  bool last_partial_ = false;
  BodyMask body_mask_;
  ScanGeometry scan_geometry_;
  std::vector<std::uint8_t> needed_;
  std::vector<std::uint8_t> walk_pixels_;  // and what walks across the lines read
  ScanRuns scan_runs_;
  std::vector<ObjectIdentifier::WalkStart> walk_starts_;
  Eigen::Isometry3d world_T_camera_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d robot_T_camera_ = Eigen::Isometry3d::Identity();
  double last_frame_s_ = 0.0;
  std::vector<Eigen::Isometry2d> path_;
  std::vector<Eigen::Vector2d> collision_points_;
  bool in_contact_ = false;
  struct MoverState {
    int obstacle = -1;               // its entry in obstacles_
    int next = 1;                    // the waypoint it walks to
    double last_seen_s = -1e9;       // the last frame that had it in view
    bool in_reach = false;           // within reach of the body now
    bool seen_before_reach = false;  // on this approach
  };
  std::vector<MoverState> movers_;

  // Metrics.
  int collisions_ = 0, collisions_moving_ = 0, collisions_moving_unseen_ = 0;
  double first_collision_s_ = -1.0;
  double distance_m_ = 0.0;
  double min_clearance_m_ = 1e9;
  std::vector<double> range_errors_;
  double vision_us_ = 0.0, model_us_ = 0.0;
  int frames_ = 0;
  // Coverage grid over the free area's bounding box, 10 cm cells.
  Eigen::Vector2d grid_origin_{0, 0};
  int grid_w_ = 0, grid_h_ = 0;
  std::vector<std::uint8_t> free_cell_, visited_cell_;
};

// A colour table trained on labelled frames of the world rendered from a few
// poses around `start` (what `vsonar train` would learn from simulator labels),
// rendered as `options` render the run (an automatic camera exposes each for
// its own light). The table knows the run's own light: for the plain loop and
// for comparison; trainOnHardScenes (hard_scene.hpp) calibrates elsewhere.
Result<ColorTable> trainOnWorld(const Config& config, const World& world,
                                const SimOptions& options);

}  // namespace vsonar::sim
