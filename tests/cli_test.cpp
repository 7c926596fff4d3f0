// End-to-end tests of the vsonar command: what a user runs, what it prints,
// its exit codes (0 ok, 2 usage, 1 runtime), and that a failed command writes
// nothing (SPEC §4).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <tuple>

#include "../io/src/test_paths.hpp"
#include "cli_runner.hpp"
#include "vsonar/angles.hpp"
#include "vsonar/camera.hpp"
#include "vsonar/config.hpp"
#include "vsonar/io/config_io.hpp"
#include "vsonar/io/file_util.hpp"
#include "vsonar/io/image_io.hpp"
#include "vsonar/io/tm_file.hpp"

namespace vsonar {
namespace {

namespace fs = std::filesystem;
using vsonar::testing::ScratchDir;
using vsonar::testing::sourceDir;

using testing::CommandRun;
using testing::slurp;
using testing::vsonar;

const std::string kConfig = sourceDir() + "/config/robocup_aibo.yaml";
const std::string kData = sourceDir() + "/examples/data";

std::string trainArgs(const std::string& out) {
  return "train --config " + kConfig + " --image " + kData + "/field_train.png --labels " + kData +
         "/field_train_labels.png -o " + out;
}

using Rgb = std::array<std::uint8_t, 3>;
const Rgb kGreen{0, 160, 0};

int pixelsOf(const io::RgbImage& image, const Rgb& c) {
  int n = 0;
  for (std::size_t i = 0; i + 2 < image.rgb.size(); i += 3)
    n += image.rgb[i] == c[0] && image.rgb[i + 1] == c[1] && image.rgb[i + 2] == c[2];
  return n;
}

int distinctColours(const io::RgbImage& image) {
  std::set<std::uint32_t> colours;
  for (std::size_t i = 0; i + 2 < image.rgb.size(); i += 3)
    colours.insert(image.rgb[i] << 16 | image.rgb[i + 1] << 8 | image.rgb[i + 2]);
  return static_cast<int>(colours.size());
}

// Issue 16: one output policy for every command (README, "Commands"). A file
// in a missing folder is an error that names the file and the folder, made no
// folder and wrote nothing; a folder a command writes into is made with its
// parents; a command that fails leaves no empty folder behind.
TEST(Cli, OutputsFollowOnePolicy) {
  ScratchDir dir;
  const CommandRun t = vsonar(dir, trainArgs(dir / "field.tm"));
  ASSERT_EQ(t.code, 0) << t.err;
  const std::string table = "--set colors.table=" + (dir / "field.tm");
  const std::string image = kData + "/field_test.png";
  const std::string missing = dir / "no/such";
  for (const auto& [what, command, file] : std::vector<std::tuple<std::string, std::string, std::string>>{
           {"train -o", trainArgs(missing + "/t.tm"), missing + "/t.tm"},
           {"train --col", trainArgs(dir / "t.tm") + " --col " + missing + "/t.col", missing + "/t.col"},
           {"classify -o", "classify " + table + " --image " + image + " -o " + missing + "/s.png",
            missing + "/s.png"},
           {"detect --json", "detect " + table + " --image " + image + " --json " + missing + "/d.json",
            missing + "/d.json"},
           {"detect --overlay", "detect " + table + " --image " + image + " --overlay " + missing +
                                    "/d.png", missing + "/d.png"},
           {"run -o", "run " + table + " --input " + kData + " -o " + missing + "/r.jsonl",
            missing + "/r.jsonl"},
           {"run --model-png", "run " + table + " --input " + kData + " -o " + (dir / "r.jsonl") +
                                   " --model-png " + missing + "/m.png", missing + "/m.png"},
           {"eval -o", "eval " + table + " " + kData + " -o " + missing + "/e.json", missing + "/e.json"},
       }) {
    SCOPED_TRACE(what);
    const CommandRun r = vsonar(dir, command);
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_NE(r.err.find(file + ": folder " + missing + " does not exist"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "no"));
    EXPECT_FALSE(fs::exists(dir / "t.tm")) << "one output of two written";
    EXPECT_FALSE(fs::exists(dir / "r.jsonl")) << "one output of two written";
  }
  // Folders are made with their parents: dataset -o, detect's overlays of several images.
  const CommandRun d = vsonar(dir, "dataset --scenes 1 -o " + (dir / "a/b/scenes"));
  ASSERT_EQ(d.code, 0) << d.err;
  EXPECT_TRUE(fs::exists(dir / "a/b/scenes/scene_0000.png"));
  const CommandRun o = vsonar(dir, "detect " + table + " --image " + image + " --image " + kData +
                                       "/field_train.png --overlay " + (dir / "c/d/overlays/"));
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_TRUE(fs::exists(dir / "c/d/overlays/field_test.png"));
  EXPECT_TRUE(fs::exists(dir / "c/d/overlays/field_train.png"));
  // A command that fails after making its folder removes the empty folders it made
  // (and no folder that was there before): a bad image among several, first.
  std::ofstream(dir / "bad.png") << "not a png";
  const CommandRun bad = vsonar(dir, "detect " + table + " --image " + (dir / "bad.png") +
                                         " --image " + image + " --overlay " + (dir / "e/f/overlays"));
  EXPECT_EQ(bad.code, 1);
  EXPECT_FALSE(fs::exists(dir / "e")) << bad.err;
  EXPECT_TRUE(fs::exists(dir / "c/d/overlays"));
  // A file may go into the folder the same command makes (review finding).
  const CommandRun j = vsonar(dir, "detect " + table + " --image " + image + " --image " + kData +
                                       "/field_train.png --overlay " + (dir / "g") + " --json " +
                                       (dir / "g/d.jsonl"));
  ASSERT_EQ(j.code, 0) << j.err;
  EXPECT_TRUE(fs::exists(dir / "g/d.jsonl"));
  // A link that was there before the command stays, dangling or not (review finding).
  fs::create_symlink(dir / "nowhere", dir / "link");
  const CommandRun l = vsonar(dir, "dataset --scenes 1 -o " + (dir / "link/sub"));
  EXPECT_EQ(l.code, 1);
  EXPECT_TRUE(fs::is_symlink(dir / "link")) << l.err;
}

// --serve: loopback unless --serve-remote, a clear word for a bad address
// (the view itself is tested in a browser: tests/browser, ctest browser_view).
TEST(Cli, ServeRefusesBadAndRemoteAddressesBeforeAnyWork) {
  ScratchDir dir;
  const std::string R = sourceDir() + "/examples/recording";
  const std::string run = "run --set colors.table=" + R + "/table.tm --input " + R +
                          "/camera.avi -o " + (dir / "r.jsonl") + " --serve ";
  for (const auto& [address, message] : std::vector<std::pair<std::string, std::string>>{
           {"0.0.0.0:8080", "0.0.0.0 is not loopback; the view has no authentication, so serving "
                            "it to other machines needs --serve-remote"},
           {"127.0.0.1:http", "the port must be a number in 0..65535"},
           {"127.0.0.1:70000", "the port must be a number in 0..65535"},
           {":8080", "no host before the ':'"}}) {
    SCOPED_TRACE(address);
    const CommandRun r = vsonar(dir, run + address);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("--serve " + address + ": " + message), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "r.jsonl"));
  }
  // A stream that cannot be opened ends the command at once, view or not (review
  // finding: a server stopped before it listened was waited for, for ever).
  for (int i = 0; i < 5; ++i) {
    const CommandRun bad = vsonar(dir, "run --set colors.table=" + R + "/table.tm --input " +
                                           (dir / "none.avi") + " -o " + (dir / "r.jsonl") +
                                           " --serve 127.0.0.1:0");
    EXPECT_EQ(bad.code, 1) << bad.err;
  }
  const CommandRun lone = vsonar(dir, "sim --seconds 1 --serve-remote -o " + (dir / "s"));
  EXPECT_EQ(lone.code, 2);
  EXPECT_NE(lone.err.find("--serve-remote needs --serve"), std::string::npos) << lone.err;
  EXPECT_FALSE(fs::exists(dir / "s"));
}

TEST(Cli, TrainsOnTheShippedExampleAndSegmentsAnotherImage) {
  ScratchDir dir;
  const CommandRun t = vsonar(dir, trainArgs(dir / "field.tm") + " --col " + (dir / "field.col"));
  ASSERT_EQ(t.code, 0) << t.err;
  EXPECT_NE(t.out.find("wrote " + (dir / "field.tm")), std::string::npos) << t.out;
  EXPECT_TRUE(io::readTmFile(dir / "field.tm").ok());
  EXPECT_TRUE(io::readColFile(dir / "field.col").ok());

  const CommandRun c =
      vsonar(dir, "classify --config " + kConfig + " --set colors.table=" + (dir / "field.tm") +
                      " --image " + kData + "/field_test.png -o " + (dir / "seg.png"));
  ASSERT_EQ(c.code, 0) << c.err;
  EXPECT_NE(c.out.find("floor_green"), std::string::npos) << c.out;
  // Every class of the test scene's mask is recognised on most of its pixels.
  const std::string seg = dir / "seg.png";
  {
    const io::RgbImage truth = io::readRgbImage(kData + "/field_test_labels.png").value();
    const io::RgbImage got = io::readRgbImage(seg).value();
    std::map<Rgb, std::pair<int, int>> per_class;  // labelled, agreeing
    for (std::size_t i = 0; i < truth.rgb.size(); i += 3) {
      const Rgb want{truth.rgb[i], truth.rgb[i + 1], truth.rgb[i + 2]};
      if (want == Rgb{0, 0, 0}) continue;
      auto& [n, ok] = per_class[want];
      ++n;
      ok += std::equal(got.rgb.begin() + i, got.rgb.begin() + i + 3, truth.rgb.begin() + i);
    }
    EXPECT_GE(per_class.size(), 6u);  // floor, white, unknown, orange, red, blue, ...
    for (const auto& [colour, counts] : per_class) {
      if (counts.first < 30) continue;
      EXPECT_GT(counts.second, 0.9 * counts.first)
          << "class colour " << int(colour[0]) << "," << int(colour[1]) << "," << int(colour[2]);
    }
  }
  // The labelled mask of the test scene agrees with the segmentation almost everywhere.
  const io::RgbImage truth = io::readRgbImage(kData + "/field_test_labels.png").value();
  const io::RgbImage got = io::readRgbImage(seg).value();
  int labelled = 0, agree = 0;
  for (std::size_t i = 0; i < truth.rgb.size(); i += 3) {
    if (truth.rgb[i] == 0 && truth.rgb[i + 1] == 0 && truth.rgb[i + 2] == 0) continue;
    ++labelled;
    agree += std::equal(got.rgb.begin() + i, got.rgb.begin() + i + 3, truth.rgb.begin() + i);
  }
  EXPECT_GT(agree, 0.97 * labelled) << agree << " of " << labelled;
}

TEST(Cli, TrainingTwiceWritesIdenticalTables) {
  ScratchDir dir;
  ASSERT_EQ(vsonar(dir, trainArgs(dir / "a.tm")).code, 0);
  ASSERT_EQ(vsonar(dir, trainArgs(dir / "b.tm")).code, 0);
  EXPECT_EQ(io::readFileBytes(dir / "a.tm").value(), io::readFileBytes(dir / "b.tm").value());
}

// "trained on N image(s), M example pixels: ..." : M.
long examplePixels(const std::string& out) {
  const std::size_t at = out.find(" example pixels");
  const std::size_t start = out.rfind(' ', at - 1);
  return std::stol(out.substr(start + 1, at - start - 1));
}

TEST(Cli, TrainRegionsApplyToTheImageTheyFollow) {
  ScratchDir dir;
  const std::string a = kData + "/field_train.png", b = kData + "/field_test.png";
  const std::string strip = "0,125,176,125,176,144,0,144";  // 176 x 19 pixels
  // After the first --image: that image only.
  const CommandRun one =
      vsonar(dir, "train --config " + kConfig + " --image " + a + " --floor-region " + strip +
                      " --image " + b + " -o " + (dir / "one.tm"));
  ASSERT_EQ(one.code, 0) << one.err;
  // Before any --image: every image.
  const CommandRun both =
      vsonar(dir, "train --config " + kConfig + " --floor-region " + strip + " --image " + a +
                      " --image " + b + " -o " + (dir / "both.tm"));
  ASSERT_EQ(both.code, 0) << both.err;
  EXPECT_EQ(examplePixels(both.out), 2 * examplePixels(one.out));
  // The second image of `one` gave nothing: said, not silent.
  EXPECT_NE(one.err.find(b + ": no examples"), std::string::npos) << one.err;
  EXPECT_EQ(both.err.find("no examples"), std::string::npos) << both.err;
  EXPECT_NEAR(examplePixels(one.out), 176 * 19, 176);
  // A --region after the second image goes to the second image alone.
  const CommandRun mixed = vsonar(
      dir, "train --config " + kConfig + " --image " + a + " --floor-region " + strip +
               " --image " + b + " --region unknown=0,0,40,0,40,40,0,40 -o " + (dir / "mixed.tm"));
  ASSERT_EQ(mixed.code, 0) << mixed.err;
  EXPECT_NEAR(examplePixels(mixed.out), examplePixels(one.out) + 40 * 40, 100);
  // The summary says what each class claims on the training images.
  EXPECT_NE(mixed.out.find("each class claims"), std::string::npos) << mixed.out;
  EXPECT_NE(mixed.out.find("floor_green: "), std::string::npos);
}

TEST(Cli, TrainAddsExamplesToAnExistingTable) {
  ScratchDir dir;
  const std::string strip = "0,125,176,125,176,144,0,144";
  ASSERT_EQ(
      vsonar(dir, "train --config " + kConfig + " --image " + kData +
                      "/field_train.png --floor-region " + strip + " -o " + (dir / "floor.tm"))
          .code,
      0);
  // New examples of the unknown class only; the floor comes from the old table.
  const CommandRun more = vsonar(
      dir, "train --config " + kConfig + " --init-table " + (dir / "floor.tm") + " --image " +
               kData + "/field_test.png --region unknown=0,0,40,0,40,40,0,40 -o " +
               (dir / "more.tm"));
  ASSERT_EQ(more.code, 0) << more.err;
  EXPECT_NE(more.out.find("floor_green"), std::string::npos) << more.out;
  const CommandRun c =
      vsonar(dir, "classify --config " + kConfig + " --set colors.table=" + (dir / "more.tm") +
                      " --image " + kData + "/field_test.png -o " + (dir / "seg.png"));
  ASSERT_EQ(c.code, 0) << c.err;
  const io::RgbImage got = io::readRgbImage(dir / "seg.png").value();
  const std::size_t bottom = (140 * 176 + 88) * 3;  // carpet at the bottom centre
  EXPECT_EQ((Rgb{got.rgb[bottom], got.rgb[bottom + 1], got.rgb[bottom + 2]}), kGreen);
  // A file that is not a table: a clear error, no output.
  const CommandRun bad = vsonar(
      dir, "train --config " + kConfig + " --init-table " + kData + "/field_test.png --image " +
               kData + "/field_test.png --floor-region " + strip + " -o " + (dir / "bad.tm"));
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.err.find("field_test.png"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.tm"));
}

TEST(Cli, TrainWarnsWhenTheFloorClaimsTheGreyAxis) {
  ScratchDir dir;
  // Carpet alone, with no limit on how far its evidence reaches: the floor
  // class takes the whole table, grey axis included, where walls and dark
  // obstacles lie.
  const CommandRun wide =
      vsonar(dir, "train --config " + kConfig + " --image " + kData +
                      "/field_train.png --floor-region 0,125,176,125,176,144,0,144"
                      " --set colors.training.max_distance_bins=0"
                      " --set colors.training.min_evidence=0 -o " +
                      (dir / "wide.tm"));
  ASSERT_EQ(wide.code, 0) << wide.err;
  EXPECT_NE(wide.err.find("warning: floor class 'floor_green'"), std::string::npos) << wide.err;
  // The preset's labelled training does not warn.
  const CommandRun ok =
      vsonar(dir, "train --config " + kConfig + " --image " + kData + "/field_train.png --labels " +
                      kData + "/field_train_labels.png -o " + (dir / "ok.tm"));
  ASSERT_EQ(ok.code, 0) << ok.err;
  EXPECT_EQ(ok.err.find("warning"), std::string::npos) << ok.err;
}

TEST(Cli, FloorRegionBootstrapsTheFloorClass) {
  ScratchDir dir;
  // The bottom strip of the training scene is carpet.
  const CommandRun t =
      vsonar(dir, "train --config " + kConfig + " --image " + kData +
                      "/field_train.png --floor-region 0,125,176,125,176,144,0,144 -o " +
                      (dir / "floor.tm"));
  ASSERT_EQ(t.code, 0) << t.err;
  EXPECT_NE(t.out.find("floor_green"), std::string::npos);
  const CommandRun c =
      vsonar(dir, "classify --config " + kConfig + " --set colors.table=" + (dir / "floor.tm") +
                      " --image " + kData + "/field_test.png -o " + (dir / "seg.png"));
  ASSERT_EQ(c.code, 0) << c.err;
  // Carpet pixels of the test scene are floor, nothing else is.
  const io::RgbImage truth = io::readRgbImage(kData + "/field_test_labels.png").value();
  const io::RgbImage got = io::readRgbImage(dir / "seg.png").value();
  int carpet = 0, carpet_ok = 0, other = 0, other_floor = 0;
  for (std::size_t i = 0; i < truth.rgb.size(); i += 3) {
    const Rgb want{truth.rgb[i], truth.rgb[i + 1], truth.rgb[i + 2]};
    const Rgb g{got.rgb[i], got.rgb[i + 1], got.rgb[i + 2]};
    if (want == Rgb{0, 0, 0}) continue;
    if (want == kGreen) {
      ++carpet;
      carpet_ok += g == kGreen;
    } else {
      ++other;
      other_floor += g == kGreen;
    }
  }
  EXPECT_GT(carpet_ok, 0.9 * carpet);
  EXPECT_LT(other_floor, 0.02 * other);
}

TEST(Cli, PrintConfigLoadsBackUnchanged) {
  ScratchDir dir;
  const CommandRun a =
      vsonar(dir, "print-config --config " + kConfig + " --set camera.pose.rpy=[0,0.3,0]");
  ASSERT_EQ(a.code, 0) << a.err;
  EXPECT_NE(a.out.find("rpy: [0, 0.3, 0]  # rpy_deg: [0, 17.1887, 0]"), std::string::npos)
      << a.out;  // radians as stored, degrees as configs give them (issue 16)
  ASSERT_TRUE(io::writeFileAtomic(dir / "printed.yaml", a.out).ok());
  const CommandRun b = vsonar(dir, "print-config --config " + (dir / "printed.yaml"));
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_EQ(a.out, b.out);
}

TEST(Cli, HelpAndVersion) {
  ScratchDir dir;
  const CommandRun h = vsonar(dir, "--help");
  EXPECT_EQ(h.code, 0);
  EXPECT_NE(h.out.find("train"), std::string::npos);
  EXPECT_NE(h.out.find("classify"), std::string::npos);
  const CommandRun t = vsonar(dir, "train --help");
  EXPECT_EQ(t.code, 0);
  EXPECT_NE(t.out.find("--floor-region"), std::string::npos);
  EXPECT_EQ(vsonar(dir, "--version").code, 0);
}

// A failing command: its exit code, exactly one line on stderr, and no output.
void expectFailure(const ScratchDir& dir, const std::string& args, int code,
                   const std::string& part, const std::string& output) {
  const bool existed = fs::exists(output);
  const std::string before = existed ? io::readFileBytes(output).value() : "";
  const CommandRun r = vsonar(dir, args);
  EXPECT_EQ(r.code, code) << args << "\n" << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(r.err.rfind("vsonar: error: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(part), std::string::npos) << r.err;
  if (existed) {
    EXPECT_EQ(io::readFileBytes(output).value(), before) << "output was changed";
  } else {
    EXPECT_FALSE(fs::exists(output)) << "output was written";
  }
  for (const auto& e : fs::directory_iterator(dir.path())) {
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  }
}

TEST(Cli, UsageErrorsExitWithTwo) {
  ScratchDir dir;
  const std::string out = dir / "t.tm";
  expectFailure(dir, trainArgs(out) + " --bogus", 2, "bogus", out);
  expectFailure(dir, "train --bogus", 2, "see vsonar train --help", out);
  expectFailure(dir, "", 2, "subcommand", out);
  expectFailure(dir, "train --config " + kConfig + " -o " + out, 2, "--image", out);
  expectFailure(dir, trainArgs(out) + " --set colors.training.decay_rat=0.4", 2,
                "colors.training.decay_rat: unknown key", out);
  expectFailure(dir, trainArgs(out) + " --set colors.training.decay_rate=fast", 2,
                "expected a number, got 'fast'", out);
  expectFailure(dir, trainArgs(out) + " --image " + kData + "/field_test.png", 2,
                "one --labels mask per --image", out);
  expectFailure(dir, trainArgs(out) + " --floor-region 1,2,3", 2, "--floor-region", out);
  // Issue 16: a region outside the image is named as such, not "no --floor-region given".
  expectFailure(dir,
                "train --config " + kConfig + " --image " + kData +
                    "/field_train.png --floor-region 500,500,600,500,600,600 -o " + out,
                2,
                "--floor-region 500,500,600,500,600,600: covers no pixel of " + kData +
                    "/field_train.png (176x144",
                out);
  expectFailure(dir,
                "classify --config " + kConfig + " --image " + kData + "/field_test.png -o " +
                    (dir / "s.png"),
                2, "no colour table", dir / "s.png");
}

// Issue 16: a world whose object types the config does not define ran with
// nothing to avoid (0 collisions through every box); now it is an error that
// names both sides, and no output folder is left behind.
// Issue 16: one default config for every command, the RoboCup preset (train,
// detect and eval had the built-in defaults, with no colour classes).
TEST(Cli, EveryCommandDefaultsToTheRoboCupPreset) {
  ScratchDir dir;
  const CommandRun t = vsonar(dir, "train --image " + kData + "/field_train.png --labels " + kData +
                                       "/field_train_labels.png -o " + (dir / "t.tm"));
  ASSERT_EQ(t.code, 0) << t.err;
  const CommandRun d = vsonar(dir, "detect --set colors.table=" + (dir / "t.tm") + " --image " +
                                       kData + "/field_test.png --json " + (dir / "d.json"));
  EXPECT_EQ(d.code, 0) << d.err;
  const CommandRun p = vsonar(dir, "print-config");
  const CommandRun q = vsonar(dir, "print-config --config " + kConfig);
  EXPECT_EQ(p.code, 0) << p.err;
  EXPECT_EQ(p.out, q.out) << "print-config without --config is not the preset";
}

// Issue 16: a pose that sees no floor is said, not left to an empty result.
TEST(Cli, DetectWarnsWhenThePoseSeesNoFloor) {
  ScratchDir dir;
  ASSERT_EQ(vsonar(dir, trainArgs(dir / "t.tm")).code, 0);
  const std::string detect = "detect --config " + kConfig + " --set colors.table=" +
                             (dir / "t.tm") + " --image " + kData + "/field_test.png --json " +
                             (dir / "d.json");
  const CommandRun up = vsonar(dir, detect + " --set camera.pose.rpy_deg=[0,-40,0]");
  EXPECT_EQ(up.code, 0) << up.err;
  EXPECT_NE(up.err.find("warning: no scan line meets the floor in view: the camera at height "
                        "0.2 m with pitch -40 degrees"),
            std::string::npos)
      << up.err;
  const CommandRun down = vsonar(dir, detect);
  EXPECT_EQ(down.code, 0) << down.err;
  EXPECT_EQ(down.err.find("warning"), std::string::npos) << down.err;
}

// Issue 16: several images in one process: a folder or --image repeated gives
// one JSON line per image, each naming it, the same rays as one at a time, and
// a folder of overlays; a bad image among them writes no JSON.
TEST(Cli, DetectTakesSeveralImagesAsJsonLines) {
  ScratchDir dir;
  ASSERT_EQ(vsonar(dir, trainArgs(dir / "t.tm")).code, 0);
  fs::create_directories(dir / "frames");
  fs::copy_file(kData + "/field_test.png", dir / "frames/a.png");
  fs::copy_file(kData + "/field_train.png", dir / "frames/b.png");
  const std::string detect = "detect --config " + kConfig + " --set colors.table=" + (dir / "t.tm");
  const CommandRun r = vsonar(dir, detect + " --image " + (dir / "frames") + " --json " +
                                       (dir / "d.jsonl") + " --overlay " + (dir / "overlays"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("2 images: "), std::string::npos) << r.out;
  std::ifstream in(dir / "d.jsonl");
  std::vector<nlohmann::json> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(nlohmann::json::parse(l));
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0]["image"], dir / "frames/a.png");
  EXPECT_EQ(lines[1]["image"], dir / "frames/b.png");
  EXPECT_TRUE(fs::exists(dir / "overlays/a.png"));
  EXPECT_TRUE(fs::exists(dir / "overlays/b.png"));
  // The same rays as the image alone.
  ASSERT_EQ(vsonar(dir, detect + " --image " + (dir / "frames/b.png") + " --json " +
                            (dir / "b.json"))
                .code,
            0);
  const nlohmann::json alone = nlohmann::json::parse(io::readFileBytes(dir / "b.json").value());
  EXPECT_EQ(lines[1]["rays"], alone["rays"]);
  // An overlay folder given with a trailing slash, not there yet: made.
  ASSERT_EQ(vsonar(dir, detect + " --image " + (dir / "frames") + " --overlay " +
                            (dir / "new") + "/")
                .code,
            0);
  EXPECT_TRUE(fs::exists(dir / "new/b.png"));
  // Overlays that would replace an input, or each other: refused before anything.
  expectFailure(dir, detect + " --image " + (dir / "frames") + " --overlay " + (dir / "frames"),
                2, "would replace the input image", dir / "frames/zz.png");
  fs::copy_file(kData + "/field_test.png", dir / "b.png");
  expectFailure(dir,
                detect + " --image " + (dir / "frames/b.png") + " --image " + (dir / "b.png") +
                    " --overlay " + (dir / "o2"),
                2, "two images would both become", dir / "o2");
  // --image repeated, one of them not an image: exit 1 naming it, no JSON.
  std::ofstream(dir / "frames/c.png") << "not a png";
  expectFailure(dir,
                detect + " --image " + (dir / "frames/a.png") + " --image " +
                    (dir / "frames/c.png") + " --json " + (dir / "e.jsonl"),
                1, "c.png", dir / "e.jsonl");
}

TEST(Cli, SimRefusesAWorldMadeForAnotherConfig) {
  ScratchDir dir;
  const CommandRun r = vsonar(dir, "sim --config " + sourceDir() +
                                       "/config/generic_indoor.yaml --seconds 1 --video 0 -o " +
                                       (dir / "sim"));
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("the default arena (made for config/robocup_aibo.yaml) has objects of "
                       "types the config does not define (ball, "),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("its types: obstacle"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "sim"));
}

TEST(Cli, RuntimeErrorsExitWithOneAndWriteNothing) {
  ScratchDir dir;
  const std::string out = dir / "t.tm";
  // A mask of the wrong size.
  io::RgbImage small;
  small.width = 8;
  small.height = 8;
  small.rgb.assign(8 * 8 * 3, 0);
  ASSERT_TRUE(io::writePng(dir / "small_mask.png", small).ok());
  expectFailure(dir,
                "train --config " + kConfig + " --image " + kData + "/field_train.png --labels " +
                    (dir / "small_mask.png") + " -o " + out,
                1, "mask is 8x8 but its image", out);
  // No examples: a mask without any class colour.
  io::RgbImage black;
  black.width = 176;
  black.height = 144;
  black.rgb.assign(176 * 144 * 3, 0);
  ASSERT_TRUE(io::writePng(dir / "black.png", black).ok());
  expectFailure(dir,
                "train --config " + kConfig + " --image " + kData + "/field_train.png --labels " +
                    (dir / "black.png") + " -o " + out,
                1, "no example pixels", out);
  // A truncated image.
  const std::string png = io::readFileBytes(kData + "/field_train.png").value();
  ASSERT_TRUE(io::writeFileAtomic(dir / "cut.png", png.substr(0, png.size() / 3)).ok());
  expectFailure(dir,
                "train --config " + kConfig + " --image " + (dir / "cut.png") + " --labels " +
                    kData + "/field_train_labels.png -o " + out,
                1, "PNG is truncated", out);
  // An unreadable image.
  expectFailure(dir,
                "train --config " + kConfig + " --image " + (dir / "none.png") + " --labels " +
                    kData + "/field_train_labels.png -o " + out,
                1, "cannot open", out);
  // A config that references an undefined class.
  ASSERT_TRUE(io::writeFileAtomic(dir / "undef.yaml",
                                  "colors: {classes: [{name: unknown}, {name: green, display_rgb: "
                                  "[0, 160, 0]}]}\nobjects: {floor_classes: [carpet]}\n")
                  .ok());
  expectFailure(dir,
                "train --config " + (dir / "undef.yaml") + " --image " + kData +
                    "/field_train.png --labels " + kData + "/field_train_labels.png -o " + out,
                1, "objects.floor_classes[0]: class 'carpet' is not defined", out);
}

TEST(Cli, BadTablesAndRawFramesAreRuntimeErrors) {
  ScratchDir dir;
  ASSERT_EQ(vsonar(dir, trainArgs(dir / "good.tm")).code, 0);
  const std::string good = io::readFileBytes(dir / "good.tm").value();
  ASSERT_TRUE(io::writeFileAtomic(dir / "short.tm", good.substr(0, 30000)).ok());
  ASSERT_TRUE(io::writeFileAtomic(dir / "long.tm", good + good.substr(0, 500)).ok());
  ASSERT_TRUE(
      io::writeFileAtomic(dir / "header.tm", "TMAP\nRGB8\n16 64 64\n" + good.substr(20)).ok());
  const std::string seg = dir / "seg.png";
  const std::string base =
      "classify --config " + kConfig + " --image " + kData + "/field_test.png -o " + seg;
  expectFailure(dir, base + " --set colors.table=" + (dir / "short.tm"), 1, "short", seg);
  expectFailure(dir, base + " --set colors.table=" + (dir / "long.tm"), 1, "long", seg);
  expectFailure(dir, base + " --set colors.table=" + (dir / "header.tm"), 1, "unsupported .tm type",
                seg);
  // An existing output stays untouched by a failed run.
  ASSERT_EQ(vsonar(dir, base + " --set colors.table=" + (dir / "good.tm")).code, 0);
  expectFailure(dir, base + " --set colors.table=" + (dir / "long.tm"), 1, "long", seg);

  // A raw YUYV frame with an odd width.
  ASSERT_TRUE(io::writeFileAtomic(dir / "f.yuyv", std::string(7 * 4 * 2, 'a')).ok());
  const std::string yuyv = "classify --config " + kConfig +
                           " --set colors.table=" + (dir / "good.tm") + " --image " +
                           (dir / "f.yuyv") + " -o " + (dir / "y.png");
  expectFailure(dir, yuyv + " --size 7x4", 1, "even width", dir / "y.png");
  expectFailure(dir, yuyv + " --size 8x4", 1, "frame has 64 bytes, the file has 56", dir / "y.png");
  expectFailure(dir, yuyv, 1, "needs its size", dir / "y.png");
}

// vsonar detect on the shipped example: JSON as SPEC §4 says, and an overlay.
TEST(Cli, DetectWritesJsonAndOverlay) {
  ScratchDir dir;
  ASSERT_EQ(vsonar(dir, trainArgs(dir / "field.tm")).code, 0);
  const std::string base = "detect --config " + kConfig +
                           " --set colors.table=" + (dir / "field.tm") + " --image " + kData +
                           "/field_test.png";
  const CommandRun r =
      vsonar(dir, base + " --json " + (dir / "d.json") + " --overlay " + (dir / "d.png"));
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(io::readFileBytes(dir / "d.json").value());
  EXPECT_EQ(j["width"], 176);
  EXPECT_EQ(j["height"], 144);
  EXPECT_NEAR(j["angle_increment_rad"].get<double>(), degToRad(5), 1e-6);
  ASSERT_GE(j["rays"].size(), 8u);
  double last = -10;
  std::set<std::string> types;
  double nearest_wall = 1e9;
  const Config config = io::loadConfig(kConfig, {}).value().config;
  const CameraModel model =
      CameraModel::create(toIntrinsics(config.camera.camera_info).value()).value();
  const PlacedCamera camera =
      PlacedCamera::create(model,
                           poseFromXyzRpy(config.camera.pose.xyz, config.camera.pose.rpy).value())
          .value();
  for (const auto& ray : j["rays"]) {
    const double a = ray["angle_rad"];
    EXPECT_GT(a, last);  // by increasing angle
    last = a;
    const double start = ray["visible_start_m"], end = ray["visible_end_m"];
    EXPECT_LE(start, end);
    for (const auto& [type, o] : ray["objects"].items()) {
      types.insert(type);
      const double range = o["range_m"];
      EXPECT_GE(range, start - 1e-3);
      EXPECT_LE(range, 20.0 + 1e-3);  // the preset's scan.max_range_m
      if (type == "wall") nearest_wall = std::min(nearest_wall, range);
      EXPECT_NEAR(std::atan2(o["y_m"].get<double>(), o["x_m"].get<double>()), a, 1e-3);
      // The ground point lies where its closest pixel sees the floor: the
      // boundary of that pixel, so within a pixel and a half of its centre.
      const std::optional<Eigen::Vector2d> uv =
          camera.pointToPixel({o["x_m"].get<double>(), o["y_m"].get<double>(), 0.0});
      ASSERT_TRUE(uv.has_value()) << type << " at " << a;
      EXPECT_NEAR(uv->x(), o["u"].get<int>(), 1.5) << type << " at " << a;
      EXPECT_NEAR(uv->y(), o["v"].get<int>(), 1.5) << type << " at " << a;
    }
  }
  // The test scene has robots, a ball and unknown obstacles in front of the camera.
  EXPECT_TRUE(types.count("unknown_obstacle")) << r.out;
  EXPECT_TRUE(types.count("ball"));
  EXPECT_TRUE(types.count("red_robot"));
  // The stripe 1.5-2 m ahead is not a wall; the field's far wall (3 m) is.
  EXPECT_GT(nearest_wall, 2.9);
  EXPECT_TRUE(types.count("wall"));
  const io::RgbImage overlay = io::readRgbImage(dir / "d.png").value();
  EXPECT_EQ(overlay.width, 176 * 4);
  // Without --json / --overlay the JSON goes to stdout.
  const CommandRun out = vsonar(dir, base);
  ASSERT_EQ(out.code, 0);
  EXPECT_EQ(nlohmann::json::parse(out.out), j);
}

// Issue 16: pictures that explain themselves. The overlay's options (every Nth
// line, detections only, no ranges, another scale) each change what is drawn
// as they say; classify --picture is the image beside its classes, scaled as
// the overlay, with a legend.
TEST(Cli, OverlayOptionsAndTheClassesPicture) {
  ScratchDir dir;
  ASSERT_EQ(vsonar(dir, trainArgs(dir / "field.tm")).code, 0);
  const std::string table = " --set colors.table=" + (dir / "field.tm");
  const std::string base = "detect" + table + " --image " + kData + "/field_test.png --overlay ";
  auto draw = [&](const std::string& name, const std::string& options) {
    const CommandRun r = vsonar(dir, base + (dir / name) + " " + options);
    EXPECT_EQ(r.code, 0) << r.err;
    return io::readRgbImage(dir / name).value();
  };
  const io::RgbImage all = draw("all.png", ""), half = draw("half.png", "--overlay-every 2"),
                     dots = draw("dots.png", "--overlay-detections-only --overlay-no-ranges"),
                     bare = draw("bare.png", "--overlay-no-ranges"),
                     small = draw("small.png", "--overlay-scale 2");
  // The scaled image itself, to count what each overlay adds to it.
  const io::RgbImage src = io::readRgbImage(kData + "/field_test.png").value();
  auto added = [&](const io::RgbImage& o) {
    int n = 0;
    for (int v = 0; v < o.height; ++v)
      for (int u = 0; u < o.width; ++u) {
        const std::uint8_t* p = &o.rgb[(static_cast<std::size_t>(v) * o.width + u) * 3];
        const std::uint8_t* q = &src.rgb[(static_cast<std::size_t>(v / 4) * 176 + u / 4) * 3];
        n += std::abs(p[0] - q[0]) + std::abs(p[1] - q[1]) + std::abs(p[2] - q[2]) > 30;
      }
    return n;
  };
  const int a = added(all), h = added(half), d = added(dots), b = added(bare);
  EXPECT_LT(h, a) << "every second line: fewer lines";
  EXPECT_GT(h, d);
  EXPECT_LT(b, a) << "the ranges are drawn";
  EXPECT_LT(d, a / 3) << "detections only: no lines";
  EXPECT_GT(d, 13 * 20) << "but every dot";
  EXPECT_EQ(small.width, 352);
  EXPECT_EQ(vsonar(dir, base + (dir / "x.png") + " --overlay-scale 0").code, 2);
  // classify --picture.
  const CommandRun c = vsonar(dir, "classify" + table + " --image " + kData +
                                       "/field_test.png -o " + (dir / "seg.png") + " --picture " +
                                       (dir / "pic.png"));
  ASSERT_EQ(c.code, 0) << c.err;
  EXPECT_NE(c.out.find("wrote " + (dir / "pic.png")), std::string::npos) << c.out;
  const io::RgbImage seg = io::readRgbImage(dir / "seg.png").value();
  const io::RgbImage pic = io::readRgbImage(dir / "pic.png").value();
  EXPECT_EQ(seg.width, 176);  // -o stays the exact segmentation
  EXPECT_EQ(pic.width, 2 * 704 + 8);
  EXPECT_GT(pic.height, 576 + 20) << "room for the legend";
  // The right half is the segmentation scaled by 4: pixel (u, v) of seg.png.
  for (const auto& [u, v] : {std::pair{10, 130}, std::pair{88, 100}, std::pair{150, 60}}) {
    const std::uint8_t* p = &pic.rgb[(static_cast<std::size_t>(4 * v + 1) * pic.width + 712 + 4 * u + 1) * 3];
    const std::uint8_t* q = &seg.rgb[(static_cast<std::size_t>(v) * 176 + u) * 3];
    EXPECT_EQ(p[0], q[0]);
    EXPECT_EQ(p[1], q[1]);
    EXPECT_EQ(p[2], q[2]);
  }
  // The legend: the floor's colour in a swatch below the pictures.
  int floor_swatch = 0;
  for (int v = 576; v < pic.height; ++v)
    for (int u = 0; u < pic.width; ++u) {
      const std::uint8_t* p = &pic.rgb[(static_cast<std::size_t>(v) * pic.width + u) * 3];
      floor_swatch += p[0] == 0 && p[1] == 160 && p[2] == 0;
    }
  EXPECT_GT(floor_swatch, 50);
}

TEST(Cli, DetectBadInputIsAClearError) {
  ScratchDir dir;
  ASSERT_EQ(vsonar(dir, trainArgs(dir / "field.tm")).code, 0);
  const std::string json = dir / "d.json";
  const std::string base = "detect --config " + kConfig +
                           " --set colors.table=" + (dir / "field.tm") + " --json " + json;
  const std::string image = " --image " + kData + "/field_test.png";
  // An image whose size is not the camera's.
  io::RgbImage big;
  big.width = 320;
  big.height = 240;
  big.rgb.assign(320 * 240 * 3, 90);
  ASSERT_TRUE(io::writePng(dir / "big.png", big).ok());
  expectFailure(dir, base + " --image " + (dir / "big.png"), 1, "camera_info is for 176x144", json);
  // The camera below the floor, a NaN pose, distortion coefficients of the wrong count.
  expectFailure(dir, base + image + " --set camera.pose.xyz=[0,0,-0.1]", 1, "below the floor",
                json);
  expectFailure(dir, base + image + " --set camera.pose.rpy=[0,.nan,0]", 2, "camera.pose", json);
  expectFailure(dir, base + image + " --set camera.camera_info.distortion_model=plumb_bob", 2,
                "5 distortion coefficients", json);
  // A camera_info file that is not one.
  ASSERT_TRUE(io::writeFileAtomic(dir / "not_info.yaml", "hello: [1, 2]\n").ok());
  expectFailure(dir, base + image + " --set camera.camera_info=" + (dir / "not_info.yaml"), 2,
                "is not a camera_info file", json);
  // Looking at the sky is no error: no ray is in view.
  const CommandRun sky = vsonar(dir, base + image + " --set camera.pose.rpy_deg=[0,-60,0]");
  ASSERT_EQ(sky.code, 0) << sky.err;
  EXPECT_TRUE(nlohmann::json::parse(io::readFileBytes(json).value())["rays"].empty());
}

// vsonar sim (issue 5, first steps): the closed loop writes what SPEC §4 names.
TEST(Cli, SimWritesSummaryMetricsAndPictures) {
  ScratchDir dir;
  const CommandRun r = vsonar(dir, "sim --seconds 2 --runs 2 --seed 3 -o " + (dir / "sim"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("run 2 (seed 4)"), std::string::npos) << r.out;
  const nlohmann::json summary = nlohmann::json::parse(slurp(dir / "sim/summary.json"));
  ASSERT_EQ(summary["runs"].size(), 2u);
  for (const char* key : {"seed", "collisions", "coverage", "distance_m", "mean_speed_mps",
                          "min_clearance_m", "range_error_median_m", "range_error_p95_m"})
    EXPECT_TRUE(summary["runs"][0].contains(key)) << key;
  for (const char* key :
       {"runs", "collisions_total", "runs_with_collision", "coverage_mean", "range_error_median_m"})
    EXPECT_TRUE(summary["aggregate"].contains(key)) << key;
  EXPECT_EQ(summary["aggregate"]["runs"], 2);
  EXPECT_EQ(summary["runs"][1]["seed"], 4);
  EXPECT_GT(summary["runs"][0]["distance_m"].get<double>(), 0.1);
  // Each run's pictures show that run: the arena from above with the robot's
  // footprint (its colour, 200 30 30) and path; the model with points of the
  // types it saw (the legend names each type drawn, in its display_rgb);
  // the camera's frame at 4x with the scan lines drawn.
  const Config config = io::loadConfig(kConfig, {}).value().config;
  for (const char* run : {"run_3", "run_4"}) {
    SCOPED_TRACE(run);
    const std::string d = dir / ("sim/" + std::string(run) + "/");
    const nlohmann::json metrics = nlohmann::json::parse(slurp(d + "metrics.json"));
    EXPECT_EQ(metrics["seed"], run == std::string("run_3") ? 3 : 4);
    const io::RgbImage path = io::readRgbImage(d + "path.png").value();
    EXPECT_GT(path.width, 600);  // the 4.2 m arena at 150 px/m
    EXPECT_GT(path.width, path.height);
    EXPECT_GT(pixelsOf(path, {200, 30, 30}), 30) << "the robot's footprint and arrow";
    // Issue 16: a scale bar (1 m, white) bottom right, the path's time key top right.
    int bar = 0, key = 0;
    for (int v = 0; v < path.height; ++v)
      for (int u = path.width - 200; u < path.width; ++u) {
        const std::uint8_t* p = &path.rgb[(static_cast<std::size_t>(v) * path.width + u) * 3];
        bar += v >= path.height - 30 && p[0] == 255 && p[1] == 255 && p[2] == 255;
        key += v < 30 && p[0] == 255 && p[1] > 40 && p[1] < 200 && p[1] == p[2];
      }
    EXPECT_GT(bar, 150) << "a 150 px bar, 2 px thick";
    EXPECT_GT(key, 50) << "the path's shades from start to now";
    const io::RgbImage model = io::readRgbImage(d + "model.png").value();
    EXPECT_EQ(model.width, 640);
    EXPECT_EQ(model.height, 640);
    int types_drawn = 0;
    for (const ObjectRule& t : config.objects.types) {
      const int n = pixelsOf(model, t.display_rgb);
      if (n == 0) continue;
      ++types_drawn;
      EXPECT_GE(n, 100) << t.name << ": its legend square (10 x 10), there only if drawn";
    }
    EXPECT_GE(types_drawn, 2);
    const io::RgbImage camera = io::readRgbImage(d + "camera.png").value();
    EXPECT_EQ(camera.width, 176 * 4);
    EXPECT_EQ(camera.height, 144 * 4);
    EXPECT_GT(distinctColours(camera), 200) << "a rendered frame, not a blank one";
  }
  // The last frame and its labels train a colour table.
  const CommandRun train = vsonar(
      dir, "train --config " + std::string(VSONAR_SOURCE_DIR) +
               "/config/robocup_aibo.yaml --image " + (dir / "sim/run_3/frame.png") + " --labels " +
               (dir / "sim/run_3/frame_labels.png") + " -o " + (dir / "sim.tm"));
  ASSERT_EQ(train.code, 0) << train.err;
  EXPECT_NE(train.out.find("floor_green"), std::string::npos) << train.out;
  // The video of the first run only (--video 1 by default): an AVI.
  EXPECT_EQ(slurp(dir / "sim/run_3/video.avi").substr(0, 4), "RIFF");
  EXPECT_FALSE(fs::exists(dir / "sim/run_4/video.avi"));
  EXPECT_FALSE(fs::exists(dir / "sim/run_3/video.avi.part.avi"));
  const CommandRun bad = vsonar(dir, "sim --seconds 0 -o " + (dir / "bad"));
  EXPECT_EQ(bad.code, 2);
  EXPECT_FALSE(fs::exists(dir / "bad/summary.json"));
}

// Issue 15 (../shared/reliability): values that would never end, run blind,
// overflow or allocate without bound are one-line errors before any output.
TEST(Cli, HostileValuesAreClearErrorsAndWriteNothing) {
  ScratchDir dir;
  const std::string sim = "sim --video 0 -o " + (dir / "s");
  expectFailure(dir, sim + " --seconds inf", 2, "--seconds must lie in", dir / "s");
  expectFailure(dir, sim + " --seconds 1e308", 2, "--seconds must lie in", dir / "s");
  expectFailure(dir, sim + " --head-pan-deg nan", 2, "--head-pan-deg", dir / "s");
  expectFailure(dir, sim + " --head-period-s -3", 2, "--head-period-s", dir / "s");
  expectFailure(dir, sim + " --odometry-noise inf", 2, "--odometry-noise", dir / "s");
  expectFailure(dir, sim + " --obstacles 20000", 2, "--obstacles", dir / "s");
  expectFailure(dir, sim + " --mats 11", 2, "--mats must be 0..10", dir / "s");
  expectFailure(dir, sim + " --mats -1", 2, "--mats must be 0..10", dir / "s");
  expectFailure(dir, sim + " --set behavior.max_speed_mps=1e308", 2, "speeds must lie in",
                dir / "s");
  // Worlds: too large a floor, a number out of range, a walk off the floor, a
  // key that is no name.
  auto world = [&](const std::string& name, const std::string& text) {
    EXPECT_TRUE(io::writeFileAtomic(dir / name, text).ok());
    return sim + " --world " + (dir / name);
  };
  expectFailure(dir,
                world("huge.yaml", "base: none\nfloor_extent: [[-1e6, -1e6], [1e6, -1e6], "
                                   "[1e6, 1e6], [-1e6, 1e6]]\n"),
                1, "floor_extent[0]: expected finite numbers within", dir / "s");
  expectFailure(dir,
                world("wide.yaml", "base: none\nfloor_extent: [[-150, -1], [150, -1], [150, 1], "
                                   "[-150, 1]]\n"),
                1, "floor_extent: the floor must fit in a 200 m square", dir / "s");
  expectFailure(dir,
                world("walk.yaml", "base: none\nfloor_extent: [[-5, -5], [5, -5], [5, 5], "
                                   "[-5, 5]]\nmovers: [{waypoints: [[1, 1], [90, 1]]}]\n"),
                1, "movers[0]: a waypoint lies outside the floor", dir / "s");
  expectFailure(dir, world("key.yaml", "{[1, 2]: 3}\n"), 1, "a key must be a name", dir / "s");
  expectFailure(dir, world("clutter.yaml", "base: paper_arena\nclutter: {obstacles: 2000}\n"), 1,
                "clutter.obstacles: at most 40", dir / "s");
  // An absurd camera matrix (it once made the scan read past the image).
  ASSERT_EQ(vsonar(dir, trainArgs(dir / "field.tm")).code, 0);
  expectFailure(dir,
                "detect --config " + kConfig + " --set colors.table=" + (dir / "field.tm") +
                    " --set 'camera.camera_info.camera_matrix.data=[169.05, -1e308, "
                    "87.5, 0, 169.05, 71.5, 0, 0, 1]' --image " + kData +
                    "/field_test.png --json " + (dir / "d.json"),
                2, "camera_matrix out of range", dir / "d.json");
  // --json - streams the JSON alone to stdout; the summary goes to stderr.
  const CommandRun streamed =
      vsonar(dir, "detect --config " + kConfig + " --set colors.table=" + (dir / "field.tm") +
                      " --image " + kData + "/field_test.png --json - --overlay " + (dir / "o.png"));
  EXPECT_EQ(streamed.code, 0) << streamed.err;
  EXPECT_FALSE(nlohmann::json::parse(streamed.out)["rays"].empty()) << streamed.out;
  EXPECT_NE(streamed.err.find("wrote -"), std::string::npos) << streamed.err;
  // train writes both outputs or neither.
  expectFailure(dir, trainArgs(dir / "t.tm") + " --col " + (dir / "no/t.col"), 1,
                "does not exist", dir / "t.tm");
  // The smaller findings: clear words and the README's exit codes.
  expectFailure(dir, "frobnicate", 2, "unknown command 'frobnicate'", dir / "none");
  expectFailure(dir, "print-config --config " + (dir / "missing.yaml"), 1, "missing.yaml",
                dir / "none");
  ASSERT_TRUE(io::writeFileAtomic(dir / "dup.yaml", "scan: {max_range_m: 3, max_range_m: 4}\n").ok());
  expectFailure(dir, "print-config --config " + (dir / "dup.yaml"), 1,
                "scan.max_range_m: given twice", dir / "none");
  expectFailure(dir, "print-config --config " + kConfig + " --set colors.classes.1abc.confidence=0.5",
                2, "index it with a number", dir / "none");
  expectFailure(dir, sim + " --set camera.pose.xyz=[0,0,-0.1]", 1, "at or below the floor",
                dir / "s");
  const std::string run = "run --config " + kConfig + " --set colors.table=" + (dir / "field.tm") +
                          " --input " + kData + "/field_test.png -o " + (dir / "r.jsonl");
  expectFailure(dir, run + " --fps -1", 2, "--fps must lie in", dir / "r.jsonl");
  expectFailure(dir, run + " --odometry /dev/zero", 1, "/dev/zero:1: line longer than",
                dir / "r.jsonl");
  ASSERT_TRUE(io::writeFileAtomic(dir / "p.jsonl", "{\"t\": 1e400}\n").ok());
  expectFailure(dir, run + " --poses " + (dir / "p.jsonl"), 1, "number overflow", dir / "r.jsonl");
}

TEST(Cli, SimWorldFilesAndTheirErrors) {
  ScratchDir dir;
  const std::string worlds = std::string(VSONAR_SOURCE_DIR) + "/config/worlds/";
  const CommandRun ok = vsonar(dir, "sim --seconds 1 --video 0 --world " + worlds +
                                        "robocup_clutter.yaml -o " + (dir / "clutter"));
  ASSERT_EQ(ok.code, 0) << ok.err;
  EXPECT_TRUE(fs::exists(dir / "clutter/summary.json"));
  EXPECT_FALSE(fs::exists(dir / "clutter/video.avi"));  // --video 0
  // A world with a typo: a clear error naming the entry, nothing written.
  const std::string bad_world = dir / "typo.yaml";
  {
    std::ofstream f(bad_world);
    f << "base: paper_arena\ncylinders: [{centre: [1, 1], radius: 0.1, hieght: 0.3}]\n";
  }
  const CommandRun typo = vsonar(dir, "sim --world " + bad_world + " -o " + (dir / "typo"));
  EXPECT_EQ(typo.code, 1);
  EXPECT_NE(typo.err.find("cylinders[0].hieght: unknown key"), std::string::npos) << typo.err;
  EXPECT_EQ(std::count(typo.err.begin(), typo.err.end(), '\n'), 1) << typo.err;
  EXPECT_FALSE(fs::exists(dir / "typo/summary.json"));
  // --obstacles is for the default world only.
  const CommandRun both =
      vsonar(dir, "sim --obstacles 3 --world " + bad_world + " -o " + (dir / "both"));
  EXPECT_EQ(both.code, 2);
  const CommandRun mats =
      vsonar(dir, "sim --mats 2 --world " + bad_world + " -o " + (dir / "both"));
  EXPECT_EQ(mats.code, 2);
  EXPECT_NE(mats.err.find("--world excludes --mats"), std::string::npos) << mats.err;
}

}  // namespace
}  // namespace vsonar
