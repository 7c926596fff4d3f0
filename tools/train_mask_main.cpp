// vsonar train-mask: the robot's own body (a leg, a bumper, the chin) as
// scan.body_mask, learned from frames of a moving camera (issue 13): what is
// not floor in (nearly) every frame and enters the image from its border.
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <iostream>
#include <sstream>

#include "command.hpp"
#include "vsonar/io/file_util.hpp"
#include "vsonar/io/image_io.hpp"
#include "vsonar/io/stream_io.hpp"
#include "vsonar/io/vision_io.hpp"
#include "vsonar/camera.hpp"
#include "vsonar/scan_lines.hpp"

namespace vsonar::tools {
namespace {

struct TrainMaskArgs {
  ConfigArgs config;
  ImageArgs image;
  std::string input;
  std::string output;
  std::string picture;
  double min_share = 0.95;
  double max_range_m = 1.0;
  double fps = 0.0;
};

// Per pixel, in how many frames its class is not floor; and the last frame, for
// the picture.
struct NonFloorCounts {
  int width = 0, height = 0, frames = 0;
  std::vector<int> count;
  io::YuvImage last;
};

NonFloorCounts countNonFloor(const TrainMaskArgs& args, const Config& config,
                             const ColorTable& table) {
  std::array<bool, 256> floor{};
  for (const std::string& f : config.objects.floor_classes) floor[classId(config.colors, f)] = true;
  io::FrameSourceOptions options;
  options.fps = args.fps;
  const ParsedImageArgs image = parseImageArgs(args.image);
  options.format = image.format;
  options.size = image.size;
  std::unique_ptr<io::FrameSource> source = orThrow(io::FrameSource::open(args.input, options));
  if (source->live()) throw UsageError("train-mask: --input must be a recorded video or a folder");
  NonFloorCounts c;
  std::vector<std::uint8_t> labels;
  const bool progress = stderrIsTty();
  io::Frame frame;
  std::string message;
  for (;;) {
    const io::FrameRead r = source->next(frame, message);
    if (r == io::FrameRead::kEnd || r == io::FrameRead::kLost) {
      if (!message.empty()) std::cerr << "vsonar: warning: " << message << "\n";
      break;
    }
    if (r == io::FrameRead::kBadFrame) {
      std::cerr << "vsonar: warning: " << message << " (skipped)\n";
      continue;
    }
    const ImageView view = frame.image.view();
    if (c.frames == 0) {
      c.width = view.width;
      c.height = view.height;
      c.count.assign(static_cast<std::size_t>(c.width) * c.height, 0);
    } else if (view.width != c.width || view.height != c.height) {
      throw RuntimeError(frame.name + ": " + std::to_string(view.width) + "x" +
                         std::to_string(view.height) + ", but the first frame is " +
                         std::to_string(c.width) + "x" + std::to_string(c.height));
    }
    labels.resize(c.count.size());
    orThrow(classifyImage(table, view, labels.data(), c.width));
    for (std::size_t i = 0; i < labels.size(); ++i) c.count[i] += floor[labels[i]] ? 0 : 1;
    ++c.frames;
    c.last = std::move(frame.image);
    if (progress) std::cerr << "\rtrain-mask: frame " << c.frames << std::flush;
  }
  if (progress) std::cerr << "\r\033[K" << std::flush;
  return c;
}

// Where a body may be: the floor near the robot (up to max_range_m, and no
// farther than the scan looks) at the config's camera pose, scaled to the
// frames' size. Farther off, just below the horizon, the walls of a room are
// nearly always in view (never floor, never the body); above it nothing is floor.
cv::Mat scannable(const Config& config, double max_range_m, int width, int height) {
  Config c = config;
  c.camera.camera_info = cameraInfoAtSize(c.camera.camera_info, width, height);
  const CameraModel model =
      orThrow(CameraModel::create(orThrow(toIntrinsics(c.camera.camera_info))));
  const PlacedCamera camera = orThrow(PlacedCamera::create(
      model, orThrow(poseFromXyzRpy(c.camera.pose.xyz, c.camera.pose.rpy))));
  cv::Mat in(height, width, CV_8U);
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      const std::optional<Eigen::Vector3d> g = camera.pixelToGround(Eigen::Vector2d(u, v));
      const double range = g ? g->head<2>().norm() : 1e300;
      in.at<std::uint8_t>(v, u) = range <= std::min(max_range_m, c.scan.max_range_m) ? 255 : 0;
    }
  return in;
}

// The pixels of the scanned floor not floor in at least min_share of the
// frames, of the largest 8-connected region that touches the image's border (a
// body enters the view from its edge; what stands still in mid-view is not the
// robot).
cv::Mat bodyPixels(const NonFloorCounts& c, const cv::Mat& scanned, double min_share,
                   std::string& note) {
  cv::Mat always(c.height, c.width, CV_8U);
  const double need = min_share * c.frames;
  for (int v = 0; v < c.height; ++v)
    for (int u = 0; u < c.width; ++u)
      always.at<std::uint8_t>(v, u) =
          scanned.at<std::uint8_t>(v, u) != 0 &&
                  c.count[static_cast<std::size_t>(v) * c.width + u] >= need
              ? 255
              : 0;
  cv::Mat components, stats, centroids;
  const int n = cv::connectedComponentsWithStats(always, components, stats, centroids, 8);
  int best = -1, best_area = 0, others = 0;
  for (int i = 1; i < n; ++i) {
    const int x = stats.at<int>(i, cv::CC_STAT_LEFT), y = stats.at<int>(i, cv::CC_STAT_TOP);
    const int w = stats.at<int>(i, cv::CC_STAT_WIDTH), h = stats.at<int>(i, cv::CC_STAT_HEIGHT);
    const int area = stats.at<int>(i, cv::CC_STAT_AREA);
    const bool border = x == 0 || y == 0 || x + w == c.width || y + h == c.height;
    if (!border) continue;
    if (area > best_area) {
      if (best >= 0) ++others;
      best = i;
      best_area = area;
    } else {
      ++others;
    }
  }
  cv::Mat body = cv::Mat::zeros(c.height, c.width, CV_8U);
  if (best >= 0) body = components == best;
  if (others > 0) {
    note = std::to_string(others) +
           " smaller region(s) at the border left out (scan.body_mask is one polygon)";
  }
  return body;
}

// One polygon around the body's pixels: the outline of the region grown by
// 2 px (so every body pixel's centre lies strictly inside), simplified by
// 1 px, its vertices on the image's border moved past it (docs/algorithm.md §4).
std::vector<std::array<double, 2>> outline(const cv::Mat& body) {
  cv::Mat grown;
  cv::dilate(body, grown, cv::getStructuringElement(cv::MORPH_RECT, {5, 5}));
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(grown, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  if (contours.empty()) return {};
  const auto largest = std::max_element(contours.begin(), contours.end(), [](auto& a, auto& b) {
    return cv::contourArea(a) < cv::contourArea(b);
  });
  std::vector<cv::Point> simple;
  cv::approxPolyDP(*largest, simple, 1.0, true);
  std::vector<std::array<double, 2>> polygon;
  for (const cv::Point& p : simple) {
    double u = p.x, v = p.y;
    if (p.x == 0) u = -1;
    if (p.y == 0) v = -1;
    if (p.x == body.cols - 1) u = body.cols;
    if (p.y == body.rows - 1) v = body.rows;
    polygon.push_back({u, v});
  }
  return polygon;
}

std::string polygonYaml(const std::vector<std::array<double, 2>>& polygon) {
  std::ostringstream s;
  s << "[";
  for (std::size_t i = 0; i < polygon.size(); ++i)
    s << (i ? ", " : "") << "[" << polygon[i][0] << ", " << polygon[i][1] << "]";
  s << "]";
  return s.str();
}

void runTrainMask(const TrainMaskArgs& args) {
  if (!(args.min_share > 0.0 && args.min_share <= 1.0))
    throw UsageError("--min-share must lie in (0, 1], got " + std::to_string(args.min_share));
  if (!(args.max_range_m > 0.0 && args.max_range_m <= 1e3))
    throw UsageError("--max-range must lie in (0, 1000] m, got " + std::to_string(args.max_range_m));
  const io::LoadedConfig loaded = loadConfigOrThrow(args.config);
  requireFolderOf(args.output);
  if (!args.picture.empty()) requireFolderOf(args.picture);
  const Config& config = loaded.config;
  if (config.objects.floor_classes.empty())
    throw UsageError("train-mask: the config names no objects.floor_classes");
  const ColorTable table = loadTableOrThrow(config);
  const NonFloorCounts counts = countNonFloor(args, config, table);
  if (counts.frames < 2) {
    throw RuntimeError("train-mask: " + std::to_string(counts.frames) + " frame(s) in " +
                       args.input + "; the body is what stays while the floor moves: give " +
                       "frames of a moving camera (10 or more)");
  }
  if (counts.frames < 10) {
    std::cerr << "vsonar: warning: only " << counts.frames
              << " frames: an obstacle that stayed in view may be taken for the body\n";
  }
  std::string note;
  const cv::Mat body =
      bodyPixels(counts, scannable(config, args.max_range_m, counts.width, counts.height),
                 args.min_share, note);
  const int body_px = cv::countNonZero(body);
  if (body_px == 0) {
    throw RuntimeError("train-mask: no pixel of the near floor's view (--max-range) at the "
                       "image's border is non-floor in " +
                       std::to_string(static_cast<int>(args.min_share * 100 + 0.5)) + "% of the " +
                       std::to_string(counts.frames) + " frames: no body in view (nothing written)");
  }
  const std::vector<std::array<double, 2>> polygon = outline(body);
  // How well the polygon, as the scan lines use it, holds the learned pixels.
  const BodyMask mask(polygon, counts.width, counts.height);
  int held = 0, extra = 0;
  for (int v = 0; v < counts.height; ++v)
    for (int u = 0; u < counts.width; ++u) {
      const bool in = mask.contains(u, v), b = body.at<std::uint8_t>(v, u) != 0;
      held += in && b;
      extra += in && !b;
    }
  const std::string yaml = "# vsonar train-mask: " + std::to_string(counts.frames) +
                           " frames of " + args.input + "; pixels of " +
                           std::to_string(counts.width) + "x" + std::to_string(counts.height) +
                           " frames\nscan:\n  body_mask: " +
                           polygonYaml(polygon) + "\n";
  if (!args.picture.empty()) {
    // The last frame, the mask tinted red and its polygon drawn; small frames 3x.
    io::RgbImage frame = io::toRgb(counts.last);
    cv::Mat rgb(counts.height, counts.width, CV_8UC3, frame.rgb.data());
    for (int v = 0; v < counts.height; ++v)
      for (int u = 0; u < counts.width; ++u) {
        if (!mask.contains(u, v)) continue;
        cv::Vec3b& p = rgb.at<cv::Vec3b>(v, u);
        p = cv::Vec3b(static_cast<std::uint8_t>((p[0] + 255) / 2), p[1] / 2, p[2] / 2);
      }
    const int scale = counts.width < 400 ? 3 : 1;
    cv::Mat big;
    cv::resize(rgb, big, {}, scale, scale, cv::INTER_NEAREST);
    std::vector<cv::Point> outline_px;
    for (const auto& q : polygon)
      outline_px.emplace_back(static_cast<int>((q[0] + 0.5) * scale),
                              static_cast<int>((q[1] + 0.5) * scale));
    cv::polylines(big, outline_px, true, cv::Scalar(255, 255, 0), 1, cv::LINE_AA);
    io::RgbImage picture;
    picture.width = big.cols;
    picture.height = big.rows;
    picture.rgb.assign(big.data, big.data + big.total() * 3);
    orThrow(io::writePng(args.picture, picture));
  }
  orThrow(io::writeFileAtomic(args.output, yaml));  // last: no YAML unless all went well
  const double image_px = static_cast<double>(counts.width) * counts.height;
  std::cout << "learned from " << counts.frames << " frames: the body covers "
            << static_cast<int>(100.0 * body_px / image_px + 0.5) << "% of the image; its polygon ("
            << polygon.size() << " vertices) holds " << static_cast<int>(100.0 * held / body_px + 0.5)
            << "% of its pixels and " << extra << " others\n";
  if (!note.empty()) std::cout << "note: " << note << "\n";
  if (body_px > 0.3 * image_px) {
    std::cerr << "vsonar: warning: the body covers more than 30% of the view: did the camera "
                 "move, and is the table's floor the floor of these frames?\n";
  }
  std::cout << "wrote " << args.output << " (use it with --set scan.body_mask=" << polygonYaml(polygon)
            << ")\n";
  if (!args.picture.empty()) std::cout << "wrote " << args.picture << "\n";
}

}  // namespace

void addTrainMaskCommand(CLI::App& app) {
  auto args = std::make_shared<TrainMaskArgs>();
  CLI::App* cmd = app.add_subcommand(
      "train-mask",
      "Learn scan.body_mask from frames of a moving camera: the pixels that are not floor (by the "
      "config's colour table) in nearly every frame and reach the image's border are the robot's "
      "own body; writes a YAML file with scan.body_mask (docs/algorithm.md §4)");
  addConfigOptions(*cmd, args->config);
  addImageOptions(*cmd, args->image);
  cmd->add_option("--input", args->input, "A folder of frames or a recorded video")->required();
  cmd->add_option("-o,--output", args->output, "YAML file to write (scan: body_mask: ...)")
      ->required();
  cmd->add_option("--picture", args->picture, "Also draw the mask over the last frame (PNG)");
  cmd->add_option("--min-share", args->min_share,
                  "Share of the frames a body pixel must be non-floor in (0, 1]")
      ->capture_default_str();
  cmd->add_option("--max-range", args->max_range_m,
                  "Only pixels that would see the floor within this many metres (at the config's "
                  "camera pose) may be the body: the far view holds walls in every frame")
      ->capture_default_str();
  cmd->add_option("--fps", args->fps, "Frame rate of a folder (only for stamps; 0 = 25)");
  cmd->callback([args] { runTrainMask(*args); });
}

}  // namespace vsonar::tools
