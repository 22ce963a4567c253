// Stable least-significant-digit radix sort by 32-bit keys: O(n), three
// passes of 11 bits.
#pragma once

#include <cstdint>
#include <vector>

namespace meshprep {

/// Sorts `items` stably by `key(item)` (32 bits), moving the items
/// themselves (in sorted order afterwards, a loop over them reads memory in
/// sequence); `scratch` is reused storage of the same type.
template <class T, class Key>
void radix_sort(std::vector<T>& items, std::vector<T>& scratch, Key key) {
  const std::size_t n = items.size();
  scratch.resize(n);
  constexpr int kBits = 11, kBuckets = 1 << kBits;
  for (int shift = 0; shift < 32; shift += kBits) {
    std::size_t count[kBuckets] = {};
    for (const T& t : items) ++count[(key(t) >> shift) & (kBuckets - 1)];
    if (n == 0 || count[(key(items[0]) >> shift) & (kBuckets - 1)] == n) continue;  // one bucket: nothing moves
    std::size_t sum = 0;
    for (auto& c : count) {
      const std::size_t c0 = c;
      c = sum;
      sum += c0;
    }
    for (const T& t : items) scratch[count[(key(t) >> shift) & (kBuckets - 1)]++] = t;
    items.swap(scratch);
  }
}

/// A key that sorts non-negative doubles in order (NaN last): the bits of
/// the nearest float.
std::uint32_t sort_key(double nonnegative);

}  // namespace meshprep
