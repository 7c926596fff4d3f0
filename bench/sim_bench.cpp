// The simulator's closed loop: how much faster than real time it runs headless
// at the AIBO's 176x144, 25 Hz vision and 31.25 Hz motion, with the hard
// renderer of issue 12 (area lights, soft shadows, an automatic camera, ...)
// beside the plain renderer of issue 5.
//
//   sim_second/176x144         one simulated second of the whole loop: 25 frames
//                              rendered, the vision pipeline, the model, 31
//                              motion steps with wander, contact and coverage,
//                              the truth of every 5th frame (hard renderer)
//   sim_second_plain/176x144   the same with the plain renderer
//   sim_render/176x144         one frame's render alone (hard), and with one
//   sim_render_no_<effect>/... effect off: shadows, antialias, blur, texture,
//   sim_render_linear/...      gamma (linear), all (plain)
//   sim_render_plain/...
//   sim_floor_lighting/arena   the floor's light map of the arena (soft shadows
//                              of every object from 3 lights): once per run
//
// The counter x_real_time = 1 s / (time per simulated second).
#include <benchmark/benchmark.h>

#include "vsonar/io/config_io.hpp"
#include "vsonar/sim/arena.hpp"
#include "vsonar/sim/closed_loop.hpp"
#include "vsonar/sim/hard_scene.hpp"

namespace vsonar::bench {
namespace {

struct SimSetup {
  Config config;
  sim::World plain_world, hard_world;
  ColorTable plain_table, hard_table;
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
    out.plain_world = sim::paperWorld(a);
    out.plain_table =
        sim::trainOnWorld(out.config, out.plain_world, sim::SimOptions::plain()).value();
    out.hard_world = out.plain_world;
    // Three lights, as `vsonar sim` gives seed 1's world.
    sim::HardSceneOptions three;
    three.min_lights = three.max_lights = 3;
    sim::addRandomLighting(out.hard_world.scene, 1, three);
    out.hard_table = sim::trainOnHardScenes(out.config, 900001, 8).value();
    return out;
  }();
  return s;
}

void simSecond(benchmark::State& state, bool hard) {
  const SimSetup& s = setup();
  sim::SimOptions o = hard ? sim::SimOptions{} : sim::SimOptions::plain();
  o.seconds = 1e6;  // stepped by the benchmark, never done
  auto loop = sim::ClosedLoop::create(s.config, hard ? s.hard_table : s.plain_table,
                                      hard ? s.hard_world : s.plain_world, o)
                  .value();
  double simulated = 0.0;
  for (auto _ : state) {
    const double until = loop->time() + 1.0;
    while (loop->time() < until) loop->step();
    simulated += 1.0;
  }
  state.counters["x_real_time"] =
      benchmark::Counter(simulated, benchmark::Counter::kIsRate);  // simulated s per wall s
}
void BM_SimSecond(benchmark::State& state) { simSecond(state, true); }
void BM_SimSecondPlain(benchmark::State& state) { simSecond(state, false); }
BENCHMARK(BM_SimSecond)->Name("sim_second/176x144")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SimSecondPlain)->Name("sim_second_plain/176x144")->Unit(benchmark::kMillisecond);

// One frame's render with one effect switched off (or all: the plain renderer),
// to say what each costs.
enum class Kind { kHard, kNoShadow, kNoAntialias, kNoBlur, kNoTexture, kLinear, kPlain };

void simRender(benchmark::State& state, Kind kind) {
  const SimSetup& s = setup();
  const CameraModel cam =
      CameraModel::create(toIntrinsics(s.config.camera.camera_info).value()).value();
  sim::Renderer renderer(cam);
  const Eigen::Isometry3d mount =
      poseFromXyzRpy(s.config.camera.pose.xyz, s.config.camera.pose.rpy).value();
  sim::RenderOptions ro = kind == Kind::kPlain ? sim::RenderOptions::plain() : sim::RenderOptions{};
  if (kind == Kind::kNoShadow) ro.shadows = false;
  if (kind == Kind::kNoAntialias) ro.antialias = false;
  if (kind == Kind::kNoBlur) ro.blur = 0.0;
  if (kind == Kind::kNoTexture) ro.floor_texture = false;
  if (kind == Kind::kLinear) ro.gamma = 1.0;
  const sim::Scene& scene = kind == Kind::kPlain ? s.plain_world.scene : s.hard_world.scene;
  const sim::FloorLighting lighting = sim::FloorLighting::build(scene, ro);
  std::vector<std::uint8_t> rgb;
  unsigned seed = 1;
  double yaw = 0.0;
  for (auto _ : state) {
    yaw += 0.1;
    const PlacedCamera placed =
        PlacedCamera::create(cam, sim::worldTRobot(sim::makePose(0.0, 0.0, yaw)) * mount).value();
    ro.seed = seed++;
    renderer.render(scene, placed, ro, rgb, nullptr, {}, &lighting);
    benchmark::DoNotOptimize(rgb.data());
  }
}
BENCHMARK_CAPTURE(simRender, hard, Kind::kHard)
    ->Name("sim_render/176x144")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(simRender, no_shadows, Kind::kNoShadow)
    ->Name("sim_render_no_shadows/176x144")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(simRender, no_antialias, Kind::kNoAntialias)
    ->Name("sim_render_no_antialias/176x144")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(simRender, no_blur, Kind::kNoBlur)
    ->Name("sim_render_no_blur/176x144")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(simRender, no_texture, Kind::kNoTexture)
    ->Name("sim_render_no_texture/176x144")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(simRender, linear, Kind::kLinear)
    ->Name("sim_render_linear/176x144")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(simRender, plain, Kind::kPlain)
    ->Name("sim_render_plain/176x144")
    ->Unit(benchmark::kMicrosecond);

void BM_FloorLighting(benchmark::State& state) {
  const SimSetup& s = setup();
  const sim::RenderOptions ro;
  for (auto _ : state) {
    sim::FloorLighting l = sim::FloorLighting::build(s.hard_world.scene, ro);
    benchmark::DoNotOptimize(l.cells());
  }
}
BENCHMARK(BM_FloorLighting)->Name("sim_floor_lighting/arena")->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace vsonar::bench
