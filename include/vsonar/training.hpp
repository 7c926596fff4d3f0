// Colour table training, the paper's section II: every hand-labelled example
// pixel spreads over the whole YUV table with geometric decay in Manhattan
// distance; each box takes the class whose share of the box's total weight
// exceeds that class's confidence threshold, else the unknown class.
//
//   W_c(b) = sum over examples e of class c of  r^(|by-ey| + |bu-eu| + |bv-ev|)
//
// (distances in table bins: 16 Y, 64 U, 64 V). Because r^(a+b+c) = r^a r^b r^c the
// spread is separable: a fill stage puts each class's example counts into its
// boxes, then a forward and a backward sweep along each of the three axes compute
// the exact sum (6 sweeps, independent of the number of examples).
// docs/algorithm.md states the choices the paper leaves open.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "vsonar/color_table.hpp"
#include "vsonar/image.hpp"
#include "vsonar/result.hpp"

namespace vsonar {

struct TrainingOptions {
  // Weight kept per bin of Manhattan distance, 0 < r < 1 (the paper: 0.5).
  double decay_rate = 0.5;
  // Boxes whose total weight (in example pixels) stays below this are unknown,
  // so colours far from every example do not inherit the nearest class.
  double min_evidence = 1.0;
  // A box goes to a class only within this Manhattan distance (in bins) of a box
  // holding an example of that class; 0 = no limit. The decay never reaches
  // zero, so without it a class trained alone (the floor, from --floor-region)
  // would claim every colour up to log2(examples) bins away.
  int max_distance_bins = 4;

  Status validate() const;
};

// Label value meaning "no example here" in label images.
inline constexpr std::uint8_t kNoLabel = 255;

// Example pixels per class, counted per table box (the fill stage's input).
class ColorExamples {
 public:
  explicit ColorExamples(int num_classes);

  int numClasses() const { return static_cast<int>(counts_.size()); }

  // One example of `class_id` with colour `p`.
  void add(int class_id, Yuv p);
  // Every pixel of `image` whose label (row r at labels + r * labels_stride) is
  // a class id below numClasses(); kNoLabel pixels are skipped. Returns the
  // image's validation error, or an error naming a label id out of range.
  Status addLabelled(const ImageView& image, const std::uint8_t* labels,
                     std::ptrdiff_t labels_stride);

  // Example count of `class_id` in each of the ColorTable::kSize boxes.
  const std::vector<double>& counts(int class_id) const { return counts_.at(class_id); }
  // Number of example pixels of `class_id`, and of all classes.
  double total(int class_id) const { return totals_.at(class_id); }
  double total() const;

 private:
  std::vector<std::vector<double>> counts_;
  std::vector<double> totals_;
};

// Spreads per-box counts in place: counts[b] becomes sum over boxes e of
// counts[e] * decay_rate^manhattan(b, e). `counts` has ColorTable::kSize entries.
void spreadEvidence(std::vector<double>& counts, double decay_rate);

// Manhattan distance (in bins) from every box to the nearest box with a
// non-zero count, by a forward and a backward min-plus sweep per axis; boxes
// farther than 65,535 (none, without examples) hold 65,535.
void distanceToExamples(const std::vector<double>& counts, std::vector<std::uint16_t>& dist);

// The lighting a class is to hold under: its examples also count as the same
// surface lit shade_min..shade_max times as brightly (each RGB channel scaled
// alike, so Y and the chroma offsets U−128, V−128 scale together: the same
// chromaticity). 1, 1: the examples only. Darker shades of a coloured surface
// stop short of the grey axis (see addShades), brighter ones where Y clips.
struct ShadeRange {
  double shade_min = 1.0;
  double shade_max = 1.0;

  bool identity() const { return shade_min == 1.0 && shade_max == 1.0; }
  Status validate() const;
};

// Per-class parameters of training.
struct ClassTraining {
  // A box goes to this class when the class holds more than this share of the
  // box's total weight, 0 < confidence <= 1.
  double confidence = 0.5;
  // Every example also counts (as up to 16 examples, see addShades) as the
  // same surface under these lights.
  ShadeRange shades;
};

// Adds to `counts` (ColorTable::kSize boxes, one class's examples) the same
// examples under the lights of `range`: each box reached that holds no example
// takes the largest count that reaches it, capped at `weight` (so that a box of
// many examples does not outweigh real examples of another class there).
// Darker shades stop where |U−128| + |V−128| would fall below 24 levels, or
// at the example's own chroma if that is less: in the dark every colour nears
// grey, and dark things of any colour lie there.
void addShades(std::vector<double>& counts, const ShadeRange& range, double weight);

// Trains a table. `classes[i]` belongs to class id i; `unknown_class` is the id
// boxes take when no class is confident or the evidence is too small. When more
// than one class passes its threshold (thresholds below 0.5), the largest share
// wins, ties to the lower id. A class wins only within max_distance_bins of its
// own examples. Fails without examples, with a class count that
// differs from the examples', or with invalid options.
Result<ColorTable> trainColorTable(const ColorExamples& examples,
                                   const std::vector<ClassTraining>& classes, int unknown_class,
                                   const TrainingOptions& options);

// The share of the grey axis (the boxes whose U and V lie within 4 of 128, at
// every Y: what white, grey and black things look like) each class id below
// `num_classes` holds. A floor class that holds most of it will also claim
// walls, grey obstacles and dark bodies.
std::vector<double> greyAxisShares(const ColorTable& table, int num_classes);

}  // namespace vsonar
