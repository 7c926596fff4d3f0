// vsonar dataset: random scenes of the hard renderer with their exact truth
// (SPEC §4, docs/dataset.md): NAME.png, NAME_labels.png, NAME.json per scene.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <regex>

#include "cli_parse.hpp"
#include "command.hpp"
#include "vsonar/io/dataset_io.hpp"
#include "vsonar/io/file_util.hpp"
#include "vsonar/sim_io/world_io.hpp"
#include "vsonar/sim/hard_scene.hpp"

namespace vsonar::tools {
namespace {

namespace fs = std::filesystem;

struct DatasetArgs {
  ConfigArgs config;
  int scenes = 0;
  unsigned seed = 1;
  std::string world;
  std::string size;
  std::vector<std::string> without;
  bool force = false;
  std::string output;
};

void runDataset(const DatasetArgs& args) {
  if (args.scenes < 1 || args.scenes > 100000) throw UsageError("--scenes must be 1..100000");
  const Result<sim::Effects> effects = sim::Effects::without(args.without);
  if (!effects) throw UsageError("--without: " + effects.error());
  Config config = loadConfigOrThrow(args.config).config;
  checkCameraAboveFloor(config);
  if (!args.size.empty()) {
    const Result<io::ImageSize> size = parseImageSize(args.size);
    if (!size) throw UsageError("--size: " + size.error());
    config.camera.camera_info =
        cameraInfoAtSize(config.camera.camera_info, size->width, size->height);
  }
  const CameraModel model =
      orThrow(CameraModel::create(orThrow(toIntrinsics(config.camera.camera_info))));
  const Eigen::Isometry3d mount =
      orThrow(poseFromXyzRpy(config.camera.pose.xyz, config.camera.pose.rpy));
  const sim::SceneRoles roles = orThrow(sim::SceneRoles::fromConfig(config));
  sim::HardSceneOptions options;
  effects->apply(options);
  if (!args.world.empty())
    (void)orThrow(io::loadWorld(args.world, args.seed));  // fails before writing
  // The folder: new or empty, unless --force.
  std::error_code ec;
  if (fs::exists(args.output, ec)) {
    if (!fs::is_directory(args.output, ec))
      throw RuntimeError(args.output + ": exists and is not a folder");
    if (!fs::is_empty(args.output, ec) && !args.force)
      throw RuntimeError(args.output +
                         ": exists and is not empty (use --force to write the scenes into it)");
  }
  OutputFolder folder(args.output);  // removed again if nothing gets into it
  // --force: an earlier dataset's scenes go, so that the folder holds these only.
  static const std::regex scene_file(R"(^scene_\d{4,}(_labels)?\.(png|json)$)");
  for (const fs::directory_entry& d : fs::directory_iterator(args.output, ec))
    if (std::regex_match(d.path().filename().string(), scene_file)) fs::remove(d.path(), ec);

  std::vector<std::string> names;
  for (const ColorClass& k : config.colors.classes) names.push_back(k.name);
  const bool tty = stderrIsTty();
  std::vector<std::uint8_t> rgb, labels;
  int rays_in_view = 0;
  std::array<int, kNumTruthKinds> kinds{};
  for (int i = 0; i < args.scenes; ++i) {
    const unsigned seed = args.seed + static_cast<unsigned>(i);
    sim::HardScene hs;
    if (args.world.empty()) {
      hs = sim::randomHardScene(roles, mount, seed, options);
    } else {
      const io::LoadedWorld world = orThrow(io::loadWorld(args.world, seed));
      hs = sim::randomView(world.world, mount, seed, options);
    }
    effects->apply(hs.render);
    sim::SceneConditions conditions;
    sim::renderHardScene(hs, model, names, rgb, labels, &conditions);
    io::DatasetScene scene;
    char name[32];
    std::snprintf(name, sizeof name, "scene_%04d", i);
    scene.name = name;
    scene.image = scene.name + ".png";
    scene.labels = scene.name + "_labels.png";
    scene.seed = seed;
    scene.camera_info = config.camera.camera_info;
    const Eigen::Vector3d t = hs.robot_T_camera.translation();
    const Eigen::Matrix3d R = hs.robot_T_camera.linear();
    // Fixed-axis roll, pitch, yaw of R = Rz(yaw) Ry(pitch) Rx(roll).
    scene.xyz = {t.x(), t.y(), t.z()};
    scene.rpy = {std::atan2(R(2, 1), R(2, 2)), std::asin(std::clamp(-R(2, 0), -1.0, 1.0)),
                 std::atan2(R(1, 0), R(0, 0))};
    scene.classes = config.colors.classes;
    scene.angle_increment_rad = config.scan.angleIncrementRad();
    scene.truth = orThrow(sim::hardSceneTruth(hs, model, config.scan));
    scene.conditions = {{"brightness", {conditions.brightness}},
                        {"light_temperatures_k", conditions.light_temperatures_k},
                        {"ambient", {conditions.ambient}},
                        {"auto_exposure", {conditions.auto_exposure ? 1.0 : 0.0}},
                        {"exposure", {conditions.exposure}},
                        {"white_balance",
                         {conditions.white_balance.x(), conditions.white_balance.y(),
                          conditions.white_balance.z()}},
                        {"noise_sigma", {conditions.noise_sigma}},
                        {"mats", {double(conditions.mats)}},
                        {"lines", {double(conditions.lines)}},
                        {"tape", {double(conditions.tape)}},
                        {"obstacles", {double(conditions.obstacles)}},
                        {"robots", {double(conditions.robots)}}};
    const std::string base = args.output + "/" + scene.name;
    orThrow(io::writePng(base + ".png", io::RgbImage{model.width(), model.height(), rgb}));
    orThrow(io::writePng(
        base + "_labels.png",
        io::renderLabels(labels, model.width(), model.height(), config.colors.classes)));
    orThrow(io::writeFileAtomic(base + ".json", io::datasetSceneJson(scene)));
    for (const RayTruth& r : scene.truth.rays) {
      rays_in_view += r.in_view;
      for (const TruthObject& o : r.objects) kinds[static_cast<std::size_t>(o.kind)] += o.seen;
    }
    if (tty) std::fprintf(stderr, "\rvsonar dataset: scene %d/%d", i + 1, args.scenes);
  }
  if (tty) std::fprintf(stderr, "\r\033[K");
  std::printf("wrote %d scenes (%dx%d, seeds %u..%u) to %s: %d rays in view; true objects seen:",
              args.scenes, model.width(), model.height(), args.seed,
              args.seed + static_cast<unsigned>(args.scenes) - 1, args.output.c_str(),
              rays_in_view);
  for (int k = 0; k < kNumTruthKinds; ++k)
    if (kinds[static_cast<std::size_t>(k)] > 0)
      std::printf(" %s %d", truthKindName(static_cast<TruthKind>(k)),
                  kinds[static_cast<std::size_t>(k)]);
  std::printf("\n");
  folder.keep();
}

}  // namespace

void addDatasetCommand(CLI::App& app) {
  auto args = std::make_shared<DatasetArgs>();
  CLI::App* cmd = app.add_subcommand(
      "dataset",
      "Render N random scenes as hard as real light makes them (soft shadows from 1-3 area lights, "
      "brightness 0.5-1.5x, colour temperature, floor texture and mats, lines at every angle, "
      "tape, obstacles of every hue, automatic exposure that lags, noise) with their exact truth: "
      "DIR/NAME.png, NAME_labels.png (classes in display_rgb, for vsonar train --labels) and "
      "NAME.json (camera and truth per ground ray of the config's scan; docs/dataset.md). "
      "Score a table on them with vsonar eval");
  addConfigOptions(*cmd, args->config);
  cmd->get_option("--config")
      ->description("Robot config YAML: classes, camera, scan (default: config/robocup_aibo.yaml)");
  cmd->add_option("--scenes", args->scenes, "Number of scenes")->required();
  cmd->add_option("--seed", args->seed, "Seed of the first scene (scene i has seed + i)")
      ->capture_default_str();
  cmd->add_option("--world", args->world,
                  "A world file (docs/worlds.md): random views of it in random light instead of "
                  "random fields");
  cmd->add_option("--size", args->size,
                  "Camera image size WIDTHxHEIGHT (the config's camera scaled, same horizontal "
                  "field of view)");
  cmd->add_option("--without", args->without,
                  "Effects to switch off, comma separated: shadows, lights, brightness, colour, "
                  "texture, mats, lines, tape, hard-colours, auto-camera, antialias, blur, "
                  "vignetting, gamma, noise, or all (the first simulator's plain scenes)")
      ->delimiter(',');
  cmd->add_flag("--force", args->force,
                "Write into a folder that is not empty (an earlier dataset's scene_NNNN files "
                "in it are removed first; other files stay)");
  cmd->add_option("-o,--output", args->output, "Output folder")->required();
  cmd->callback([args] { runDataset(*args); });
}

}  // namespace vsonar::tools
