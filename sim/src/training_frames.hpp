// Training a colour table from the simulator's own labelled frames, shared by
// trainOnWorld and trainOnHardScenes (never installed).
#pragma once

#include <cstdint>
#include <vector>

#include "vsonar/color_table.hpp"
#include "vsonar/config.hpp"
#include "vsonar/training.hpp"

namespace vsonar::sim::internal {

// A rendered RGB frame and its per-pixel class ids, as the camera delivers it
// (YUYV), added to `examples`.
Status addRenderedExamples(ColorExamples& examples, const std::vector<std::uint8_t>& rgb,
                           const std::vector<std::uint8_t>& labels, int width, int height);

// The config's table from `examples`: its classes' confidences, its unknown
// class, its training options.
Result<ColorTable> trainForConfig(const ColorExamples& examples, const Config& config);

}  // namespace vsonar::sim::internal
