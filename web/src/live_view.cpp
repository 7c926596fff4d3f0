#include "vsonar/web/live_view.hpp"

#include <arpa/inet.h>
#include <httplib.h>
#include <netinet/in.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <limits>
#include <mutex>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <thread>

#include "json_util.hpp"  // io's REP-117 JSON helpers
#include "vsonar/io/vision_io.hpp"

namespace vsonar::web {

extern const char* const kViewPage;  // web/page/view.html, embedded by CMake

namespace {

// The longest a frame waits for its turn at the camera's pace (s).
constexpr double kMaxPaceWaitS = 1.0;

using io::internal::Json;
using Clock = std::chrono::steady_clock;

// REP 117 in JSON as vsonar run writes it: numbers (0.1 mm), "inf", "-inf", null (NaN).
Json range(double r) { return io::internal::number(std::isfinite(r) ? io::internal::round4(r) : r); }

double round3(double x) { return std::round(x * 1e3) / 1e3; }

Json rgb(const std::array<std::uint8_t, 3>& c) { return Json::array({c[0], c[1], c[2]}); }

// localhost, 127.0.0.0/8 or ::1, as addresses (not a name that starts with "127.").
bool isLoopback(const std::string& host) {
  if (host == "localhost") return true;
  in_addr v4{};
  if (::inet_pton(AF_INET, host.c_str(), &v4) == 1) return (ntohl(v4.s_addr) >> 24) == 127;
  in6_addr v6{};
  return ::inet_pton(AF_INET6, host.c_str(), &v6) == 1 && IN6_IS_ADDR_LOOPBACK(&v6);
}

// Open event streams at most (each holds one of the server's few threads; the
// page needs one).
constexpr int kMaxStreams = 4;

}  // namespace

Result<ServeAddress> parseServeAddress(const std::string& text, bool allow_remote) {
  ServeAddress a;
  std::string port = text;
  if (!text.empty() && text.front() == '[') {  // [v6]:port
    const std::size_t close = text.find("]:");
    if (close == std::string::npos) return Error{"--serve " + text + ": [ADDRESS]:PORT for IPv6"};
    a.host = text.substr(1, close - 1);
    port = text.substr(close + 2);
  } else if (const std::size_t colon = text.rfind(':'); colon != std::string::npos) {
    a.host = text.substr(0, colon);
    port = text.substr(colon + 1);
  }
  if (a.host.empty()) return Error{"--serve " + text + ": no host before the ':'"};
  char* end = nullptr;
  const long p = std::strtol(port.c_str(), &end, 10);
  if (port.empty() || end == nullptr || *end != '\0' || p < 0 || p > 65535)
    return Error{"--serve " + text + ": the port must be a number in 0..65535 (0: any free one)"};
  a.port = static_cast<int>(p);
  if (!isLoopback(a.host) && !allow_remote)
    return Error{"--serve " + text + ": " + a.host +
                 " is not loopback; the view has no authentication, so serving it to other "
                 "machines needs --serve-remote"};
  return a;
}

struct LiveView::Impl {
  httplib::Server server;
  std::thread thread;
  std::string host;
  int port = 0;
  bool remote = false;  // not loopback: any Host header is accepted
  Config config;
  std::string source;
  std::string config_json;
  int scale = 1;

  mutable std::mutex mutex;
  std::condition_variable changed;
  std::uint64_t seq = 0;
  std::string event;  // the last frame, JSON
  std::string jpeg;   // and its picture
  bool stopping = false;
  int clients = 0;
  // The page's controls.
  bool paused = false;
  int steps = 0;
  // Pacing: stamp t0 was shown at wall0.
  bool paced = false;
  double t0 = 0.0;
  Clock::time_point wall0;
  // Health: publishes, and their rate over the last second.
  int published = 0;
  std::vector<Clock::time_point> recent;

  void routes();
};

void LiveView::Impl::routes() {
  // The page's own origin only: a request from another site's page (a form
  // posting to /control, DNS rebinding reading the frames) is refused.
  server.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    const std::string p = std::to_string(port);
    const std::string hostname = host.find(':') != std::string::npos ? "[" + host + "]" : host;
    auto ours = [&](const std::string& h) {
      return h == hostname + ":" + p || h == "localhost:" + p || h == "127.0.0.1:" + p ||
             h == "[::1]:" + p;
    };
    const std::string host_header = req.get_header_value("Host");
    const std::string origin = req.get_header_value("Origin");
    const bool host_ok = remote || ours(host_header);
    const bool origin_ok = origin.empty() || (origin.rfind("http://", 0) == 0 &&
                                              (remote || ours(origin.substr(7))));
    if (host_ok && origin_ok) return httplib::Server::HandlerResponse::Unhandled;
    res.status = 403;
    res.set_content("the live view answers its own page only\n", "text/plain");
    return httplib::Server::HandlerResponse::Handled;
  });
  server.Get("/", [](const httplib::Request&, httplib::Response& res) {
    res.set_header("Cache-Control", "no-store");
    res.set_content(kViewPage, "text/html; charset=utf-8");
  });
  server.Get("/config", [this](const httplib::Request&, httplib::Response& res) {
    res.set_content(config_json, "application/json");
  });
  server.Get("/frame.json", [this](const httplib::Request&, httplib::Response& res) {
    std::lock_guard<std::mutex> lock(mutex);
    if (event.empty()) {
      res.status = 503;
      res.set_content("{\"error\": \"no frame yet\"}", "application/json");
      return;
    }
    res.set_content(event, "application/json");
  });
  server.Get("/camera.jpg", [this](const httplib::Request&, httplib::Response& res) {
    std::lock_guard<std::mutex> lock(mutex);
    res.set_header("Cache-Control", "no-store");
    if (jpeg.empty()) {
      res.status = 503;
      return;
    }
    res.set_content(jpeg, "image/jpeg");
  });
  server.Post("/control", [this](const httplib::Request& req, httplib::Response& res) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (req.body == "pause") {
        paused = true;
      } else if (req.body == "resume") {
        paused = false;
        steps = 0;
      } else if (req.body == "step") {
        paused = true;
        ++steps;
      } else {
        res.status = 400;
        res.set_content("control: pause, resume or step\n", "text/plain");
        return;
      }
    }
    changed.notify_all();
    res.set_content(paused ? "paused\n" : "running\n", "text/plain");
  });
  server.Get("/events", [this](const httplib::Request&, httplib::Response& res) {
    res.set_header("Cache-Control", "no-store");
    auto last = std::make_shared<std::uint64_t>(0);
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (clients >= kMaxStreams) {
        res.status = 503;
        res.set_content("too many open views (" + std::to_string(kMaxStreams) + ")\n",
                        "text/plain");
        return;
      }
      ++clients;
    }
    res.set_chunked_content_provider(
        "text/event-stream",
        [this, last](std::size_t, httplib::DataSink& sink) {
          std::unique_lock<std::mutex> lock(mutex);
          changed.wait_for(lock, std::chrono::seconds(1),
                           [&] { return stopping || seq != *last; });
          // The last frame still goes out before the stream ends.
          if (stopping && seq == *last) {
            lock.unlock();
            sink.done();
            return true;
          }
          // A comment each second without a frame: a closed page is noticed.
          std::string message = ": waiting\n\n";
          if (seq != *last) {
            *last = seq;
            message = "data: " + event + "\n\n";
          }
          lock.unlock();
          return sink.write(message.data(), message.size());
        },
        [this](bool) {
          {
            std::lock_guard<std::mutex> lock(mutex);
            // The last page gone: a paused loop goes on (nobody could resume it).
            if (--clients == 0) {
              paused = false;
              steps = 0;
            }
          }
          changed.notify_all();
        });
  });
}

LiveView::LiveView() : impl_(std::make_unique<Impl>()) {}

LiveView::~LiveView() {
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    impl_->stopping = true;
  }
  impl_->changed.notify_all();
  impl_->server.stop();
  if (impl_->thread.joinable()) impl_->thread.join();
}

Result<std::unique_ptr<LiveView>> LiveView::start(const ServeAddress& address, const Config& config,
                                                  std::string source) {
  std::unique_ptr<LiveView> view(new LiveView());
  Impl& v = *view->impl_;
  v.config = config;
  v.source = std::move(source);
  v.scale = io::overlayScale(config.camera.camera_info.image_width);
  Json c;
  c["source"] = v.source;
  c["width"] = config.camera.camera_info.image_width;
  c["height"] = config.camera.camera_info.image_height;
  c["scale"] = v.scale;
  c["max_range_m"] = config.scan.max_range_m;
  c["too_old_s"] = config.model.too_old_s;
  c["angle_increment_rad"] = config.scan.angleIncrementRad();
  Json classes = Json::array();
  for (const ColorClass& k : config.colors.classes)
    classes.push_back({{"name", k.name}, {"rgb", rgb(k.display_rgb)}});
  c["classes"] = classes;
  Json types = Json::array();
  for (const ObjectRule& t : config.objects.types) {
    const bool avoid = std::find(config.behavior.avoid_types.begin(),
                                 config.behavior.avoid_types.end(),
                                 t.name) != config.behavior.avoid_types.end();
    types.push_back({{"name", t.name}, {"rgb", rgb(t.display_rgb)}, {"avoid", avoid}});
  }
  c["types"] = types;
  v.config_json = c.dump();
  v.routes();
  // An idle connection closes after 1 s (5 s by default): the command ends soon
  // after its stream when a page is open.
  v.server.set_keep_alive_timeout(1);
  v.host = address.host;
  if (address.port == 0) {
    v.port = v.server.bind_to_any_port(address.host);
    if (v.port <= 0) return Error{"--serve " + address.host + ":0: cannot listen there"};
  } else {
    if (!v.server.bind_to_port(address.host, address.port))
      return Error{"--serve " + address.host + ":" + std::to_string(address.port) +
                   ": cannot listen there (in use, or not an address of this machine)"};
    v.port = address.port;
  }
  v.remote = !isLoopback(address.host);
  v.thread = std::thread([&v] { v.server.listen_after_bind(); });
  // Running before start() returns: stop() does nothing to a server that has
  // not started listening yet, and the destructor would wait for ever.
  for (int i = 0; i < 2000 && !v.server.is_running(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  return view;
}

std::string LiveView::url() const {
  const std::string host =
      impl_->host.find(':') != std::string::npos ? "[" + impl_->host + "]" : impl_->host;
  return "http://" + host + ":" + std::to_string(impl_->port) + "/";
}

int LiveView::clients() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->clients;
}

void LiveView::publish(const VisualSonar& sonar, const FrameInfo& info) {
  Impl& v = *impl_;
  const ObjectOptions& objects = v.config.objects;
  const VisionFrame& vision = sonar.vision();
  const VisionPipeline& pipeline = sonar.pipeline();
  const ScanGeometry& geometry = pipeline.geometry();
  const ScanRuns& runs = pipeline.runs();
  Json e;
  e["frame"] = info.frame;
  e["t"] = round3(info.t);
  e["name"] = info.name;
  e["vision"] = sonar.lastFrameHadVision();
  e["has_vision"] = sonar.hasVision();
  // The rays in view: where they run on the picture (its pixels, as drawn:
  // scaled), what was found, and their run-length classes.
  Json rays = Json::array();
  int in_view = 0, found = 0;
  if (sonar.hasVision() && vision.numRays() == static_cast<int>(geometry.rays().size())) {
    for (int k = 0; k < vision.numRays(); ++k) {
      const RayResult& r = vision.ray(k);
      const ScanRay& g = geometry.rays()[static_cast<std::size_t>(k)];
      if (!r.in_view || !g.in_view || g.num_pixels == 0) continue;
      ++in_view;
      Json ray;
      ray["k"] = k;
      ray["angle_rad"] = round3(r.angle_rad);
      ray["visible_start_m"] = range(r.visible_start_m);
      ray["visible_end_m"] = range(r.visible_end_m);
      const ScanPixel* px = geometry.pixels(g);
      const ScanPixel& a = px[0];
      const ScanPixel& b = px[g.num_pixels - 1];
      ray["line"] = Json::array({a.u, a.v, b.u, b.v});
      Json o = Json::object();
      for (int t = 0; t < vision.numTypes(); ++t) {
        const Detection& d = vision.at(k, t);
        if (!d.valid) continue;
        ++found;
        o[objects.types[static_cast<std::size_t>(t)].name] = {
            {"range_m", d.at_near_edge ? Json("-inf") : range(d.range_m)}, {"u", d.u}, {"v", d.v}};
      }
      ray["objects"] = o;
      Json rl = Json::array();
      if (k < runs.numRays()) {
        const Run* run = runs.runs(k);
        for (std::uint32_t i = 0; i < runs.numRuns(k); ++i)
          rl.push_back({run[i].class_id, run[i].count, run[i].u0, run[i].v0, run[i].u1, run[i].v1});
      }
      ray["runs"] = rl;
      rays.push_back(ray);
    }
  }
  e["rays"] = rays;
  std::vector<double> scan;
  sonar.scan(sonar.avoidMask(), scan);
  Json ranges = Json::array();
  for (double r : scan) ranges.push_back(range(r));
  e["scan"] = {{"angle_min_rad", 0.0},
               {"angle_increment_rad", sonar.model().angleIncrementRad()},
               {"ranges", ranges}};
  const WanderCommand c = sonar.command(info.t);
  e["command"] = {{"forward_mps", round3(c.forward_mps)},
                  {"turn_rad_s", round3(c.turn_rad_s)},
                  {"backing_up", c.backing_up}};
  // The model: [slice angle, type, x, y, age] per point.
  Json model = Json::array();
  const RadialModel& m = sonar.model();
  for (int k = 0; k < m.numAngles(); ++k)
    for (int t = 0; t < m.numTypes(); ++t) {
      const ModelPoint p = m.at(k, t);
      if (p.valid)
        model.push_back({round3(k * m.angleIncrementRad()), t, round3(p.x_m), round3(p.y_m),
                         round3(std::max(0.0, info.t - p.last_seen_s))});
    }
  e["model"] = model;
  // The picture, Figure 1.
  std::vector<unsigned char> jpeg;
  if (info.camera != nullptr && sonar.lastFrameHadVision()) {  // else the last picture stays
    const io::RgbImage overlay = io::drawOverlay(*info.camera, geometry, vision, objects, v.scale);
    cv::Mat rgb(overlay.height, overlay.width, CV_8UC3, const_cast<std::uint8_t*>(overlay.rgb.data()));
    cv::Mat bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    cv::imencode(".jpg", bgr, jpeg, {cv::IMWRITE_JPEG_QUALITY, 85});
  }
  const Clock::time_point now = Clock::now();
  std::lock_guard<std::mutex> lock(v.mutex);
  ++v.published;
  v.recent.push_back(now);
  v.recent.erase(v.recent.begin(),
                 std::find_if(v.recent.begin(), v.recent.end(), [&](Clock::time_point p) {
                   return now - p <= std::chrono::seconds(1);
                 }));
  Json health;
  health["vision_us"] = std::round(info.vision_us * 10) / 10;
  health["rays_in_view"] = in_view;
  health["detections"] = found;
  health["model_points"] = model.size();
  health["frames"] = v.published;
  health["fps"] = static_cast<double>(v.recent.size());
  health["warnings"] = info.warnings;
  Json figures = Json::object();
  for (const auto& [name, value] : info.figures) figures[name] = round3(value);
  health["figures"] = figures;
  health["paused"] = v.paused;
  e["health"] = health;
  v.event = e.dump();
  if (!jpeg.empty()) v.jpeg.assign(jpeg.begin(), jpeg.end());
  ++v.seq;
  v.changed.notify_all();
}

void LiveView::pace(double t, const std::function<bool()>& stop) {
  Impl& v = *impl_;
  std::unique_lock<std::mutex> lock(v.mutex);
  bool held = false;
  while (v.paused && v.steps == 0) {
    if (stop()) return;
    held = true;
    v.changed.wait_for(lock, std::chrono::milliseconds(50));
  }
  if (v.paused && v.steps > 0) {
    --v.steps;
    held = true;
  }
  if (held || !v.paced || t < v.t0) {  // after a pause, the pace starts afresh
    v.paced = true;
    v.t0 = t;
    v.wall0 = Clock::now();
    return;
  }
  // A stamp far ahead of the pace (a jump in a recording's time) starts it
  // afresh: the stream must not stand still for as long as the jump.
  const double ahead_s = (t - v.t0) - std::chrono::duration<double>(Clock::now() - v.wall0).count();
  if (ahead_s > kMaxPaceWaitS) {
    v.t0 = t;
    v.wall0 = Clock::now();
    return;
  }
  const auto due = v.wall0 + std::chrono::duration_cast<Clock::duration>(
                                 std::chrono::duration<double>(t - v.t0));
  while (Clock::now() < due) {
    if (stop() || v.paused) return;  // paused: the next frame waits above
    v.changed.wait_until(lock, std::min(due, Clock::now() + std::chrono::milliseconds(50)));
  }
}

}  // namespace vsonar::web
