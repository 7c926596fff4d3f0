// Angles, in one place for all of vsonar: π, degrees, wrapping.
#pragma once

#include <cmath>

namespace vsonar {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDeg = kPi / 180.0;  // one degree in radians (tests: 20 * kDeg)

constexpr double degToRad(double deg) { return deg * kPi / 180.0; }
constexpr double radToDeg(double rad) { return rad * 180.0 / kPi; }

// The angle in [-π, π] that points where `rad` does.
inline double wrapAngle(double rad) { return std::remainder(rad, 2.0 * kPi); }

}  // namespace vsonar
