// Progress reporting for long work: count, rate and ETA on stderr (the CLI decides whether to show it).
#pragma once
#include <chrono>
#include <cstddef>
#include <functional>
#include <mutex>
#include <string>

namespace aerorom {

/// Callback the library calls as work proceeds: (done, total, label). Thread-safe to call.
using ProgressFn = std::function<void(std::size_t done, std::size_t total, const std::string& label)>;

/// A stderr progress bar: "label  123/456  27%  41.0/s  ETA 8s". Redraws at most 10 times a second.
class ProgressBar {
 public:
  explicit ProgressBar(std::string label, bool enabled = true);
  ~ProgressBar();
  void update(std::size_t done, std::size_t total);
  void finish();
  /// A ProgressFn bound to this bar (nullptr-safe to call from worker threads).
  ProgressFn fn();

 private:
  std::string label_;
  bool enabled_;
  bool finished_ = false;
  std::mutex mu_;
  std::chrono::steady_clock::time_point start_, last_;
  std::size_t done_ = 0, total_ = 0;
};

}  // namespace aerorom
