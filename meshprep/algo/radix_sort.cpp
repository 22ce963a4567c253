#include "meshprep/algo/radix_sort.h"

#include <cmath>
#include <cstring>

namespace meshprep {

std::uint32_t sort_key(double nonnegative) {
  if (!(nonnegative > 0)) return nonnegative <= 0 ? 0u : 0xffffffffu;  // -0.0 too (its sign bit would sort it last)
  const float f = static_cast<float>(nonnegative);  // +inf for doubles beyond float range: still in order
  std::uint32_t bits;
  std::memcpy(&bits, &f, sizeof bits);
  return bits;
}

}  // namespace meshprep
