// The live view's pace (docs/web.md): a recording plays at its stamps' rate,
// and a jump in its stamps does not make the stream stand still for as long.
#include "vsonar/web/live_view.hpp"

#include <gtest/gtest.h>

#include <chrono>

#include "../../io/src/test_paths.hpp"
#include "vsonar/io/config_io.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

TEST(LiveView, ARecordingPlaysAtItsPaceAndAJumpInItsStampsDoesNotStallIt) {
  const vsonar::Config config =
      vsonar::io::loadConfig(vsonar::testing::sourceDir() + "/config/robocup_aibo.yaml", {})
          .value()
          .config;
  auto view = vsonar::web::LiveView::start({"127.0.0.1", 0}, config, "test");
  ASSERT_TRUE(view.ok()) << view.error();
  const auto never = [] { return false; };
  const Clock::time_point start = Clock::now();
  (*view)->pace(10.0, never);
  (*view)->pace(10.3, never);  // 0.3 s of the recording: 0.3 s of wall time, at least
  EXPECT_GE(since(start), 0.29);
  const Clock::time_point jump = Clock::now();
  (*view)->pace(3610.3, never);  // an hour later in the stamps: the pace starts afresh
  (*view)->pace(3610.34, never);
  EXPECT_LT(since(jump), 30.0) << "not an hour (a bound for a busy machine)";
  // Stamps going back start it afresh too.
  const Clock::time_point back = Clock::now();
  (*view)->pace(5.0, never);
  EXPECT_LT(since(back), 30.0);
}

}  // namespace
