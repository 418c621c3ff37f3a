// One worker pool for the library's embarrassingly parallel loops (runs of ingest, grid points of
// the fit): indices handed out one at a time from a shared counter.
#pragma once
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "aerorom/error.hpp"

namespace aerorom::detail {

/// Calls body(i) once for every i in [0, n) on min(threads, n) threads (the calling thread is one
/// of them; threads < 1 counts as 1), then done(i, count of indices finished so far) after each
/// index, one call at a time. An exception thrown by a body does not stop the others. After all
/// indices the failures are reported together: an exception that is not an aerorom::Error (an
/// internal error) is rethrown as it was; otherwise the errors are gathered in index order by an
/// ErrorCollector (one is rethrown unchanged, several become an ErrorList naming each).
template <class Body, class Done>
void parallel_for(std::size_t n, int threads, Body&& body, Done&& done) {
  std::vector<std::exception_ptr> err(n);
  std::atomic<std::size_t> next{0};
  std::size_t finished = 0;
  std::mutex mu;
  auto worker = [&] {
    for (std::size_t i = next++; i < n; i = next++) {
      try {
        body(i);
      } catch (...) {
        err[i] = std::current_exception();
      }
      std::lock_guard<std::mutex> lk(mu);
      done(i, ++finished);
    }
  };
  const auto nt = static_cast<std::size_t>(std::max(1, threads));
  {
    std::vector<std::jthread> pool;
    for (std::size_t t = 1; t < std::min(nt, n); ++t) pool.emplace_back(worker);
    worker();
  }
  ErrorCollector problems;
  for (auto& e : err) {
    if (!e) continue;
    try {
      std::rethrow_exception(e);
    } catch (const Error&) {
      problems.add_current();
    }
  }
  problems.throw_if_any();
}

}  // namespace aerorom::detail
