// The per-frame vision pipeline (issue 3) side by side with what a user would
// otherwise do, in one run. Names: <case>/<cold|hot>/<W>x<H>[/<step>deg]:
//
//   pipeline            VisionPipeline::process with the camera pose changing every frame
//                       (a panning head): scan-line geometry, lazy classification of the
//                       scan-line pixels only, RLE, objects
//   pipeline_issue12    the preset as issue 12 shipped it (3 m, no smoothing, none of issue
//                       13's rules; issue12Config): the baseline of issue 13's "no more than 1.3x"
//   pipeline_unsmoothed today's preset with scan.smooth_px 0: what smoothing costs
//   pipeline_fixed_pose the same with a fixed pose (geometry computed once and reused)
//   pipeline_noprefetch the same stages wired by hand without software prefetch (the
//                       plain loop; the pipeline itself always prefetches)
//   full_classify_scan  classify the whole frame, then geometry, RLE of the same scan lines
//                       from the label image, objects
//   opencv_baseline     cvtColor YUYV->BGR->HSV, inRange on the floor colour, the first
//                       non-floor pixel of every column from the bottom, pixel->ground
//   pipeline_on_mat     pipeline with the robot on a mat the table calls unknown: the
//                       near-ground rule holds and objects.near_ground_learn acts
//                       (pipeline_on_mat_unlearned: the same frames, learning off)
//   memcpy              copy the frame
#include <benchmark/benchmark.h>

#include <cstring>
#include <map>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "bench_frames.hpp"
#include "vsonar/vision.hpp"

namespace vsonar::bench {
namespace {

enum class Pose { kMoving, kFixed };

// The preset as issue 12 shipped it (git show 1c54f9d:config/robocup_aibo.yaml):
// 3 m, no smoothing, a wall of white only that counts floor to the end of the
// ray and is not walked across, no size in metres for unknown obstacles, no
// bridging, edges or peek depth, none of the ground rules: the cost issue 13
// is held to.
Config issue12Config(int w, int h, double step) {
  Config c = benchConfig(w, h, step);
  c.scan.max_range_m = 3.0;
  c.scan.smooth_px = 0;
  c.objects.near_ground_classes.clear();
  c.objects.near_ground_learn.clear();
  c.objects.darker_type.clear();
  for (ObjectRule& r : c.objects.types) {
    r.bridge_px = 0;
    r.edge_px = 0;
    r.edge_of.clear();
    r.peek_m = -1.0;
    if (r.name == "wall") {
      r.ok = {"white"};
      r.k = 5;
      r.min_width_rel = 0.0;
      r.max_floor_after = 1.0;
      r.floor_after_px = 0;
      r.min_across_m = 0.0;
      r.min_best_to_floor_after = 1.0;
    }
    if (r.name == "unknown_obstacle") r.min_width_m = 0.0;
  }
  return c;
}

// The preset as it is, as issue 12 shipped it, or as it is without smoothing.
enum class Preset { kToday, kIssue12, kUnsmoothed };

template <bool kCold>
void BM_Pipeline(benchmark::State& state, int w, int h, double step, Pose pose_mode,
                 Preset preset) {
  Config c = preset == Preset::kIssue12 ? issue12Config(w, h, step) : benchConfig(w, h, step);
  if (preset == Preset::kUnsmoothed) c.scan.smooth_px = 0;
  VisionPipeline pipeline = VisionPipeline::create(c, benchTable()).value();
  const FramePool& pool = kCold ? coldPool(w, h) : hotPool(w, h);
  const Eigen::Isometry3d poses[2] = {benchPose(0.0), benchPose(0.25)};
  VisionFrame out;
  (void)pipeline.process(pool.frame(0), poses[0], out);  // warm-up: sizes the buffers
  std::size_t i = 0;
  int rays = 0;
  for (auto _ : state) {
    const Eigen::Isometry3d& p = poses[pose_mode == Pose::kMoving ? (i & 1) : 0];
    (void)pipeline.process(pool.frame(kCold ? i : 0), p, out);
    ++i;
    benchmark::DoNotOptimize(out.ray(0));
  }
  rays = pipeline.geometry().raysInView();
  state.counters["rays_in_view"] = rays;
  state.counters["pixels_scanned"] = static_cast<double>(pipeline.geometry().numPixels());
}

// The robot on a grey mat the table calls unknown: the bench frame with its
// lower 35 % of rows painted a noisy grey (floor beyond it), so that the
// near-ground rule holds and, with `learn`, objects.near_ground_learn learns
// the mat's colours and relabels them on every ray: the rule's cost when it acts.
void BM_PipelineOnMat(benchmark::State& state, int w, int h, bool learn) {
  Config c = benchConfig(w, h, 5.0);
  if (!learn) c.objects.near_ground_learn.clear();
  VisionPipeline pipeline = VisionPipeline::create(c, benchTable()).value();
  static std::map<std::pair<int, int>, std::unique_ptr<FramePool>> pools;
  std::unique_ptr<FramePool>& pool = pools[{w, h}];
  if (!pool) {
    LabelledFrame f = renderFrame(w, h, 4);
    std::mt19937 rng(11);
    for (int v = h - h * 35 / 100; v < h; ++v) {
      for (int u = 0; u < w; u += 2) {
        std::uint8_t* q = f.yuyv.data() + (static_cast<std::size_t>(v) * w + u) * 2;
        q[0] = static_cast<std::uint8_t>(96 + rng() % 9);
        q[1] = static_cast<std::uint8_t>(124 + rng() % 9);
        q[2] = static_cast<std::uint8_t>(96 + rng() % 9);
        q[3] = static_cast<std::uint8_t>(132 + rng() % 9);
      }
    }
    pool = std::make_unique<FramePool>(f, kColdPoolBytes);
  }
  const Eigen::Isometry3d poses[2] = {benchPose(0.0), benchPose(0.25)};
  VisionFrame out;
  (void)pipeline.process(pool->frame(0), poses[0], out);  // warm-up: sizes the buffers
  if (!(out.nearGroundShare() >= c.objects.near_ground_share)) {
    state.SkipWithError("the mat is not ground the robot stands on: the bench measures nothing");
    return;
  }
  std::size_t i = 0;
  for (auto _ : state) {
    (void)pipeline.process(pool->frame(i), poses[i & 1], out);
    ++i;
    benchmark::DoNotOptimize(out.ray(0));
  }
  state.counters["near_ground_share"] = out.nearGroundShare();
}

// The pipeline's stages wired by hand, set up as VisionPipeline sets them up.
struct Stages {
  Stages(int w, int h, double step)
      : c(benchConfig(w, h, step)),
        model(CameraModel::create(toIntrinsics(c.camera.camera_info).value()).value()),
        objects(ObjectIdentifier::create(c.colors, c.objects).value()),
        table(benchTable()) {
    geometry.reserve(c.scan.numAngles(), w, h);
    runs.reserve(geometry);
  }
  const Config c;
  const CameraModel model;
  const ObjectIdentifier objects;
  const ColorTable& table;
  const Eigen::Isometry3d poses[2] = {benchPose(0.0), benchPose(0.25)};
  const BodyMask mask;
  ScanGeometry geometry;
  ScanRuns runs;
  VisionFrame out;
};

// VisionPipeline::process's stages (a new pose every frame) with the plain
// loops: no software prefetch in the geometry nor in the classification.
void BM_PipelineNoPrefetch(benchmark::State& state, int w, int h, double step) {
  Stages st(w, h, step);
  const FramePool& pool = coldPool(w, h);
  std::size_t i = 0;
  for (auto _ : state) {
    const ImageView frame = pool.frame(i);
    const PlacedCamera cam = PlacedCamera::create(st.model, st.poses[i & 1]).value();
    (void)computeScanGeometry(cam, st.c.scan, ImageLayout::of(frame), st.mask, st.geometry,
                              nullptr);
    (void)classifyScanLines(st.geometry, st.table, frame, st.runs, false);
    st.objects.identify(st.geometry, st.runs, st.out, PixelClasses(st.geometry, st.table, frame));
    ++i;
    benchmark::DoNotOptimize(st.out.ray(0));
  }
}

template <bool kCold>
void BM_FullClassifyScan(benchmark::State& state, int w, int h, double step) {
  Stages st(w, h, step);
  const FramePool& pool = kCold ? coldPool(w, h) : hotPool(w, h);
  std::vector<std::uint8_t> labels(static_cast<std::size_t>(w) * h);
  std::size_t i = 0;
  for (auto _ : state) {
    const ImageView frame = pool.frame(kCold ? i : 0);
    (void)classifyImage(st.table, frame, labels.data(), w);
    const PlacedCamera cam = PlacedCamera::create(st.model, st.poses[i & 1]).value();
    (void)computeScanGeometry(cam, st.c.scan, ImageLayout::of(frame), st.mask, st.geometry);
    (void)runLengthEncodeLabels(st.geometry, labels.data(), w, st.runs);
    st.objects.identify(st.geometry, st.runs, st.out, PixelClasses(st.geometry, labels.data(), w));
    ++i;
    benchmark::DoNotOptimize(st.out.ray(0));
  }
}

// The scan-line geometry alone, for a new pose every call.
void BM_Geometry(benchmark::State& state, int w, int h, double step) {
  const Config c = benchConfig(w, h, step);
  const CameraModel model = CameraModel::create(toIntrinsics(c.camera.camera_info).value()).value();
  const Eigen::Isometry3d poses[2] = {benchPose(0.0), benchPose(0.25)};
  ScanGeometry geometry;
  geometry.reserve(c.scan.numAngles(), w, h);
  ImageLayout layout;
  layout.width = w;
  layout.height = h;
  layout.stride_bytes = 2 * w;
  const BodyMask mask;
  std::size_t i = 0;
  for (auto _ : state) {
    const PlacedCamera cam = PlacedCamera::create(model, poses[i++ & 1]).value();
    (void)computeScanGeometry(cam, c.scan, layout, mask, geometry);
    benchmark::DoNotOptimize(geometry.allPixels());
  }
  state.counters["pixels"] = static_cast<double>(geometry.numPixels());
}

// What a user would write with OpenCV today (single thread).
template <bool kCold>
void BM_OpenCvBaseline(benchmark::State& state, int w, int h) {
  const Config c = benchConfig(w, h);
  const CameraModel model = CameraModel::create(toIntrinsics(c.camera.camera_info).value()).value();
  const PlacedCamera cam = PlacedCamera::create(model, benchPose()).value();
  const FramePool& pool = kCold ? coldPool(w, h) : hotPool(w, h);
  cv::Mat bgr, hsv, floor;
  std::vector<double> range(static_cast<std::size_t>(w));
  std::size_t i = 0;
  for (auto _ : state) {
    const ImageView f = pool.frame(kCold ? i++ : 0);
    const cv::Mat yuyv(h, w, CV_8UC2, const_cast<std::uint8_t*>(f.data));
    cv::cvtColor(yuyv, bgr, cv::COLOR_YUV2BGR_YUYV);
    cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
    cv::inRange(hsv, cv::Scalar(45, 70, 35), cv::Scalar(85, 255, 255), floor);
    for (int u = 0; u < w; ++u) {
      int v = h - 1;
      while (v >= 0 && floor.at<std::uint8_t>(v, u) != 0) --v;
      const std::optional<Eigen::Vector3d> g =
          v >= 0 ? cam.pixelToGround({u, v + 0.5}) : std::nullopt;
      range[static_cast<std::size_t>(u)] = g ? g->head<2>().norm() : 0.0;
    }
    benchmark::DoNotOptimize(range.data());
    benchmark::ClobberMemory();
  }
}

template <bool kCold>
void BM_Memcpy(benchmark::State& state, int w, int h) {
  const FramePool& pool = kCold ? coldPool(w, h) : hotPool(w, h);
  std::vector<std::uint8_t> dst(pool.frameBytes());
  std::size_t i = 0;
  for (auto _ : state) {
    std::memcpy(dst.data(), pool.frame(kCold ? i++ : 0).data, dst.size());
    benchmark::DoNotOptimize(dst.data());
    benchmark::ClobberMemory();
  }
}

}  // namespace

void registerPipelineBenchmarks() {
  cv::setNumThreads(1);
  const std::pair<int, int> sizes[] = {
      {176, 144}, {320, 240}, {640, 480}, {1280, 720}, {1920, 1080}};
  for (const auto& [w, h] : sizes) {
    const std::string size = std::to_string(w) + "x" + std::to_string(h);
    auto name = [&](const char* c, const char* temp, const std::string& rest = "") {
      return std::string(c) + "/" + temp + "/" + size + rest;
    };
    for (double step : {5.0, 1.0}) {
      const std::string s = "/" + std::to_string(static_cast<int>(step)) + "deg";
      benchmark::RegisterBenchmark(name("pipeline", "cold", s).c_str(), BM_Pipeline<true>, w, h,
                                   step, Pose::kMoving, Preset::kToday);
      benchmark::RegisterBenchmark(name("pipeline", "hot", s).c_str(), BM_Pipeline<false>, w, h,
                                   step, Pose::kMoving, Preset::kToday);
      benchmark::RegisterBenchmark(name("pipeline_issue12", "cold", s).c_str(), BM_Pipeline<true>,
                                   w, h, step, Pose::kMoving, Preset::kIssue12);
      benchmark::RegisterBenchmark(name("pipeline_unsmoothed", "cold", s).c_str(),
                                   BM_Pipeline<true>, w, h, step, Pose::kMoving,
                                   Preset::kUnsmoothed);
      benchmark::RegisterBenchmark(name("pipeline_fixed_pose", "cold", s).c_str(),
                                   BM_Pipeline<true>, w, h, step, Pose::kFixed, Preset::kToday);
      benchmark::RegisterBenchmark(name("pipeline_noprefetch", "cold", s).c_str(),
                                   BM_PipelineNoPrefetch, w, h, step);
      benchmark::RegisterBenchmark(name("full_classify_scan", "cold", s).c_str(),
                                   BM_FullClassifyScan<true>, w, h, step);
      benchmark::RegisterBenchmark(name("scan_geometry", "hot", s).c_str(), BM_Geometry, w, h,
                                   step);
      benchmark::RegisterBenchmark(name("full_classify_scan", "hot", s).c_str(),
                                   BM_FullClassifyScan<false>, w, h, step);
    }
    benchmark::RegisterBenchmark(name("pipeline_on_mat", "cold", "/5deg").c_str(), BM_PipelineOnMat,
                                 w, h, true);
    benchmark::RegisterBenchmark(name("pipeline_on_mat_unlearned", "cold", "/5deg").c_str(),
                                 BM_PipelineOnMat, w, h, false);
    benchmark::RegisterBenchmark(name("opencv_baseline", "cold").c_str(), BM_OpenCvBaseline<true>,
                                 w, h);
    benchmark::RegisterBenchmark(name("opencv_baseline", "hot").c_str(), BM_OpenCvBaseline<false>,
                                 w, h);
    benchmark::RegisterBenchmark(name("memcpy", "cold").c_str(), BM_Memcpy<true>, w, h);
    benchmark::RegisterBenchmark(name("memcpy", "hot").c_str(), BM_Memcpy<false>, w, h);
  }
}

}  // namespace vsonar::bench
