// Progress lines: what a log (not a terminal) shows, -q, and nested work.
#include <gtest/gtest.h>

#include <functional>
#include <stdexcept>
#include <string>

#include "meshprep/util/log.h"
#include "meshprep/util/progress.h"

using meshprep::Progress;
namespace log = meshprep::log;

namespace {

/// What `work` printed on stderr at log level `level` (restored after).
std::string stderr_of(log::Level level, const std::function<void()>& work) {
  const log::Level old = log::level();
  log::set_level(level);
  testing::internal::CaptureStderr();
  work();
  log::set_level(old);
  return testing::internal::GetCapturedStderr();
}

std::size_t count(const std::string& s, const std::string& part) {
  std::size_t n = 0;
  for (std::size_t at = s.find(part); at != std::string::npos; at = s.find(part, at + 1)) ++n;
  return n;
}

}  // namespace

TEST(Progress, ALogGetsALineEveryTenPercentAndOneAtTheEnd) {
  const std::string out = stderr_of(log::Level::Normal, [] {
    Progress p("work", 40, 0);
    for (int i = 0; i < 40; ++i) p.advance();
  });
  // stderr is a pipe here: the first step (2 %), then 10, 20, ..., 100 %, each once.
  EXPECT_EQ(count(out, "progress: "), 11u) << out;
  EXPECT_EQ(count(out, "progress: 50% (work)\n"), 1u) << out;
  EXPECT_EQ(count(out, "progress: 100% (work)\n"), 1u) << out;
}

TEST(Progress, QuietShowsNothing) {
  EXPECT_EQ(stderr_of(log::Level::Quiet,
                      [] {
                        Progress p("work", 3, 0);
                        p.advance(3);
                      }),
            "");
}

TEST(Progress, NestedWorkReportsThroughTheOutermostOnly) {
  const std::string out = stderr_of(log::Level::Normal, [] {
    Progress rows("rows", 2, 0);
    for (int r = 0; r < 2; ++r) {
      Progress inner("score", 7, 0);
      for (int i = 0; i < 7; ++i) inner.advance();
      inner.finish();
      rows.advance();
    }
    rows.finish();
    // After the outer one, a new one reports again.
    Progress next("next", 1, 0);
    next.advance();
  });
  EXPECT_EQ(count(out, "(score)"), 0u) << out;
  EXPECT_EQ(count(out, "progress: 50% (rows)\n"), 1u) << out;
  EXPECT_EQ(count(out, "progress: 100% (rows)\n"), 1u) << out;
  EXPECT_EQ(count(out, "progress: 100% (next)\n"), 1u) << out;
}

TEST(Progress, WorkLeftByAnErrorDoesNotClaimToHaveFinished) {
  const std::string out = stderr_of(log::Level::Normal, [] {
    try {
      Progress p("work", 10, 0);
      p.advance(3);
      throw std::runtime_error("bad input");
    } catch (const std::runtime_error&) {
    }
    Progress after("after", 1, 0);  // the abandoned one is not live any more
    after.advance();
  });
  EXPECT_EQ(count(out, "(work)"), 1u) << out;  // the 30 % line, no 100 %
  EXPECT_EQ(count(out, "progress: 100% (work)"), 0u) << out;
  EXPECT_EQ(count(out, "progress: 100% (after)\n"), 1u) << out;
}

TEST(Progress, WorkThatEndsBeforeItsDelayShowsNothing) {
  const std::string out = stderr_of(log::Level::Normal, [] {
    Progress p("quick", 40, 3600.0);
    for (int i = 0; i < 40; ++i) p.advance();
  });
  EXPECT_EQ(out, "");
}

TEST(Progress, TheDelayComesFromTheEnvironmentOrIsOneSecond) {
  const char* old = std::getenv("PANOPREP_PROGRESS_AFTER");
  const std::string saved = old ? old : "";
  ::setenv("PANOPREP_PROGRESS_AFTER", "2.5", 1);
  EXPECT_EQ(Progress::default_after_seconds(), 2.5);
  ::setenv("PANOPREP_PROGRESS_AFTER", "soon", 1);
  EXPECT_EQ(Progress::default_after_seconds(), 1.0);
  ::setenv("PANOPREP_PROGRESS_AFTER", "-1", 1);
  EXPECT_EQ(Progress::default_after_seconds(), 1.0);
  ::unsetenv("PANOPREP_PROGRESS_AFTER");
  EXPECT_EQ(Progress::default_after_seconds(), 1.0);
  if (old) ::setenv("PANOPREP_PROGRESS_AFTER", saved.c_str(), 1);
}
