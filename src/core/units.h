#pragma once
/// @file
/// The one place units convert: degrees ↔ radians, metres ↔ centimetres.
/// The paper and the YAML files speak cm and degrees; MuJoCo speaks metres
/// and radians. Convert at the boundaries, with these.

namespace mearm {

inline constexpr double kPi = 3.14159265358979323846;

constexpr double DegToRad(double deg) { return deg * kPi / 180.0; }
constexpr double RadToDeg(double rad) { return rad * 180.0 / kPi; }
constexpr double MToCm(double m) { return m * 100.0; }
constexpr double CmToM(double cm) { return cm / 100.0; }

}  // namespace mearm
