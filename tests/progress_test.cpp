// Progress lines: what a log (not a terminal) shows, -q, and nested work.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "meshprep/util/log.h"
#include "meshprep/util/progress.h"

using meshprep::Progress;
namespace log = meshprep::log;

namespace {

/// Restores the log level a test changed.
struct LevelGuard {
  log::Level old = log::level();
  ~LevelGuard() { log::set_level(old); }
};

std::size_t count(const std::string& s, const std::string& part) {
  std::size_t n = 0;
  for (std::size_t at = s.find(part); at != std::string::npos; at = s.find(part, at + 1)) ++n;
  return n;
}

}  // namespace

TEST(Progress, ALogGetsALineEveryTenPercentAndOneAtTheEnd) {
  LevelGuard g;
  log::set_level(log::Level::Normal);
  testing::internal::CaptureStderr();
  {
    Progress p("work", 40);
    for (int i = 0; i < 40; ++i) p.advance();
  }
  const std::string out = testing::internal::GetCapturedStderr();
  // stderr is a pipe here: 0, 10, ..., 100 %, each once.
  EXPECT_EQ(count(out, "progress: "), 11u) << out;
  EXPECT_EQ(count(out, "progress: 50% (work)\n"), 1u) << out;
  EXPECT_EQ(count(out, "progress: 100% (work)\n"), 1u) << out;
}

TEST(Progress, QuietShowsNothing) {
  LevelGuard g;
  log::set_level(log::Level::Quiet);
  testing::internal::CaptureStderr();
  {
    Progress p("work", 3);
    p.advance(3);
  }
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

TEST(Progress, NestedWorkReportsThroughTheOutermostOnly) {
  LevelGuard g;
  log::set_level(log::Level::Normal);
  testing::internal::CaptureStderr();
  {
    Progress rows("rows", 2);
    for (int r = 0; r < 2; ++r) {
      Progress inner("score", 7);
      for (int i = 0; i < 7; ++i) inner.advance();
      inner.finish();
      rows.advance();
    }
  }
  // After the outer one, a new one reports again.
  {
    Progress next("next", 1);
    next.advance();
  }
  const std::string out = testing::internal::GetCapturedStderr();
  EXPECT_EQ(count(out, "(score)"), 0u) << out;
  EXPECT_EQ(count(out, "progress: 50% (rows)\n"), 1u) << out;
  EXPECT_EQ(count(out, "progress: 100% (rows)\n"), 1u) << out;
  EXPECT_EQ(count(out, "progress: 100% (next)\n"), 1u) << out;
}

TEST(Progress, WorkLeftByAnErrorDoesNotClaimToHaveFinished) {
  LevelGuard g;
  log::set_level(log::Level::Normal);
  testing::internal::CaptureStderr();
  try {
    Progress p("work", 10);
    p.advance(3);
    throw std::runtime_error("bad input");
  } catch (const std::runtime_error&) {
  }
  {
    Progress after("after", 1);  // the abandoned one is not live any more
    after.advance();
  }
  const std::string out = testing::internal::GetCapturedStderr();
  EXPECT_EQ(count(out, "(work)"), 1u) << out;  // the 30 % line, no 100 %
  EXPECT_EQ(count(out, "progress: 100% (work)"), 0u) << out;
  EXPECT_EQ(count(out, "progress: 100% (after)\n"), 1u) << out;
}
