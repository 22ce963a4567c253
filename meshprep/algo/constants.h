// Mathematical constants, once.
#pragma once

namespace meshprep {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr float kPiF = 3.14159265358979323846f;

}  // namespace meshprep
