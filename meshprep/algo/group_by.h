// Counting-sort grouping (compressed rows): the items 0..n-1 grouped by key.
#pragma once

#include <cstdint>
#include <vector>

namespace meshprep {

constexpr std::uint32_t kNoGroup = 0xffffffffu;

/// Items i in 0..n-1 with key(i) < groups (kNoGroup: left out), grouped:
/// group g holds items[start[g] .. start[g + 1]), in increasing index order.
struct Groups {
  std::vector<std::uint32_t> start, items;
};

template <class Key>
Groups group_by(std::size_t n, std::size_t groups, Key key) {
  Groups g;
  g.start.assign(groups + 1, 0);
  for (std::size_t i = 0; i < n; ++i)
    if (const std::uint32_t k = key(i); k != kNoGroup) ++g.start[k + 1];
  for (std::size_t k = 0; k < groups; ++k) g.start[k + 1] += g.start[k];
  g.items.resize(g.start[groups]);
  std::vector<std::uint32_t> fill(g.start.begin(), g.start.end() - 1);
  for (std::size_t i = 0; i < n; ++i)
    if (const std::uint32_t k = key(i); k != kNoGroup) g.items[fill[k]++] = static_cast<std::uint32_t>(i);
  return g;
}

}  // namespace meshprep
