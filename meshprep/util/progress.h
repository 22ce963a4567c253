// Progress of long work: a bar on a terminal, plain "progress: N%" lines
// every 10 % otherwise (for farms and CI logs), nothing with -q. Work that
// ends within `after_seconds` (default: PANOPREP_PROGRESS_AFTER seconds, or
// 1) shows nothing; longer work shows from then on, and its 100 %.
// Thread-safe. Nested work reports through the outermost one only (per
// calling thread): a sweep's or a check's progress counts its rows or
// scenes, not each render or score inside.
//
// A sink set on a thread (ProgressSink) receives that thread's outermost
// progress instead of stderr, at every whole percentage and without the
// delay; when it returns false the work stops: advance() throws Cancelled.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <string>

namespace meshprep {

/// Thrown by Progress::advance when a sink asked to stop.
class Cancelled : public std::runtime_error {
 public:
  Cancelled() : std::runtime_error("cancelled") {}
};

/// For the lifetime of this object, the outermost progress of work started
/// on this thread goes to `sink(label, percent)` (from any thread the work
/// uses; calls are serialised). Returning false cancels the work.
class ProgressSink {
 public:
  using Fn = std::function<bool(const std::string& label, int percent)>;
  explicit ProgressSink(Fn sink);
  ~ProgressSink();
  ProgressSink(const ProgressSink&) = delete;
  ProgressSink& operator=(const ProgressSink&) = delete;
  /// The sink in force on this thread (null: none).
  static const Fn* current();

 private:
  Fn fn_;
  const Fn* previous_;
};

/// For its lifetime, work started on this thread is nested in a Progress
/// of another thread (a parallel loop's body): its own progress shows
/// nothing, and the outer one reports.
class NestedProgress {
 public:
  NestedProgress();
  ~NestedProgress();
  NestedProgress(const NestedProgress&) = delete;
  NestedProgress& operator=(const NestedProgress&) = delete;
};

class Progress {
 public:
  /// `total` units of work named `label`, shown once it has run for
  /// `after_seconds` (negative: the default).
  Progress(std::string label, std::uint64_t total, double after_seconds = -1);
  /// PANOPREP_PROGRESS_AFTER (seconds, a number >= 0), else 1.
  static double default_after_seconds();
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// Adds `n` finished units; prints when the whole percentage changes.
  /// Throws Cancelled when the sink asked to stop.
  void advance(std::uint64_t n = 1);
  void finish();

 private:
  void print(int percent);
  /// True once the work has run long enough to be shown.
  bool due(int percent);
  std::string label_;
  std::uint64_t total_;
  std::chrono::steady_clock::time_point start_;
  double after_seconds_;
  std::atomic<bool> due_{false};
  std::atomic<int> checked_{-1};  ///< the last percentage `due` looked at the clock for
  std::atomic<std::uint64_t> done_{0};
  std::atomic<int> shown_{-1};
  std::mutex mutex_;
  bool tty_ = false, enabled_ = true, finished_ = false;
  const ProgressSink::Fn* sink_ = nullptr;  ///< the calling thread's, when outermost
  std::atomic<bool> cancelled_{false};
  std::atomic<int> sent_{-1};  ///< the last percentage given to the sink
};

}  // namespace meshprep
