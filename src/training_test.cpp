#include "vsonar/training.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>

namespace vsonar {
namespace {

// A class's training with its confidence alone (no shades).
ClassTraining conf(double confidence) {
  ClassTraining t;
  t.confidence = confidence;
  return t;
}

struct Box {
  int y, u, v;
};

Box boxOf(int index) {
  return {index / (ColorTable::kUBins * ColorTable::kVBins),
          (index / ColorTable::kVBins) % ColorTable::kUBins, index % ColorTable::kVBins};
}

// The definition: W(b) = sum over examples e of count(e) * r^manhattan(b, e).
std::vector<double> bruteForceSpread(const std::vector<double>& counts, double r) {
  std::vector<double> out(ColorTable::kSize, 0.0);
  std::vector<int> sources;
  for (int i = 0; i < ColorTable::kSize; ++i) {
    if (counts[i] != 0.0) sources.push_back(i);
  }
  for (int b = 0; b < ColorTable::kSize; ++b) {
    const Box q = boxOf(b);
    double sum = 0.0;
    for (int e : sources) {
      const Box p = boxOf(e);
      sum +=
          counts[e] * std::pow(r, std::abs(p.y - q.y) + std::abs(p.u - q.u) + std::abs(p.v - q.v));
    }
    out[b] = sum;
  }
  return out;
}

Yuv randomColour(std::mt19937& rng) {
  return {static_cast<std::uint8_t>(rng()), static_cast<std::uint8_t>(rng()),
          static_cast<std::uint8_t>(rng())};
}

// Clustered random examples of `n` classes, like labelled images give.
ColorExamples randomExamples(int n, unsigned seed, int per_class) {
  std::mt19937 rng(seed);
  ColorExamples ex(n);
  for (int c = 0; c < n; ++c) {
    const Yuv centre = randomColour(rng);
    std::normal_distribution<double> noise(0.0, 12.0);
    for (int i = 0; i < per_class; ++i) {
      auto jitter = [&](std::uint8_t x) {
        return static_cast<std::uint8_t>(std::clamp(x + noise(rng), 0.0, 255.0));
      };
      ex.add(c, {jitter(centre.y), jitter(centre.u), jitter(centre.v)});
    }
  }
  return ex;
}

TEST(SpreadEvidence, SweepsEqualTheBruteForceSum) {
  for (double r : {0.5, 0.3, 0.8}) {
    std::mt19937 rng(1234);
    std::vector<double> counts(ColorTable::kSize, 0.0);
    for (int i = 0; i < 40; ++i) counts[rng() % ColorTable::kSize] += 1 + rng() % 5;
    const std::vector<double> expected = bruteForceSpread(counts, r);
    std::vector<double> swept = counts;
    spreadEvidence(swept, r);
    for (int b = 0; b < ColorTable::kSize; ++b) {
      ASSERT_NEAR(swept[b], expected[b], 1e-9 * std::max(1.0, expected[b]))
          << "box " << b << " rate " << r;
    }
  }
}

TEST(DistanceToExamples, EqualsTheBruteForceManhattanDistance) {
  std::mt19937 rng(5);
  std::vector<double> counts(ColorTable::kSize, 0.0);
  std::vector<int> sources;
  for (int i = 0; i < 12; ++i) {
    const int b = static_cast<int>(rng() % ColorTable::kSize);
    counts[b] = 1.0;
    sources.push_back(b);
  }
  std::vector<std::uint16_t> dist;
  distanceToExamples(counts, dist);
  for (int b = 0; b < ColorTable::kSize; b += 7) {
    const Box q = boxOf(b);
    int best = 1 << 20;
    for (int e : sources) {
      const Box p = boxOf(e);
      best = std::min(best, std::abs(p.y - q.y) + std::abs(p.u - q.u) + std::abs(p.v - q.v));
    }
    ASSERT_EQ(dist[b], best) << b;
  }
  distanceToExamples(std::vector<double>(ColorTable::kSize, 0.0), dist);
  EXPECT_EQ(dist[123], 65535);
}

// A class trained alone (the floor from --floor-region) claims only colours
// near its examples, however many examples it has.
TEST(TrainColorTable, MaxDistanceKeepsALoneClassNearItsExamples) {
  ColorExamples ex(2);
  for (int i = 0; i < 200000; ++i) ex.add(1, {100, 110, 120});
  const ColorTable t = trainColorTable(ex, {conf(0.5), conf(0.5)}, 0, {}).value();
  EXPECT_EQ(t.classify(100, 110, 120), 1);
  EXPECT_EQ(t.classify(100, 110 + 4 * 4, 120), 1);  // 4 bins away
  EXPECT_EQ(t.classify(100, 110 + 4 * 5, 120), 0);  // 5 bins: unknown
  EXPECT_EQ(t.classify(230, 128, 128), 0);          // white is not floor
  TrainingOptions unlimited;
  unlimited.max_distance_bins = 0;
  const ColorTable u = trainColorTable(ex, {conf(0.5), conf(0.5)}, 0, unlimited).value();
  EXPECT_EQ(u.classify(230, 128, 128), 1);  // what the limit prevents: 200000 * 0.5^14 > 1
}

TEST(SpreadEvidence, OneExampleDecaysGeometricallyWithManhattanDistance) {
  std::vector<double> counts(ColorTable::kSize, 0.0);
  counts[ColorTable::boxIndex(8, 32, 32)] = 1.0;
  spreadEvidence(counts, 0.5);
  EXPECT_DOUBLE_EQ(counts[ColorTable::boxIndex(8, 32, 32)], 1.0);
  EXPECT_DOUBLE_EQ(counts[ColorTable::boxIndex(8, 33, 32)], 0.5);
  EXPECT_DOUBLE_EQ(counts[ColorTable::boxIndex(9, 31, 33)], 0.125);
  EXPECT_DOUBLE_EQ(counts[ColorTable::boxIndex(0, 32, 32)], std::pow(0.5, 8));
}

// The table the sweeps give equals the table the definition gives.
TEST(TrainColorTable, EqualsTheTableOfTheBruteForceWeights) {
  const int n = 3;
  const ColorExamples ex = randomExamples(n, 99, 30);
  const std::vector<ClassTraining> params{conf(0.5), conf(0.6), conf(0.4)};
  TrainingOptions options;
  options.min_evidence = 0.01;
  options.max_distance_bins = 0;  // the definition alone
  const Result<ColorTable> table = trainColorTable(ex, params, 0, options);
  ASSERT_TRUE(table.ok()) << table.error();

  std::vector<std::vector<double>> w;
  for (int c = 0; c < n; ++c) w.push_back(bruteForceSpread(ex.counts(c), options.decay_rate));
  int checked = 0;
  for (int b = 0; b < ColorTable::kSize; ++b) {
    double total = 0;
    for (int c = 0; c < n; ++c) total += w[c][b];
    int want = 0;
    double best = 0;
    bool near_tie = false;
    if (total >= options.min_evidence) {
      for (int c = 0; c < n; ++c) {
        const double share = w[c][b] / total;
        near_tie = near_tie || std::abs(share - params[c].confidence) < 1e-9 ||
                   (share > params[c].confidence && std::abs(share - best) < 1e-9);
        if (share > params[c].confidence && share > best) {
          want = c;
          best = share;
        }
      }
    }
    if (near_tie || std::abs(total - options.min_evidence) < 1e-9) continue;  // float ties
    ASSERT_EQ(table->data()[b], want) << "box " << b;
    ++checked;
  }
  EXPECT_GT(checked, ColorTable::kSize - 100);
}

TEST(TrainColorTable, IsDeterministic) {
  const ColorExamples ex = randomExamples(5, 7, 500);
  const std::vector<ClassTraining> params(5, conf(0.5));
  const Result<ColorTable> a = trainColorTable(ex, params, 0, {});
  const Result<ColorTable> b = trainColorTable(ex, params, 0, {});
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_TRUE(*a == *b);
  EXPECT_GT(a->boxCounts().size(), 2u);  // more than one class was learned
}

TEST(TrainColorTable, ExamplesWinTheirOwnBoxesAndFarColoursStayUnknown) {
  ColorExamples ex(3);  // 0 = unknown, 1 = green, 2 = orange
  for (int i = 0; i < 200; ++i) ex.add(1, {100, 90, 80});
  for (int i = 0; i < 50; ++i) ex.add(2, {150, 60, 200});
  const std::vector<ClassTraining> params(3, conf(0.5));
  TrainingOptions options;  // min_evidence 1
  const ColorTable t = trainColorTable(ex, params, 0, options).value();
  EXPECT_EQ(t.classify(100, 90, 80), 1);
  EXPECT_EQ(t.classify(150, 60, 200), 2);
  EXPECT_EQ(t.classify(100, 94, 80), 1);  // a neighbouring box
  // 200 * 0.5^d < 1 for d >= 8: far boxes have too little evidence.
  EXPECT_EQ(t.classify(100, 90 + 4 * 9, 80), 0);
  EXPECT_EQ(t.classify(250, 250, 10), 0);
  // Without a minimum and a distance limit, every box with any weight goes to a confident class.
  options.min_evidence = 0;
  options.max_distance_bins = 0;
  const ColorTable all = trainColorTable(ex, params, 0, options).value();
  EXPECT_EQ(all.classify(100, 90 + 4 * 9, 80), 1);
}

TEST(TrainColorTable, ConfidenceThresholdDecidesMixedBoxes) {
  ColorExamples ex(3);
  for (int i = 0; i < 60; ++i) ex.add(1, {100, 100, 100});
  for (int i = 0; i < 40; ++i) ex.add(2, {100, 100, 100});
  const ColorTable half = trainColorTable(ex, {conf(0.5), conf(0.5), conf(0.5)}, 0, {}).value();
  EXPECT_EQ(half.classify(100, 100, 100), 1);  // 60 % > 50 %
  const ColorTable strict = trainColorTable(ex, {conf(0.5), conf(0.7), conf(0.5)}, 0, {}).value();
  EXPECT_EQ(strict.classify(100, 100, 100), 0);  // 60 % < 70 %: unknown
  const ColorTable loose = trainColorTable(ex, {conf(0.5), conf(0.3), conf(0.3)}, 0, {}).value();
  EXPECT_EQ(loose.classify(100, 100, 100), 1);  // both pass, the larger share wins
}

TEST(TrainColorTable, RejectsNoExamplesAndBadOptions) {
  const ColorExamples empty(2);
  const Result<ColorTable> none = trainColorTable(empty, {conf(0.5), conf(0.5)}, 0, {});
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.error().find("no example pixels"), std::string::npos);

  ColorExamples ex(2);
  ex.add(1, {1, 2, 3});
  TrainingOptions bad;
  bad.decay_rate = 1.0;
  EXPECT_FALSE(trainColorTable(ex, {conf(0.5), conf(0.5)}, 0, bad).ok());
  EXPECT_FALSE(trainColorTable(ex, {conf(0.5)}, 0, {}).ok());         // class count
  EXPECT_FALSE(trainColorTable(ex, {conf(0.5), conf(1.5)}, 0, {}).ok());  // confidence
  EXPECT_FALSE(trainColorTable(ex, {conf(0.5), conf(0.5)}, 2, {}).ok());  // unknown id
}

// Turf: Y 104, U 108, V 100 (chroma offsets -20, -28); the same surface lit
// a times as brightly is (104 a, 128 - 20 a, 128 - 28 a).
Yuv turfLit(double a) {
  return {static_cast<std::uint8_t>(104 * a + 0.5), static_cast<std::uint8_t>(128 - 20 * a + 0.5),
          static_cast<std::uint8_t>(128 - 28 * a + 0.5)};
}

TEST(TrainColorTable, ShadesMakeTheFloorHoldInShadowAndBrighterLight) {
  ColorExamples ex(3);  // 0 = unknown, 1 = turf, 2 = white
  for (int i = 0; i < 500; ++i) ex.add(1, turfLit(1.0));
  for (int i = 0; i < 100; ++i) ex.add(2, {230, 128, 128});
  std::vector<ClassTraining> params(3, conf(0.5));
  const ColorTable plain = trainColorTable(ex, params, 0, {}).value();
  params[1].shades = {0.4, 1.6};
  const ColorTable shaded = trainColorTable(ex, params, 0, {}).value();
  for (double a : {0.45, 0.6, 1.4, 1.55}) {
    EXPECT_EQ(plain.classify(turfLit(a)), 0) << a;   // never seen: unknown
    EXPECT_EQ(shaded.classify(turfLit(a)), 1) << a;  // the same turf
  }
  EXPECT_EQ(shaded.classify(turfLit(1.0)), 1);
  // Beyond the range, and other chromaticities, stay unknown.
  EXPECT_EQ(shaded.classify(turfLit(0.2)), 0);
  EXPECT_EQ(shaded.classify(turfLit(2.2)), 0);
  EXPECT_EQ(shaded.classify(104, 148, 128), 0);
  EXPECT_EQ(shaded.classify(230, 128, 128), 2);
}

TEST(TrainColorTable, ShadesStopShortOfGreyAndLoseToRealExamples) {
  ColorExamples ex(3);  // 0 = unknown, 1 = turf, 2 = dark (a robot's body)
  for (int i = 0; i < 500; ++i) ex.add(1, turfLit(1.0));
  for (int i = 0; i < 40; ++i) ex.add(2, turfLit(0.6));  // examples where turf's shade falls
  std::vector<ClassTraining> params(3, conf(0.5));
  params[1].shades = {0.1, 1.0};
  const ColorTable t = trainColorTable(ex, params, 0, {}).value();
  EXPECT_EQ(t.classify(turfLit(0.6)), 2);  // real examples win their boxes
  EXPECT_EQ(t.classify(turfLit(0.8)), 1);
  // Dark and nearly grey: |U-128| + |V-128| < 24 is left to real examples.
  EXPECT_EQ(t.classify(turfLit(0.25)), 0);
  EXPECT_EQ(t.classify(20, 127, 126), 0);
}

TEST(TrainColorTable, ShadesStopWhereAChannelWouldClip) {
  // U - 128 = -58: beyond 2.2x brighter U would clip at 0, another chromaticity.
  ColorExamples ex(2);
  for (int i = 0; i < 100; ++i) ex.add(1, {56, 70, 128});
  std::vector<ClassTraining> params(2, conf(0.5));
  params[1].shades = {1.0, 4.0};
  const ColorTable t = trainColorTable(ex, params, 0, {}).value();
  EXPECT_EQ(t.classify(112, 12, 128), 1);  // 2x: still the surface
  EXPECT_EQ(t.classify(216, 1, 128), 0);   // ~4x, U clipped: not extrapolated
}

TEST(TrainColorTable, RejectsBadShades) {
  ColorExamples ex(2);
  ex.add(1, {100, 100, 100});
  for (const ShadeRange bad :
       {ShadeRange{1.2, 1.5}, ShadeRange{0.0, 1.0}, ShadeRange{0.5, 0.9}, ShadeRange{0.5, 20.0}}) {
    const Result<ColorTable> r = trainColorTable(ex, {conf(0.5), {0.5, bad}}, 0, {});
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().find("shade"), std::string::npos) << r.error();
  }
}

TEST(ColorExamples, AddLabelledCountsLabelledPixelsOnly) {
  const std::vector<std::uint8_t> yuv{10, 20, 30, 40, 50, 60, 70, 80, 90};
  ImageView v;
  v.data = yuv.data();
  v.width = 3;
  v.height = 1;
  v.stride_bytes = 9;
  v.format = PixelFormat::kYuv444;
  ColorExamples ex(2);
  const std::vector<std::uint8_t> labels{1, kNoLabel, 0};
  ASSERT_TRUE(ex.addLabelled(v, labels.data(), 3).ok());
  EXPECT_EQ(ex.total(), 2.0);
  EXPECT_EQ(ex.counts(1)[ColorTable::index(10, 20, 30)], 1.0);
  EXPECT_EQ(ex.counts(0)[ColorTable::index(70, 80, 90)], 1.0);
  const std::vector<std::uint8_t> bad{1, 7, 0};
  const Status s = ex.addLabelled(v, bad.data(), 3);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().find("label id 7"), std::string::npos);
}

}  // namespace
}  // namespace vsonar
