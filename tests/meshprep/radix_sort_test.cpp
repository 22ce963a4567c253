#include "meshprep/algo/radix_sort.h"

#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "tests/test_util.h"

namespace meshprep {
namespace {

struct Item {
  std::uint32_t key, id;
};

TEST(RadixSort, MatchesAStableSortOnRandomKeys) {
  testutil::Xorshift rng(99);
  auto rnd = [&] { return rng.next(); };
  for (const std::size_t n : {0u, 1u, 7u, 5000u, 300000u}) {  // the last: many chunks, in parallel
    for (const int spread : {3, 32}) {                        // many ties; then full 32-bit keys
      std::vector<Item> items(n), scratch;
      for (std::size_t i = 0; i < n; ++i)
        items[i] = {spread == 32 ? std::uint32_t(rnd()) : std::uint32_t(rnd() % 3) << 20, std::uint32_t(i)};
      std::vector<Item> expect = items;
      std::stable_sort(expect.begin(), expect.end(), [](const Item& a, const Item& b) { return a.key < b.key; });
      radix_sort(items, scratch, [](const Item& i) { return i.key; });
      ASSERT_EQ(items.size(), n);
      for (std::size_t i = 0; i < n; ++i) {
        EXPECT_EQ(items[i].key, expect[i].key) << i;
        EXPECT_EQ(items[i].id, expect[i].id) << "ties keep their order, at " << i;
      }
    }
  }
}

TEST(RadixSort, SortsByWideKeysToTheBitsAsked) {
  struct Wide {
    std::uint64_t key;
    std::uint32_t id;
  };
  testutil::Xorshift rng(7);
  std::vector<Wide> items(100000), scratch;
  for (std::size_t i = 0; i < items.size(); ++i) {
    items[i] = {rng.next() & ((std::uint64_t(1) << 48) - 1), std::uint32_t(i)};
    if (i % 3 == 0) items[i].key = items[i / 2].key;  // ties
  }
  std::vector<Wide> expect = items;
  std::stable_sort(expect.begin(), expect.end(), [](const Wide& a, const Wide& b) { return a.key < b.key; });
  radix_sort(
      items, scratch, [](const Wide& w) { return w.key; }, 48);
  for (std::size_t i = 0; i < items.size(); ++i) {
    ASSERT_EQ(items[i].key, expect[i].key) << i;
    ASSERT_EQ(items[i].id, expect[i].id) << i;
  }
  // Only the low 32 bits asked for: the high ones do not count (ties keep their order).
  std::vector<Wide> low = {{(std::uint64_t(5) << 40) | 2, 0}, {(std::uint64_t(1) << 40) | 1, 1}, {3, 2}};
  radix_sort(low, scratch, [](const Wide& w) { return w.key; });
  EXPECT_EQ(low[0].id, 1u);
  EXPECT_EQ(low[1].id, 0u);
  EXPECT_EQ(low[2].id, 2u);
}

TEST(RadixSort, TheSameOnOneThreadAsOnTwo) {
  std::vector<Item> one(200000), two, scratch;
  for (std::size_t i = 0; i < one.size(); ++i)
    one[i] = {std::uint32_t((i * 2654435761u) >> 7) % 5000u, std::uint32_t(i)};
  two = one;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    radix_sort(one, scratch, [](const Item& i) { return i.key; });
  }
  radix_sort(two, scratch, [](const Item& i) { return i.key; });
  for (std::size_t i = 0; i < one.size(); ++i) ASSERT_EQ(one[i].id, two[i].id) << i;
}

TEST(RadixSort, SortKeyOrdersNonNegativeDoubles) {
  const double inf = std::numeric_limits<double>::infinity();
  const double values[] = {-0.0, 0.0, 1e-300, 1e-40, 1e-30, 0.5, 1.0, 1.0 + 1e-6, 3e38, 1e300, inf};
  for (std::size_t i = 0; i + 1 < std::size(values); ++i)
    EXPECT_LE(sort_key(values[i]), sort_key(values[i + 1])) << values[i] << " vs " << values[i + 1];
  EXPECT_LT(sort_key(1e-30), sort_key(0.5));
  EXPECT_EQ(sort_key(-0.0), sort_key(0.0));
  EXPECT_EQ(sort_key(std::nan("")), 0xffffffffu) << "NaN sorts last";
}

}  // namespace
}  // namespace meshprep
