#include "vsonar/config.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace vsonar {
namespace {

Config twoClasses() {
  Config c;
  c.colors.classes.resize(2);
  c.colors.classes[0].name = "unknown";
  c.colors.classes[0].display_rgb = {128, 128, 128};
  c.colors.classes[1].name = "green";
  c.colors.classes[1].display_rgb = {0, 160, 0};
  c.objects.floor_classes = {"green"};
  return c;
}

void expectError(const Config& c, const std::string& part) {
  const Status s = validate(c);
  ASSERT_FALSE(s.ok()) << "expected an error containing: " << part;
  EXPECT_NE(s.error().find(part), std::string::npos) << s.error();
}

TEST(ConfigValidate, AcceptsAConsistentConfig) {
  EXPECT_TRUE(validate(twoClasses()).ok());
  const Config defaults;  // (a named one: GCC 12 warns of a temporary's vector)
  EXPECT_TRUE(validate(defaults).ok());  // defaults alone are consistent
}

TEST(ConfigValidate, NamesTheKeyOfAnUndefinedClass) {
  Config c = twoClasses();
  ObjectRule ball;
  ball.name = "ball";
  ball.ok = {"orange"};
  ball.best = "orange";
  c.objects.types.push_back(ball);
  expectError(c, "objects.types[0].ok[0]: class 'orange' is not defined");
  c = twoClasses();
  c.objects.floor_classes.push_back("grey");
  expectError(c, "objects.floor_classes[1]: class 'grey' is not defined");
  c = twoClasses();
  c.colors.unknown_class = "nothing";
  expectError(c, "colors.unknown_class");
  c = twoClasses();
  ObjectRule wall;
  wall.name = "wall";
  wall.ok = {"green"};
  wall.best = "unknown";
  c.objects.types.push_back(wall);
  expectError(c, "must also be one of the ok classes");
}

TEST(ConfigValidate, RejectsDuplicatesAndBadNumbers) {
  Config c = twoClasses();
  c.colors.classes[1].name = "unknown";
  expectError(c, "defined twice");
  c = twoClasses();
  c.colors.classes[1].display_rgb = {128, 128, 128};
  expectError(c, "same display colour");
  c = twoClasses();
  c.colors.classes[1].confidence = 0;
  expectError(c, "colors.classes[1].confidence");
  c = twoClasses();
  c.colors.training.decay_rate = 2;
  expectError(c, "decay_rate");
  c = twoClasses();
  c.camera.pose.rpy[1] = std::nan("");
  expectError(c, "camera.pose");
  c = twoClasses();
  c.scan.max_range_m = 1e5;  // issue 15: 10 km at most (1e308 once drew rings for ever)
  expectError(c, "max_range_m <= 10000");
}

// Issue 15: sets of types are 32-bit masks, so 33 types are refused (a shift
// by 32 once aliased type 32 with type 0), and 32 are fine.
TEST(ConfigValidate, AtMostThirtyTwoObjectTypes) {
  Config c = twoClasses();
  ObjectRule r;
  r.ok = {"unknown"};
  r.best = "unknown";
  for (int i = 0; i < kMaxObjectTypes; ++i) {
    r.name = "type" + std::to_string(i);
    c.objects.types.push_back(r);
  }
  c.behavior.avoid_types = {"type31"};
  ASSERT_TRUE(validate(c).ok()) << validate(c).error();
  EXPECT_EQ(avoidTypeMask(c), 1u << 31);
  r.name = "type32";
  c.objects.types.push_back(r);
  expectError(c, "at most 32 object types");
}

TEST(ConfigClassIds, UnknownDefaultsToClassZero) {
  Config c = twoClasses();
  EXPECT_EQ(unknownClassId(c.colors), 0);
  c.colors.unknown_class = "green";
  EXPECT_EQ(unknownClassId(c.colors), 1);
  EXPECT_EQ(classId(c.colors, "green"), 1);
  EXPECT_EQ(classId(c.colors, "none"), -1);
}

}  // namespace
}  // namespace vsonar

namespace vsonar {
namespace {

TEST(CameraInfo, ToCameraInfoInvertsToIntrinsics) {
  CameraIntrinsics k = pinholeIntrinsics(640, 480, 70.0);
  k.distortion = DistortionModel::kPlumbBob;
  k.coefficients = {-0.2, 0.05, 0.001, 0.0, 0.0};
  const CameraIntrinsics back = toIntrinsics(toCameraInfo(k)).value();
  EXPECT_EQ(back.width, 640);
  EXPECT_DOUBLE_EQ(back.fx, k.fx);
  EXPECT_DOUBLE_EQ(back.cy, k.cy);
  EXPECT_EQ(back.distortion, DistortionModel::kPlumbBob);
  EXPECT_EQ(back.coefficients, k.coefficients);
}

}  // namespace
}  // namespace vsonar
