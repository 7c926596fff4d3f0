// The radial model (issue 4) beside an occupancy grid fed the same rays, in one
// run. Names: <case>/<angles>x<types>[/r<metres>]:
//
//   model_vision   RadialModel::visionUpdate of one frame (Figure 3)
//   model_motion   RadialModel::motionUpdate for one odometry step (Figure 4)
//   model_motion_keep_near   the same with model.keep_near_m 0.3 (the presets'):
//                  each point's motion since it was seen is counted too
//   grid_raytrace  the same frame into a robot-centred occupancy grid at 5 cm:
//                  every in-view ray traced cell by cell (free) to its end (occupied),
//                  as costmap_2d's ObstacleLayer does
//   grid_shift     moving the grid's window with the robot (costmap_2d's
//                  updateOrigin: copy the overlapping cells, clear the rest)
//
// Memory of both is reported as counters (bytes).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstring>
#include <random>

#include "vsonar/angles.hpp"
#include "vsonar/radial_model.hpp"

namespace vsonar::bench {
namespace {

// A frame like the camera's: rays within ±30 degrees of `heading` in view,
// obstacles of a few types on most of them.
VisionFrame makeFrame(int angles, int types, double heading, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> range(0.4, 2.5);
  VisionFrame f;
  f.reset(angles, types);
  for (int k = 0; k < angles; ++k) {
    const double a = 2 * kPi * k / angles;
    f.ray(k).angle_rad = a;
    for (int t = 0; t < types; ++t) f.at(k, t).valid = false;
    const double diff = std::remainder(a - heading, 2 * kPi);
    if (std::abs(diff) > degToRad(30)) continue;
    f.ray(k).in_view = true;
    f.ray(k).visible_start_m = 0.25;
    f.ray(k).visible_end_m = 3.0;
    const int t = static_cast<int>(rng() % types);
    if (rng() % 4 == 0) continue;  // some rays free
    const double r = range(rng);
    Detection& d = f.at(k, t);
    d.valid = true;
    d.range_m = r;
    d.x_m = r * std::cos(a);
    d.y_m = r * std::sin(a);
    f.ray(k).visible_end_m = r;
  }
  return f;
}

// A model that has looked all around (the motion update moves every point).
RadialModel fullModel(int angles, int types, const ModelOptions& options = {}) {
  RadialModel m(options, angles, types);
  for (int h = 0; h < 6; ++h) (void)m.visionUpdate(makeFrame(angles, types, h * kPi / 3, h), 0.0);
  return m;
}

void BM_ModelVision(benchmark::State& state, int angles, int types) {
  RadialModel m = fullModel(angles, types);
  const VisionFrame frames[2] = {makeFrame(angles, types, 0.0, 10),
                                 makeFrame(angles, types, 0.2, 11)};
  double t = 1.0;
  for (auto _ : state) {
    (void)m.visionUpdate(frames[static_cast<int>(t) & 1], t);
    t += 1.0 / 25;
    benchmark::DoNotOptimize(m.at(0, 0));
  }
  state.counters["bytes"] = static_cast<double>(m.memoryBytes());
}

void BM_ModelMotion(benchmark::State& state, int angles, int types, double keep_near_m) {
  ModelOptions options;
  options.keep_near_m = keep_near_m;
  RadialModel m = fullModel(angles, types, options);
  Eigen::Isometry2d step = Eigen::Isometry2d::Identity();
  step.translate(Eigen::Vector2d(-0.2 / 31.25, 0.0));  // 0.2 m/s at 31.25 Hz
  step.rotate(0.01);
  Eigen::Isometry2d back = step.inverse();
  int i = 0;
  for (auto _ : state) {
    m.motionUpdate((i++ & 1) ? back : step, 0.5);  // back and forth: the model stays full
    benchmark::DoNotOptimize(m.at(0, 0));
  }
  state.counters["bytes"] = static_cast<double>(m.memoryBytes());
}

// A robot-centred occupancy grid: side `side_m`, 5 cm cells, one byte a cell
// (costmap_2d's unsigned char costs), `layers` of them (one per object type to
// keep what the radial model keeps apart; 1 for plain occupancy).
struct Grid {
  static constexpr double kRes = 0.05;
  int n;
  int layers;
  std::vector<std::uint8_t> cells, scratch;
  Grid(double side_m, int layers_)
      : n(static_cast<int>(std::lround(side_m / kRes))),
        layers(layers_),
        cells(static_cast<std::size_t>(n) * n * layers, 0),
        scratch(cells.size(), 0) {}
  std::size_t bytes() const { return cells.size(); }

  // Bresenham from the centre to (x, y) metres: free cells, then the end occupied.
  void trace(int layer, double x, double y, bool occupied) {
    int x0 = n / 2, y0 = n / 2;
    const int x1 = std::clamp(n / 2 + static_cast<int>(std::lround(x / kRes)), 0, n - 1);
    const int y1 = std::clamp(n / 2 + static_cast<int>(std::lround(y / kRes)), 0, n - 1);
    const int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0);
    const int sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
    int err = dx + dy;
    std::uint8_t* g = cells.data() + static_cast<std::size_t>(layer) * n * n;
    while (x0 != x1 || y0 != y1) {
      g[static_cast<std::size_t>(y0) * n + x0] = 0;  // free
      const int e2 = 2 * err;
      if (e2 >= dy) {
        err += dy;
        x0 += sx;
      }
      if (e2 <= dx) {
        err += dx;
        y0 += sy;
      }
    }
    if (occupied) g[static_cast<std::size_t>(y1) * n + x1] = 254;  // LETHAL_OBSTACLE
  }

  void update(const VisionFrame& f) {
    for (int k = 0; k < f.numRays(); ++k) {
      const RayResult& r = f.ray(k);
      if (!r.in_view) continue;
      for (int t = 0; t < f.numTypes() && t < layers; ++t) {
        const Detection& d = f.at(k, t);
        const double end = d.valid ? d.range_m : r.visible_end_m;
        trace(t, end * std::cos(r.angle_rad), end * std::sin(r.angle_rad), d.valid);
      }
    }
  }

  // Shift the window by (cx, cy) cells: copy the overlap, clear the rest.
  void shift(int cx, int cy) {
    std::fill(scratch.begin(), scratch.end(), 0);
    for (int l = 0; l < layers; ++l) {
      const std::uint8_t* src = cells.data() + static_cast<std::size_t>(l) * n * n;
      std::uint8_t* dst = scratch.data() + static_cast<std::size_t>(l) * n * n;
      const int w = n - std::abs(cx);
      for (int y = std::max(0, -cy); y < std::min(n, n - cy); ++y) {
        std::memcpy(dst + static_cast<std::size_t>(y) * n + std::max(0, -cx),
                    src + static_cast<std::size_t>(y + cy) * n + std::max(0, cx),
                    static_cast<std::size_t>(w));
      }
    }
    cells.swap(scratch);
  }
};

void BM_GridRaytrace(benchmark::State& state, int angles, int types, double side_m) {
  Grid g(side_m, types);
  const VisionFrame frames[2] = {makeFrame(angles, types, 0.0, 10),
                                 makeFrame(angles, types, 0.2, 11)};
  int i = 0;
  for (auto _ : state) {
    g.update(frames[i++ & 1]);
    benchmark::DoNotOptimize(g.cells.data());
  }
  state.counters["bytes"] = static_cast<double>(g.bytes());
}

void BM_GridShift(benchmark::State& state, int types, double side_m) {
  Grid g(side_m, types);
  int i = 0;
  for (auto _ : state) {
    g.shift((i & 1) ? 1 : -1, 0);  // one cell (5 cm) per step, back and forth
    ++i;
    benchmark::DoNotOptimize(g.cells.data());
  }
  state.counters["bytes"] = static_cast<double>(g.bytes());
}

}  // namespace

void registerModelBenchmarks() {
  for (int angles : {72, 360}) {
    const std::string shape = std::to_string(angles) + "x8";
    benchmark::RegisterBenchmark(("model_vision/" + shape).c_str(), BM_ModelVision, angles, 8);
    benchmark::RegisterBenchmark(("model_motion/" + shape).c_str(), BM_ModelMotion, angles, 8, 0.0);
    benchmark::RegisterBenchmark(("model_motion_keep_near/" + shape).c_str(), BM_ModelMotion,
                                 angles, 8, 0.3);
    for (double side : {5.0, 10.0, 20.0}) {
      const std::string r = "/r" + std::to_string(static_cast<int>(side / 2));
      benchmark::RegisterBenchmark(("grid_raytrace/" + shape + r).c_str(), BM_GridRaytrace, angles,
                                   8, side);
    }
    // A plain occupancy grid (one layer, types not kept apart), for comparison.
    benchmark::RegisterBenchmark(("grid_raytrace/" + std::to_string(angles) + "x1/r5").c_str(),
                                 BM_GridRaytrace, angles, 1, 10.0);
  }
  // The model at the grid's resolution: as many slices as 5 cm cells around
  // the covered radius (2πr / 5 cm), so its cost grows with r where the grid's
  // grows with r².
  for (double side : {5.0, 10.0, 20.0}) {
    const int angles = static_cast<int>(std::lround(kPi * side / Grid::kRes));
    const std::string name =
        std::to_string(angles) + "x8/r" + std::to_string(static_cast<int>(side / 2));
    benchmark::RegisterBenchmark(("model_vision/" + name).c_str(), BM_ModelVision, angles, 8);
    benchmark::RegisterBenchmark(("model_motion/" + name).c_str(), BM_ModelMotion, angles, 8, 0.0);
  }
  for (double side : {5.0, 10.0, 20.0}) {
    const std::string r = "/r" + std::to_string(static_cast<int>(side / 2));
    benchmark::RegisterBenchmark(("grid_shift/8" + r).c_str(), BM_GridShift, 8, side);
    benchmark::RegisterBenchmark(("grid_shift/1" + r).c_str(), BM_GridShift, 1, side);
  }
}

}  // namespace vsonar::bench
