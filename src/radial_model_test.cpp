#include "vsonar/radial_model.hpp"

#include "vsonar/odometry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "vsonar/angles.hpp"

namespace vsonar {
namespace {

constexpr int kAngles = 72, kTypes = 2;

Eigen::Isometry2d motion(double dx, double dy, double dtheta) {
  // The robot moves by (dx, dy, dtheta) in its old frame; points move against it.
  Eigen::Isometry2d old_T_new = Eigen::Isometry2d::Identity();
  old_T_new.translate(Eigen::Vector2d(dx, dy));
  old_T_new.rotate(dtheta);
  return old_T_new.inverse();
}

// A frame that sees rays [first, last] from `start` to `end`, with obstacles
// of type `type` at the given ranges (NaN: none).
VisionFrame frameSeeing(int first, int last, double start, double end,
                        const std::vector<std::pair<int, double>>& obstacles, int type = 0) {
  VisionFrame f;
  f.reset(kAngles, kTypes);
  for (int k = 0; k < kAngles; ++k) {
    f.ray(k).angle_rad = k * 5 * kDeg;
    for (int t = 0; t < kTypes; ++t) f.at(k, t).valid = false;
  }
  for (int k = first; k <= last; ++k) {
    const int s = (k + kAngles) % kAngles;
    f.ray(s).in_view = true;
    f.ray(s).visible_start_m = start;
    f.ray(s).visible_end_m = end;
  }
  for (const auto& [k, r] : obstacles) {
    const int s = (k + kAngles) % kAngles;
    Detection& d = f.at(s, type);
    d.valid = true;
    d.range_m = r;
    d.x_m = r * std::cos(s * 5 * kDeg);
    d.y_m = r * std::sin(s * 5 * kDeg);
    f.ray(s).visible_end_m = std::min(end, r);
  }
  return f;
}

TEST(RadialModel, FedOdometryMovesClearsOrLeavesTheModel) {
  RadialModel m({}, kAngles, kTypes);
  OdometryTracker odometry;
  EXPECT_EQ(feedOdometry(odometry, m, 0.0, 5.0, 1.0, 0.0), OdometryEvent::kFirst);
  ASSERT_TRUE(m.visionUpdate(frameSeeing(-3, 3, 0.3, 3.0, {{0, 1.5}}), 0.0).ok());
  // 0.2 m forward: the point straight ahead comes 0.2 m closer.
  EXPECT_EQ(feedOdometry(odometry, m, 0.1, 5.2, 1.0, 0.0), OdometryEvent::kMoved);
  EXPECT_NEAR(m.at(0, 0).range(), 1.3, 1e-5);
  // Back in time or NaN: nothing moves.
  EXPECT_EQ(feedOdometry(odometry, m, 0.05, 6.0, 1.0, 0.0), OdometryEvent::kBackInTime);
  EXPECT_EQ(feedOdometry(odometry, m, 0.2, NAN, 1.0, 0.0), OdometryEvent::kNotFinite);
  EXPECT_NEAR(m.at(0, 0).range(), 1.3, 1e-5);
  // A jump (beyond model.max_odometry_step_m): the model is cleared.
  EXPECT_EQ(feedOdometry(odometry, m, 0.3, 9.0, 1.0, 0.0), OdometryEvent::kJump);
  for (int k = 0; k < kAngles; ++k) EXPECT_FALSE(m.at(k, 0).valid);
}

TEST(RadialModel, VisionUpdateIsFigureThree) {
  RadialModel m({}, kAngles, kTypes);
  ASSERT_TRUE(m.visionUpdate(frameSeeing(-3, 3, 0.3, 3.0, {{0, 1.5}, {1, 2.0}}), 1.0).ok());
  EXPECT_TRUE(m.at(0, 0).valid);
  EXPECT_NEAR(m.at(0, 0).range(), 1.5, 1e-6);
  EXPECT_EQ(m.at(0, 0).last_seen_s, 1.0);
  // A nearer point replaces it; a farther one does not.
  ASSERT_TRUE(m.visionUpdate(frameSeeing(-3, 3, 0.3, 3.0, {{0, 1.0}, {1, 2.0}}), 2.0).ok());
  EXPECT_NEAR(m.at(0, 0).range(), 1.0, 1e-6);
  // Seen again without it: dropped (it lies in the visible part).
  ASSERT_TRUE(m.visionUpdate(frameSeeing(-3, 3, 0.3, 3.0, {{1, 2.0}}), 3.0).ok());
  EXPECT_FALSE(m.at(0, 0).valid);
  // Too close to be seen (closer than the visible start): kept.
  ASSERT_TRUE(m.visionUpdate(frameSeeing(-3, 3, 0.3, 3.0, {{2, 0.5}}), 4.0).ok());
  ASSERT_TRUE(m.visionUpdate(frameSeeing(-3, 3, 0.8, 3.0, {}), 5.0).ok());
  EXPECT_TRUE(m.at(2, 0).valid);
  // Beyond the visible end (hidden behind something): kept.
  ASSERT_TRUE(m.visionUpdate(frameSeeing(-3, 3, 0.3, 1.5, {{1, 1.5}}), 6.0).ok());
  EXPECT_TRUE(m.at(1, 0).valid);
  // Rays out of view change nothing.
  ASSERT_TRUE(m.visionUpdate(frameSeeing(20, 25, 0.3, 3.0, {}), 7.0).ok());
  EXPECT_TRUE(m.at(1, 0).valid);
  // Types are kept apart.
  EXPECT_FALSE(m.at(1, 1).valid);
}

TEST(RadialModel, EveryPointStaysInsideItsSliceAndTheNearestWins) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> r(0.2, 3.0), a(-kPi, kPi), small(-0.05, 0.05);
  RadialModel m({}, kAngles, kTypes);
  for (int step = 0; step < 200; ++step) {
    std::vector<std::pair<int, double>> obs;
    for (int k = 0; k < 4; ++k) obs.push_back({static_cast<int>(rng() % kAngles), r(rng)});
    ASSERT_TRUE(m.visionUpdate(frameSeeing(0, kAngles - 1, 0.1, 3.5, obs), step * 0.1).ok());
    m.motionUpdate(motion(small(rng), small(rng), small(rng)), step * 0.1 + 0.05);
    for (int k = 0; k < kAngles; ++k) {
      for (int t = 0; t < kTypes; ++t) {
        const ModelPoint p = m.at(k, t);
        if (!p.valid) continue;
        const double angle = std::atan2(p.y_m, p.x_m);
        const double diff = std::remainder(angle - k * 5 * kDeg, 2 * kPi);
        ASSERT_LE(std::abs(diff), 2.5 * kDeg + 1e-9) << "slice " << k;
      }
    }
  }
}

TEST(RadialModel, SliceOfPointAgreesWithAtan2) {
  for (int n : {72, 360, 8}) {
    const RadialModel m({}, n, 1);
    std::mt19937 rng(n);
    std::uniform_real_distribution<double> c(-3.0, 3.0);
    for (int i = 0; i < 20000; ++i) {
      const double x = c(rng), y = c(rng);
      const int want = m.sliceOf(std::atan2(y, x));
      const double frac = std::atan2(y, x) / (2 * kPi / n);
      if (std::abs(frac - std::floor(frac) - 0.5) < 1e-9) continue;  // exactly on a boundary
      ASSERT_EQ(m.sliceOfPoint(x, y), want) << x << "," << y << " n " << n;
    }
  }
}

TEST(RadialModel, MotionAndItsInverseBringPointsBack) {
  RadialModel m({}, kAngles, kTypes);
  // Isolated points (no neighbours, so no fill-in).
  ASSERT_TRUE(
      m.visionUpdate(
           frameSeeing(0, kAngles - 1, 0.1, 3.5, {{0, 1.0}, {9, 1.7}, {30, 2.2}, {50, 0.8}}), 0.0)
          .ok());
  const RadialModel before = m;
  const Eigen::Isometry2d mv = motion(0.07, -0.02, 0.01);
  m.motionUpdate(mv, 0.1);
  m.motionUpdate(mv.inverse(), 0.2);
  for (int k = 0; k < kAngles; ++k) {
    ASSERT_EQ(m.at(k, 0).valid, before.at(k, 0).valid) << k;
    if (!m.at(k, 0).valid) continue;
    EXPECT_NEAR(m.at(k, 0).x_m, before.at(k, 0).x_m, 1e-6);
    EXPECT_NEAR(m.at(k, 0).y_m, before.at(k, 0).y_m, 1e-6);
  }
}

TEST(RadialModel, TwoSmallMotionsAreTheirComposition) {
  RadialModel a({}, kAngles, kTypes), b({}, kAngles, kTypes);
  const VisionFrame f =
      frameSeeing(0, kAngles - 1, 0.1, 3.5, {{3, 1.2}, {20, 2.0}, {44, 1.5}, {60, 0.9}});
  ASSERT_TRUE(a.visionUpdate(f, 0.0).ok());
  ASSERT_TRUE(b.visionUpdate(f, 0.0).ok());
  const Eigen::Isometry2d m1 = motion(0.03, 0.01, 0.02), m2 = motion(0.02, -0.01, -0.01);
  a.motionUpdate(m1, 0.1);
  a.motionUpdate(m2, 0.2);
  b.motionUpdate(m2 * m1, 0.2);
  for (int k = 0; k < kAngles; ++k) {
    ASSERT_EQ(a.at(k, 0).valid, b.at(k, 0).valid) << k;
    if (!a.at(k, 0).valid) continue;
    EXPECT_NEAR(a.at(k, 0).x_m, b.at(k, 0).x_m, 1e-6);
    EXPECT_NEAR(a.at(k, 0).y_m, b.at(k, 0).y_m, 1e-6);
  }
}

// The paper's Figure 5: an object seen, then turned away from, is still
// reported where it is after the robot moves.
TEST(RadialModel, RemembersWhatItTurnedAwayFrom) {
  RadialModel m({}, kAngles, kTypes);
  // A box 1 m ahead, seen on rays -2..2 (-10..10 degrees).
  std::vector<std::pair<int, double>> box;
  for (int k = -2; k <= 2; ++k) box.push_back({k, 1.0 / std::cos(k * 5 * kDeg)});
  ASSERT_TRUE(m.visionUpdate(frameSeeing(-5, 5, 0.2, 3.0, box), 0.0).ok());
  // Turn 90 degrees left (the camera now looks left) and walk 0.3 m forward.
  m.motionUpdate(motion(0.0, 0.0, kPi / 2), 0.5);
  m.motionUpdate(motion(0.3, 0.0, 0.0), 1.0);
  ASSERT_TRUE(m.visionUpdate(frameSeeing(13, 23, 0.2, 3.0, {}), 1.0).ok());  // sees only the left
  // In the new frame the box centre is at (1, 0) of the old frame: rotated by
  // -90 degrees it is at (0, -1), then 0.3 m forward (along new x): (-0.3, -1).
  const int k = m.sliceOf(std::atan2(-1.0, -0.3));
  ASSERT_TRUE(m.at(k, 0).valid) << "slice " << k;
  EXPECT_NEAR(m.at(k, 0).range(), std::hypot(0.3, 1.0), 0.1);
  std::vector<double> ranges;
  m.nearestRanges(1u, ranges);
  EXPECT_TRUE(std::isfinite(ranges[static_cast<std::size_t>(k)]));
}

TEST(RadialModel, OldObservationsVanish) {
  ModelOptions o;
  o.too_old_s = 2.0;
  RadialModel m(o, kAngles, kTypes);
  ASSERT_TRUE(m.visionUpdate(frameSeeing(-2, 2, 0.2, 3.0, {{0, 1.0}}), 0.0).ok());
  m.motionUpdate(Eigen::Isometry2d::Identity(), 1.9);
  EXPECT_TRUE(m.at(0, 0).valid);
  m.motionUpdate(Eigen::Isometry2d::Identity(), 2.1);
  EXPECT_FALSE(m.at(0, 0).valid);
}

// vsonar's addition to Figure 4 (model.keep_near_m): what lies beside the body,
// where the camera cannot see it again, is forgotten as the robot moves, not as
// time passes.
ModelOptions keepNear() {
  ModelOptions o;
  o.too_old_s = 1.0;
  o.keep_near_m = 0.3;
  o.keep_near_moved_m = 0.5;
  return o;
}

TEST(KeepNear, APointBesideARobotTurningInPlaceOutlivesTooOldUntilItHasMovedEnough) {
  for (const bool on : {false, true}) {
    RadialModel m(on ? keepNear() : ModelOptions{}, kAngles, kTypes);
    ModelOptions paper;
    paper.too_old_s = 1.0;
    if (!on) m = RadialModel(paper, kAngles, kTypes);
    ASSERT_TRUE(m.visionUpdate(frameSeeing(-2, 2, 0.2, 3.0, {{0, 0.25}}), 0.0).ok());
    // Turning 0.1 rad every 0.25 s: the point 0.25 m away moves 0.025 m a step.
    auto find = [&m] {
      for (int k = 0; k < kAngles; ++k)
        if (m.at(k, 0).valid) return m.at(k, 0);
      return ModelPoint{};
    };
    int step = 0;
    for (; step < 19; ++step) m.motionUpdate(motion(0, 0, 0.1), 0.25 * (step + 1));
    const ModelPoint p = find();
    if (!on) {
      EXPECT_FALSE(p.valid) << "the paper: gone after too_old_s (1 s), 4.75 s ago";
      continue;
    }
    ASSERT_TRUE(p.valid) << "4.75 s old, beside the body, 0.475 m moved";
    EXPECT_NEAR(p.range(), 0.25, 1e-5);
    EXPECT_NEAR(p.moved_m, 19 * 2 * 0.25 * std::sin(0.05), 1e-3);
    EXPECT_TRUE(m.remembers(p, 4.75));
    EXPECT_NEAR(std::atan2(p.y_m, p.x_m), -1.9, 1e-5);
    for (; step < 23; ++step) m.motionUpdate(motion(0, 0, 0.1), 0.25 * (step + 1));
    EXPECT_FALSE(find().valid) << "moved past keep_near_moved_m (0.5 m): forgotten";
  }
}

TEST(KeepNear, SeeingThePointAgainStartsItsMotionAfresh) {
  RadialModel m(keepNear(), kAngles, kTypes);
  ASSERT_TRUE(m.visionUpdate(frameSeeing(-2, 2, 0.2, 3.0, {{0, 0.25}}), 0.0).ok());
  for (int step = 1; step <= 8; ++step) m.motionUpdate(motion(0, 0, 0.1), 0.25 * step);
  for (int step = 1; step <= 8; ++step) m.motionUpdate(motion(0, 0, -0.1), 2.0 + 0.25 * step);
  ASSERT_TRUE(m.at(0, 0).valid);
  EXPECT_NEAR(m.at(0, 0).moved_m, 16 * 0.025, 2e-3);
  ASSERT_TRUE(m.visionUpdate(frameSeeing(-2, 2, 0.2, 3.0, {{0, 0.25}}), 4.0).ok());
  EXPECT_EQ(m.at(0, 0).moved_m, 0.0);
  EXPECT_EQ(m.at(0, 0).last_seen_s, 4.0);
}

TEST(KeepNear, FarPointsAndPointsTheRobotLeavesBehindGoByAgeAsInThePaper) {
  RadialModel m(keepNear(), kAngles, kTypes);
  // One point beyond keep_near_m, one within it that the robot backs away from.
  ASSERT_TRUE(m.visionUpdate(frameSeeing(-2, 2, 0.2, 3.0, {{0, 0.25}, {2, 1.0}}), 0.0).ok());
  m.motionUpdate(Eigen::Isometry2d::Identity(), 0.9);
  EXPECT_TRUE(m.at(2, 0).valid);
  m.motionUpdate(Eigen::Isometry2d::Identity(), 1.1);
  EXPECT_FALSE(m.at(2, 0).valid) << "1 m away: too old is too old, even standing still";
  EXPECT_TRUE(m.at(0, 0).valid) << "beside the body, not moved: kept";
  EXPECT_TRUE(m.remembers(m.at(0, 0), 1.2));
  m.motionUpdate(motion(-0.1, 0, 0), 1.2);  // kept (it was near), then moved away
  ASSERT_TRUE(m.at(0, 0).valid);
  EXPECT_NEAR(m.at(0, 0).range(), 0.35, 1e-5);
  EXPECT_FALSE(m.remembers(m.at(0, 0), 1.3)) << "0.35 m away now: age alone";
  m.motionUpdate(Eigen::Isometry2d::Identity(), 1.3);
  EXPECT_FALSE(m.at(0, 0).valid);
}

TEST(KeepNear, AFilledInPointHasMovedAsMuchAsTheMoreMovedOfItsTwo) {
  for (const bool higher_moved_more : {false, true}) {
    RadialModel m(keepNear(), kAngles, kTypes);
    // A seen first and turned 2 degrees within its slice, then B seen in the
    // neighbouring slice (A in slice 0 and B in 1, or the other way round).
    const int a = higher_moved_more ? 1 : 0, b = 1 - a;
    const double turn = (higher_moved_more ? -2 : 2) * kDeg;  // A: -2 or +7 degrees
    ASSERT_TRUE(m.visionUpdate(frameSeeing(a, a, 0.1, 3.0, {{a, 0.25}}), 0.0).ok());
    m.motionUpdate(motion(0, 0, turn), 0.1);
    ASSERT_TRUE(m.visionUpdate(frameSeeing(b, b, 0.1, 3.0, {{b, 0.25}}), 0.1).ok());
    const double a_moved = 2 * 0.25 * std::sin(kDeg);
    ASSERT_TRUE(m.at(a, 0).valid);
    EXPECT_NEAR(m.at(a, 0).moved_m, a_moved, 1e-4);
    EXPECT_EQ(m.at(b, 0).moved_m, 0.0);
    // 0.2 m forward: the two points spread over several slices, those between
    // them filled.
    m.motionUpdate(motion(0.2, 0, 0), 0.2);
    auto sliceAfter = [&](double deg) {
      return m.sliceOf(std::atan2(0.25 * std::sin(deg * kDeg), 0.25 * std::cos(deg * kDeg) - 0.2));
    };
    const int to_a = sliceAfter(a * 5 - turn / kDeg), to_b = sliceAfter(b * 5);
    ASSERT_TRUE(m.at(to_a, 0).valid);
    ASSERT_TRUE(m.at(to_b, 0).valid);
    EXPECT_NEAR(m.at(to_a, 0).moved_m, a_moved + 0.2, 1e-4);
    EXPECT_NEAR(m.at(to_b, 0).moved_m, 0.2, 1e-4);
    auto signedSlice = [](int k) { return k > kAngles / 2 ? k - kAngles : k; };
    const int lo = std::min(signedSlice(to_a), signedSlice(to_b));
    const int hi = std::max(signedSlice(to_a), signedSlice(to_b));
    ASSERT_GE(hi - lo, 4) << "slices to fill between them";
    for (int k = lo + 1; k < hi; ++k) {
      const ModelPoint p = m.at((k + kAngles) % kAngles, 0);
      ASSERT_TRUE(p.valid) << "filled slice " << k;
      EXPECT_NEAR(p.moved_m, a_moved + 0.2, 1e-4) << "filled slice " << k;
      EXPECT_EQ(p.last_seen_s, 0.0) << "the older of the two";
    }
  }
}

TEST(KeepNear, WhereTwoPointsMeetInASliceTheNearerWinsWithItsOwnMotion) {
  RadialModel m(keepNear(), kAngles, kTypes);
  // F: 0.5 m in slice 0, turned to +2 degrees (moved 17 mm); then N seen at
  // 0.2 m in slice 1 (+5 degrees).
  ASSERT_TRUE(m.visionUpdate(frameSeeing(0, 0, 0.1, 3.0, {{0, 0.5}}), 0.0).ok());
  m.motionUpdate(motion(0, 0, -2 * kDeg), 0.1);
  ASSERT_TRUE(m.visionUpdate(frameSeeing(1, 1, 0.1, 3.0, {{1, 0.2}}), 0.2).ok());
  const double f_moved = 2 * 0.5 * std::sin(kDeg);
  ASSERT_NEAR(m.at(0, 0).moved_m, f_moved, 1e-4);
  // A 12 mm step to the left puts both in slice 0 (F at 0.6, N at 1.6 degrees).
  m.motionUpdate(motion(0, 0.012, 0), 0.3);
  const ModelPoint p = m.at(0, 0);
  ASSERT_TRUE(p.valid);
  EXPECT_FALSE(m.at(1, 0).valid);
  EXPECT_NEAR(p.range(), 0.2, 0.01) << "the nearer wins";
  EXPECT_NEAR(p.moved_m, 0.012, 1e-4) << "with its own motion, not F's " << f_moved + 0.012;
  EXPECT_NEAR(p.last_seen_s, 0.2, 1e-6);
}

// As the robot walks towards a straight wall, the wall covers more and more
// slices; connectivity fill-in keeps it whole (Figure 5's bold points).
TEST(RadialModel, AStraightWallStaysConnectedAsTheRobotApproaches) {
  RadialModel m({}, kAngles, kTypes);
  std::vector<std::pair<int, double>> wall;  // x = 2 m, rays -5..5
  for (int k = -5; k <= 5; ++k) wall.push_back({k, 2.0 / std::cos(k * 5 * kDeg)});
  ASSERT_TRUE(m.visionUpdate(frameSeeing(-6, 6, 0.2, 3.0, wall), 0.0).ok());
  for (int step = 1; step <= 14; ++step) {
    m.motionUpdate(motion(0.1, 0.0, 0.0), step * 0.1);
    int lo = 0, hi = 0;
    while (m.at((lo - 1 + kAngles) % kAngles, 0).valid && lo > -kAngles / 2) --lo;
    while (m.at((hi + 1) % kAngles, 0).valid && hi < kAngles / 2) ++hi;
    // The wall's ends (y = ±2 tan 25° = ±0.93 m) are now seen at wider angles.
    const double x = 2.0 - 0.1 * step, end_deg = std::atan2(0.93, x) / kDeg;
    EXPECT_GE(hi * 5, end_deg - 5.0) << "step " << step;
    EXPECT_LE(lo * 5, -(end_deg - 5.0)) << "step " << step;
    for (int k = lo; k <= hi; ++k) {
      const ModelPoint p = m.at((k + kAngles) % kAngles, 0);
      ASSERT_TRUE(p.valid);
      EXPECT_NEAR(p.x_m, x, 0.02) << "on the wall, slice " << k;
    }
  }
}

// Without connectivity (every gap too large to fill), the same approach leaves
// holes: the fill-in is what keeps the wall whole. At 0.6 m the wall spans the
// 23 slices -11..11; without fill-in the model holds only the 11 points seen
// (moved, still on the wall), with it the wall's whole width.
TEST(RadialModel, WithoutFillInTheWallFragments) {
  std::vector<std::pair<int, double>> wall;
  for (int k = -5; k <= 5; ++k) wall.push_back({k, 2.0 / std::cos(k * 5 * kDeg)});
  auto approach = [&](double max_gap_m) {
    ModelOptions o;
    o.max_gap_m = max_gap_m;
    RadialModel m(o, kAngles, kTypes);
    EXPECT_TRUE(m.visionUpdate(frameSeeing(-6, 6, 0.2, 3.0, wall), 0.0).ok());
    for (int step = 1; step <= 14; ++step) m.motionUpdate(motion(0.1, 0.0, 0.0), step * 0.1);
    int on_wall = 0;
    for (int k = -11; k <= 11; ++k) {
      const ModelPoint p = m.at((k + kAngles) % kAngles, 0);
      if (!p.valid) continue;
      ++on_wall;
      EXPECT_NEAR(p.x_m, 0.6, 0.02) << "slice " << k;
    }
    return on_wall;
  };
  const int without = approach(1e-6), with = approach(ModelOptions{}.max_gap_m);
  EXPECT_LE(without, 11) << "no fill-in: only the points seen";
  EXPECT_GE(without, 9) << "and they are kept";
  EXPECT_GE(with, 21) << "the fill-in covers the wall's width";
}

TEST(RadialModel, Rep117Scan) {
  RadialModel m({}, kAngles, kTypes);
  ASSERT_TRUE(m.visionUpdate(frameSeeing(-3, 3, 0.2, 3.0, {{0, 1.0}}), 0.0).ok());
  ASSERT_TRUE(m.visionUpdate(frameSeeing(10, 10, 0.2, 3.0, {{10, 2.0}}, 1), 0.0).ok());
  std::vector<double> s;
  m.scan(1u, 0.5, s);  // avoid type 0 only
  EXPECT_NEAR(s[0], 1.0, 1e-6);
  EXPECT_TRUE(std::isinf(s[1]) && s[1] > 0);  // seen free
  EXPECT_TRUE(std::isnan(s[40]));             // never seen
  EXPECT_TRUE(std::isinf(s[10]));             // a type-1 object only: free for type 0
  m.scan(3u, 0.5, s);
  EXPECT_NEAR(s[10], 2.0, 1e-6);
  m.scan(1u, 10.0, s);  // long after: no information any more
  EXPECT_TRUE(std::isnan(s[1]));
}

// "Seen clear" belongs to a direction of the world: when the robot turns, the
// marks turn with it (and only ever get older), so +inf never claims a
// direction the camera did not see.
TEST(RadialModel, SeenClearTurnsWithTheRobot) {
  RadialModel m({}, kAngles, kTypes);
  ASSERT_TRUE(m.visionUpdate(frameSeeing(-2, 2, 0.2, 3.0, {}), 0.0).ok());  // -10° .. 10° clear
  std::vector<double> s;
  m.scan(1u, 0.1, s);
  EXPECT_TRUE(std::isinf(s[0]) && s[0] > 0);
  // The robot turns 90° left in 30 steps of 3°: what was ahead is now at -90°.
  for (int i = 1; i <= 30; ++i) m.motionUpdate(motion(0, 0, 3 * kDeg), 0.1 * i / 30);
  m.scan(1u, 0.2, s);
  for (int k = -2; k <= 2; ++k) {
    EXPECT_TRUE(std::isnan(s[static_cast<std::size_t>((k + kAngles) % kAngles)]))
        << "slice " << k << ": never seen in this direction";
  }
  // Whatever still says clear lies where the clear directions went (-100°..-80°).
  for (int k = 0; k < kAngles; ++k) {
    if (!(std::isinf(s[static_cast<std::size_t>(k)]) && s[static_cast<std::size_t>(k)] > 0))
      continue;
    EXPECT_GE(k, kAngles - 20) << k;
    EXPECT_LE(k, kAngles - 16) << k;
  }
  // A small turn (under half a slice) keeps the marks where they are.
  RadialModel small({}, kAngles, kTypes);
  ASSERT_TRUE(small.visionUpdate(frameSeeing(-2, 2, 0.2, 3.0, {}), 0.0).ok());
  small.motionUpdate(motion(0, 0, 2 * kDeg), 0.05);
  small.scan(1u, 0.1, s);
  for (int k = -2; k <= 2; ++k)
    EXPECT_TRUE(std::isinf(s[static_cast<std::size_t>((k + kAngles) % kAngles)])) << k;
  // 6° left in all: the clear directions move a slice to the right; slice 2
  // now looks where the camera never looked, slice -1 where it did.
  small.motionUpdate(motion(0, 0, 4 * kDeg), 0.1);
  small.scan(1u, 0.15, s);
  EXPECT_TRUE(std::isnan(s[2])) << "the direction never seen";
  EXPECT_TRUE(std::isinf(s[0]) && std::isinf(s[kAngles - 1])) << "seen clear before the turn";
}

// Stamps are what the caller has, e.g. Unix time (1.7e9 s): stored times are
// relative to an epoch that moves along, so ageing stays exact to well below a
// frame period however long the robot runs.
TEST(RadialModel, UnixStampsKeepTheirResolution) {
  ModelOptions o;
  o.too_old_s = 0.5;
  RadialModel m(o, kAngles, kTypes);
  const double t0 = 1.7e9;
  for (int step = 0; step < 3000; ++step) {  // 3000 s: the epoch moves twice
    const double t = t0 + step;
    ASSERT_TRUE(m.visionUpdate(frameSeeing(0, 0, 0.2, 3.0, {{0, 1.0}}), t + 0.001).ok());
    EXPECT_NEAR(m.at(0, 0).last_seen_s, t + 0.001, 1e-4) << step;
    m.motionUpdate(Eigen::Isometry2d::Identity(), t + 0.499);
    ASSERT_TRUE(m.at(0, 0).valid) << step;  // 0.498 s old: kept
    m.motionUpdate(Eigen::Isometry2d::Identity(), t + 0.502);
    ASSERT_FALSE(m.at(0, 0).valid) << step;  // 0.501 s old: gone
  }
}

TEST(RadialModel, RejectsFramesOfAnotherShape) {
  RadialModel m({}, kAngles, kTypes);
  VisionFrame f;
  f.reset(36, kTypes);
  EXPECT_FALSE(m.visionUpdate(f, 0.0).ok());
  ModelOptions bad;
  bad.too_old_s = 0.0;
  EXPECT_FALSE(bad.validate().ok());
  for (const double near : {-0.1, std::nan(""), double{INFINITY}}) {
    ModelOptions o;
    o.keep_near_m = near;
    EXPECT_FALSE(o.validate().ok()) << near;
  }
  for (const double moved : {0.0, -1.0, std::nan(""), double{INFINITY}}) {
    ModelOptions o;
    o.keep_near_m = 0.3;
    o.keep_near_moved_m = moved;
    EXPECT_FALSE(o.validate().ok()) << moved;
  }
}

}  // namespace
}  // namespace vsonar
