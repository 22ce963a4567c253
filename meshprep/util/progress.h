// Progress of long work: a bar on a terminal, plain "progress: N%" lines
// otherwise (for farms and CI logs), nothing with -q. Thread-safe. Nested
// work reports through the outermost one only: a sweep's or a check's
// progress counts its rows or scenes, not each render or score inside.
#pragma once

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>

namespace meshprep {

class Progress {
 public:
  /// `total` units of work named `label`.
  Progress(std::string label, std::uint64_t total);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// Adds `n` finished units; prints when the whole percentage changes.
  void advance(std::uint64_t n = 1);
  void finish();

 private:
  void print(int percent);
  std::string label_;
  std::uint64_t total_;
  std::atomic<std::uint64_t> done_{0};
  std::atomic<int> shown_{-1};
  std::mutex mutex_;
  bool tty_ = false, enabled_ = true, finished_ = false;
};

}  // namespace meshprep
