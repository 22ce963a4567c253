// Numbers in JSON reports: NaN as null, infinities as "inf" / "-inf".
#pragma once

#include <cmath>

#include <nlohmann/json.hpp>

namespace projector {

/// JSON has no infinity: +inf is written as the string "inf" (a render equal
/// to its image has infinite PSNR), NaN as null.
inline nlohmann::json json_number(double v) {
  if (std::isnan(v)) return nullptr;
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return v;
}

}  // namespace projector
