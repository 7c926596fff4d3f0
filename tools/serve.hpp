// --serve for vsonar run and vsonar sim: the live web view (web/, docs/web.md),
// or a clear error where this build has none (cpp-httplib was missing).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "vsonar/config.hpp"
#include "vsonar/io/image_io.hpp"
#include "vsonar/sonar.hpp"

namespace vsonar::tools {

struct ServeArgs {
  std::string address;  // "" : no view
  bool remote = false;
};

// --serve [HOST:]PORT and --serve-remote.
void addServeOptions(CLI::App& command, ServeArgs& args);

// A UsageError for a bad or remote address (without --serve-remote), or for a
// view this build does not have: before any work.
void checkServeArgs(const ServeArgs& args);

class LiveServer {
 public:
  // Null without --serve; else listening, its address said on stderr. A bad
  // address is a UsageError, one that cannot be bound a RuntimeError.
  static std::unique_ptr<LiveServer> start(const ServeArgs& args, const Config& config,
                                           const std::string& source);
  virtual ~LiveServer() = default;
  // After each frame: its state to the page, then the page's pause / step and
  // the pace of the stamps (returns early once `stop` says so).
  struct Frame {
    int index = 0;
    double t = 0.0;
    std::string name;
    const io::RgbImage* camera = nullptr;
    double loop_us = 0.0;
    std::vector<std::string> warnings;
    std::vector<std::pair<std::string, double>> figures;
  };
  virtual void frame(const VisualSonar& sonar, const Frame& frame,
                     const std::function<bool()>& stop) = 0;
};

}  // namespace vsonar::tools
