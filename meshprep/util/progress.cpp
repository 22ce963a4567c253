#include "meshprep/util/progress.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>

#include "meshprep/util/log.h"

namespace meshprep {

namespace {
thread_local int live = 0;  ///< Progress objects of this thread not yet finished
thread_local const ProgressSink::Fn* sink_here = nullptr;
}  // namespace

ProgressSink::ProgressSink(Fn sink) : fn_(std::move(sink)), previous_(sink_here) { sink_here = &fn_; }
ProgressSink::~ProgressSink() { sink_here = previous_; }
const ProgressSink::Fn* ProgressSink::current() { return sink_here; }

NestedProgress::NestedProgress() { ++live; }
NestedProgress::~NestedProgress() { --live; }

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
  const bool outermost = live++ == 0;  // else nested work: the outer one reports
  if (outermost) sink_ = sink_here;
  enabled_ = outermost && !sink_ && log::level() != log::Level::Quiet;
}

Progress::~Progress() {
  // Left by an error: no "100 %" before its message, only the bar's line ended.
  if (std::uncaught_exceptions() > 0 && !finished_) {
    finished_ = true;
    --live;
    if (enabled_ && tty_ && shown_.load() >= 0) std::fputc('\n', stderr);
    return;
  }
  finish();
}

void Progress::advance(std::uint64_t n) {
  const std::uint64_t d = done_.fetch_add(n) + n;
  const int p = static_cast<int>(std::min<std::uint64_t>(100, d * 100 / total_));
  if (sink_) {
    if (cancelled_.load()) throw Cancelled();
    int sent = sent_.load();
    if (p > sent && sent_.compare_exchange_strong(sent, p)) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!(*sink_)(label_, p)) {
        cancelled_.store(true);
        throw Cancelled();
      }
    }
    return;
  }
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
  --live;
  if (sink_) {
    if (sent_.load() < 100 && !cancelled_.load()) (*sink_)(label_, 100);
    return;
  }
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
