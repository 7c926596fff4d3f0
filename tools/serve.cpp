#include "serve.hpp"

#include <iostream>

#include "command.hpp"
#if VSONAR_WITH_WEB
#include "vsonar/web/live_view.hpp"
#endif

namespace vsonar::tools {

void addServeOptions(CLI::App& command, ServeArgs& args) {
  command.add_option("--serve", args.address,
                     "Serve a live view at [HOST:]PORT (e.g. 8080 or 127.0.0.1:8080; 0: a free "
                     "port): the camera with scan lines, the radial model with the scan and the "
                     "command, health figures, pause / step, a ray's runs; plays at the stamps' "
                     "pace (docs/web.md)");
  command.add_flag("--serve-remote", args.remote,
                   "Let --serve listen on an address other machines reach (the view has no "
                   "authentication)");
}

void checkServeArgs(const ServeArgs& args) {
  if (args.address.empty()) {
    if (args.remote) throw UsageError("--serve-remote needs --serve");
    return;
  }
#if VSONAR_WITH_WEB
  const Result<web::ServeAddress> address = web::parseServeAddress(args.address, args.remote);
  if (!address) throw UsageError(address.error());
#else
  throw UsageError("--serve: this vsonar was built without the live view (libcpp-httplib-dev "
                   "was missing: make deps, then rebuild)");
#endif
}

#if VSONAR_WITH_WEB
namespace {

class WebServer : public LiveServer {
 public:
  explicit WebServer(std::unique_ptr<web::LiveView> view) : view_(std::move(view)) {}
  void frame(const VisualSonar& sonar, const Frame& f, const std::function<bool()>& stop) override {
    web::FrameInfo info;
    info.frame = f.index;
    info.t = f.t;
    info.name = f.name;
    info.camera = f.camera;
    info.vision_us = f.loop_us;
    info.warnings = f.warnings;
    info.figures = f.figures;
    view_->publish(sonar, info);
    view_->pace(f.t, stop);
  }

 private:
  std::unique_ptr<web::LiveView> view_;
};

}  // namespace
#endif

std::unique_ptr<LiveServer> LiveServer::start(const ServeArgs& args, const Config& config,
                                              const std::string& source) {
  checkServeArgs(args);
  if (args.address.empty()) return nullptr;
#if VSONAR_WITH_WEB
  const Result<web::ServeAddress> address = web::parseServeAddress(args.address, args.remote);
  Result<std::unique_ptr<web::LiveView>> view = web::LiveView::start(*address, config, source);
  if (!view) throw RuntimeError(view.error());
  std::cerr << "vsonar: live view at " << (*view)->url() << " (Ctrl-C stops)" << std::endl;
  return std::make_unique<WebServer>(std::move(*view));
#else
  (void)config;
  (void)source;
  return nullptr;  // checkServeArgs threw
#endif
}

}  // namespace vsonar::tools
