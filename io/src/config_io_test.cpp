#include "vsonar/io/config_io.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "test_paths.hpp"
#include "vsonar/angles.hpp"
#include "vsonar/io/file_util.hpp"

namespace vsonar::io {
namespace {

namespace fs = std::filesystem;
using vsonar::testing::ScratchDir;
using vsonar::testing::sourceDir;

void expectError(const Result<Config>& r, const std::string& part) {
  ASSERT_FALSE(r.ok()) << "expected an error containing: " << part;
  EXPECT_NE(r.error().find(part), std::string::npos) << r.error();
}

TEST(ShippedConfigs, EveryPresetLoadsAndValidates) {
  // The presets, and the configs of the real-image examples (docs/real_data.md).
  int presets = 0, examples = 0;
  for (const char* dir : {"/config", "/examples/real"}) {
    for (const auto& e : fs::directory_iterator(sourceDir() + dir)) {
      if (e.path().extension() != ".yaml") continue;
      const Result<LoadedConfig> c = loadConfig(e.path().string(), {});
      ASSERT_TRUE(c.ok()) << c.error();
      EXPECT_FALSE(c->config.colors.classes.empty()) << e.path();
      EXPECT_FALSE(c->config.objects.floor_classes.empty()) << e.path();
      ++(std::string(dir) == "/config" ? presets : examples);
    }
  }
  EXPECT_GE(presets, 2);
  EXPECT_GE(examples, 2);  // TORSO-21's turf, the MSL fisheye
}

TEST(ShippedConfigs, RobocupPresetHasThePapersClassesAndObjects) {
  const Config c = loadConfig(sourceDir() + "/config/robocup_aibo.yaml", {}).value().config;
  for (const char* name :
       {"unknown", "floor_green", "white", "orange", "cyan", "yellow", "red", "blue"}) {
    EXPECT_GE(classId(c.colors, name), 0) << name;
  }
  std::vector<std::string> types;
  for (const ObjectRule& r : c.objects.types) types.push_back(r.name);
  EXPECT_EQ(types, (std::vector<std::string>{"wall", "stripe", "unknown_obstacle", "red_robot",
                                             "blue_robot", "ball", "cyan_goal", "yellow_goal"}));
  EXPECT_NEAR(c.camera.pose.rpy[1], 20.0 * kDeg, 1e-12);  // rpy_deg
}

TEST(ConfigYaml, PrintedConfigLoadsBackUnchanged) {
  for (const char* preset : {"robocup_aibo.yaml", "generic_indoor.yaml"}) {
    const Config c = loadConfig(sourceDir() + "/config/" + preset, {}).value().config;
    const std::string text = toYaml(c);
    const Result<Config> back = parseConfig(text, "");
    ASSERT_TRUE(back.ok()) << back.error();
    EXPECT_EQ(toYaml(*back), text);
    EXPECT_EQ(back->camera.pose.rpy, c.camera.pose.rpy);  // doubles survive exactly
  }
  const Config defaults;  // (a named one: GCC 12 warns of a temporary's vector)
  EXPECT_EQ(toYaml(parseConfig("", "").value()), toYaml(defaults));
}

// Issue 15: values the loader takes (.inf for "never a jump") print as YAML
// reads them, so print-config loads back and further --sets still apply.
TEST(ConfigYaml, InfinitePrintsAsYamlAndLoadsBack) {
  const Result<Config> c = parseConfig("model: {max_odometry_step_m: .inf, max_gap_m: .inf}\n", "");
  ASSERT_TRUE(c.ok()) << c.error();
  const std::string text = toYaml(*c);
  EXPECT_NE(text.find("max_odometry_step_m: .inf"), std::string::npos) << text;
  const Result<Config> back = parseConfig(text, "");
  ASSERT_TRUE(back.ok()) << back.error();
  EXPECT_TRUE(std::isinf(back->model.max_odometry_step_m));
  const Result<Config> set = applySet(*c, "scan.max_range_m=5", "/cwd");
  ASSERT_TRUE(set.ok()) << set.error();
  EXPECT_TRUE(std::isinf(set->model.max_gap_m));
  EXPECT_EQ(set->scan.max_range_m, 5.0);
}

// Issue 15: a key that is not a name is an error with its place, not
// yaml-cpp's "bad conversion".
TEST(ConfigYaml, AKeyThatIsNotANameIsAClearError) {
  expectError(parseConfig("scan: {[1, 2]: 3}\n", ""), "scan: a key must be a name");
  expectError(parseConfig("{a: 1}: 3\n", ""), "the top level: a key must be a name");
}

TEST(ConfigYaml, UnknownKeysAreRejectedWithTheirPath) {
  expectError(parseConfig("colors:\n  training:\n    decay_rat: 0.5\n", ""),
              "colors.training.decay_rat: unknown key");
  expectError(parseConfig("colours: {}\n", ""), "colours: unknown key");
  expectError(parseConfig("colors:\n  classes:\n    - {name: a, colour: [1, 2, 3]}\n", ""),
              "colors.classes[0].colour: unknown key");
}

TEST(ConfigYaml, WrongTypesNameTheKeyAndWhatWasExpected) {
  expectError(parseConfig("colors: {training: {decay_rate: fast}}\n", ""),
              "colors.training.decay_rate: expected a number, got 'fast'");
  expectError(parseConfig("camera: {pose: {xyz: [1, 2]}}\n", ""),
              "camera.pose.xyz: expected 3 numbers");
  expectError(parseConfig("colors: {classes: [{name: a, display_rgb: [1, 2, 300]}]}\n", ""),
              "colors.classes[0].display_rgb[2]: expected an integer 0..255");
  expectError(parseConfig("objects: {types: [{name: a, k: 2.5}]}\n", ""),
              "objects.types[0].k: expected an integer");
  expectError(parseConfig("colors: [1, 2]\n", ""), "colors: expected a mapping");
  expectError(parseConfig("colors: {table: [a]}\n", ""), "colors.table: expected a file path");
  expectError(parseConfig("colors: {\n", "", "x.yaml"), "x.yaml: not valid YAML");
  expectError(parseConfig("camera: {pose: {rpy: [0, 0, 0], rpy_deg: [0, 1, 0]}}\n", ""),
              "not both");
}

TEST(ConfigYaml, RelativePathsResolveAgainstTheConfigFolder) {
  const Config c =
      parseConfig("colors: {table: tables/field.tm, col: /abs/x.col}\n", "/robot/cfg").value();
  EXPECT_EQ(c.colors.table, "/robot/cfg/tables/field.tm");
  EXPECT_EQ(c.colors.col, "/abs/x.col");
}

TEST(ConfigSet, OverridesNestedKeysSequenceItemsAndDegrees) {
  const Config base = loadConfig(sourceDir() + "/config/robocup_aibo.yaml", {}).value().config;
  Config c = applySet(base, "camera.pose.rpy=[0,0.35,0]", "/cwd").value();
  EXPECT_DOUBLE_EQ(c.camera.pose.rpy[1], 0.35);
  c = applySet(c, "camera.pose.rpy_deg=[0,45,0]", "/cwd").value();
  EXPECT_NEAR(c.camera.pose.rpy[1], kPi / 4, 1e-12);
  c = applySet(c, "colors.classes.2.confidence=0.9", "/cwd").value();
  EXPECT_DOUBLE_EQ(c.colors.classes[2].confidence, 0.9);
  c = applySet(c, "colors.table=my.tm", "/cwd").value();
  EXPECT_EQ(c.colors.table, "/cwd/my.tm");
  c = applySet(c, "objects.floor_classes=[floor_green, white]", "/cwd").value();
  EXPECT_EQ(c.objects.floor_classes, (std::vector<std::string>{"floor_green", "white"}));
  // Everything not set stays: with the five keys put back, the whole config
  // is the one loaded, key for key.
  EXPECT_NE(toYaml(c), toYaml(base));
  Config back = c;
  back.camera.pose.rpy = base.camera.pose.rpy;
  back.colors.classes[2].confidence = base.colors.classes[2].confidence;
  back.colors.table = base.colors.table;
  back.objects.floor_classes = base.objects.floor_classes;
  EXPECT_EQ(toYaml(back), toYaml(base));
  // And a set of a key to its own value changes nothing.
  const Config same =
      applySet(base, "scan.max_range_m=" + std::to_string(base.scan.max_range_m), "/cwd").value();
  EXPECT_EQ(toYaml(same), toYaml(base));
}

TEST(ConfigSet, BadAssignmentsAreRejectedAndNothingChanges) {
  const Config base;
  expectError(applySet(base, "colors.training.decay_rat=0.4", ""),
              "--set colors.training.decay_rat: colors.training.decay_rat: unknown key");
  expectError(applySet(base, "colors.nothing.deeper=1", ""), "unknown key colors.nothing");
  expectError(applySet(base, "colors.training.decay_rate=abc", ""),
              "colors.training.decay_rate: expected a number, got 'abc'");
  expectError(applySet(base, "camera.pose.rpy=[0,1]", ""), "camera.pose.rpy: expected 3 numbers");
  expectError(applySet(base, "colors.classes.0.name=x", ""), "has no item 0");
  expectError(applySet(base, "noequals", ""), "expected path.to.key=VALUE");
  expectError(applySet(base, "=3", ""), "expected path.to.key=VALUE");
}

TEST(LoadConfig, SortsErrorsIntoFileAndCommandLine) {
  ScratchDir dir;
  ASSERT_TRUE(writeFileAtomic(dir / "bad.yaml", "colors: {bogus: 1}\n").ok());
  ConfigErrorKind kind = ConfigErrorKind::kNone;
  Result<LoadedConfig> r = loadConfig(dir / "bad.yaml", {}, &kind);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(kind, ConfigErrorKind::kFile);
  EXPECT_NE(r.error().find("bad.yaml: colors.bogus: unknown key"), std::string::npos) << r.error();

  r = loadConfig("", {"colors.bogus=1"}, &kind);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(kind, ConfigErrorKind::kUsage);

  r = loadConfig(dir / "missing.yaml", {}, &kind);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(kind, ConfigErrorKind::kFile);

  // A class referenced by a rule but not defined.
  ASSERT_TRUE(writeFileAtomic(dir / "undef.yaml",
                              "colors: {classes: [{name: unknown}]}\n"
                              "objects: {types: [{name: ball, ok: [orange], best: orange}]}\n")
                  .ok());
  r = loadConfig(dir / "undef.yaml", {}, &kind);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("objects.types[0].ok[0]: class 'orange' is not defined"),
            std::string::npos)
      << r.error();
}

TEST(LoadConfig, ClassesFromAColFile) {
  ScratchDir dir;
  ASSERT_TRUE(writeFileAtomic(dir / "c.col",
                              "0 (1 1 1) \"unclassified\" 8 1\n1 (0 200 0) \"green\" 8 0.75\n")
                  .ok());
  const Result<LoadedConfig> r = loadConfig("", {"colors.col=" + (dir / "c.col")});
  ASSERT_TRUE(r.ok()) << r.error();
  ASSERT_EQ(r->config.colors.classes.size(), 2u);
  EXPECT_EQ(r->config.colors.classes[1].name, "green");
  EXPECT_EQ(unknownClassId(r->config.colors), 0);
  const Result<LoadedConfig> both =
      loadConfig(sourceDir() + "/config/robocup_aibo.yaml", {"colors.col=" + (dir / "c.col")});
  ASSERT_FALSE(both.ok());
  EXPECT_NE(both.error().find("not both"), std::string::npos);
}

}  // namespace
}  // namespace vsonar::io

namespace vsonar::io {
namespace {

// A camera_info file as ROS's camera_calibration_parsers writes it.
constexpr const char* kCameraInfo = R"(image_width: 640
image_height: 480
camera_name: narrow_stereo
camera_matrix:
  rows: 3
  cols: 3
  data: [520.1, 0, 321.3, 0, 519.4, 238.6, 0, 0, 1]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [-0.21, 0.045, 0.0003, -0.0004, 0]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]
projection_matrix:
  rows: 3
  cols: 4
  data: [430.2, 0, 325.1, 0, 0, 480.6, 238.2, 0, 0, 0, 1, 0]
)";

TEST(CameraInfoConfig, LoadsARosCameraInfoFileRelativeToTheConfig) {
  vsonar::testing::ScratchDir dir;
  std::filesystem::create_directories(dir.path() / "calib");
  ASSERT_TRUE(writeFileAtomic(dir / "calib/cam.yaml", kCameraInfo).ok());
  ASSERT_TRUE(writeFileAtomic(dir / "robot.yaml", "camera: {camera_info: calib/cam.yaml}\n").ok());
  const Result<LoadedConfig> r = loadConfig(dir / "robot.yaml", {});
  ASSERT_TRUE(r.ok()) << r.error();
  const CameraInfo& info = r->config.camera.camera_info;
  EXPECT_EQ(info.image_width, 640);
  EXPECT_EQ(info.camera_name, "narrow_stereo");
  const CameraIntrinsics k = toIntrinsics(info).value();
  EXPECT_DOUBLE_EQ(k.fx, 520.1);
  EXPECT_DOUBLE_EQ(k.cy, 238.6);
  EXPECT_EQ(k.distortion, DistortionModel::kPlumbBob);
  EXPECT_EQ(k.coefficients.size(), 5u);
  // The printed config holds the keys inline and loads back the same.
  const Result<Config> back = parseConfig(toYaml(r->config), "");
  ASSERT_TRUE(back.ok()) << back.error();
  EXPECT_EQ(toYaml(*back), toYaml(r->config));
}

// Issue 16: print-config leaves out what vsonar does not use and a reader
// assumes anyway: P = [K | 0] and R = I (a P of its own is kept, above). Read
// back, a camera_info without P has [K | 0].
TEST(CameraInfoConfig, PrintsNoUnusedProjectionOrRectification) {
  const Config preset = loadConfig(sourceDir() + "/config/robocup_aibo.yaml", {}).value().config;
  const std::string yaml = toYaml(preset);
  EXPECT_EQ(yaml.find("projection_matrix"), std::string::npos) << yaml;
  EXPECT_EQ(yaml.find("rectification_matrix"), std::string::npos);
  EXPECT_NE(yaml.find("camera_matrix"), std::string::npos);
  const Config wide =
      loadConfig(sourceDir() + "/config/robocup_aibo.yaml",
                 {"camera.camera_info.camera_matrix.data=[300, 0, 160, 0, 300, 120, 0, 0, 1]"})
          .value()
          .config;
  // --set keeps the P it had (the built-in default): still not printed.
  EXPECT_EQ(toYaml(wide).find("projection_matrix"), std::string::npos);
  // A camera_info map given without P reads as [K | 0].
  const Config inline_k =
      parseConfig("camera: {camera_info: {image_width: 320, image_height: 240, camera_matrix: "
                  "{rows: 3, cols: 3, data: [300, 0, 160, 0, 300, 120, 0, 0, 1]}}}\n",
                  "")
          .value();
  EXPECT_EQ(inline_k.camera.camera_info.projection_matrix.data,
            (std::vector<double>{300, 0, 160, 0, 0, 300, 120, 0, 0, 0, 1, 0}));
  const Config back = parseConfig(yaml, "").value();
  EXPECT_EQ(toYaml(back), yaml);
  // Review finding: --set still reaches P and R key by key.
  const Result<LoadedConfig> set =
      loadConfig(sourceDir() + "/config/robocup_aibo.yaml",
                 {"camera.camera_info.projection_matrix.data=[1,0,2,0,0,1,3,0,0,0,1,0]",
                  "camera.camera_info.rectification_matrix.data=[1,0,0,0,1,0,0,0,1]"});
  ASSERT_TRUE(set.ok()) << set.error();
  EXPECT_EQ(set->config.camera.camera_info.projection_matrix.data[2], 2.0);
  EXPECT_NE(toYaml(set->config).find("projection_matrix"), std::string::npos) << "its own P";
}

TEST(CameraInfoConfig, BadCameraInfoIsAClearError) {
  vsonar::testing::ScratchDir dir;
  ASSERT_TRUE(writeFileAtomic(dir / "notinfo.yaml", "some: [other, file]\n").ok());
  ASSERT_TRUE(writeFileAtomic(dir / "a.yaml", "camera: {camera_info: notinfo.yaml}\n").ok());
  Result<LoadedConfig> r = loadConfig(dir / "a.yaml", {});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("is not a camera_info file"), std::string::npos) << r.error();
  ASSERT_TRUE(writeFileAtomic(dir / "b.yaml", "camera: {camera_info: missing.yaml}\n").ok());
  r = loadConfig(dir / "b.yaml", {});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("cannot read camera_info file"), std::string::npos) << r.error();
  // Coefficients of the wrong count for the model, and a matrix of the wrong shape.
  r = loadConfig("", {"camera.camera_info.distortion_model=equidistant"});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("equidistant needs 4 distortion coefficients"), std::string::npos)
      << r.error();
  r = loadConfig("", {"camera.camera_info.camera_matrix.data=[1, 2, 3]"});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("camera_matrix: rows x cols is 3x3 but data holds 3"), std::string::npos)
      << r.error();
  r = loadConfig("", {"camera.camera_info.distortion_model=rational_polynomial"});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("not supported"), std::string::npos) << r.error();
}

}  // namespace
}  // namespace vsonar::io
