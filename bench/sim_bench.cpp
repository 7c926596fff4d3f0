// The simulator's closed loop (issue 5): how much faster than real time it runs
// headless at the AIBO's 176x144, 25 Hz vision and 31.25 Hz motion.
//
//   sim_second/176x144   one simulated second of the whole loop: 25 frames
//                        rendered (ray cast per pixel, noise, YUYV), the vision
//                        pipeline, the model, 31 motion steps with wander, contact
//                        and coverage, the truth of every 5th frame
//   sim_render/176x144   one frame's render alone
//
// The counter x_real_time = 1 s / (time per simulated second).
#include <benchmark/benchmark.h>

#include "vsonar/io/config_io.hpp"
#include "vsonar/sim/arena.hpp"
#include "vsonar/sim/closed_loop.hpp"

namespace vsonar::bench {
namespace {

struct SimSetup {
  Config config;
  sim::World world;
  ColorTable table;
};

const SimSetup& setup() {
  static const SimSetup s = [] {
    SimSetup out;
    out.config = io::loadConfig(std::string(VSONAR_SOURCE_DIR) + "/config/robocup_aibo.yaml", {})
                     .value()
                     .config;
    sim::ArenaOptions a;
    a.robot_x = a.robot_y = a.robot_yaw = 0.0;
    a.obstacles = 8;
    out.world = sim::paperWorld(a);
    out.table = sim::trainOnWorld(out.config, out.world).value();
    return out;
  }();
  return s;
}

void BM_SimSecond(benchmark::State& state) {
  const SimSetup& s = setup();
  sim::SimOptions o;
  o.seconds = 1e6;  // stepped by the benchmark, never done
  auto loop = sim::ClosedLoop::create(s.config, s.table, s.world, o).value();
  double simulated = 0.0;
  for (auto _ : state) {
    const double until = loop->time() + 1.0;
    while (loop->time() < until) loop->step();
    simulated += 1.0;
  }
  state.counters["x_real_time"] =
      benchmark::Counter(simulated, benchmark::Counter::kIsRate);  // simulated s per wall s
}
BENCHMARK(BM_SimSecond)->Name("sim_second/176x144")->Unit(benchmark::kMillisecond);

void BM_SimRender(benchmark::State& state) {
  const SimSetup& s = setup();
  const CameraModel cam =
      CameraModel::create(toIntrinsics(s.config.camera.camera_info).value()).value();
  sim::Renderer renderer(cam);
  const Eigen::Isometry3d mount =
      poseFromXyzRpy(s.config.camera.pose.xyz, s.config.camera.pose.rpy).value();
  std::vector<std::uint8_t> rgb;
  unsigned seed = 1;
  double yaw = 0.0;
  for (auto _ : state) {
    yaw += 0.1;
    const PlacedCamera placed =
        PlacedCamera::create(cam, sim::worldTRobot({0.0, 0.0, yaw}) * mount).value();
    sim::RenderOptions ro;
    ro.seed = seed++;
    renderer.render(s.world.scene, placed, ro, rgb);
    benchmark::DoNotOptimize(rgb.data());
  }
}
BENCHMARK(BM_SimRender)->Name("sim_render/176x144")->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace vsonar::bench
