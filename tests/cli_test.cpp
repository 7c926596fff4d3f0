// End-to-end tests of the vsonar command: what a user runs, what it prints,
// its exit codes (0 ok, 2 usage, 1 runtime), and that a failed command writes
// nothing (SPEC §4).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "../io/src/test_paths.hpp"
#include "vsonar/io/file_util.hpp"
#include "vsonar/io/image_io.hpp"
#include "vsonar/io/tm_file.hpp"

namespace vsonar {
namespace {

namespace fs = std::filesystem;
using vsonar::testing::ScratchDir;
using vsonar::testing::sourceDir;

struct CommandRun {
  int code = -1;
  std::string out;
  std::string err;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

CommandRun vsonar(const ScratchDir& dir, const std::string& args) {
  const std::string out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd = std::string(VSONAR_CLI) + " " + args + " >" + out + " 2>" + err;
  const int status = std::system(cmd.c_str());
  CommandRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  fs::remove(out);
  fs::remove(err);
  return r;
}

const std::string kConfig = sourceDir() + "/config/robocup_aibo.yaml";
const std::string kData = sourceDir() + "/examples/data";

std::string trainArgs(const std::string& out) {
  return "train --config " + kConfig + " --image " + kData + "/field_train.png --labels " + kData +
         "/field_train_labels.png -o " + out;
}

// The class colour at (x, y) of a segmented PNG.
std::array<std::uint8_t, 3> colourAt(const std::string& png, int x, int y) {
  const io::RgbImage img = io::readRgbImage(png).value();
  const std::size_t i = (static_cast<std::size_t>(y) * img.width + x) * 3;
  return {img.rgb[i], img.rgb[i + 1], img.rgb[i + 2]};
}

using Rgb = std::array<std::uint8_t, 3>;
const Rgb kGreen{0, 160, 0}, kOrange{255, 128, 0}, kUnknown{128, 128, 128}, kWhite{255, 255, 255},
    kYellow{255, 230, 0}, kBlue{0, 0, 220}, kRed{220, 0, 0};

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
  // Known surfaces of the test scene (examples/data/make_example_scene.cpp).
  const std::string seg = dir / "seg.png";
  EXPECT_EQ(colourAt(seg, 90, 170), kOrange);    // the ball
  EXPECT_EQ(colourAt(seg, 160, 220), kGreen);    // carpet
  EXPECT_EQ(colourAt(seg, 120, 70), kWhite);     // the border wall
  EXPECT_EQ(colourAt(seg, 40, 60), kYellow);     // the yellow goal
  EXPECT_EQ(colourAt(seg, 175, 138), kBlue);     // the blue robot's uniform
  EXPECT_EQ(colourAt(seg, 70, 100), kRed);       // the red robot's uniform
  EXPECT_EQ(colourAt(seg, 260, 185), kUnknown);  // the brown box: an unknown obstacle
  EXPECT_EQ(colourAt(seg, 160, 20), kUnknown);   // the room beyond the field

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

TEST(Cli, FloorRegionBootstrapsTheFloorClass) {
  ScratchDir dir;
  // The bottom strip of the training scene is carpet (and a bit of the stripe).
  const CommandRun t =
      vsonar(dir, "train --config " + kConfig + " --image " + kData +
                      "/field_train.png --floor-region 0,215,100,215,100,240,0,240 -o " +
                      (dir / "floor.tm"));
  ASSERT_EQ(t.code, 0) << t.err;
  EXPECT_NE(t.out.find("floor_green"), std::string::npos);
  const CommandRun c =
      vsonar(dir, "classify --config " + kConfig + " --set colors.table=" + (dir / "floor.tm") +
                      " --image " + kData + "/field_test.png -o " + (dir / "seg.png"));
  ASSERT_EQ(c.code, 0) << c.err;
  EXPECT_EQ(colourAt(dir / "seg.png", 160, 220), kGreen);
  EXPECT_EQ(colourAt(dir / "seg.png", 90, 170), kUnknown);  // the ball is not floor
}

TEST(Cli, PrintConfigLoadsBackUnchanged) {
  ScratchDir dir;
  const CommandRun a =
      vsonar(dir, "print-config --config " + kConfig + " --set camera.pose.rpy=[0,0.3,0]");
  ASSERT_EQ(a.code, 0) << a.err;
  EXPECT_NE(a.out.find("rpy: [0, 0.3, 0]"), std::string::npos) << a.out;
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
  expectFailure(dir,
                "classify --config " + kConfig + " --image " + kData + "/field_test.png -o " +
                    (dir / "s.png"),
                2, "no colour table", dir / "s.png");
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
  black.width = 320;
  black.height = 240;
  black.rgb.assign(320 * 240 * 3, 0);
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

}  // namespace
}  // namespace vsonar
