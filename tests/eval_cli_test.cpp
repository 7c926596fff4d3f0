// `vsonar dataset` and `vsonar eval` end to end (issue 12): the files they
// write, the scores they give good and bad tables, label-only folders, and
// every bad input named in the issue.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "../io/src/test_paths.hpp"
#include "cli_runner.hpp"
#include "vsonar/io/file_util.hpp"
#include "vsonar/io/config_io.hpp"
#include "vsonar/io/image_io.hpp"
#include "vsonar/scan_lines.hpp"

namespace vsonar {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::CommandRun;
using testing::slurp;
using testing::vsonar;
using vsonar::testing::ScratchDir;
using vsonar::testing::sourceDir;

const std::string kConfig = sourceDir() + "/config/robocup_aibo.yaml";

// Scenes of the hard renderer: made once for the tests of this file.
class DatasetCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new ScratchDir();
    const CommandRun train = vsonar(*dir_, "dataset --scenes 5 --seed 100 -o " + (*dir_ / "train"));
    ASSERT_EQ(train.code, 0) << train.err;
    const CommandRun test = vsonar(*dir_, "dataset --scenes 6 --seed 11 -o " + (*dir_ / "test"));
    ASSERT_EQ(test.code, 0) << test.err;
    const CommandRun table = vsonar(*dir_, "train --config " + kConfig + " --dataset " +
                                               (*dir_ / "train") + " -o " + (*dir_ / "good.tm"));
    ASSERT_EQ(table.code, 0) << table.err;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static std::string path(const std::string& name) { return *dir_ / name; }
  static std::string evalArgs(const std::string& table, const std::string& folder) {
    return "eval --config " + kConfig + " --set colors.table=" + table + " " + folder;
  }
  static ScratchDir* dir_;
};
ScratchDir* DatasetCli::dir_ = nullptr;

TEST_F(DatasetCli, WritesEachSceneWithItsCameraAndTruth) {
  for (const char* f :
       {"scene_0000.png", "scene_0000_labels.png", "scene_0000.json", "scene_0005.json"})
    EXPECT_TRUE(fs::exists(path("test/") + f)) << f;
  EXPECT_FALSE(fs::exists(path("test/scene_0006.json")));
  const json s = json::parse(slurp(path("test/scene_0002.json")));
  EXPECT_EQ(s["format"], "vsonar-dataset-scene");
  EXPECT_EQ(s["image"], "scene_0002.png");
  EXPECT_EQ(s["seed"], 13);
  for (const char* k : {"image_width", "image_height", "camera_matrix", "distortion_model",
                        "distortion_coefficients", "projection_matrix"})
    EXPECT_TRUE(s["camera"]["camera_info"].contains(k)) << k;
  EXPECT_EQ(s["camera"]["pose"]["xyz"].size(), 3u);
  EXPECT_EQ(s["camera"]["pose"]["rpy"].size(), 3u);
  EXPECT_EQ(s["classes"].size(), 8u);
  ASSERT_EQ(s["rays"].size(), 72u);  // every 5 degrees, in view or not
  int in_view = 0, objects = 0;
  for (const json& r : s["rays"]) {
    if (!r["in_view"]) continue;
    ++in_view;
    EXPECT_LE(r["visible_start_m"].get<double>(), r["visible_end_m"].get<double>());
    for (const auto& [type, o] : r["objects"].items()) {
      ++objects;
      EXPECT_TRUE(o.contains("kind") && o.contains("range_m") && o.contains("seen")) << type;
    }
  }
  EXPECT_GT(in_view, 5);
  EXPECT_GT(objects, 5);
  // The image is the config's camera size; --size makes another.
  EXPECT_EQ(io::readRgbImage(path("test/scene_0000.png")).value().width, 176);
  ScratchDir d;
  const CommandRun big = vsonar(d, "dataset --scenes 1 --size 320x240 -o " + (d / "big"));
  ASSERT_EQ(big.code, 0) << big.err;
  EXPECT_EQ(io::readRgbImage(d / "big/scene_0000.png").value().height, 240);
  EXPECT_EQ(json::parse(slurp(d / "big/scene_0000.json"))["camera"]["camera_info"]["image_width"],
            320);
}

TEST_F(DatasetCli, EvalScoresATableAndDrawsTheWorstScenesFirst) {
  ScratchDir d;
  const CommandRun r = vsonar(
      d, evalArgs(path("good.tm"), path("test")) + " -o " + (d / "eval.json") + " --overlay");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("recall"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("false obstacles"), std::string::npos) << r.out;
  const json e = json::parse(slurp(d / "eval.json"));
  for (const char* k :
       {"scenes", "rays_in_view", "recall", "recall_by_kind", "false_obstacle_rate",
        "lines_as_obstacles", "range_error_median_px", "range_error_p95_px",
        "range_error_median_rel", "range_error_p95_rel", "confusion", "worst_scenes"})
    EXPECT_TRUE(e.contains(k)) << k;
  EXPECT_EQ(e["scenes"], 6);
  EXPECT_EQ(e["truth"], "dataset");
  EXPECT_DOUBLE_EQ(e["match_tolerance"].get<double>(), 0.10);  // a number, the default
  EXPECT_GT(e["recall"].get<double>(), 0.0);
  EXPECT_LT(e["range_error_median_px"].get<double>(), 1.0);  // where it is right, it is exact
  // Every scene lists its errors: as many misses and false reports as it counts.
  int marked_misses = 0, misses = 0, marked_false = 0, false_rays = 0;
  for (const json& sc : e["scene_scores"]) {
    misses += sc["misses"].get<int>();
    false_rays += sc["false_obstacle_rays"].get<int>();
    for (const json& m : sc["marks"]) {
      const std::string what = m["what"];
      marked_misses += what == "missed";
      marked_false += what == "false_obstacle" || what == "line_as_obstacle";
      EXPECT_TRUE(m["range_m"].is_number() || m["range_m"] == "-inf") << m;
      EXPECT_TRUE(m["angle_rad"].is_number()) << m;
    }
  }
  EXPECT_EQ(marked_misses, misses);
  EXPECT_EQ(marked_false, false_rays);
  EXPECT_GT(misses + false_rays, 0);
  // Every miss is counted once under what the table saw there, and printed.
  int seen_as = 0;
  for (const auto& [kind, row] : e["missed_seen_as"].items())
    for (const auto& [cls, n] : row.items()) seen_as += n.get<int>();
  EXPECT_EQ(seen_as, misses);
  if (misses > 0) {
    EXPECT_NE(r.out.find(" seen as: "), std::string::npos) << r.out;
  }
  // Worst first: the first picture is the worst scene's.
  const std::string worst = e["worst_scenes"][0]["name"];
  EXPECT_TRUE(fs::exists(d / ("eval_overlays/001_" + worst + ".png")));
  int pictures = 0;
  for (const auto& f : fs::directory_iterator(d / "eval_overlays"))
    pictures += f.path().extension() == ".png";
  EXPECT_EQ(pictures, 6);
  // A second run replaces its own pictures, and leaves other files alone.
  { std::ofstream(d / "eval_overlays/001_mine.png") << "not ours"; }
  fs::remove(d / "eval_overlays/.vsonar-eval-overlays");
  ASSERT_EQ(
      vsonar(d, evalArgs(path("good.tm"), path("test")) + " -o " + (d / "eval.json") + " --overlay")
          .code,
      0);
  EXPECT_EQ(slurp(d / "eval_overlays/001_mine.png"), "not ours");  // the folder was not marked
  ASSERT_EQ(
      vsonar(d, evalArgs(path("good.tm"), path("test")) + " -o " + (d / "eval.json") + " --overlay")
          .code,
      0);
  EXPECT_FALSE(fs::exists(d / "eval_overlays/001_mine.png"));  // marked now: a previous picture
  const io::RgbImage picture =
      io::readRgbImage(d / ("eval_overlays/001_" + worst + ".png")).value();
  EXPECT_GT(picture.width, 3 * 176);  // three panels
  // The default output is DIR/eval.json.
  ScratchDir copy;
  fs::copy(path("test"), copy / "test");
  ASSERT_EQ(vsonar(copy, evalArgs(path("good.tm"), copy / "test")).code, 0);
  EXPECT_TRUE(fs::exists(copy / "test/eval.json"));
  // ... and eval results in the folder are not taken for scenes the next time.
  ASSERT_EQ(
      vsonar(copy, evalArgs(path("good.tm"), copy / "test") + " -o " + (copy / "test/b.json")).code,
      0);
  EXPECT_EQ(json::parse(slurp(copy / "test/b.json"))["format"], "vsonar-eval");
  ASSERT_EQ(vsonar(copy, evalArgs(path("good.tm"), copy / "test")).code, 0);
  EXPECT_EQ(json::parse(slurp(copy / "test/eval.json"))["scenes"], 6);
}

// Masks with only the floor's pixels labelled: a table that knows nothing but the floor.
void floorOnlyMasks(const std::string& from, const std::string& to) {
  fs::create_directories(to);
  for (const auto& f : fs::directory_iterator(from)) {
    const std::string name = f.path().filename().string();
    if (name.size() < 11 || name.substr(name.size() - 11) != "_labels.png") continue;
    io::RgbImage mask = io::readRgbImage(f.path().string()).value();
    for (std::size_t i = 0; i < mask.rgb.size(); i += 3) {
      const bool floor = mask.rgb[i] == 0 && mask.rgb[i + 1] == 160 && mask.rgb[i + 2] == 0;
      if (!floor) mask.rgb[i] = mask.rgb[i + 1] = mask.rgb[i + 2] = 0;
    }
    ASSERT_TRUE(io::writePng(to + "/" + name, mask).ok());
    fs::copy(from + "/" + name.substr(0, name.size() - 11) + ".png", to);
  }
}

TEST_F(DatasetCli, ATableTrainedOnTheFloorOnlyScoresVisiblyWorse) {
  ScratchDir d;
  floorOnlyMasks(path("train"), d / "floor_only");
  ASSERT_EQ(vsonar(d, "train --config " + kConfig + " --dataset " + (d / "floor_only") + " -o " +
                          (d / "bad.tm"))
                .code,
            0);
  ASSERT_EQ(vsonar(d, evalArgs(path("good.tm"), path("test")) + " -o " + (d / "good.json")).code,
            0);
  ASSERT_EQ(vsonar(d, evalArgs(d / "bad.tm", path("test")) + " -o " + (d / "bad.json")).code, 0);
  const json good = json::parse(slurp(d / "good.json")), bad = json::parse(slurp(d / "bad.json"));
  EXPECT_EQ(good["objects"], bad["objects"]);  // the same truth
  // The floor class claims what is near it (walls, lines, shadows): it finds
  // far fewer objects.
  EXPECT_LT(bad["recall"].get<double>(), 0.5 * good["recall"].get<double>())
      << "good " << good["recall"] << " bad " << bad["recall"];
  EXPECT_GT(bad["confusion"]["wall"]["none"].get<int>(),
            good["confusion"]["wall"]["none"].get<int>());
}

TEST_F(DatasetCli, EvalScoresImagesWithHandLabelledMasksToo) {
  ScratchDir d;
  // The dataset's images and masks without their JSON: a user's own frames.
  fs::create_directories(d / "frames");
  for (int i : {0, 1, 2}) {
    const std::string n = "scene_000" + std::to_string(i);
    fs::copy(path("test/" + n + ".png"), d / ("frames/" + n + ".png"));
    fs::copy(path("test/" + n + "_labels.png"), d / ("frames/" + n + "_labels.png"));
  }
  { std::ofstream(d / "frames/notes.json") << "{\"camera\": \"mine\"}"; }  // not a scene
  const CommandRun r = vsonar(d, evalArgs(path("good.tm"), d / "frames"));
  ASSERT_EQ(r.code, 0) << r.err;
  const json e = json::parse(slurp(d / "frames/eval.json"));
  EXPECT_EQ(e["truth"], "labels");
  EXPECT_EQ(e["scenes"], 3);
  EXPECT_GT(e["objects"].get<int>(), 10);
  // Other names and colours: TORSO-21 names its image NAME_1 and its mask NAME_0.
  fs::create_directories(d / "torso");
  fs::copy(path("test/scene_0000.png"), d / "torso/a_1.png");
  io::RgbImage mask = io::readRgbImage(path("test/scene_0000_labels.png")).value();
  for (std::size_t i = 0; i < mask.rgb.size(); i += 3) {  // floor 254 grey, the rest black
    const bool floor = mask.rgb[i] == 0 && mask.rgb[i + 1] == 160 && mask.rgb[i + 2] == 0;
    mask.rgb[i] = mask.rgb[i + 1] = mask.rgb[i + 2] = floor ? 254 : 0;
  }
  ASSERT_TRUE(io::writePng(d / "torso/a_0.png", mask).ok());
  const CommandRun t = vsonar(d, evalArgs(path("good.tm"), d / "torso") +
                                     " --image-suffix _1 --labels-suffix _0 --label-color "
                                     "floor_green=254,254,254 --label-color unknown=0,0,0");
  ASSERT_EQ(t.code, 0) << t.err;
  EXPECT_EQ(json::parse(slurp(d / "torso/eval.json"))["scenes"], 1);
}

// Runs `vsonar eval` on a broken folder: exit 1, one line naming `file`, no eval.json.
void expectEvalError(const ScratchDir& d, const std::string& args, const std::string& folder,
                     const std::string& words) {
  const CommandRun r = vsonar(d, args);
  EXPECT_EQ(r.code, 1) << args << "\n" << r.err;
  EXPECT_NE(r.err.find(words), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(folder + "/eval.json")) << folder;
  EXPECT_FALSE(fs::exists(folder + "/eval_overlays")) << folder;
}

TEST_F(DatasetCli, EvalBadInputIsAClearErrorAndWritesNothing) {
  ScratchDir d;
  const std::string table = path("good.tm");
  fs::create_directories(d / "empty");
  expectEvalError(d, evalArgs(table, d / "empty") + " --overlay", d / "empty", "no scenes");
  // A scene whose JSON is malformed, or missing.
  auto copyScenes = [&](const std::string& name) {
    fs::create_directories(d / name);
    for (const char* f : {"scene_0000.png", "scene_0000_labels.png", "scene_0000.json",
                          "scene_0001.png", "scene_0001_labels.png", "scene_0001.json"})
      fs::copy(path("test/") + f, d / (name + "/" + f));
    return d / name;
  };
  const std::string broken = copyScenes("broken");
  {
    std::ofstream f(broken + "/scene_0001.json");
    f << "{\"format\": \"vsonar-dataset-scene\", \"rays\": [";
  }
  expectEvalError(d, evalArgs(table, broken) + " --overlay", broken,
                  "scene_0001.json: not valid JSON");
  {
    std::ofstream f(broken + "/scene_0001.json");
    f << "{\"format\": \"vsonar-dataset-scene\", \"name\": \"x\"}";
  }
  expectEvalError(d, evalArgs(table, broken), broken, "scene_0001.json: image: missing");
  const std::string lost = copyScenes("lost");
  fs::remove(lost + "/scene_0001.json");
  expectEvalError(d, evalArgs(table, lost), lost, "scene_0001.json: missing");
  // A config whose classes differ from the dataset's.
  const std::string other = copyScenes("other");
  expectEvalError(d, evalArgs(table, other) + " --set colors.classes.7.display_rgb=[1,2,3]", other,
                  "differ from the config's");
  // Label folders: a mask of the wrong size, a colour no class has.
  fs::create_directories(d / "labels");
  fs::copy(path("test/scene_0000.png"), d / "labels/a.png");
  ASSERT_TRUE(io::writePng(d / "labels/a_labels.png",
                           io::RgbImage{10, 10, std::vector<std::uint8_t>(300, 0)})
                  .ok());
  expectEvalError(d, evalArgs(table, d / "labels"), d / "labels",
                  "a_labels.png: labels are 10x10 but the image is 176x144");
  io::RgbImage mask = io::readRgbImage(path("test/scene_0000_labels.png")).value();
  mask.rgb[3 * 500] = 1;  // one pixel of a colour no class has
  ASSERT_TRUE(io::writePng(d / "labels/a_labels.png", mask).ok());
  expectEvalError(d, evalArgs(table, d / "labels"), d / "labels", "which no class has");
  // A config scanning at another angle step than the dataset's truth.
  expectEvalError(d, evalArgs(table, other) + " --set scan.angle_increment_deg=2", other,
                  "its rays are every 5 degrees");
  // Not a folder; no table.
  expectEvalError(d, evalArgs(table, d / "nowhere"), d / "nowhere", "not a folder");
  const CommandRun no_table = vsonar(d, "eval --config " + kConfig + " " + path("test"));
  EXPECT_EQ(no_table.code, 2) << no_table.err;
}

// The README's baseline: config/tables/robocup_hard_176x144.tm is what its commands make
// (deterministic training; a box or two may differ with the CPU's rounding of pow).
// vsonar train-mask (issue 13): a dark "leg" painted into the same place of
// every frame of the hard scenes (each scene a new view: the camera moved) is
// learned as scan.body_mask; what stands in the scenes is not.
TEST_F(DatasetCli, TrainMaskLearnsTheBodyThatStaysWhileTheViewMoves) {
  ScratchDir d;
  fs::create_directories(d / "frames");
  // The leg: a quadrilateral from the bottom-left corner (176x144 frames).
  const std::vector<std::array<double, 2>> leg = {{0, 100}, {30, 92}, {52, 144}, {0, 144}};
  const BodyMask truth(leg, 176, 144);
  int frames = 0;
  for (const std::string folder : {"train", "test"}) {
    for (const auto& f : fs::directory_iterator(path(folder))) {
      const std::string name = f.path().filename().string();
      if (f.path().extension() != ".png" || name.find("_labels") != std::string::npos) continue;
      io::RgbImage image = io::readRgbImage(f.path().string()).value();
      for (int v = 0; v < image.height; ++v)
        for (int u = 0; u < image.width; ++u)
          if (truth.contains(u, v)) {
            std::uint8_t* p = &image.rgb[(static_cast<std::size_t>(v) * image.width + u) * 3];
            p[0] = 40 + (u * 7 + v * 3) % 9;  // a dark, slightly noisy leg
            p[1] = 38;
            p[2] = 45;
          }
      ASSERT_TRUE(io::writePng(d / ("frames/" + folder + "_" + name), image).ok());
      ++frames;
    }
  }
  ASSERT_EQ(frames, 11);
  const std::string args = "train-mask --config " + kConfig + " --set colors.table=" +
                           path("good.tm") + " --input " + (d / "frames");
  const CommandRun r = vsonar(d, args + " -o " + (d / "mask.yaml") + " --picture " +
                                     (d / "mask.png"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("learned from 11 frames"), std::string::npos) << r.out;
  const Config c = io::loadConfig(d / "mask.yaml", {}).value().config;
  ASSERT_GE(c.scan.body_mask.size(), 3u);
  // The learned polygon covers the leg and little else: intersection over union.
  const BodyMask learned(c.scan.body_mask, 176, 144);
  int both = 0, either = 0;
  for (int v = 0; v < 144; ++v)
    for (int u = 0; u < 176; ++u) {
      both += truth.contains(u, v) && learned.contains(u, v);
      either += truth.contains(u, v) || learned.contains(u, v);
    }
  ASSERT_GT(either, 0);
  EXPECT_GT(static_cast<double>(both) / either, 0.85) << both << " of " << either;
  const io::RgbImage picture = io::readRgbImage(d / "mask.png").value();
  EXPECT_EQ(picture.width, 3 * 176);  // small frames are drawn 3x
  // One frame cannot tell the body from the view: a clear error, nothing written.
  fs::create_directories(d / "one");
  fs::copy(d / "frames/test_scene_0000.png", d / "one/a.png");
  const CommandRun bad = vsonar(d, "train-mask --config " + kConfig + " --set colors.table=" +
                                       path("good.tm") + " --input " + (d / "one") + " -o " +
                                       (d / "one.yaml"));
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.err.find("moving camera"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(d / "one.yaml"));
  // Frames without a body: nothing on the floor's part of the view stays (the
  // walls and the room above the horizon never are floor); nothing written.
  fs::create_directories(d / "plain");
  for (const auto& f : fs::directory_iterator(path("test")))
    if (f.path().extension() == ".png" && f.path().string().find("_labels") == std::string::npos)
      fs::copy(f.path(), d / ("plain/" + f.path().filename().string()));
  const CommandRun none =
      vsonar(d, "train-mask --config " + kConfig + " --set colors.table=" + path("good.tm") +
                    " --input " + (d / "plain") + " -o " + (d / "none.yaml"));
  EXPECT_EQ(none.code, 1) << none.out;
  EXPECT_NE(none.err.find("no body in view"), std::string::npos) << none.err;
  EXPECT_FALSE(fs::exists(d / "none.yaml"));
  EXPECT_EQ(vsonar(d, args + " -o " + (d / "x.yaml") + " --min-share 1.5").code, 2);
}

TEST(DatasetCliBaseline, TheShippedTableIsWhatTheCommandsMake) {
  ScratchDir d;
  ASSERT_EQ(vsonar(d, "dataset --scenes 10 --seed 1000 -o " + (d / "train")).code, 0);
  ASSERT_EQ(
      vsonar(d, "train --config " + kConfig + " --dataset " + (d / "train") + " -o " + (d / "t.tm"))
          .code,
      0);
  const std::string made = slurp(d / "t.tm");
  const std::string shipped = slurp(sourceDir() + "/config/tables/robocup_hard_176x144.tm");
  ASSERT_EQ(made.size(), shipped.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < made.size(); ++i) differ += made[i] != shipped[i];
  EXPECT_LE(differ, 65u)
      << "of 65,536 boxes: regenerate it with the commands in config/tables/README.md";
}

TEST(DatasetCliBadInput, RefusesAFolderThatIsNotEmptyAndBadOptions) {
  ScratchDir d;
  fs::create_directories(d / "full");
  { std::ofstream(d / "full/notes.txt") << "mine"; }
  const CommandRun r = vsonar(d, "dataset --scenes 1 -o " + (d / "full"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("is not empty (use --force"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "full/scene_0000.png"));
  EXPECT_EQ(slurp(d / "full/notes.txt"), "mine");
  const CommandRun forced = vsonar(d, "dataset --scenes 2 --force -o " + (d / "full"));
  EXPECT_EQ(forced.code, 0) << forced.err;
  EXPECT_TRUE(fs::exists(d / "full/scene_0001.json"));
  // Again with fewer scenes: the earlier scenes go, the user's file stays.
  EXPECT_EQ(vsonar(d, "dataset --scenes 1 --force -o " + (d / "full")).code, 0);
  EXPECT_TRUE(fs::exists(d / "full/scene_0000.json"));
  EXPECT_FALSE(fs::exists(d / "full/scene_0001.json"));
  EXPECT_EQ(slurp(d / "full/notes.txt"), "mine");
  const CommandRun bad_effect = vsonar(d, "dataset --scenes 1 --without glare -o " + (d / "x"));
  EXPECT_EQ(bad_effect.code, 2);
  EXPECT_NE(bad_effect.err.find("unknown effect 'glare'"), std::string::npos) << bad_effect.err;
  EXPECT_EQ(vsonar(d, "dataset --scenes 0 -o " + (d / "y")).code, 2);
  EXPECT_EQ(vsonar(d, "dataset --scenes 1 --size 0x3 -o " + (d / "z")).code, 2);
  EXPECT_FALSE(fs::exists(d / "x"));
  EXPECT_FALSE(fs::exists(d / "y"));
  EXPECT_FALSE(fs::exists(d / "z"));
  // Everything off: the plain renderer's scenes.
  const CommandRun plain = vsonar(d, "dataset --scenes 2 --without all -o " + (d / "plain"));
  EXPECT_EQ(plain.code, 0) << plain.err;
  EXPECT_EQ(json::parse(slurp(d / "plain/scene_0000.json"))["conditions"]["lines"], 0);
}

}  // namespace
}  // namespace vsonar
