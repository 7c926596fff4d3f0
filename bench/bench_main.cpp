// One benchmark binary, one run: every side-by-side comparison of docs/benchmarks.md.
#include <benchmark/benchmark.h>

namespace vsonar::bench {
void registerColorTableBenchmarks();
void registerPipelineBenchmarks();
void registerModelBenchmarks();
}  // namespace vsonar::bench

int main(int argc, char** argv) {
  vsonar::bench::registerColorTableBenchmarks();
  vsonar::bench::registerPipelineBenchmarks();
  vsonar::bench::registerModelBenchmarks();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
