#include "meshprep/util/progress.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>

#include "meshprep/util/log.h"

namespace meshprep {

namespace {
std::atomic<int> live{0};  ///< Progress objects not yet finished
}  // namespace

double Progress::default_after_seconds() {
  if (const char* s = std::getenv("PANOPREP_PROGRESS_AFTER")) {
    char* end = nullptr;
    const double v = std::strtod(s, &end);
    if (end != s && *end == 0 && v >= 0) return v;
  }
  return 1.0;
}

Progress::Progress(std::string label, std::uint64_t total, double after_seconds)
    : label_(std::move(label)),
      total_(total ? total : 1),
      start_(std::chrono::steady_clock::now()),
      after_seconds_(after_seconds < 0 ? default_after_seconds() : after_seconds) {
  tty_ = ::isatty(STDERR_FILENO);
  const bool outermost = live.fetch_add(1) == 0;  // else nested work: the outer one reports
  enabled_ = outermost && log::level() != log::Level::Quiet;
}

Progress::~Progress() {
  // Left by an error: no "100 %" before its message, only the bar's line ended.
  if (std::uncaught_exceptions() > 0 && !finished_) {
    finished_ = true;
    live.fetch_sub(1);
    if (enabled_ && tty_ && shown_.load() >= 0) std::fputc('\n', stderr);
    return;
  }
  finish();
}

void Progress::advance(std::uint64_t n) {
  const std::uint64_t d = done_.fetch_add(n) + n;
  const int p = static_cast<int>(std::min<std::uint64_t>(100, d * 100 / total_));
  // Plain lines every 10 % keep logs short; the bar follows every percent.
  const int step = tty_ ? 1 : 10;
  int shown = shown_.load();
  if ((p / step > shown / step || (shown < 0 && p >= 0)) && due(p)) {
    if (shown_.compare_exchange_strong(shown, p)) print(p);
  }
}

bool Progress::due(int percent) {
  if (due_.load(std::memory_order_relaxed)) return true;
  if (checked_.exchange(percent) == percent) return false;  // the clock once a percentage
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (s < after_seconds_) return false;
  due_.store(true);
  return true;
}

void Progress::finish() {
  if (finished_) return;
  finished_ = true;
  live.fetch_sub(1);
  checked_.store(-1);
  if (!due(100)) return;  // short work: nothing was shown, and nothing is
  if (shown_.load() < 100) print(100);
  if (enabled_ && tty_) std::fputc('\n', stderr);
}

void Progress::print(int percent) {
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (tty_) {
    const int width = 30, fill = percent * width / 100;
    std::fprintf(stderr, "\r%s [%.*s%*s] %3d%%", label_.c_str(), fill, "==============================", width - fill,
                 "", percent);
  } else {
    std::fprintf(stderr, "progress: %d%% (%s)\n", percent, label_.c_str());
  }
  std::fflush(stderr);
}

}  // namespace meshprep
