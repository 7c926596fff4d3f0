// vsonar sim: the closed loop in the built-in simulator (SPEC §4-5). The robot
// wanders the paper's arena with random clutter on vision alone; per run
// metrics.json, path.png (Figure 7), model.png (Figure 6), camera.png (Figure
// 1); summary.json over all runs.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <set>
#include <string>

#include "command.hpp"
#include "serve.hpp"
#include "vsonar/io/file_util.hpp"
#include "vsonar/io/run_io.hpp"
#include "vsonar/io/vision_io.hpp"
#include "vsonar/sim/arena.hpp"
#include "vsonar/sim/hard_scene.hpp"
#include "vsonar/sim_io/outputs.hpp"
#include "vsonar/sim_io/world_io.hpp"

namespace vsonar::tools {
namespace {

namespace fs = std::filesystem;

struct SimArgs {
  ConfigArgs config;
  double seconds = 50.0;
  unsigned seed = 1;
  int runs = 1;
  int obstacles = sim::ArenaOptions{}.obstacles;
  int moving_robots = 0;
  int mats = 0;
  std::string world;
  sim::RobotOptions robot;
  bool headless = false;
  int videos = 1;
  std::vector<std::string> without;
  bool train_on_world = false;
  int calibration_scenes = 8;
  unsigned calibration_seed = 900001;
  int deliver_every = 1;
  double frame_latency_s = 0.0;
  bool record = false;
  ServeArgs serve;
  std::string output;
};

// What CLI11 cannot check of the arguments.
void checkSimArgs(const SimArgs& args) {
  checkServeArgs(args.serve);
  // A week of simulated time at most: a run's length must end (and fit the
  // clock's float arithmetic).
  if (!(args.seconds > 0 && args.seconds <= 604800.0))
    throw UsageError("--seconds must lie in (0, 604800] (a week)");
  if (args.runs < 1 || args.runs > 100000) throw UsageError("--runs must be 1..100000");
  if (args.obstacles < 0 || args.obstacles > sim::kMaxObstacles) {
    throw UsageError("--obstacles must be 0.." + std::to_string(sim::kMaxObstacles) +
                     " (the arena holds no more clear of each other)");
  }
  if (args.moving_robots < 0 || args.moving_robots > sim::kMaxMovingRobots) {
    throw UsageError("--moving-robots must be 0.." + std::to_string(sim::kMaxMovingRobots));
  }
  if (args.mats < 0 || args.mats > sim::kMaxMats) {
    throw UsageError("--mats must be 0.." + std::to_string(sim::kMaxMats));
  }
  if (!(std::abs(args.robot.head_pan_amplitude_deg) <= 180.0))
    throw UsageError("--head-pan-deg must lie in [-180, 180]");
  if (!(args.robot.head_pan_period_s >= 0.0 && args.robot.head_pan_period_s <= 3600.0))
    throw UsageError("--head-period-s must lie in [0, 3600] (0: looks straight ahead)");
  if (!(args.robot.odometry_noise >= 0.0 && args.robot.odometry_noise <= 1.0))
    throw UsageError("--odometry-noise must lie in [0, 1]");
  if (args.calibration_scenes < 1 || args.calibration_scenes > 1000)
    throw UsageError("--calibration-scenes must be 1..1000");
  if (args.deliver_every < 1) throw UsageError("--deliver-every must be >= 1");
  if (!(args.frame_latency_s >= 0.0) || !std::isfinite(args.frame_latency_s))
    throw UsageError("--frame-latency must be >= 0");
  if (args.record && args.deliver_every != 1)
    throw UsageError(
        "--record needs every frame (vsonar run stamps a folder's frames index / "
        "fps): drop --deliver-every");
}

// What every run shares.
struct SimSetup {
  sim::HardSceneOptions hard;  // the renderer's effects, for the calibration scenes and lights
  sim::SimOptions base;        // each run's options but its length, seed and body
  sim::RobotOptions robot;
  std::optional<ColorTable> calibrated;  // none with --train-on-world
};

// The effects --without leaves on, and the frame starvation of --deliver-every
// and --frame-latency.
void setEffects(const SimArgs& args, SimSetup& setup) {
  const Result<sim::Effects> effects = sim::Effects::without(args.without);
  if (!effects) throw UsageError("--without: " + effects.error());
  effects->apply(setup.hard);
  sim::SimOptions& base = setup.base;
  base.deliver_every_n_frames = args.deliver_every;
  base.deliver_latency_s = args.frame_latency_s;
  // A recording and the live view show whole frames, not only the pixels
  // vision reads: the same loop, ~5x the rendering.
  if (args.record || !args.serve.address.empty()) base.render_what_vision_reads = false;
  effects->apply(base.render);
  if (!effects->auto_camera) base.camera.auto_exposure = base.camera.auto_white_balance = false;
  if (!effects->light_changes) base.light_changes.enabled = false;
}

// The body the config's behaviour plans with is the body that collides.
sim::RobotOptions robotFor(const SimArgs& args, const Config& config) {
  sim::RobotOptions robot = args.robot;
  if (config.behavior.body_length_m > 0) robot.length_m = config.behavior.body_length_m;
  if (config.behavior.body_width_m > 0) robot.width_m = config.behavior.body_width_m;
  return robot;
}

// The colour table calibrated once, in other rooms and other light (random
// hard scenes), as a user would.
ColorTable calibrate(const SimArgs& args, const Config& config, const sim::HardSceneOptions& hard,
                     bool tty) {
  if (tty)
    std::fprintf(stderr, "\rvsonar sim: calibrating the colour table on %d other scenes",
                 args.calibration_scenes);
  ColorTable table =
      orThrow(sim::trainOnHardScenes(config, args.calibration_seed, args.calibration_scenes, hard));
  if (tty) std::fprintf(stderr, "\r\033[K");
  return table;
}

// A world whose objects are of types the config does not define would run
// with nothing to avoid and nothing to score (0 collisions through every
// box): an error that names both sides (issue 16).
void checkWorldTypes(const sim::World& world, const Config& config, const SimArgs& args) {
  std::set<std::string> missing;
  auto check = [&](const sim::Surface& s) {
    if (!s.object_type.empty() && objectTypeId(config.objects, s.object_type) < 0)
      missing.insert(s.object_type);
  };
  for (const sim::Box& b : world.scene.boxes) check(b.surface);
  for (const sim::Cylinder& c : world.scene.cylinders) check(c.surface);
  for (const sim::Sphere& p : world.scene.spheres) check(p.surface);
  if (missing.empty()) return;
  std::string names, types;
  for (const std::string& m : missing) names += (names.empty() ? "" : ", ") + m;
  for (const ObjectRule& t : config.objects.types) types += (types.empty() ? "" : ", ") + t.name;
  const std::string world_name =
      args.world.empty() ? "the default arena (made for config/robocup_aibo.yaml)" : args.world;
  throw RuntimeError(world_name + " has objects of types the config does not define (" + names +
                     "; its types: " + types + "): give a world made for this config (--world)");
}

// Run r's world: the default arena from its seed, or the world file (its
// warnings said once, on the first run, and its object types checked).
sim::World worldFor(const SimArgs& args, const Config& config, unsigned seed, int r,
                    const sim::RobotOptions& robot) {
  sim::World world;
  if (args.world.empty()) {
    world = sim::defaultWorld(seed, args.obstacles, args.moving_robots, args.mats);
  } else {
    io::LoadedWorld loaded_world = orThrow(io::loadWorld(args.world, seed, robot));
    if (r == 0)
      for (const std::string& w : loaded_world.warnings)
        std::fprintf(stderr, "vsonar: warning: %s: %s\n", args.world.c_str(), w.c_str());
    world = std::move(loaded_world.world);
  }
  if (r == 0) checkWorldTypes(world, config, args);
  return world;
}

// Steps the loop to its end: every 5th camera frame into the video (if any),
// the progress on a terminal once per simulated second.
void stepToEnd(sim::ClosedLoop& loop, io::SimVideo* video, const SimArgs& args, int r,
               unsigned seed, bool tty, LiveServer* view) {
  int frames_seen = 0;
  double shown = -1.0;
  double served = -1.0;  // the stamp of the last frame given to the view
  int served_frames = 0;
  while (loop.step()) {
    if (view != nullptr && loop.sonar().hasFrame() && loop.sonar().time() != served) {
      served = loop.sonar().time();
      const CameraModel& cam = loop.pipeline().camera();
      const io::RgbImage camera{cam.width(), cam.height(), loop.lastRgb()};
      LiveServer::Frame f;
      f.index = served_frames++;
      f.t = served;
      f.name = "run " + std::to_string(r + 1) + " (seed " + std::to_string(seed) + ")";
      f.camera = &camera;
      f.figures = {{"sim_time_s", loop.time()},
                   {"collisions", loop.collisions()},
                   {"distance_m", loop.distance()},
                   {"coverage", loop.coverage()}};
      for (const std::string& w : loop.warningTexts()) f.warnings.push_back(w);
      view->frame(loop.sonar(), f, [] { return false; });
    }
    if (video != nullptr && loop.frames() != frames_seen) {
      frames_seen = loop.frames();
      if (frames_seen % 5 == 1) {
        loop.renderFullFrame();  // the loop renders only what vision reads
        orThrow(video->add(loop));
      }
    }
    if (tty && loop.time() - shown >= 1.0) {
      shown = loop.time();
      std::fprintf(stderr, "\rvsonar sim: run %d/%d (seed %u)  t = %5.1f / %.0f s", r + 1,
                   args.runs, seed, loop.time(), args.seconds);
    }
  }
}

// The last frame and its exact labels (classes' display_rgb; black: no
// class), ready for `vsonar train --image frame.png --labels frame_labels.png`,
// and the frame with the scan lines and detections (camera.png).
void writeLastFrame(const std::string& dir, const sim::ClosedLoop& loop, const Config& config) {
  const CameraModel& cam = loop.pipeline().camera();
  io::RgbImage frame{cam.width(), cam.height(), loop.lastRgb()};
  orThrow(io::writePng(dir + "/frame.png", frame));
  {
    std::vector<std::string> names;
    for (const ColorClass& k : config.colors.classes) names.push_back(k.name);
    const PlacedCamera placed = orThrow(PlacedCamera::create(cam, loop.lastWorldTCamera()));
    std::vector<std::uint8_t> rgb, labels;
    sim::renderRgb(loop.world().scene, placed, sim::RenderOptions::plain(), rgb, &labels, names);
    orThrow(
        io::writePng(dir + "/frame_labels.png",
                     io::renderLabels(labels, cam.width(), cam.height(), config.colors.classes)));
  }
  orThrow(io::writePng(dir + "/camera.png",
                       io::drawOverlay(frame, loop.pipeline().geometry(), loop.lastVision(),
                                       config.objects, io::overlayScale(cam.width()))));
}

// A finished run's files: metrics.json, path.png, model.png and the last frame's pictures.
void writeRunFiles(const std::string& dir, const sim::ClosedLoop& loop, const sim::RunMetrics& m,
                   const Config& config) {
  orThrow(io::writeFileAtomic(dir + "/metrics.json", io::metricsJson(m)));
  orThrow(io::writePng(dir + "/path.png", io::drawPath(loop)));
  orThrow(io::writePng(dir + "/model.png", io::drawSimModel(loop)));
  if (loop.hasFrame()) writeLastFrame(dir, loop, config);
}

// Run r: its world and light, its table (once calibrated, or trained on the
// world), the loop to its end with the video and recording, then its files.
sim::RunMetrics simulateRun(const SimArgs& args, const Config& config, const SimSetup& setup, int r,
                            bool tty, LiveServer* view) {
  const unsigned seed = args.seed + static_cast<unsigned>(r);
  sim::World world = worldFor(args, config, seed, r, setup.robot);
  // The room's lights (and a floor texture), unless the world has its own.
  sim::addRandomLighting(world.scene, seed * 31u + 7u, setup.hard);
  sim::SimOptions options = setup.base;
  const ColorTable table =
      setup.calibrated ? *setup.calibrated : orThrow(sim::trainOnWorld(config, world, options));
  options.seconds = args.seconds;
  options.seed = seed;
  options.robot = setup.robot;
  std::unique_ptr<sim::ClosedLoop> loop =
      orThrow(sim::ClosedLoop::create(config, table, world, options));
  const std::string dir =
      args.runs == 1 ? args.output : args.output + "/run_" + std::to_string(seed);
  OutputFolder folder(dir);  // removed again if this run fails before writing into it
  // The video: every 5th camera frame, played at 25 fps (5x real time).
  io::SimVideo video;
  const bool with_video = r < args.videos;
  if (with_video) orThrow(video.open(dir + "/video.avi", 25.0));
  std::unique_ptr<io::SonarRecorder> recorder;
  if (args.record) {
    recorder = orThrow(io::SonarRecorder::open(dir + "/record", config, table, options.vision_hz));
    loop->setObserver(recorder.get());
  }
  stepToEnd(*loop, with_video ? &video : nullptr, args, r, seed, tty, view);
  const sim::RunMetrics m = loop->metrics();
  if (recorder) orThrow(recorder->close());
  loop->renderFullFrame();  // for the pictures of the last frame
  if (with_video) orThrow(video.close());
  writeRunFiles(dir, *loop, m, config);
  if (tty) std::fprintf(stderr, "\r\033[K");
  // Clearance: how near the body came to an obstacle without touching it (a
  // touch is a collision); under a centimetre in mm, so that a near miss does
  // not read "0.000 m" beside "0 collisions".
  char clearance[64];
  if (m.min_clearance_m >= 1e8) {
    std::snprintf(clearance, sizeof clearance, "no obstacle in the world");
  } else if (m.min_clearance_m < 0.01) {
    std::snprintf(clearance, sizeof clearance, "min clearance %.1f mm", 1000 * m.min_clearance_m);
  } else {
    std::snprintf(clearance, sizeof clearance, "min clearance %.3f m", m.min_clearance_m);
  }
  std::printf(
      "run %d (seed %u): %.0f s, %d collisions, coverage %.0f%%, %.1f m at %.2f m/s, "
      "%s, range error median %.3f m / p95 %.3f m\n",
      r + 1, seed, m.seconds, m.collisions, 100 * m.coverage, m.distance_m, m.mean_speed_mps,
      clearance, m.range_error_median_m, m.range_error_p95_m);
  folder.keep();
  return m;
}

void runSim(const SimArgs& args) {
  checkSimArgs(args);
  SimSetup setup;
  setEffects(args, setup);
  const io::LoadedConfig loaded = loadConfigOrThrow(args.config);  // default: the paper's robot
  const Config& config = loaded.config;
  checkCameraAboveFloor(config);
  setup.robot = robotFor(args, config);
  // No folder yet: the first run creates it (with its own) once its world is
  // read and checked, so a bad world writes nothing.
  const bool tty = stderrIsTty();
  // The colour table: calibrated once, or (--train-on-world) on each run's own world.
  if (!args.train_on_world) setup.calibrated = calibrate(args, config, setup.hard, tty);
  std::vector<sim::RunMetrics> all;
  const auto wall0 = std::chrono::steady_clock::now();
  // The live view: every run in turn, at the pace of simulated time.
  const std::unique_ptr<LiveServer> view = LiveServer::start(args.serve, config, "vsonar sim");
  for (int r = 0; r < args.runs; ++r)
    all.push_back(simulateRun(args, config, setup, r, tty, view.get()));
  orThrow(io::writeFileAtomic(args.output + "/summary.json", io::summaryJson(all)));
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const double factor = args.seconds * args.runs / wall;
  std::printf("simulated %.0f s in %.1f s (%.*fx real time); wrote %s/summary.json\n",
              args.seconds * args.runs, wall, factor < 10 ? 1 : 0, factor, args.output.c_str());
  const std::string first =
      args.runs == 1 ? args.output : args.output + "/run_" + std::to_string(args.seed);
  std::printf(
      "look at %s/path.png (the path, Figure 7), model.png (the radial model, Figure 6), "
      "camera.png (the last frame, Figure 1)%s\n",
      first.c_str(), args.videos > 0 ? " and video.avi" : "");
}

}  // namespace

void addSimCommand(CLI::App& app) {
  auto args = std::make_shared<SimArgs>();
  CLI::App* cmd = app.add_subcommand(
      "sim",
      "The closed loop in the built-in simulator: a robot wanders a world (default: the paper's "
      "4.2 m x 2.7 m arena with random clutter from the seed) on vision alone, with the config's "
      "camera, model and wander behaviour (default config: config/robocup_aibo.yaml). The camera "
      "is rendered as real light makes it (1-3 area lights with soft shadows, random brightness "
      "and colour temperature, a light that changes during the run, automatic exposure that "
      "lags, floor texture, noise; --without switches effects off) and the colour table is "
      "calibrated once on other scenes in other light (--train-on-world: on the run's own). Writes "
      "DIR/summary.json and, per run (DIR itself for one run, DIR/run_SEED for several), "
      "metrics.json, path.png (the paper's Figure 7), model.png (Figure 6), camera.png (Figure 1), "
      "video.avi, and the last frame with its exact labels (frame.png, frame_labels.png: what "
      "vsonar train --image --labels takes). Never opens a window");
  addConfigOptions(*cmd, args->config);
  cmd->get_option("--config")
      ->description("Robot config YAML (default: config/robocup_aibo.yaml, the paper's AIBO)");
  cmd->add_option("--seconds", args->seconds, "Simulated seconds per run")->capture_default_str();
  cmd->add_option("--seed", args->seed, "Seed of the first run (clutter, noise)")
      ->capture_default_str();
  cmd->add_option("--runs", args->runs, "Runs, seeds seed .. seed + runs - 1")
      ->capture_default_str();
  CLI::Option* world =
      cmd->add_option("--world", args->world,
                      "A world file (config/worlds/*.yaml, docs/worlds.md); default: the paper's "
                      "arena with random clutter from the seed");
  cmd->add_option("--obstacles", args->obstacles, "Random obstacles in the default arena")
      ->capture_default_str()
      ->excludes(world);
  cmd->add_option("--moving-robots", args->moving_robots,
                  "Robots walking to and fro in the default arena")
      ->capture_default_str()
      ->excludes(world);
  cmd->add_option("--mats", args->mats,
                  "Mats of other floor colours in the default arena (grey, beige, blue-grey, dark "
                  "green, brown, light grey: flat, 0.5-1.6 m by 0.4-1.2 m, anywhere on the "
                  "carpet), which the "
                  "colour table may read as obstacles; the rest of the arena stays as without them")
      ->capture_default_str()
      ->excludes(world);
  cmd->add_option("--video", args->videos,
                  "Write video.avi (camera with scan lines | world from above | radial model, 5x "
                  "real time) for the first N runs; 0: none")
      ->capture_default_str();
  cmd->add_option("--head-pan-deg", args->robot.head_pan_amplitude_deg,
                  "The head's scan pattern: it pans +-this many degrees ...")
      ->capture_default_str();
  cmd->add_option("--head-period-s", args->robot.head_pan_period_s,
                  "... once left and right in this many seconds (0: looks straight ahead)")
      ->capture_default_str();
  cmd->add_option(
         "--odometry-noise", args->robot.odometry_noise,
         "Odometry error: each step's translation and rotation are scaled by 1 + N(0, this)")
      ->capture_default_str();
  cmd->add_option("--without", args->without,
                  "Effects of the hard renderer to switch off, comma separated: shadows, lights, "
                  "brightness, colour, texture, antialias, blur, vignetting, gamma, noise, "
                  "auto-camera (automatic exposure / white balance that lag), light-changes (the "
                  "light dims and brightens during a run), or all (the plain renderer of issue 5)")
      ->delimiter(',');
  cmd->add_flag("--train-on-world", args->train_on_world,
                "Train the colour table on each run's own world and light (perfect labels, the "
                "same light) instead of calibrating once on other scenes");
  cmd->add_option("--calibration-scenes", args->calibration_scenes,
                  "How many random hard scenes (other rooms, other light) the table is trained on")
      ->capture_default_str();
  cmd->add_option("--calibration-seed", args->calibration_seed,
                  "Seed of the first calibration scene")
      ->capture_default_str();
  cmd->add_option("--deliver-every", args->deliver_every,
                  "Frame starvation: the sonar gets one camera frame in N (a busy CPU)")
      ->capture_default_str();
  cmd->add_option("--frame-latency", args->frame_latency_s,
                  "Frame starvation: each frame reaches the sonar this many seconds after it was "
                  "taken (a slow camera), with its own stamp")
      ->capture_default_str();
  cmd->add_flag("--record", args->record,
                "Also write what the sonar loop got and answered to DIR/record (per run): "
                "whole camera frames as raw YUYV (frames/*.yuyv, replayed exactly) and as a plain "
                "video (camera.avi, MJPEG: any player, vsonar run --input as it is), poses.jsonl, "
                "odometry.csv, config.yaml, table.tm and sonar.jsonl, for vsonar run to replay "
                "(README: Replay a simulated run)");
  addServeOptions(*cmd, args->serve);
  cmd->add_flag("--headless", args->headless, "No window (accepted for SPEC; there is none)");
  cmd->add_option("-o,--output", args->output, "Output folder")->required();
  cmd->callback([args] { runSim(*args); });
}

}  // namespace vsonar::tools
