// Colour table benchmarks (issue 2): training time for ten labelled 640x480
// images, and full-image classification against the memory floor (a plain
// read, and a memcpy, of the same frame), cold and hot, in one run.
//
// Names: <case>/<cold|hot>/<W>x<H>, cases classify, read, memcpy; and
// train/10x640x480. bench/make_table.py turns the JSON into docs/benchmarks.md.
#include <benchmark/benchmark.h>

#include <cstring>
#include <map>
#include <memory>

#include "bench_frames.hpp"
#include "vsonar/color_table.hpp"
#include "vsonar/labels.hpp"
#include "vsonar/training.hpp"

namespace vsonar::bench {
namespace {

// The classes of config/robocup_aibo.yaml (display colours match the example masks).
std::vector<ColorClass> robocupClasses() {
  const std::vector<std::pair<const char*, std::array<std::uint8_t, 3>>> list{
      {"unknown", {128, 128, 128}}, {"floor_green", {0, 160, 0}}, {"white", {255, 255, 255}},
      {"orange", {255, 128, 0}},    {"cyan", {0, 200, 255}},      {"yellow", {255, 230, 0}},
      {"red", {220, 0, 0}},         {"blue", {0, 0, 220}}};
  std::vector<ColorClass> classes;
  for (const auto& [name, rgb] : list) {
    ColorClass c;
    c.name = name;
    c.display_rgb = rgb;
    c.confidence = 0.6;
    classes.push_back(c);
  }
  return classes;
}

ColorTable trainedTable() {
  const Scene scene = loadScene(320, 240);
  const std::vector<ColorClass> classes = robocupClasses();
  const std::vector<std::uint8_t> yuyv = toYuyv(scene, 3.0, 1);
  const ImageView v{yuyv.data(), scene.width, scene.height, 2 * scene.width, PixelFormat::kYuyv};
  const LabelImage labels =
      labelsFromMask(scene.labels_rgb.data(), scene.width, scene.height, classes);
  ColorExamples ex(static_cast<int>(classes.size()));
  (void)ex.addLabelled(v, labels.ids.data(), labels.width);
  std::vector<ClassTraining> params(classes.size(), ClassTraining{0.6});
  return trainColorTable(ex, params, 0, {}).value();
}

void BM_Train(benchmark::State& state) {
  const Scene scene = loadScene(640, 480);
  const std::vector<ColorClass> classes = robocupClasses();
  const LabelImage labels =
      labelsFromMask(scene.labels_rgb.data(), scene.width, scene.height, classes);
  std::vector<std::vector<std::uint8_t>> frames;
  for (unsigned i = 0; i < 10; ++i) frames.push_back(toYuyv(scene, 3.0, i));
  const std::vector<ClassTraining> params(classes.size(), ClassTraining{0.6});
  for (auto _ : state) {
    ColorExamples ex(static_cast<int>(classes.size()));
    for (const auto& f : frames) {
      const ImageView v{f.data(), scene.width, scene.height, 2 * scene.width, PixelFormat::kYuyv};
      (void)ex.addLabelled(v, labels.ids.data(), labels.width);
    }
    Result<ColorTable> t = trainColorTable(ex, params, 0, {});
    benchmark::DoNotOptimize(t);
  }
  state.SetLabel("10 images, 8 classes");
}

// One fixture per size: the cold pool is built once and shared by the cases.
struct Frames {
  std::unique_ptr<FramePool> cold;
  std::unique_ptr<FramePool> hot;
};
Frames& framesFor(int w, int h) {
  static std::map<std::pair<int, int>, Frames> cache;
  Frames& f = cache[{w, h}];  // all sizes stay: 3 x 256 MiB, rebuilt never
  if (!f.cold) {
    const Scene scene = loadScene(w, h);
    f.cold = std::make_unique<FramePool>(scene, kColdPoolBytes);
    f.hot = std::make_unique<FramePool>(scene, 0);
  }
  return f;
}

template <bool kCold>
void BM_Classify(benchmark::State& state, int w, int h) {
  static const ColorTable table = trainedTable();
  const FramePool& pool = kCold ? *framesFor(w, h).cold : *framesFor(w, h).hot;
  std::vector<std::uint8_t> labels(static_cast<std::size_t>(w) * h);
  std::size_t i = 0;
  for (auto _ : state) {
    (void)classifyImage(table, pool.frame(kCold ? i++ : 0), labels.data(), w);
    benchmark::DoNotOptimize(labels.data());
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * w * h * 2);
}

// The plain way: one pixelAt and one lookup per pixel, what classifyImage
// replaces with one 32-bit load per pixel pair.
template <bool kCold>
void BM_ClassifyPlain(benchmark::State& state, int w, int h) {
  static const ColorTable table = trainedTable();
  const FramePool& pool = kCold ? *framesFor(w, h).cold : *framesFor(w, h).hot;
  std::vector<std::uint8_t> labels(static_cast<std::size_t>(w) * h);
  std::size_t i = 0;
  for (auto _ : state) {
    const ImageView v = pool.frame(kCold ? i++ : 0);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x)
        labels[static_cast<std::size_t>(y) * w + x] = table.classify(pixelAt(v, x, y));
    }
    benchmark::DoNotOptimize(labels.data());
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * w * h * 2);
}

// The memory floor: read every byte of the frame once (a sum of 64-bit words).
template <bool kCold>
void BM_Read(benchmark::State& state, int w, int h) {
  const FramePool& pool = kCold ? *framesFor(w, h).cold : *framesFor(w, h).hot;
  std::size_t i = 0;
  for (auto _ : state) {
    const ImageView v = pool.frame(kCold ? i++ : 0);
    const std::size_t n = pool.frameBytes() / 8;
    std::uint64_t sum = 0;
    for (std::size_t k = 0; k < n; ++k) {
      std::uint64_t word;
      std::memcpy(&word, v.data + 8 * k, 8);
      sum += word;
    }
    benchmark::DoNotOptimize(sum);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * w * h * 2);
}

template <bool kCold>
void BM_Memcpy(benchmark::State& state, int w, int h) {
  const FramePool& pool = kCold ? *framesFor(w, h).cold : *framesFor(w, h).hot;
  std::vector<std::uint8_t> dst(pool.frameBytes());
  std::size_t i = 0;
  for (auto _ : state) {
    std::memcpy(dst.data(), pool.frame(kCold ? i++ : 0).data, dst.size());
    benchmark::DoNotOptimize(dst.data());
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * w * h * 2);
}

}  // namespace
}  // namespace vsonar::bench

int main(int argc, char** argv) {
  using namespace vsonar::bench;
  benchmark::RegisterBenchmark("train/10x640x480", BM_Train)->Unit(benchmark::kMillisecond);
  for (const auto& [w, h] : {std::pair{176, 144}, std::pair{640, 480}, std::pair{1920, 1080}}) {
    const std::string size = "/" + std::to_string(w) + "x" + std::to_string(h);
    auto reg = [&, w = w, h = h](const std::string& name, void (*fn)(benchmark::State&, int, int)) {
      benchmark::RegisterBenchmark((name + size).c_str(), fn, w, h)->Unit(benchmark::kMicrosecond);
    };
    reg("classify/cold", BM_Classify<true>);
    reg("classify_plain/cold", BM_ClassifyPlain<true>);
    reg("read/cold", BM_Read<true>);
    reg("memcpy/cold", BM_Memcpy<true>);
    reg("classify/hot", BM_Classify<false>);
    reg("classify_plain/hot", BM_ClassifyPlain<false>);
    reg("read/hot", BM_Read<false>);
    reg("memcpy/hot", BM_Memcpy<false>);
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
