// Disjoint sets (union-find) over 0..n-1, with path halving. A set's root
// is its lowest member, so roots come out in a fixed order whatever the
// order of the unions.
#pragma once

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <vector>

namespace meshprep {

struct DisjointSets {
  std::vector<std::uint32_t> parent;

  DisjointSets() = default;
  explicit DisjointSets(std::size_t n) { reset(n); }
  /// n singletons again (keeps the storage: for many small uses in a row).
  void reset(std::size_t n) {
    parent.resize(n);
    std::iota(parent.begin(), parent.end(), 0u);
  }
  std::uint32_t find(std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a), b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

}  // namespace meshprep
