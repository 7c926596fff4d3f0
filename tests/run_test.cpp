// `vsonar run` end to end (issue 4): a sequence rendered by the simulator, the
// robot driving towards a box and then turning away from it, as an image folder,
// a video file and a live stream (a FIFO carrying MJPEG, as ffmpeg would feed
// it), with exact odometry. And the bad input of the issue: odometry going back
// in time, NaN, jumps, poses whose stamps match no frame, unreadable videos, a
// camera that disappears, Ctrl-C — each with a clear message and nothing lost.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <sstream>
#include <thread>

#include "../io/src/test_paths.hpp"
#include "cli_runner.hpp"
#include "sim_fixture.hpp"
#include "vsonar/angles.hpp"
#include "vsonar/io/image_io.hpp"
#include "vsonar/io/tm_file.hpp"
#include "vsonar/io/vision_io.hpp"
#include "vsonar/sim/closed_loop.hpp"
#include "vsonar/sim_io/outputs.hpp"
#include "vsonar/sonar.hpp"

extern char** environ;

namespace vsonar {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::ScratchDir;

constexpr int kFrames = 100;  // 4 s at 25 Hz
constexpr double kFramePeriod = 0.04;
constexpr double kOdomPeriod = 0.032;   // 31.25 Hz, the AIBO's motion updates
const Eigen::Vector2d kBox(0.9, -0.1);  // the arena's brown box (sim_fixture.hpp)

// The robot's true pose in the arena: 2 s forward at 0.15 m/s from (-1, 0),
// then 2 s turning left on the spot at 0.8 rad/s (the box leaves the view).
Eigen::Vector3d robotPose(double t) {
  const double drive = std::min(t, 2.0), turn = std::max(0.0, t - 2.0);
  return {-1.0 + 0.15 * drive, 0.0, 0.8 * turn};
}

std::string configPath() { return testing::sourceDir() + "/config/robocup_aibo.yaml"; }

// The sequence, rendered once for the suite: frames/NNNN.png, odometry.csv,
// poses.jsonl, sequence.avi, the trained table, and the frames as JPEG bytes.
class RunSequence : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("vsonar_run_sequence_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "frames");
    const Config c = io::loadConfig(configPath(), {}).value().config;
    io::TmFile tm;
    tm.table = testing::trainOnArena(c);
    ASSERT_TRUE(io::writeTmFile(path("field.tm"), tm).ok());
    const CameraModel model =
        CameraModel::create(toIntrinsics(c.camera.camera_info).value()).value();
    const Eigen::Isometry3d robot_T_camera =
        poseFromXyzRpy(c.camera.pose.xyz, c.camera.pose.rpy).value();
    const sim::Scene scene = testing::arena();
    cv::VideoWriter video(path("sequence.avi"), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25,
                          cv::Size(model.width(), model.height()));
    ASSERT_TRUE(video.isOpened());
    std::ofstream poses(path("poses.jsonl"));
    for (int i = 0; i < kFrames; ++i) {
      const double t = i * kFramePeriod;
      const Eigen::Vector3d p = robotPose(t);  // x, y, yaw
      const Eigen::Isometry3d world_T_camera =
          sim::worldTRobot(sim::makePose(p.x(), p.y(), p.z())) * robot_T_camera;
      const testing::Frame f =
          testing::render(scene, model, world_T_camera, c, 1000 + static_cast<unsigned>(i));
      io::RgbImage rgb{model.width(), model.height(), f.rgb};
      char name[32];
      std::snprintf(name, sizeof name, "frames/%04d.png", i);
      ASSERT_TRUE(io::writePng(path(name), rgb).ok());
      cv::Mat m(model.height(), model.width(), CV_8UC3, rgb.rgb.data()), bgr;
      cv::cvtColor(m, bgr, cv::COLOR_RGB2BGR);
      video.write(bgr);
      std::vector<std::uint8_t> jpeg;
      cv::imencode(".jpg", bgr, jpeg, {cv::IMWRITE_JPEG_QUALITY, 95});
      jpegs_.push_back(jpeg);
      poses << json{{"t", t}, {"xyz", c.camera.pose.xyz}, {"rpy", c.camera.pose.rpy}}.dump()
            << "\n";
    }
    std::ofstream odo(path("odometry.csv"));
    odo << "t,x,y,theta\n";
    for (int k = 0; k * kOdomPeriod <= kFrames * kFramePeriod; ++k) {
      const Eigen::Vector3d p = robotPose(k * kOdomPeriod);
      odo << k * kOdomPeriod << "," << p.x() << "," << p.y() << "," << p.z() << "\n";
    }
  }
  static void TearDownTestSuite() {
    if (!std::getenv("VSONAR_KEEP_SEQUENCE")) fs::remove_all(dir_);
  }

  static std::string path(const std::string& name) { return (dir_ / name).string(); }
  static std::string base() {
    return "run --config " + configPath() + " --set colors.table=" + path("field.tm");
  }

  static fs::path dir_;
  static std::vector<std::vector<std::uint8_t>> jpegs_;
};
fs::path RunSequence::dir_;
std::vector<std::vector<std::uint8_t>> RunSequence::jpegs_;

using testing::CommandRun;
using testing::slurp;
using testing::vsonar;

std::vector<std::string> textLines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

std::vector<json> readLines(const std::string& path) {
  std::ifstream in(path);
  std::vector<json> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(json::parse(l));  // throws if cut
  return lines;
}

int countLines(const std::string& path) {
  std::ifstream in(path);
  int n = 0;
  for (std::string l; std::getline(in, l);) ++n;
  return n;
}

double range(const json& v) {
  if (v.is_null()) return std::nan("");
  if (v.is_string()) return v == "inf" ? INFINITY : -INFINITY;
  return v.get<double>();
}

// Where the box is in the robot's frame at time t, and whether the model of a
// line remembers an unknown obstacle there.
bool modelHasBox(const json& line, double t) {
  const Eigen::Vector3d p = robotPose(t);
  const Eigen::Vector2d rel = Eigen::Rotation2Dd(-p.z()) * (kBox - p.head<2>());
  if (!line["model"].contains("unknown_obstacle")) return false;
  for (const json& q : line["model"]["unknown_obstacle"]) {
    const Eigen::Vector2d m(q[1].get<double>(), q[2].get<double>());
    if ((m - rel).norm() < 0.25) return true;  // within the box's half-diagonal + a margin
  }
  return false;
}

void expectWellFormed(const std::vector<json>& lines) {
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const json& l = lines[i];
    for (const char* key : {"frame", "t", "name", "vision", "scan", "command", "model", "odometry"})
      ASSERT_TRUE(l.contains(key)) << "line " << i << " lacks " << key;
    ASSERT_EQ(l["scan"]["ranges"].size(), 72u) << i;
    EXPECT_NEAR(l["scan"]["angle_increment_rad"].get<double>(), degToRad(5), 1e-6);
  }
}

TEST_F(RunSequence, FolderWithOdometryRemembersTheBoxItTurnedAwayFrom) {
  ScratchDir dir;
  const CommandRun r = vsonar(dir, base() + " --input " + path("frames") + " --odometry " +
                                       path("odometry.csv") + " -o " + (dir / "out.jsonl"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_NE(r.out.find("100 frames, 100 with vision, 0 warnings"), std::string::npos) << r.out;
  const std::vector<json> lines = readLines(dir / "out.jsonl");
  ASSERT_EQ(lines.size(), static_cast<std::size_t>(kFrames));
  expectWellFormed(lines);
  for (int i = 0; i < kFrames; ++i) {
    EXPECT_EQ(lines[i]["frame"], i);
    EXPECT_NEAR(lines[i]["t"].get<double>(), i * kFramePeriod, 1e-9);
    EXPECT_TRUE(lines[i]["vision"].get<bool>());
    // Odometry at the last sample at or before the frame.
    const double t_odo = std::floor(i * kFramePeriod / kOdomPeriod + 1e-9) * kOdomPeriod;
    EXPECT_NEAR(lines[i]["odometry"]["x_m"].get<double>(), robotPose(t_odo).x(), 1e-3) << i;
  }
  // Driving towards the box: seen and in the model where it is.
  EXPECT_TRUE(modelHasBox(lines[49], 49 * kFramePeriod));
  // Turned ~90 degrees left: out of view (no ray in view looks at it) ...
  const json& last = lines.back();
  const double t_last = (kFrames - 1) * kFramePeriod;
  const Eigen::Vector3d p = robotPose(t_last);
  const Eigen::Vector2d rel = Eigen::Rotation2Dd(-p.z()) * (kBox - p.head<2>());
  const double box_angle = std::atan2(rel.y(), rel.x());
  EXPECT_LT(box_angle, degToRad(-70));
  // ... but remembered where it now is, moved by odometry (the paper's Figure 5).
  EXPECT_TRUE(modelHasBox(last, t_last)) << last["model"].dump();
  // The scan reports it: finite range towards the box.
  int k = static_cast<int>(std::lround(box_angle / degToRad(5)));
  k = (k % 72 + 72) % 72;
  bool finite = false;
  for (int d = -2; d <= 2; ++d)
    finite = finite || std::isfinite(range(last["scan"]["ranges"][(k + d + 72) % 72]));
  EXPECT_TRUE(finite);
  // Behind the robot nothing was ever seen: no information.
  EXPECT_TRUE(std::isnan(range(last["scan"]["ranges"][36])));
  // Free ahead at the start (the box is 1.9 m away): full speed.
  EXPECT_GT(lines[0]["command"]["forward_mps"].get<double>(), 0.15);
  // The picture: written, the default size.
  const Result<io::RgbImage> png = io::readRgbImage(dir / "model.png");
  ASSERT_TRUE(png.ok()) << png.error();
  EXPECT_EQ(png->width, 640);
  EXPECT_EQ(png->height, 640);
}

TEST_F(RunSequence, WithoutOdometryTheModelIsNotMoved) {
  ScratchDir dir;
  const CommandRun r = vsonar(dir, base() + " --input " + path("frames") + " -o " +
                                       (dir / "out.jsonl") + " --model-png none");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<json> lines = readLines(dir / "out.jsonl");
  ASSERT_EQ(lines.size(), static_cast<std::size_t>(kFrames));
  EXPECT_TRUE(lines.back()["odometry"].is_null());
  EXPECT_FALSE(fs::exists(dir / "model.png"));
  // The box was last seen around 2.3 s ahead-right; unmoved, it stays there in
  // the model while the real robot has turned: without odometry it cannot know.
  EXPECT_FALSE(modelHasBox(lines.back(), (kFrames - 1) * kFramePeriod));
}

TEST_F(RunSequence, VideoFileGivesTheSameStream) {
  ScratchDir dir;
  const CommandRun r = vsonar(dir, base() + " --input " + path("sequence.avi") + " --odometry " +
                                       path("odometry.csv") + " --poses " + path("poses.jsonl") +
                                       " -o " + (dir / "out.jsonl"));
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<json> lines = readLines(dir / "out.jsonl");
  ASSERT_EQ(lines.size(), static_cast<std::size_t>(kFrames));
  expectWellFormed(lines);
  EXPECT_NEAR(lines[10]["t"].get<double>(), 0.4, 1e-6);  // the container's stamps
  int with_vision = 0;
  for (const json& l : lines) with_vision += l["vision"].get<bool>();
  EXPECT_EQ(with_vision, kFrames);
  EXPECT_TRUE(modelHasBox(lines.back(), (kFrames - 1) * kFramePeriod))
      << lines.back()["model"].dump();
}

TEST_F(RunSequence, BadOdometryIsSkippedOrResetsTheModelAndTheStreamGoesOn) {
  ScratchDir dir;
  std::ifstream in(path("odometry.csv"));
  std::ofstream out(dir / "odo.csv");
  int n = 0;
  for (std::string l; std::getline(in, l); ++n) {
    out << l << "\n";
    if (n == 20) out << "0.1,0,0,0\n";          // back in time (line 22)
    if (n == 30) out << "0.97,nan,0,0\n";       // NaN (line 33)
    if (n == 90) out << "2.885,5.0,3.0,1.0\n";  // a jump of several metres (line 94)
  }
  out.close();
  const CommandRun r = vsonar(dir, base() + " --input " + path("frames") + " --odometry " +
                                       (dir / "odo.csv") + " -o " + (dir / "out.jsonl"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("odo.csv:22: t = 0.100000: the stamp does not advance"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("odo.csv:33: t = 0.970000: a value is not finite"), std::string::npos);
  EXPECT_NE(r.err.find("odo.csv:94: t = 2.885000: the robot jumped"), std::string::npos);
  const std::vector<json> lines = readLines(dir / "out.jsonl");
  ASSERT_EQ(lines.size(), static_cast<std::size_t>(kFrames));  // nothing lost
  // The warnings are on the lines of the frames they happened before.
  // The bad row jumps away and the next good row jumps back: two jumps, both
  // before frame 73 (2.885 s and 2.912 s < 73 * 0.04 = 2.92 s).
  std::vector<int> jump_frames;
  for (const json& l : lines) {
    if (!l.contains("warnings")) continue;
    for (const json& w : l["warnings"])
      if (w.get<std::string>().find("jumped") != std::string::npos)
        jump_frames.push_back(l["frame"]);
  }
  ASSERT_EQ(jump_frames, (std::vector<int>{73, 73}));
  // Right after the jump the model holds only what this frame saw: every point
  // lies in the camera's view (about ±28 degrees), the older memory is gone.
  for (const auto& [type, points] : lines[73]["model"].items()) {
    for (const json& q : points) {
      const double a = wrapAngle(q[0].get<double>());
      EXPECT_LT(std::abs(a), degToRad(35)) << type;
    }
  }
  // Tracking goes on from the good rows after the jump.
  EXPECT_NEAR(lines[74]["odometry"]["x_m"].get<double>(), robotPose(2.944).x(), 1e-4);
  EXPECT_NEAR(lines[74]["odometry"]["theta_rad"].get<double>(), robotPose(2.944).z(), 1e-4);
}

TEST_F(RunSequence, PosesWithMismatchedStampsSkipVisionWithAWarning) {
  ScratchDir dir;
  std::ifstream in(path("poses.jsonl"));
  std::ofstream out(dir / "poses.jsonl");
  int i = 0;
  for (std::string l; std::getline(in, l); ++i) {
    json j = json::parse(l);
    if (i >= 50) j["t"] = j["t"].get<double>() + 10.0;  // frames 50.. have no pose near them
    out << j.dump() << "\n";
  }
  out.close();
  const CommandRun r = vsonar(dir, base() + " --input " + path("frames") + " --poses " +
                                       (dir / "poses.jsonl") + " -o " + (dir / "out.jsonl"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("0050.png: no camera pose within 0.020000 s of its stamp 2.000000 s"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("further 'pose' warnings only in the output"), std::string::npos);
  const std::vector<json> lines = readLines(dir / "out.jsonl");
  ASSERT_EQ(lines.size(), static_cast<std::size_t>(kFrames));
  for (int k = 0; k < kFrames; ++k) {
    EXPECT_EQ(lines[k]["vision"].get<bool>(), k < 50) << k;
    EXPECT_EQ(lines[k].contains("warnings"), k >= 50) << k;
  }
}

// Issue 16: frames vision can use none of (here another camera's size) make
// a failed run, saying why, with every line kept.
TEST_F(RunSequence, AStreamVisionCanUseNoneOfFailsSayingWhy) {
  ScratchDir dir;
  fs::create_directories(dir / "frames");
  io::RgbImage small;
  small.width = 64;
  small.height = 48;
  small.rgb.assign(64 * 48 * 3, 90);
  for (int i = 0; i < 5; ++i) {
    ASSERT_TRUE(io::writePng(dir / ("frames/000" + std::to_string(i) + ".png"), small).ok());
  }
  const CommandRun r =
      vsonar(dir, base() + " --input " + (dir / "frames") + " -o " + (dir / "out.jsonl"));
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("vision could use none of the 5 frames of"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("(the first: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("64x48"), std::string::npos) << r.err;  // the reason names the size
  EXPECT_EQ(readLines(dir / "out.jsonl").size(), 5u);           // nothing lost
}

TEST_F(RunSequence, AnUnreadableFrameIsSkippedAndTheRestRuns) {
  ScratchDir dir;
  fs::create_directories(dir / "frames");
  for (int i = 0; i < 10; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "frames/%04d.png", i);
    fs::copy_file(path(name), dir / name);
  }
  std::ofstream(dir / "frames/0004.png") << "not a png";
  const CommandRun r =
      vsonar(dir, base() + " --input " + (dir / "frames") + " -o " + (dir / "out.jsonl"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("0004.png"), std::string::npos) << r.err;
  const std::vector<json> lines = readLines(dir / "out.jsonl");
  ASSERT_EQ(lines.size(), 10u);
  for (int k = 0; k < 10; ++k) EXPECT_EQ(lines[k]["vision"].get<bool>(), k != 4) << k;
}

TEST_F(RunSequence, InputThatCannotBeReadFailsBeforeWritingAnything) {
  ScratchDir dir;
  std::ofstream(dir / "garbage.avi") << "this is not a video";
  std::ofstream(dir / "bad.csv") << "t,x,y,theta\n0,0,0,0\n0.1,zero,0,0\n";
  fs::create_directories(dir / "empty");
  struct Case {
    std::string args, message;
  } cases[] = {
      {" --input " + (dir / "garbage.avi"), "cannot read it as a video"},
      {" --input " + (dir / "missing.avi"), "no such file, folder or camera"},
      {" --input /dev/video97", "no such file, folder or camera"},
      {" --input " + (dir / "empty"), "no image files in the folder"},
      {" --input " + path("frames") + " --odometry " + (dir / "bad.csv"),
       "bad.csv:3: expected four numbers t,x,y,theta"},
      {" --input " + path("frames") + " --poses " + (dir / "bad.csv"), "not a JSON object"},
  };
  for (const Case& c : cases) {
    const CommandRun r = vsonar(dir, base() + c.args + " -o " + (dir / "out.jsonl"));
    EXPECT_EQ(r.code, 1) << c.args;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find("vsonar: error: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out.jsonl")) << c.args;
    EXPECT_FALSE(fs::exists(dir / "model.png")) << c.args;
  }
  const CommandRun usage = vsonar(
      dir, base() + " --input " + path("frames") + " --max-frames -1 -o " + (dir / "out.jsonl"));
  EXPECT_EQ(usage.code, 2) << usage.err;
}

TEST_F(RunSequence, ATruncatedVideoKeepsWhatItHadWithAWarning) {
  ScratchDir dir;
  const std::uintmax_t size = fs::file_size(path("sequence.avi"));
  fs::copy_file(path("sequence.avi"), dir / "cut.avi");
  fs::resize_file(dir / "cut.avi", size / 2);
  const CommandRun r =
      vsonar(dir, base() + " --input " + (dir / "cut.avi") + " -o " + (dir / "out.jsonl"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("of 100 frames (truncated or damaged)"), std::string::npos) << r.err;
  const int n = countLines(dir / "out.jsonl");
  EXPECT_GT(n, 10);
  EXPECT_LT(n, kFrames);
  EXPECT_EQ(readLines(dir / "out.jsonl").size(), static_cast<std::size_t>(n));
}

// A live stream through a FIFO (what `ffmpeg -f v4l2 -i /dev/video0 -f mjpeg fifo`
// or a network camera would feed): `frames` JPEGs, then either the writer goes
// away (the camera disappears) or keeps going until `stop`.
class FifoCamera {
 public:
  FifoCamera(std::string path, const std::vector<std::vector<std::uint8_t>>& jpegs, int frames,
             bool keep_going)
      : path_(std::move(path)) {
    ::signal(SIGPIPE, SIG_IGN);
    EXPECT_EQ(::mkfifo(path_.c_str(), 0600), 0);
    writer_ = std::thread([this, &jpegs, frames, keep_going] {
      int fd = -1;
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
      while (fd < 0 && !stop_ && std::chrono::steady_clock::now() < deadline) {
        fd = ::open(path_.c_str(), O_WRONLY | O_NONBLOCK);  // fails until the reader opens
        if (fd < 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
      if (fd < 0) return;
      ::fcntl(fd, F_SETFL, 0);  // blocking writes from here on
      for (int i = 0; (i < frames || keep_going) && !stop_; ++i) {
        const std::vector<std::uint8_t>& j = jpegs[static_cast<std::size_t>(i) % jpegs.size()];
        if (::write(fd, j.data(), j.size()) != static_cast<ssize_t>(j.size())) break;
        if (keep_going) std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
      ::close(fd);
    });
  }
  ~FifoCamera() {
    stop_ = true;
    writer_.join();
  }
  FifoCamera(const FifoCamera&) = delete;
  FifoCamera& operator=(const FifoCamera&) = delete;

 private:
  std::string path_;
  std::atomic<bool> stop_{false};
  std::thread writer_;
};

TEST_F(RunSequence, ACameraThatDisappearsStopsCleanlyKeepingItsLines) {
  ScratchDir dir;
  FifoCamera camera(dir / "camera", jpegs_, 30, false);
  const CommandRun r =
      vsonar(dir, base() + " --input " + (dir / "camera") + " -o " + (dir / "out.jsonl"));
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("stopped delivering frames after"), std::string::npos) << r.err;
  const std::vector<json> lines = readLines(dir / "out.jsonl");
  EXPECT_GE(lines.size(), 25u);  // FFmpeg may keep the last frames of a cut stream
  EXPECT_LE(lines.size(), 30u);
  EXPECT_NE(r.err.find("the " + std::to_string(lines.size()) + " frames before are in"),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(fs::exists(dir / "model.png"));
  for (std::size_t i = 1; i < lines.size(); ++i)  // live stamps: the clock at arrival
    EXPECT_GE(lines[i]["t"].get<double>(), lines[i - 1]["t"].get<double>());
}

// Issue 15: a disk that fills up mid-stream (here a file size limit, which
// fails write(2) the same way) leaves the file ending with its last whole
// line, and says so; and the model picture's folder is checked before the
// stream starts.
TEST_F(RunSequence, AFullDiskLeavesOnlyWholeLines) {
  ScratchDir dir;
  const std::string out = dir / "out.jsonl", err = dir / "err.txt";
  const std::string cmd = "bash -c \"trap '' XFSZ; ulimit -f 24; exec " + std::string(VSONAR_CLI) +
                          " " + base() + " --input " + path("frames") + " -o " + out +
                          " --model-png none\" 2>" + err + " >/dev/null";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1) << slurp(err);
  EXPECT_NE(slurp(err).find("write failed after"), std::string::npos) << slurp(err);
  EXPECT_NE(slurp(err).find("ends with the last whole line"), std::string::npos) << slurp(err);
  const std::string text = slurp(out);
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n') << "a partial last line";
  const std::vector<json> lines = readLines(out);  // every line whole
  EXPECT_GE(lines.size(), 1u);
  EXPECT_LT(lines.size(), static_cast<std::size_t>(kFrames));  // the limit did cut the stream
  expectWellFormed(lines);

  const CommandRun r = vsonar(dir, base() + " --input " + path("frames") + " -o " +
                                       (dir / "b.jsonl") + " --model-png " + (dir / "no/m.png"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("does not exist"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "b.jsonl"));
}

// Starts `vsonar ARGS` (words split at spaces) in the background, stdout and
// stderr to files; -1 when it could not.
pid_t spawnVsonar(const std::string& args, const std::string& so, const std::string& se) {
  const std::string cmd = std::string(VSONAR_CLI) + " " + args;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, so.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, se.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<std::string> words;
  std::istringstream ss(cmd);
  for (std::string w; ss >> w;) words.push_back(w);
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int r = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return r == 0 ? pid : -1;
}

// Issue 15: a FIFO nobody writes to yet does not block run in open(2) for
// ever: it says it waits, and Ctrl-C stops it, with no output made.
TEST_F(RunSequence, AFifoWithNoWriterSaysItWaitsAndStopsOnCtrlC) {
  ScratchDir dir;
  ASSERT_EQ(::mkfifo((dir / "camera").c_str(), 0600), 0);
  const std::string out = dir / "out.jsonl", so = dir / "so.txt", se = dir / "se.txt";
  const pid_t pid = spawnVsonar(base() + " --input " + (dir / "camera") + " -o " + out, so, se);
  ASSERT_GT(pid, 0);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (slurp(se).find("waiting for one") == std::string::npos &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_NE(slurp(se).find("a FIFO with no writer yet; waiting for one (Ctrl-C stops)"),
            std::string::npos)
      << slurp(se);
  ::kill(pid, SIGINT);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by the signal instead of stopping";
  EXPECT_EQ(WEXITSTATUS(status), 1) << slurp(se);
  EXPECT_NE(slurp(se).find("stopped while waiting for a writer on the FIFO"), std::string::npos)
      << slurp(se);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(dir / "model.png"));
}

TEST_F(RunSequence, CtrlCStopsCleanlyKeepingEveryLine) {
  ScratchDir dir;
  FifoCamera camera(dir / "camera", jpegs_, 0, true);
  const std::string out = dir / "out.jsonl", so = dir / "so.txt", se = dir / "se.txt";
  const pid_t pid = spawnVsonar(base() + " --input " + (dir / "camera") + " -o " + out, so, se);
  ASSERT_GT(pid, 0);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (countLines(out) < 10 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_GE(countLines(out), 10) << slurp(se);
  ::kill(pid, SIGINT);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by the signal instead of stopping";
  EXPECT_EQ(WEXITSTATUS(status), 0) << slurp(se);
  const std::vector<json> lines = readLines(out);  // every line whole
  EXPECT_GE(lines.size(), 10u);
  EXPECT_NE(slurp(so).find("stopped by a signal after " + std::to_string(lines.size()) + " frames"),
            std::string::npos)
      << slurp(so);
  EXPECT_TRUE(fs::exists(dir / "model.png"));
}

// vsonar sim's video plays back: OpenCV reads its frames (camera | world |
// model side by side), one for every 5th camera frame.
TEST(SimVideo, IsAVideoOpenCvReadsBack) {
  ScratchDir dir;
  const CommandRun r = vsonar(dir, "sim --seconds 4 --seed 2 -o " + (dir / "sim"));
  ASSERT_EQ(r.code, 0) << r.err;
  cv::VideoCapture video(dir / "sim/video.avi");
  ASSERT_TRUE(video.isOpened());
  cv::Mat frame;
  int frames = 0;
  while (video.read(frame)) {
    ++frames;
    EXPECT_EQ(frame.rows, 320);
    EXPECT_GT(frame.cols, 3 * 300);  // three panels
  }
  EXPECT_EQ(frames, 21);  // camera frames 1, 6, ..., 101 of 0 .. 4 s at 25 Hz
  EXPECT_NEAR(video.get(cv::CAP_PROP_FPS), 25.0, 1e-6);
}

// Issue 14: one sonar loop. The simulator records what its sonar loop got
// (frames, camera poses, odometry) and answered (sonar.jsonl); vsonar run fed
// that recording must write the same lines, byte for byte: the same scans,
// commands, models and odometry, frame by frame. Frames on time (a frame and an
// odometry sample often share a stamp: the order matters) and frames 0.2 s late
// (the odometry waits in the loop for its frame), a walker in both.
TEST(OneLoop, VsonarRunReplaysTheSimulatorsLoopLineForLine) {
  for (const auto& [late, frames] : {std::pair{"0", 301u}, std::pair{"0.2", 296u}}) {
    SCOPED_TRACE(std::string("frames ") + late + " s late");
    ScratchDir dir;
    const CommandRun sim =
        vsonar(dir, std::string("sim --seconds 12 --seed 4 --moving-robots 1 --video 0 --record ") +
                        "--frame-latency " + late + " -o " + (dir / "sim"));
    ASSERT_EQ(sim.code, 0) << sim.err;
    const std::string rec = dir / "sim/record";
    for (const char* f :
         {"config.yaml", "table.tm", "poses.jsonl", "odometry.csv", "sonar.jsonl", "replay.sh"})
      ASSERT_TRUE(fs::exists(rec + "/" + f)) << f;
    const CommandRun run = vsonar(
        dir, "run --config " + rec + "/config.yaml --input " + rec +
                 "/frames --size 176x144 --fps 25 --poses " + rec + "/poses.jsonl --odometry " +
                 rec + "/odometry.csv --model-png none -o " + (dir / "run.jsonl"));
    ASSERT_EQ(run.code, 0) << run.err;
    const std::vector<std::string> want = textLines(rec + "/sonar.jsonl");
    const std::vector<std::string> got = textLines(dir / "run.jsonl");
    // 12 s at 25 Hz, less the frames still on their way at the end.
    ASSERT_EQ(want.size(), frames);
    ASSERT_EQ(got.size(), want.size());
    for (std::size_t i = 0; i < want.size(); ++i) ASSERT_EQ(got[i], want[i]) << "frame " << i;
    // A sequence worth comparing: the robot walked and turned, saw obstacles,
    // and the commands changed.
    const json last = json::parse(want.back());
    EXPECT_GT(
        std::hypot(last["odometry"]["x_m"].get<double>(), last["odometry"]["y_m"].get<double>()),
        0.5);
    int finite = 0, turning = 0;
    for (const std::string& l : want) {
      const json j = json::parse(l);
      for (const json& r : j["scan"]["ranges"]) finite += r.is_number();
      turning += std::abs(j["command"]["turn_rad_s"].get<double>()) > 0.1;
    }
    EXPECT_GT(finite, 1000);
    EXPECT_GT(turning, 10);
  }
}

// The loop's warnings are part of its answer: a recording whose odometry
// jumps and turns NaN replays with the same warning texts (the odometry's by
// its line in odometry.csv), and a recording is whole only once replay.sh is.
TEST(OneLoop, WarningsReplayAsTheLoopSaidThem) {
  ScratchDir dir;
  const Config config = io::loadConfig(configPath(), {}).value().config;
  const ColorTable table(0);  // every colour class 0, unknown
  VisualSonar sonar = VisualSonar::create(config, table).value();
  const std::string rec = dir / "rec";
  auto recorder = io::SonarRecorder::open(rec, config, table, 25.0).value();
  const int w = config.camera.camera_info.image_width, h = config.camera.camera_info.image_height;
  const std::vector<std::uint8_t> grey(static_cast<std::size_t>(2 * w * h), 128);
  const ImageView image{grey.data(), w, h, 2 * w, PixelFormat::kYuyv};
  const Eigen::Isometry3d pose = sonar.pipeline().configuredPose();
  int warned = 0;
  for (int k = 0; k < 20; ++k) {
    const double t = k / 25.0;
    const double x = k == 7 ? std::nan("") : 0.01 * k + (k >= 12 ? 5.0 : 0.0);  // NaN, a jump
    sonar.addOdometry(t, x, 0.0, 0.0);
    recorder->onOdometry(t, x, 0.0, 0.0);
    ASSERT_TRUE(sonar.addFrame(t, image, pose));
    warned += !sonar.warnings().empty();
    recorder->onFrame(t, image, pose, sonar);
    sonar.clearWarnings();
  }
  EXPECT_EQ(warned, 2);
  EXPECT_FALSE(fs::exists(rec + "/replay.sh")) << "not whole before close()";
  ASSERT_TRUE(recorder->close().ok());
  ASSERT_TRUE(fs::exists(rec + "/replay.sh"));
  const CommandRun run = vsonar(dir, "run --config " + rec + "/config.yaml --input " + rec +
                                         "/frames --size " + std::to_string(w) + "x" +
                                         std::to_string(h) + " --fps 25 --poses " + rec +
                                         "/poses.jsonl --odometry " + rec +
                                         "/odometry.csv --model-png none -o " + (dir / "run.jsonl"));
  ASSERT_EQ(run.code, 0) << run.err;
  const std::vector<std::string> want = textLines(rec + "/sonar.jsonl");
  const std::vector<std::string> got = textLines(dir / "run.jsonl");
  ASSERT_EQ(want.size(), 20u);
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) ASSERT_EQ(got[i], want[i]) << "frame " << i;
  // Line 1 is the header: the sample of frame 7 is line 9, the jump line 14.
  EXPECT_NE(want[7].find("odometry.csv:9: t = 0.280000: a value is not finite"), std::string::npos)
      << want[7];
  EXPECT_NE(want[12].find("odometry.csv:14: t = 0.480000: the robot jumped"), std::string::npos)
      << want[12];
}

// A scan ray of two vsonar run lines agrees: both the same kind of "no
// reading" (inf / NaN / -inf, written as strings or null), or ranges within 10 %.
bool raysAgree(const json& a, const json& b) {
  if (!a.is_number() || !b.is_number()) return a == b;
  return std::abs(a.get<double>() - b.get<double>()) <= 0.1 * std::max(b.get<double>(), 0.01);
}

// Issue 16: --record also writes a plain camera stream, camera.avi, that any
// player opens and vsonar run takes as it is (no --size, no --fps): whole
// frames (not only the pixels vision reads), the recorded ones up to JPEG's
// loss, and a replay close to the loop's own answers.
TEST(OneLoop, TheRecordingsVideoIsAPlainStreamRunTakesAsItIs) {
  ScratchDir dir;
  const CommandRun sim = vsonar(dir, "sim --seconds 4 --seed 3 --video 0 --record -o " + (dir / "sim"));
  ASSERT_EQ(sim.code, 0) << sim.err;
  const std::string rec = dir / "sim/record";
  cv::VideoCapture video(rec + "/camera.avi");
  ASSERT_TRUE(video.isOpened());
  EXPECT_NEAR(video.get(cv::CAP_PROP_FPS), 25.0, 1e-6);
  cv::Mat bgr;
  int frames = 0;
  double worst_mean_error = 0.0, darkest_top = 1e9;
  while (video.read(bgr)) {
    ASSERT_EQ(bgr.cols, 176);
    ASSERT_EQ(bgr.rows, 144);
    char name[32];
    std::snprintf(name, sizeof name, "/frames/%06d.yuyv", frames);
    const io::YuvImage raw =
        io::readImage(rec + name, io::ImageFileFormat::kYuyv, io::ImageSize{176, 144}).value();
    const io::RgbImage rgb = io::toRgb(raw);
    double error = 0.0;
    for (int v = 0; v < 144; ++v)
      for (int u = 0; u < 176; ++u)
        for (int c = 0; c < 3; ++c)
          error += std::abs(int(bgr.at<cv::Vec3b>(v, u)[2 - c]) -
                            int(rgb.rgb[(static_cast<std::size_t>(v) * 176 + u) * 3 + c]));
    worst_mean_error = std::max(worst_mean_error, error / (144.0 * 176 * 3));
    // Whole frames: the top rows (no scan line reaches them) are drawn too.
    const cv::Scalar top = cv::mean(bgr.rowRange(0, 8));
    darkest_top = std::min(darkest_top, top[0] + top[1] + top[2]);
    ++frames;
  }
  EXPECT_EQ(frames, 101);  // 0 .. 4 s at 25 Hz
  EXPECT_LT(worst_mean_error, 6.0) << "levels of 255, per channel";
  EXPECT_GT(darkest_top, 30.0) << "the top of a frame is black: not rendered";

  const CommandRun run = vsonar(dir, "run --config " + rec + "/config.yaml --input " + rec +
                                         "/camera.avi --poses " + rec + "/poses.jsonl --odometry " +
                                         rec + "/odometry.csv --model-png none -o " +
                                         (dir / "run.jsonl"));
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_NE(run.out.find("(101 frames, 101 with vision, 0 warnings)"), std::string::npos) << run.out;
  const std::vector<std::string> want = textLines(rec + "/sonar.jsonl");
  const std::vector<std::string> got = textLines(dir / "run.jsonl");
  ASSERT_EQ(got.size(), want.size());
  int rays = 0, agree = 0;
  for (std::size_t i = 0; i < want.size(); ++i) {
    const json a = json::parse(got[i]), b = json::parse(want[i]);
    EXPECT_DOUBLE_EQ(a["t"].get<double>(), b["t"].get<double>()) << "frame " << i;
    EXPECT_EQ(a["odometry"], b["odometry"]) << "frame " << i;
    for (std::size_t k = 0; k < b["scan"]["ranges"].size(); ++k, ++rays)
      agree += raysAgree(a["scan"]["ranges"][k], b["scan"]["ranges"][k]);
  }
  EXPECT_GT(agree, 0.8 * rays) << agree << " of " << rays << " scan rays";
}

// The README's `vsonar run` example, as written there, on the recording
// shipped in examples/recording (made by its make_recording.sh).
TEST(OneLoop, TheShippedRecordingRunsAsTheReadmeSaysIt) {
  ScratchDir dir;
  const std::string readme = slurp(testing::sourceDir() + "/README.md");
  const std::string example =
      "build/bin/vsonar run --set colors.table=$R/table.tm --input $R/camera.avi \\\n"
      "    --poses $R/poses.jsonl --odometry $R/odometry.csv -o out/run.jsonl";
  ASSERT_NE(readme.find("R=examples/recording\n" + example), std::string::npos)
      << "the README's run example changed: change this test with it";
  const std::string r = testing::sourceDir() + "/examples/recording";
  const CommandRun run = vsonar(dir, "run --set colors.table=" + r + "/table.tm --input " + r +
                                         "/camera.avi --poses " + r + "/poses.jsonl --odometry " +
                                         r + "/odometry.csv -o " + (dir / "run.jsonl"));
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_NE(run.out.find("(251 frames, 251 with vision, 0 warnings)"), std::string::npos) << run.out;
  EXPECT_TRUE(fs::exists(dir / "model.png"));
  const std::vector<std::string> lines = textLines(dir / "run.jsonl");
  ASSERT_EQ(lines.size(), 251u);
  // A sequence worth showing: the robot walked, saw things near and far, turned.
  const json last = json::parse(lines.back());
  EXPECT_GT(last["odometry"]["x_m"].get<double>(), 1.0);
  int near = 0, turning = 0;
  for (const std::string& l : lines) {
    const json j = json::parse(l);
    bool seen_near = false;
    for (const json& x : j["scan"]["ranges"]) seen_near |= x.is_number() && x.get<double>() < 0.5;
    near += seen_near;
    turning += std::abs(j["command"]["turn_rad_s"].get<double>()) > 0.1;
  }
  EXPECT_GT(near, 50);
  EXPECT_GT(turning, 20);
}

TEST(OneLoop, ARecordingNeedsEveryFrame) {
  ScratchDir dir;
  const CommandRun r =
      vsonar(dir, "sim --seconds 1 --deliver-every 2 --record -o " + (dir / "sim"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--record needs every frame"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "sim"));
}

}  // namespace
}  // namespace vsonar
