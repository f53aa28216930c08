#pragma once
// Units and frames, stated once for the whole project.
//
// Every physical quantity in memory and in every file is SI: metres, seconds,
// radians, kilograms, pascals. Names carry units where they could be doubted
// (`_m`, `_s`, `_rad`, `_per_m`, `_px`).
//
// Lab frame: right-handed, x along the arm's rest direction at the base, y to
// its left, origin at the arm's base. Angles are counter-clockwise from +x.
// Image pixels (x right, y down) appear only in names ending in `_px`.

#include <numbers>

namespace octoarm {

inline constexpr double kPi = std::numbers::pi;

// Converts an angle in degrees to radians (files and code use radians).
constexpr double DegreesToRadians(double degrees) { return degrees * kPi / 180.0; }
constexpr double RadiansToDegrees(double radians) { return radians * 180.0 / kPi; }

}  // namespace octoarm
