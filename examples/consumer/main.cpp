// Uses the installed library: trains a two-class table from a few example
// colours, classifies a frame, and writes/reads the table as a .tm file.
//   vsonar_consumer [PATH_OF_INSTALLED_vsonar_COMMAND]
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "vsonar/color_table.hpp"
#include "vsonar/io/tm_file.hpp"
#include "vsonar/training.hpp"

int main(int argc, char** argv) {
  using namespace vsonar;
  ColorExamples examples(2);  // 0 = unknown, 1 = floor
  for (int i = 0; i < 100; ++i) examples.add(1, {120, 100, 90});
  for (int i = 0; i < 100; ++i) examples.add(0, {200, 160, 200});
  const Result<ColorTable> table = trainColorTable(examples, {{0.5}, {0.5}}, 0, {});
  if (!table) {
    std::fprintf(stderr, "training failed: %s\n", table.error().c_str());
    return 1;
  }
  // A 4x1 YUYV frame: floor, floor, obstacle, obstacle.
  const std::vector<std::uint8_t> yuyv{120, 100, 120, 90, 200, 160, 200, 200};
  ImageView frame{yuyv.data(), 4, 1, 8, PixelFormat::kYuyv};
  std::uint8_t labels[4] = {};
  if (!classifyImage(*table, frame, labels, 4)) return 1;
  std::printf("labels: %d %d %d %d\n", labels[0], labels[1], labels[2], labels[3]);
  if (labels[0] != 1 || labels[1] != 1 || labels[2] != 0 || labels[3] != 0) return 1;

  io::TmFile file;
  file.table = *table;
  const std::string bytes = io::serializeTm(file);
  const Result<io::TmFile> back = io::parseTm(bytes, "memory");
  if (!back || back->table != *table) return 1;

  if (argc > 1) {  // the installed command runs too
    const std::string cmd = std::string(argv[1]) + " print-config >/dev/null";
    if (std::system(cmd.c_str()) != 0) return 1;
  }
  std::printf("vsonar consumer: ok\n");
  return 0;
}
