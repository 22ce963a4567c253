// The small shared helpers: enum name tables, the seeded generators, the timer.
#include <gtest/gtest.h>

#include <stdexcept>
#include <thread>

#include "meshprep/algo/random.h"
#include "meshprep/decimate.h"
#include "meshprep/util/enum_names.h"
#include "meshprep/util/timer.h"

namespace {
enum class Colour { Red, Green, Blue };
constexpr meshprep::EnumTable<Colour, 3> kColours{
    {{Colour::Red, "red"}, {Colour::Green, "green"}, {Colour::Blue, "blue"}}};
}  // namespace

TEST(EnumNames, OneTableGivesNamesParsingAndLists) {
  EXPECT_STREQ(meshprep::enum_name(kColours, Colour::Green), "green");
  EXPECT_STREQ(meshprep::enum_name(kColours, static_cast<Colour>(7)), "?");
  Colour c = Colour::Red;
  EXPECT_TRUE(meshprep::enum_parse(kColours, "blue", c));
  EXPECT_EQ(c, Colour::Blue);
  EXPECT_FALSE(meshprep::enum_parse(kColours, "Blue", c));  // exact
  EXPECT_EQ(c, Colour::Blue);                               // left alone
  EXPECT_EQ(meshprep::enum_list(kColours), "red | green | blue");
  EXPECT_EQ(meshprep::enum_names(kColours), (std::vector<std::string>{"red", "green", "blue"}));
  EXPECT_EQ(meshprep::enum_parse_or_throw(kColours, "red", "--colour"), Colour::Red);
  try {
    meshprep::enum_parse_or_throw(kColours, "mauve", "--colour");
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "--colour: 'mauve' (red | green | blue)");
  }
  // The library's tables: every value has a distinct name.
  for (const auto& [s, name] : meshprep::kStopReasonNames) EXPECT_STREQ(meshprep::to_string(s), name);
}

TEST(Random, TheGeneratorsGiveTheirPublishedSequences) {
  meshprep::Xorshift64 x(1);
  EXPECT_EQ(x.next(), 1082269761ull);  // Marsaglia's xorshift64 (13, 7, 17) from 1
  meshprep::SplitMix64 s(0);
  EXPECT_EQ(s.next(), 0xE220A8397B1DCDAFull);  // Vigna's splitmix64 from 0
  meshprep::Xorshift64 y(meshprep::seed_state(7, 1));
  for (int i = 0; i < 1000; ++i) {
    const double u = y.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    ASSERT_LT(y.below(5), 5u);
  }
  EXPECT_EQ(y.below(0), 0u);
}

TEST(Timer, LapsAddUpToTheWhole) {
  meshprep::Timer whole, laps;
  std::this_thread::sleep_for(std::chrono::milliseconds(2));
  const double a = laps.lap();
  std::this_thread::sleep_for(std::chrono::milliseconds(2));
  const double b = laps.lap();
  const double w = whole.seconds();
  EXPECT_GE(a, 0.002);
  EXPECT_GE(b, 0.002);
  EXPECT_GE(w, a + b - 1e-6);
}
