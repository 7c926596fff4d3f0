// No heap allocation per frame once set up (SPEC §2): the whole vision pipeline
// runs many frames, with the camera pose changing every frame (a panning head),
// while a global operator new counts every allocation.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "vsonar/sonar.hpp"

#include "sim_fixture.hpp"
#include "vsonar/vision.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace vsonar {
namespace {

TEST(Allocation, VisionPipelineAllocatesNothingPerFrame) {
  for (double step_deg : {5.0, 1.0}) {
    Config config = testing::robocupConfig(320, 240, 60.0);
    config.scan.angle_increment_deg = step_deg;
    const ColorTable table = testing::trainOnArena(config);
    VisionPipeline pipeline = VisionPipeline::create(config, table).value();
    const sim::Scene scene = testing::arena();
    std::vector<Eigen::Isometry3d> poses;
    std::vector<testing::Frame> frames;
    for (int i = 0; i < 8; ++i) {
      poses.push_back(poseFromXyzRpy({0, 0, 0.25}, {0, 25 * kDeg, (-40 + 10 * i) * kDeg}).value());
      frames.push_back(testing::render(scene, pipeline.camera(), poses.back(), config, i));
    }
    VisionFrame out;
    ASSERT_TRUE(pipeline.process(frames[0].view(320, 240), poses[0], out).ok());  // warm-up

    const long before = g_allocations.load();
    int detections = 0;
    for (int i = 0; i < 64; ++i) {
      const Status s = pipeline.process(frames[i % 8].view(320, 240), poses[(i * 3) % 8], out);
      ASSERT_TRUE(s.ok());
      for (int k = 0; k < out.numRays(); ++k) {
        for (int t = 0; t < out.numTypes(); ++t) detections += out.at(k, t).valid;
      }
    }
    EXPECT_EQ(g_allocations.load() - before, 0) << "at " << step_deg << " degree steps";
    EXPECT_GT(detections, 64);  // the frames were really processed
  }
}

// The same with the robot on a grey mat in every other frame: the near-ground
// rule holds there and objects.near_ground_learn learns the mat's colours and
// relabels them. The warm-up frame is off the mat, so what learning needs must
// be set up by any frame, not only by the first that learns.
TEST(Allocation, LearningTheGroundsColoursAllocatesNothingPerFrame) {
  Config config = testing::robocupConfig(320, 240, 60.0);
  ASSERT_FALSE(config.objects.near_ground_learn.empty());  // the preset learns
  const ColorTable table = testing::trainOnArena(config);
  VisionPipeline pipeline = VisionPipeline::create(config, table).value();
  const sim::Scene field = testing::arena();
  sim::Scene mat = field;
  sim::FloorRegion rug;  // under the robot to 0.55 m ahead, the room's grey (unknown)
  rug.polygon = {{-0.5, -1.35}, {0.55, -1.35}, {0.55, 1.35}, {-0.5, 1.35}};
  rug.surface = testing::surface({105, 98, 92}, "unknown", "unknown_obstacle");
  mat.regions.push_back(rug);
  std::vector<Eigen::Isometry3d> poses;
  std::vector<testing::Frame> frames;
  for (int i = 0; i < 8; ++i) {
    poses.push_back(poseFromXyzRpy({0, 0, 0.25}, {0, 25 * kDeg, (-20 + 5 * i) * kDeg}).value());
    frames.push_back(
        testing::render(i % 2 ? mat : field, pipeline.camera(), poses.back(), config, i));
  }
  VisionFrame out;
  ASSERT_TRUE(pipeline.process(frames[0].view(320, 240), poses[0], out).ok());  // off the mat
  ASSERT_LT(out.nearGroundShare(), 0.5);
  const long before = g_allocations.load();
  int on_mat = 0;
  for (int i = 0; i < 64; ++i) {
    ASSERT_TRUE(pipeline.process(frames[i % 8].view(320, 240), poses[i % 8], out).ok());
    on_mat += out.nearGroundShare() >= config.objects.near_ground_share;
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_GE(on_mat, 16);  // the rule held (and learning acted) on the mat's frames
}

// The loop every front end runs (VisualSonar): odometry, the held samples'
// motion updates, vision with the head panning, the vision update, the scan
// and the wander command, frame after frame.
TEST(Allocation, TheSonarLoopAllocatesNothingPerFrame) {
  Config config = testing::robocupConfig(320, 240, 60.0);
  const ColorTable table = testing::trainOnArena(config);
  VisualSonar sonar = VisualSonar::create(config, table).value();
  const sim::Scene scene = testing::arena();
  std::vector<Eigen::Isometry3d> poses;
  std::vector<testing::Frame> frames;
  for (int i = 0; i < 8; ++i) {
    poses.push_back(poseFromXyzRpy({0, 0, 0.25}, {0, 25 * kDeg, (-40 + 10 * i) * kDeg}).value());
    frames.push_back(testing::render(scene, sonar.pipeline().camera(), poses.back(), config, i));
  }
  std::vector<double> scan;
  auto frame = [&](int i) {
    const double t = i * 0.04;
    // Odometry at its own rate, some of it ahead of the frame (held).
    for (int k = 0; k < 2; ++k) {
      const double to = t + 0.02 * k;
      sonar.addOdometry(to, 0.006 * to, 0.0, 0.01 * to);
    }
    EXPECT_TRUE(sonar.addFrame(t, frames[i % 8].view(320, 240), poses[(i * 3) % 8]));
    sonar.scan(sonar.avoidMask(), scan);
    return sonar.command(t + 0.01).forward_mps;
  };
  for (int i = 0; i < 8; ++i) frame(i);  // warm-up: every pose's geometry, the outputs sized

  const long before = g_allocations.load();
  double forward = 0.0;
  int detections = 0;
  for (int i = 8; i < 200; ++i) {
    forward += frame(i);
    const VisionFrame& v = sonar.vision();
    for (int k = 0; k < v.numRays(); ++k) {
      for (int t = 0; t < v.numTypes(); ++t) detections += v.at(k, t).valid;
    }
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_TRUE(sonar.warnings().empty());
  EXPECT_GT(forward, 0.0);
  EXPECT_GT(detections, 200) << "the frames were really seen";
}

}  // namespace
}  // namespace vsonar
