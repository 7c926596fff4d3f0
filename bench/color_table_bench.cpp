// Colour table benchmarks (issue 2): training time for ten labelled 640x480
// frames, and full-image classification against the memory floor (a plain
// read of the same frame; memcpy is in pipeline_bench.cpp), cold and hot.
//
// Names: <case>/<cold|hot>/<W>x<H> with case classify, classify_plain, read;
// and train/10x640x480.
#include <benchmark/benchmark.h>

#include <cstring>

#include "bench_frames.hpp"
#include "vsonar/training.hpp"

namespace vsonar::bench {
namespace {

void BM_Train(benchmark::State& state) {
  const Config c = benchConfig(640, 480);
  std::vector<LabelledFrame> frames;
  for (unsigned i = 0; i < 10; ++i) frames.push_back(renderFrame(640, 480, 10 + i));
  for (auto _ : state) {
    ColorExamples ex(static_cast<int>(c.colors.classes.size()));
    for (const LabelledFrame& f : frames) (void)ex.addLabelled(f.view(), f.labels.data(), f.width);
    Result<ColorTable> t = trainColorTable(ex, c.colors);
    benchmark::DoNotOptimize(t);
  }
  state.SetLabel("10 frames, 8 classes");
}

template <bool kCold>
void BM_Classify(benchmark::State& state, int w, int h) {
  const ColorTable& table = benchTable();
  const FramePool& pool = kCold ? coldPool(w, h) : hotPool(w, h);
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
  const ColorTable& table = benchTable();
  const FramePool& pool = kCold ? coldPool(w, h) : hotPool(w, h);
  std::vector<std::uint8_t> labels(static_cast<std::size_t>(w) * h);
  std::size_t i = 0;
  for (auto _ : state) {
    const ImageView v = pool.frame(kCold ? i++ : 0);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        labels[static_cast<std::size_t>(y) * w + x] = table.classify(pixelAt(v, x, y));
      }
    }
    benchmark::DoNotOptimize(labels.data());
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * w * h * 2);
}

// The memory floor: read every byte of the frame once (a sum of 64-bit words).
template <bool kCold>
void BM_Read(benchmark::State& state, int w, int h) {
  const FramePool& pool = kCold ? coldPool(w, h) : hotPool(w, h);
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

}  // namespace

void registerColorTableBenchmarks() {
  benchmark::RegisterBenchmark("train/10x640x480", BM_Train)->Unit(benchmark::kMillisecond);
  for (const auto& [w, h] : {std::pair{176, 144}, std::pair{640, 480}, std::pair{1920, 1080}}) {
    const std::string size = "/" + std::to_string(w) + "x" + std::to_string(h);
    auto reg = [&, w = w, h = h](const std::string& name, void (*fn)(benchmark::State&, int, int)) {
      benchmark::RegisterBenchmark((name + size).c_str(), fn, w, h)->Unit(benchmark::kMicrosecond);
    };
    reg("classify/cold", BM_Classify<true>);
    reg("classify_plain/cold", BM_ClassifyPlain<true>);
    reg("read/cold", BM_Read<true>);
    reg("classify/hot", BM_Classify<false>);
    reg("classify_plain/hot", BM_ClassifyPlain<false>);
    reg("read/hot", BM_Read<false>);
  }
}

}  // namespace vsonar::bench
