// vsonar_node: the visual sonar node (see sonar_node.hpp for its topics).
#include <console_bridge/console.h>
#include <ros/ros.h>

#include <exception>
#include <map>
#include <mutex>
#include <string>

#include "vsonar_ros/sonar_node.hpp"

namespace {

// tf2 reports each refused transform (TF_NAN_INPUT, TF_OLD_DATA,
// TF_REPEATED_DATA, ...) through console_bridge, one stderr line per message:
// a broken tf publisher at 100 Hz makes 100 lines a second. This process's
// handler passes them to rosout throttled like the node's own warnings, at most
// one per ~warn_period_s per kind (the first word), with the count held back.
// (Only in the node's own process: a nodelet does not change its manager's.)
class ThrottledConsoleBridge : public console_bridge::OutputHandler {
 public:
  explicit ThrottledConsoleBridge(double period_s) : period_s_(period_s) {}

  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level < console_bridge::CONSOLE_BRIDGE_LOG_WARN) return;
    const std::string kind = text.substr(0, text.find_first_of(" :"));
    std::lock_guard<std::mutex> lock(mutex_);
    Throttle& t = throttles_[kind];
    const ros::WallTime now = ros::WallTime::now();
    if (!t.last.isZero() && (now - t.last).toSec() < period_s_) {
      ++t.suppressed;
      return;
    }
    std::string line = "tf2: " + text.substr(0, text.find('\n'));
    if (t.suppressed > 0) {
      line += " (and " + std::to_string(t.suppressed) + " more " + kind + " in the last " +
              std::to_string((now - t.last).toSec()) + " s)";
    }
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) {
      ROS_ERROR_STREAM(line);
    } else {
      ROS_WARN_STREAM(line);
    }
    t.last = now;
    t.suppressed = 0;
  }

 private:
  struct Throttle {
    ros::WallTime last;
    int suppressed = 0;
  };
  double period_s_;
  std::mutex mutex_;  // tf2's listener thread logs too
  std::map<std::string, Throttle> throttles_;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "vsonar");
  ros::NodeHandle nh, pnh("~");  // alive until the end: the last one gone shuts ROS down
  ThrottledConsoleBridge tf2_messages(pnh.param("warn_period_s", 5.0));
  console_bridge::useOutputHandler(&tf2_messages);
  int code = 0;
  try {
    vsonar_ros::SonarNode node(nh, pnh);
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL_STREAM("vsonar: " << e.what());
    code = 1;
  }
  console_bridge::restorePreviousOutputHandler();
  return code;
}
