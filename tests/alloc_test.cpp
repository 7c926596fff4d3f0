// No heap allocation per frame once set up (SPEC §2): the whole vision pipeline
// runs many frames, with the camera pose changing every frame (a panning head),
// while a global operator new counts every allocation.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "vsonar/behavior.hpp"
#include "vsonar/odometry.hpp"
#include "vsonar/radial_model.hpp"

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

using testing::kDeg;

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

// The per-frame work after vision: odometry, the model's motion and vision
// updates, its queries and the wander command.
TEST(Allocation, ModelOdometryAndBehaviourAllocateNothingPerFrame) {
  Config config = testing::robocupConfig(320, 240, 60.0);
  const ColorTable table = testing::trainOnArena(config);
  VisionPipeline pipeline = VisionPipeline::create(config, table).value();
  const sim::Scene scene = testing::arena();
  const Eigen::Isometry3d pose = poseFromXyzRpy({0, 0, 0.25}, {0, 25 * kDeg, 0}).value();
  const testing::Frame frame = testing::render(scene, pipeline.camera(), pose, config, 1);
  VisionFrame vision;
  ASSERT_TRUE(pipeline.process(frame.view(320, 240), pose, vision).ok());
  RadialModel model(config.model, vision.numRays(), vision.numTypes());
  OdometryTracker odometry(config.model);
  std::vector<double> scan, ranges;
  Eigen::Isometry2d step;
  odometry.update(0.0, 0.0, 0.0, 0.0, step);
  ASSERT_TRUE(model.visionUpdate(vision, 0.0).ok());  // warm-up: sizes the outputs
  model.scan(~0u, 0.0, scan);
  model.nearestRanges(~0u, ranges);

  const long before = g_allocations.load();
  double forward = 0.0;
  WanderState state;
  for (int i = 1; i <= 200; ++i) {
    const double t = i * 0.032;
    if (odometry.update(t, 0.006 * i, 0.0, 0.01 * i, step) == OdometryEvent::kMoved)
      model.motionUpdate(step, t);
    ASSERT_TRUE(model.visionUpdate(vision, t).ok());
    model.scan(~0u, t, scan);
    model.nearestRanges(~0u, ranges);
    forward += wander(ranges, config.behavior, state).forward_mps;
    forward += wander(ranges, config.behavior).forward_mps;  // the stateless form too
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_GT(forward, 0.0);
}

}  // namespace
}  // namespace vsonar
