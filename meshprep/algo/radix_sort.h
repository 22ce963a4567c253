// Stable least-significant-digit radix sort by 32-bit (or wider) keys: O(n),
// a pass per 11 bits (three for 32), each over fixed chunks in parallel (so
// the result does not depend on the number of threads; it is the stable
// order anyway).
#pragma once

#include <tbb/parallel_for.h>

#include <cstdint>
#include <vector>

namespace meshprep {

/// Sorts `items` stably by `key(item)` (an unsigned integer; its lowest
/// `key_bits` bits count, at most 64), moving the items themselves (in
/// sorted order afterwards, a loop over them reads memory in sequence);
/// `scratch` is reused storage of the same type.
template <class T, class Key>
void radix_sort(std::vector<T>& items, std::vector<T>& scratch, Key key, int key_bits = 32) {
  const std::size_t n = items.size();
  if (n == 0) return;
  scratch.resize(n);
  constexpr int kBits = 11, kBuckets = 1 << kBits;
  constexpr std::size_t kChunk = 1 << 16;  // items a task: histograms stay small, tasks stay worth it
  const std::size_t chunks = (n + kChunk - 1) / kChunk;
  // count[c][b]: items of chunk c in bucket b, then where chunk c's first
  // item of bucket b goes (buckets in order, chunks in order within one).
  std::vector<std::size_t> count(chunks * kBuckets);
  for (int shift = 0; shift < key_bits; shift += kBits) {
    auto digit = [&](const T& t) { return (std::uint64_t(key(t)) >> shift) & (kBuckets - 1); };
    auto each_chunk = [&](auto body) {
      if (chunks < 2)
        for (std::size_t c = 0; c < chunks; ++c) body(c);
      else
        tbb::parallel_for(std::size_t(0), chunks, body);
    };
    std::fill(count.begin(), count.end(), 0);
    each_chunk([&](std::size_t c) {
      std::size_t* h = &count[c * kBuckets];
      for (std::size_t i = c * kChunk; i < std::min(n, (c + 1) * kChunk); ++i) ++h[digit(items[i])];
    });
    std::size_t first = 0;  // one bucket holds everything: nothing moves
    for (std::size_t c = 0; c < chunks; ++c) first += count[c * kBuckets + digit(items[0])];
    if (first == n) continue;
    std::size_t sum = 0;
    for (int b = 0; b < kBuckets; ++b)
      for (std::size_t c = 0; c < chunks; ++c) {
        const std::size_t k = count[c * kBuckets + b];
        count[c * kBuckets + b] = sum;
        sum += k;
      }
    each_chunk([&](std::size_t c) {
      std::size_t* at = &count[c * kBuckets];
      for (std::size_t i = c * kChunk; i < std::min(n, (c + 1) * kChunk); ++i)
        scratch[at[digit(items[i])]++] = items[i];
    });
    items.swap(scratch);
  }
}

/// A key that sorts non-negative doubles in order (NaN last): the bits of
/// the nearest float.
std::uint32_t sort_key(double nonnegative);

}  // namespace meshprep
