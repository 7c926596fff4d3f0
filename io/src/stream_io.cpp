#include "vsonar/io/stream_io.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <opencv2/videoio.hpp>
#include <sstream>

#include "cv_image.hpp"
#include "vsonar/camera.hpp"

namespace vsonar::io {
namespace {

namespace fs = std::filesystem;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

// A number as strtod reads it, the whole field ("nan", "inf" included).
bool parseNumber(const std::string& field, double& out) {
  const std::string f = trim(field);
  if (f.empty()) return false;
  char* end = nullptr;
  out = std::strtod(f.c_str(), &end);
  return end == f.c_str() + f.size();
}

// Reads one line of at most kMaxLineBytes (a hostile file may be one endless
// line: /dev/zero). False at the end of the input; `too_long` when cut.
constexpr std::size_t kMaxLineBytes = 1 << 16;
bool boundedLine(std::istream& in, std::string& line, bool& too_long) {
  line.clear();
  too_long = false;
  for (int c; (c = in.get()) != std::char_traits<char>::eof();) {
    if (c == '\n') return true;
    if (line.size() == kMaxLineBytes) {
      too_long = true;
      return true;
    }
    line.push_back(static_cast<char>(c));
  }
  return !line.empty();
}

}  // namespace

Result<std::vector<OdometrySample>> readOdometryCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Error{path + ": cannot open the odometry file"};
  std::vector<OdometrySample> out;
  std::string line;
  int number = 0;
  bool first_content = true;
  for (bool too_long = false; boundedLine(in, line, too_long);) {
    ++number;
    if (too_long)
      return Error{path + ":" + std::to_string(number) + ": line longer than " +
                   std::to_string(kMaxLineBytes) + " bytes"};
    const std::string l = trim(line);
    if (l.empty() || l[0] == '#') continue;
    std::vector<std::string> fields;
    std::stringstream ss(l);
    for (std::string f; std::getline(ss, f, ',');) fields.push_back(f);
    OdometrySample s;
    s.line = number;
    const bool ok = fields.size() == 4 && parseNumber(fields[0], s.t) &&
                    parseNumber(fields[1], s.x) && parseNumber(fields[2], s.y) &&
                    parseNumber(fields[3], s.theta);
    if (!ok) {
      if (first_content && fields.size() == 4 && trim(fields[0]) == "t") {  // the header
        first_content = false;
        continue;
      }
      return Error{path + ":" + std::to_string(number) +
                   ": expected four numbers t,x,y,theta, got '" + l + "'"};
    }
    first_content = false;
    out.push_back(s);
  }
  if (in.bad()) return Error{path + ": read error"};
  return out;
}

Result<std::vector<PoseSample>> readPosesJsonl(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Error{path + ": cannot open the poses file"};
  std::vector<PoseSample> out;
  std::string line;
  int number = 0;
  for (bool too_long = false; boundedLine(in, line, too_long);) {
    ++number;
    const std::string where = path + ":" + std::to_string(number) + ": ";
    if (too_long) return Error{where + "line longer than " + std::to_string(kMaxLineBytes) + " bytes"};
    if (trim(line).empty()) continue;
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(line);
    } catch (const nlohmann::json::exception& e) {
      // nlohmann's text after its "[json.exception.…] " tag says what is wrong.
      const std::string what = e.what();
      const std::size_t tag = what.find("] ");
      return Error{where + "not a JSON object (" +
                   (tag == std::string::npos ? what : what.substr(tag + 2)) + ")"};
    }
    if (!j.is_object()) return Error{where + "not a JSON object"};
    auto num = [](const nlohmann::json& v, double& d) {
      if (v.is_null()) {
        d = kNan;
        return true;
      }
      if (!v.is_number()) return false;
      d = v.get<double>();
      return true;
    };
    auto triple = [&](const char* key, std::array<double, 3>& v) {
      if (!j.contains(key) || !j[key].is_array() || j[key].size() != 3) return false;
      for (int i = 0; i < 3; ++i) {
        if (!num(j[key][static_cast<std::size_t>(i)], v[static_cast<std::size_t>(i)])) return false;
      }
      return true;
    };
    PoseSample p;
    p.line = number;
    std::array<double, 3> xyz{}, rpy{};
    if (!j.contains("t") || !num(j["t"], p.t)) return Error{where + "needs \"t\": seconds"};
    if (!triple("xyz", xyz)) return Error{where + "needs \"xyz\": [x, y, z] in metres"};
    if (!triple("rpy", rpy)) return Error{where + "needs \"rpy\": [roll, pitch, yaw] in radians"};
    p.finite = std::isfinite(p.t);
    for (int i = 0; i < 3; ++i) {
      p.finite = p.finite && std::isfinite(xyz[static_cast<std::size_t>(i)]) &&
                 std::isfinite(rpy[static_cast<std::size_t>(i)]);
    }
    if (p.finite) {
      Result<Eigen::Isometry3d> pose = poseFromXyzRpy(xyz, rpy);
      if (!pose) return Error{where + pose.error()};
      p.robot_T_camera = *pose;
    }
    out.push_back(p);
  }
  if (in.bad()) return Error{path + ": read error"};
  return out;
}

std::vector<PoseSample> usablePoses(const std::vector<PoseSample>& poses, const std::string& path,
                                    std::vector<std::string>& skipped) {
  std::vector<PoseSample> out;
  for (const PoseSample& p : poses) {
    const std::string where = path + ":" + std::to_string(p.line) + ": ";
    if (!p.finite) {
      skipped.push_back(where + "a value is not finite; pose skipped");
    } else if (!out.empty() && !(p.t > out.back().t)) {
      skipped.push_back(where + "the stamp does not advance; pose skipped");
    } else {
      out.push_back(p);
    }
  }
  return out;
}

std::optional<Eigen::Isometry3d> poseAt(const std::vector<PoseSample>& usable, double t,
                                        double tolerance_s) {
  if (usable.empty() || !std::isfinite(t)) return std::nullopt;
  const auto after = std::lower_bound(usable.begin(), usable.end(), t,
                                      [](const PoseSample& p, double v) { return p.t < v; });
  const PoseSample* best = nullptr;
  if (after != usable.end()) best = &*after;
  if (after != usable.begin()) {
    const PoseSample* before = &*std::prev(after);
    if (!best || t - before->t <= best->t - t) best = before;
  }
  if (!(std::abs(best->t - t) <= tolerance_s)) return std::nullopt;
  return best->robot_T_camera;
}

namespace {

// ---- a folder of images ----------------------------------------------------------
bool isImageFile(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  for (const char* e : {".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".ppm", ".yuyv",
                        ".yuv422", ".uyvy", ".nv12"}) {
    if (ext == e) return true;
  }
  return false;
}

class FolderSource : public FrameSource {
 public:
  FolderSource(std::string dir, std::vector<std::string> files, FrameSourceOptions options)
      : dir_(std::move(dir)), files_(std::move(files)), options_(options) {}

  FrameRead next(Frame& frame, std::string& message) override {
    if (next_ >= files_.size()) return FrameRead::kEnd;
    const std::string& path = files_[next_];
    frame.index = static_cast<int>(next_);
    frame.t = frame.index / options_.fps;
    frame.name = fs::path(path).filename().string();
    ++next_;
    Result<YuvImage> image = readImage(path, options_.format, options_.size);
    if (!image) {
      message = image.error();
      return FrameRead::kBadFrame;
    }
    frame.image = std::move(image).value();
    return FrameRead::kFrame;
  }
  int frameCount() const override { return static_cast<int>(files_.size()); }
  bool live() const override { return false; }
  std::string description() const override { return "folder " + dir_; }

 private:
  std::string dir_;
  std::vector<std::string> files_;
  FrameSourceOptions options_;
  std::size_t next_ = 0;
};

// A FIFO's open(2) blocks until a writer comes, and FFmpeg's with it, where no
// signal can stop it. Open it without blocking here and wait for the writer's
// first bytes with poll(2), which a stop request can end; FFmpeg then reads
// this descriptor ("pipe:N"), made blocking.
class FifoReader {
 public:
  ~FifoReader() {
    if (fd_ >= 0) ::close(fd_);
  }
  Status open(const std::string& path, const FrameSourceOptions& options) {
    fd_ = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd_ < 0) return Error{path + ": cannot open the FIFO (" + std::strerror(errno) + ")"};
    bool told = false;
    for (;;) {
      pollfd p{fd_, POLLIN, 0};
      const int r = ::poll(&p, 1, 100);
      if (r > 0 && (p.revents & POLLIN) != 0) break;
      if (r > 0) return Error{path + ": the writer closed the FIFO before sending anything"};
      if (r < 0 && errno != EINTR) {
        return Error{path + ": cannot wait on the FIFO (" + std::strerror(errno) + ")"};
      }
      if (options.stop && options.stop()) {
        return Error{path + ": stopped while waiting for a writer on the FIFO"};
      }
      if (!told && options.waiting) {
        options.waiting(path + ": a FIFO with no writer yet; waiting for one (Ctrl-C stops)");
        told = true;
      }
    }
    const int flags = ::fcntl(fd_, F_GETFL);
    if (flags < 0 || ::fcntl(fd_, F_SETFL, flags & ~O_NONBLOCK) != 0) {
      return Error{path + ": cannot read the FIFO (" + std::strerror(errno) + ")"};
    }
    return okStatus();
  }
  std::string url() const { return "pipe:" + std::to_string(fd_); }

 private:
  int fd_ = -1;
};

// ---- a video file, a V4L2 camera or a FIFO, through OpenCV ---------------------
class CaptureSource : public FrameSource {
 public:
  CaptureSource(std::string input, bool live, FrameSourceOptions options,
                std::unique_ptr<cv::VideoCapture> capture, std::unique_ptr<FifoReader> fifo)
      : input_(std::move(input)),
        live_(live),
        options_(std::move(options)),
        fifo_(std::move(fifo)),
        capture_(std::move(capture)) {
    const double fps = capture_->get(cv::CAP_PROP_FPS);
    if (options_.fps <= 0.0) options_.fps = fps > 0.0 && fps < 1000.0 ? fps : 25.0;
    const double count = capture_->get(cv::CAP_PROP_FRAME_COUNT);
    count_ = !live_ && count > 0 ? static_cast<int>(count) : -1;
    opened_ = std::chrono::steady_clock::now();
  }

  FrameRead next(Frame& frame, std::string& message) override {
    cv::Mat bgr;
    bool ok = false;
    try {
      ok = capture_->read(bgr) && !bgr.empty();
    } catch (const cv::Exception&) {
      ok = false;
    }
    if (!ok) {
      if (live_) {
        message = description() + " stopped delivering frames after " + std::to_string(index_) +
                  " frames (disconnected?)";
        return FrameRead::kLost;
      }
      if (count_ > 0 && index_ < count_) {
        message = description() + " ended after " + std::to_string(index_) + " of " +
                  std::to_string(count_) + " frames (truncated or damaged)";
      }
      return FrameRead::kEnd;
    }
    frame.index = index_++;
    frame.name = "frame " + std::to_string(frame.index);
    if (live_) {
      frame.t = std::chrono::duration<double>(std::chrono::steady_clock::now() - opened_).count();
    } else {
      // Container time when it is there and advances, else index / fps.
      const double ms = capture_->get(cv::CAP_PROP_POS_MSEC);
      const double t = ms / 1000.0;
      frame.t = std::isfinite(t) && t >= 0.0 && t > last_t_ ? t : frame.index / options_.fps;
      last_t_ = frame.t;
    }
    if (bgr.type() == CV_8UC1) cv::cvtColor(bgr, bgr, cv::COLOR_GRAY2BGR);
    if (bgr.type() == CV_8UC4) cv::cvtColor(bgr, bgr, cv::COLOR_BGRA2BGR);
    if (bgr.type() != CV_8UC3) {
      message = frame.name + ": unsupported pixel type from the decoder";
      return FrameRead::kBadFrame;
    }
    frame.image = rgbToYuvImage(internal::rgbFromBgr(bgr));
    return FrameRead::kFrame;
  }
  int frameCount() const override { return count_; }
  bool live() const override { return live_; }
  std::string description() const override { return (live_ ? "camera " : "video ") + input_; }

 private:
  std::string input_;
  bool live_;
  FrameSourceOptions options_;
  std::unique_ptr<FifoReader> fifo_;  // the FIFO's descriptor, closed after the capture
  std::unique_ptr<cv::VideoCapture> capture_;
  int count_ = -1;
  int index_ = 0;
  double last_t_ = -1.0;
  std::chrono::steady_clock::time_point opened_;
};

}  // namespace

Result<std::vector<std::string>> listImageFiles(const std::string& folder) {
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(folder, ec)) {
    if (e.is_regular_file() && isImageFile(e.path())) files.push_back(e.path().string());
  }
  if (ec) return Error{folder + ": cannot list the folder: " + ec.message()};
  if (files.empty()) return Error{folder + ": no image files in the folder"};
  std::sort(files.begin(), files.end());
  return files;
}

Result<std::unique_ptr<FrameSource>> FrameSource::open(const std::string& input,
                                                       const FrameSourceOptions& given) {
  FrameSourceOptions options = given;
  if (!(options.fps >= 0.0) || !std::isfinite(options.fps)) return Error{"fps must be >= 0"};
  struct stat st {};
  if (::stat(input.c_str(), &st) != 0) return Error{input + ": no such file, folder or camera"};
  if (S_ISDIR(st.st_mode)) {
    if (options.fps <= 0.0) options.fps = 25.0;
    Result<std::vector<std::string>> files = listImageFiles(input);
    if (!files) return Error{files.error()};
    return std::unique_ptr<FrameSource>(
        new FolderSource(input, std::move(files).value(), options));
  }
  const bool device = S_ISCHR(st.st_mode), fifo = S_ISFIFO(st.st_mode);
  std::unique_ptr<FifoReader> fifo_reader;
  if (fifo) {
    fifo_reader = std::make_unique<FifoReader>();
    if (Status s = fifo_reader->open(input, options); !s) return Error{s.error()};
  }
  auto capture = std::make_unique<cv::VideoCapture>();
  try {
    capture->open(fifo ? fifo_reader->url() : input, device ? cv::CAP_V4L2 : cv::CAP_FFMPEG);
  } catch (const cv::Exception&) {
  }
  if (!capture->isOpened()) {
    if (device) return Error{input + ": cannot open the camera (V4L2)"};
    return Error{input + ": cannot read it as a video (not a format FFmpeg decodes?)"};
  }
  return std::unique_ptr<FrameSource>(new CaptureSource(input, device || fifo, options,
                                                        std::move(capture), std::move(fifo_reader)));
}

}  // namespace vsonar::io
