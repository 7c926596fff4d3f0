// The live web view of `vsonar run --serve` and `vsonar sim --serve` (issue 16):
// one page (web/page/view.html, served from memory) that shows the camera with
// its scan lines and detections, the radial model (the paper's Figure 6) with
// the REP-117 scan and the command, the loop's health figures, and the
// run-length classes of a ray picked on the picture; frames arrive as
// server-sent events. The loop can be paused and stepped from the page.
//
//   GET  /             the page
//   GET  /config       classes and types (names, colours), the avoid set, ranges
//   GET  /events       text/event-stream: one JSON event per frame (docs/web.md)
//   GET  /camera.jpg   the last frame's picture (Figure 1), JPEG
//   GET  /frame.json   the last frame's event, once
//   POST /control      body "pause", "resume" or "step"
//
// Loopback only unless allow_remote: the view has no authentication.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "vsonar/config.hpp"
#include "vsonar/io/image_io.hpp"
#include "vsonar/result.hpp"
#include "vsonar/sonar.hpp"

namespace vsonar::web {

struct ServeAddress {
  std::string host = "127.0.0.1";
  int port = 8080;  // 0: any free port
};

// "PORT", "HOST:PORT" or "[V6]:PORT"; an error names what is wrong. A host
// that is not loopback (127.0.0.0/8, ::1, localhost) needs allow_remote.
Result<ServeAddress> parseServeAddress(const std::string& text, bool allow_remote);

// One frame as the page shows it.
struct FrameInfo {
  int frame = 0;
  double t = 0.0;
  std::string name;
  const io::RgbImage* camera = nullptr;  // the whole frame the sonar got
  double vision_us = 0.0;                // the loop's time for this frame
  std::vector<std::string> warnings;     // this frame's
  // Other figures of the front end, shown as they are ("collisions": 0, ...).
  std::vector<std::pair<std::string, double>> figures;
};

class LiveView {
 public:
  // Listens on `address` (port 0: a free one; url() says which) in a thread of
  // its own. `source` names the front end on the page ("vsonar run", ...).
  static Result<std::unique_ptr<LiveView>> start(const ServeAddress& address, const Config& config,
                                                 std::string source);
  ~LiveView();  // stops the server: open pages see the stream end
  LiveView(const LiveView&) = delete;
  LiveView& operator=(const LiveView&) = delete;

  std::string url() const;

  // The sonar's state after a frame (its last vision, model, scan, command) for
  // the page; the picture is drawn and encoded here, in the caller's thread.
  void publish(const VisualSonar& sonar, const FrameInfo& info);

  // Between frames: waits while the page has the loop paused (a step lets one
  // frame through), and keeps the stream at the pace of its stamps (a file
  // plays at the camera's rate, not as fast as it can be read). Returns early
  // when `stop` says so (checked every 50 ms).
  void pace(double t, const std::function<bool()>& stop);

  int clients() const;  // open event streams, for tests and progress

 private:
  LiveView();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vsonar::web
