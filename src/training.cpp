#include "vsonar/training.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

namespace vsonar {
namespace {

// What an inferred shade of a class counts for, at most, in example pixels:
// enough to outlast min_evidence after the spread, far fewer than a cluster of
// real examples of another class in the same boxes, which therefore wins them.
constexpr double kShadeWeight = 16.0;

}  // namespace

Status TrainingOptions::validate() const {
  if (!(decay_rate > 0.0 && decay_rate < 1.0)) {
    return Error{"colors.training.decay_rate must lie in (0, 1), got " +
                 std::to_string(decay_rate)};
  }
  if (!(min_evidence >= 0.0) || !std::isfinite(min_evidence)) {
    return Error{"colors.training.min_evidence must be a finite number >= 0, got " +
                 std::to_string(min_evidence)};
  }
  if (max_distance_bins < 0) {
    return Error{"colors.training.max_distance_bins must be >= 0, got " +
                 std::to_string(max_distance_bins)};
  }
  return okStatus();
}

Status ShadeRange::validate() const {
  if (!(shade_min > 0.0 && shade_min <= 1.0 && shade_max >= 1.0 && shade_max <= 16.0)) {
    return Error{"need 0 < shade_min <= 1 <= shade_max <= 16, got " + std::to_string(shade_min) +
                 " and " + std::to_string(shade_max)};
  }
  return okStatus();
}

ColorExamples::ColorExamples(int num_classes)
    : counts_(static_cast<std::size_t>(num_classes), std::vector<double>(ColorTable::kSize, 0.0)),
      totals_(static_cast<std::size_t>(num_classes), 0.0) {}

void ColorExamples::add(int class_id, Yuv p) {
  counts_.at(class_id)[ColorTable::index(p.y, p.u, p.v)] += 1.0;
  totals_[class_id] += 1.0;
}

Status ColorExamples::addLabelled(const ImageView& image, const std::uint8_t* labels,
                                  std::ptrdiff_t labels_stride) {
  if (Status s = validate(image); !s) return s;
  for (int r = 0; r < image.height; ++r) {
    const std::uint8_t* row = labels + labels_stride * r;
    for (int x = 0; x < image.width; ++x) {
      const std::uint8_t id = row[x];
      if (id == kNoLabel) continue;
      if (id >= numClasses()) {
        return Error{"label id " + std::to_string(id) + " at (" + std::to_string(x) + ", " +
                     std::to_string(r) + ") is not one of the " + std::to_string(numClasses()) +
                     " classes"};
      }
      add(id, pixelAt(image, x, r));
    }
  }
  return okStatus();
}

double ColorExamples::total() const { return std::accumulate(totals_.begin(), totals_.end(), 0.0); }

namespace {

// One axis of the separable spread: for every line of `n` cells spaced `step`
// apart, out[i] = sum_j in[j] r^|i-j|, by a forward sweep (f[i] = in[i] + r f[i-1])
// and a backward sweep (g[i] = in[i] + r g[i+1]); out = f + g - in.
void sweepAxis(std::vector<double>& a, int n, int step, int lines_outer, int outer_step,
               int lines_inner, double r, std::vector<double>& scratch) {
  for (int o = 0; o < lines_outer; ++o) {
    for (int in = 0; in < lines_inner; ++in) {
      double* line = a.data() + o * outer_step + in;
      double carry = 0.0;
      for (int i = 0; i < n; ++i) {  // forward
        carry = line[i * step] + r * carry;
        scratch[i] = carry;
      }
      carry = 0.0;
      for (int i = n - 1; i >= 0; --i) {  // backward, then combine
        const double x = line[i * step];
        carry = x + r * carry;
        line[i * step] = scratch[i] + carry - x;
      }
    }
  }
}

}  // namespace

void spreadEvidence(std::vector<double>& counts, double decay_rate) {
  constexpr int kY = ColorTable::kYBins;
  constexpr int kU = ColorTable::kUBins;
  constexpr int kV = ColorTable::kVBins;
  std::vector<double> scratch(kU);  // longest axis
  // Layout [y][u][v], v fastest.
  sweepAxis(counts, kV, 1, kY * kU, kV, 1, decay_rate, scratch);       // along v
  sweepAxis(counts, kU, kV, kY, kU * kV, kV, decay_rate, scratch);     // along u
  sweepAxis(counts, kY, kU * kV, 1, 0, kU * kV, decay_rate, scratch);  // along y
}

void distanceToExamples(const std::vector<double>& counts, std::vector<std::uint16_t>& dist) {
  constexpr int kY = ColorTable::kYBins, kU = ColorTable::kUBins, kV = ColorTable::kVBins;
  constexpr std::uint16_t kFar = 65535;
  dist.assign(ColorTable::kSize, kFar);
  for (int b = 0; b < ColorTable::kSize; ++b) {
    if (counts[b] != 0.0) dist[b] = 0;
  }
  // L1 distance is separable: along each axis, d[i] = min(d[i], d[i-1] + 1) forward
  // and backward, as the decay sweeps do with sums and products.
  auto sweep = [&](int n, int step, int outer, int outer_step, int inner) {
    for (int o = 0; o < outer; ++o) {
      for (int in = 0; in < inner; ++in) {
        std::uint16_t* line = dist.data() + o * outer_step + in;
        for (int i = 1; i < n; ++i) {
          line[i * step] = std::min<std::uint16_t>(
              line[i * step], line[(i - 1) * step] == kFar ? kFar : line[(i - 1) * step] + 1);
        }
        for (int i = n - 2; i >= 0; --i) {
          line[i * step] = std::min<std::uint16_t>(
              line[i * step], line[(i + 1) * step] == kFar ? kFar : line[(i + 1) * step] + 1);
        }
      }
    }
  };
  sweep(kV, 1, kY * kU, kV, 1);
  sweep(kU, kV, kY, kU * kV, kV);
  sweep(kY, kU * kV, 1, 0, kU * kV);
}

void addShades(std::vector<double>& counts, const ShadeRange& range, double weight) {
  // Log-spaced factors, fine enough that neighbouring ones land at most half a
  // Y bin (8 levels) apart over [0.25, 4]; the spread after fills the rest.
  constexpr int kSteps = 64;
  // In the dark every colour nears grey: inferred darker shades of a coloured
  // surface stop this far (|U−128| + |V−128|, 8-bit levels: 6 chroma bins) short
  // of the grey axis, where dark things of any colour lie; only real examples
  // go nearer.
  constexpr double kMinChroma = 24.0;
  std::array<double, kSteps> factors;
  for (int i = 0; i < kSteps; ++i) {
    factors[i] = range.shade_min * std::pow(range.shade_max / range.shade_min, i / (kSteps - 1.0));
  }
  const auto level = [](double x) {
    return static_cast<std::uint8_t>(std::clamp(x + 0.5, 0.0, 255.0));
  };
  std::vector<double> shaded(counts.size(), 0.0);
  for (int b = 0; b < ColorTable::kSize; ++b) {
    const double c = counts[b];
    if (c <= 0.0) continue;
    const Yuv centre = ColorTable::boxCentre(b);
    const double y = centre.y, u = centre.u - 128.0, v = centre.v - 128.0;
    const double chroma = std::abs(u) + std::abs(v);
    const double min_a = chroma > 0.0 ? std::min(1.0, kMinChroma / chroma) : 1.0;
    for (const double a : factors) {
      // Lights so bright that Y, U or V clips are not extrapolated: a clipped
      // colour has another chromaticity, which is no longer the surface.
      if (a < min_a || a * y > 255.0 || std::abs(a * u) > 127.0 || std::abs(a * v) > 127.0) {
        continue;
      }
      double& s =
          shaded[ColorTable::index(level(a * y), level(128.0 + a * u), level(128.0 + a * v))];
      s = std::max(s, std::min(c, weight));
    }
  }
  for (int b = 0; b < ColorTable::kSize; ++b) {
    if (counts[b] <= 0.0) counts[b] = shaded[b];
  }
}

Result<ColorTable> trainColorTable(const ColorExamples& examples,
                                   const std::vector<ClassTraining>& classes, int unknown_class,
                                   const TrainingOptions& options) {
  if (Status s = options.validate(); !s) return Error{s.error()};
  const int n = examples.numClasses();
  if (static_cast<int>(classes.size()) != n) {
    return Error{"training got " + std::to_string(classes.size()) + " class settings for " +
                 std::to_string(n) + " example classes"};
  }
  if (n == 0 || n > kNoLabel) {
    return Error{"training needs between 1 and " + std::to_string(kNoLabel) + " classes, got " +
                 std::to_string(n)};
  }
  if (unknown_class < 0 || unknown_class >= n) {
    return Error{"unknown class id " + std::to_string(unknown_class) + " is not a class"};
  }
  for (int c = 0; c < n; ++c) {
    const double t = classes[c].confidence;
    if (!(t > 0.0 && t <= 1.0)) {
      return Error{"class " + std::to_string(c) + ": confidence must lie in (0, 1], got " +
                   std::to_string(t)};
    }
    if (Status s = classes[c].shades.validate(); !s) {
      return Error{"class " + std::to_string(c) + ": " + s.error()};
    }
  }
  if (examples.total() <= 0.0) return Error{"training has no example pixels"};

  std::vector<std::vector<double>> weight(n);
  std::vector<std::vector<std::uint16_t>> dist(n);
  for (int c = 0; c < n; ++c) {
    weight[c] = examples.counts(c);
    if (!classes[c].shades.identity()) addShades(weight[c], classes[c].shades, kShadeWeight);
    if (options.max_distance_bins > 0) distanceToExamples(weight[c], dist[c]);
    if (examples.total(c) > 0.0) spreadEvidence(weight[c], options.decay_rate);
  }

  ColorTable table(static_cast<std::uint8_t>(unknown_class));
  for (int b = 0; b < ColorTable::kSize; ++b) {
    double total = 0.0;
    for (int c = 0; c < n; ++c) total += weight[c][b];
    if (total < options.min_evidence || total <= 0.0) continue;
    int best = -1;
    double best_share = 0.0;
    for (int c = 0; c < n; ++c) {
      const double share = weight[c][b] / total;
      if (share > classes[c].confidence && share > best_share) {
        best = c;
        best_share = share;
      }
    }
    if (best >= 0 && options.max_distance_bins > 0 && dist[best][b] > options.max_distance_bins) {
      best = -1;  // too far from any example of the class
    }
    if (best >= 0) table.data()[b] = static_cast<std::uint8_t>(best);
  }
  return table;
}

std::vector<double> greyAxisShares(const ColorTable& table, int num_classes) {
  std::vector<double> share(static_cast<std::size_t>(std::max(num_classes, 0)), 0.0);
  constexpr int kMid = ColorTable::kUBins / 2;  // U, V bins 31 and 32 hold 124..131
  int boxes = 0;
  for (int y = 0; y < ColorTable::kYBins; ++y) {
    for (int u = kMid - 1; u <= kMid; ++u) {
      for (int v = kMid - 1; v <= kMid; ++v) {
        const int c = table.box(y, u, v);
        if (c < num_classes) share[static_cast<std::size_t>(c)] += 1.0;
        ++boxes;
      }
    }
  }
  for (double& s : share) s /= boxes;
  return share;
}

}  // namespace vsonar
