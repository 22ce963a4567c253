// Progress of long work: a bar on a terminal, plain "progress: N%" lines
// every 10 % otherwise (for farms and CI logs), nothing with -q. Work that
// ends within `after_seconds` (default: PANOPREP_PROGRESS_AFTER seconds, or
// 1) shows nothing; longer work shows from then on, and its 100 %.
// Thread-safe. Nested work reports through the outermost one only: a
// sweep's or a check's progress counts its rows or scenes, not each render
// or score inside.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

namespace meshprep {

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
};

}  // namespace meshprep
