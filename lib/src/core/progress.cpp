#include "aerorom/progress.hpp"

#include <cstdio>

namespace aerorom {

ProgressBar::ProgressBar(std::string label, bool enabled)
    : label_(std::move(label)), enabled_(enabled), start_(std::chrono::steady_clock::now()), last_(start_) {}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::update(std::size_t done, std::size_t total) {
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(mu_);
  done_ = done;
  total_ = total;
  auto now = std::chrono::steady_clock::now();
  if (done < total && now - last_ < std::chrono::milliseconds(100)) return;
  last_ = now;
  double el = std::chrono::duration<double>(now - start_).count();
  double rate = el > 0 ? static_cast<double>(done) / el : 0.0;
  double eta = rate > 0 ? static_cast<double>(total - done) / rate : 0.0;
  double pct = total ? 100.0 * static_cast<double>(done) / static_cast<double>(total) : 100.0;
  std::fprintf(stderr, "\r%s  %zu/%zu  %3.0f%%  %.1f/s  ETA %.0fs   ", label_.c_str(), done, total, pct, rate, eta);
  std::fflush(stderr);
}

void ProgressBar::finish() {
  std::lock_guard<std::mutex> lock(mu_);
  if (!enabled_ || finished_) return;
  finished_ = true;
  if (total_ == 0) return;
  double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::fprintf(stderr, "\r%s  %zu/%zu  100%%  done in %.2fs          \n", label_.c_str(), done_, total_, el);
}

ProgressFn ProgressBar::fn() {
  return [this](std::size_t d, std::size_t t, const std::string&) { update(d, t); };
}

}  // namespace aerorom
