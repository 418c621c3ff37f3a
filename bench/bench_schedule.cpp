// ns and instructions per ModelTable lookup, the two scheduled lookups of a SectionRom step:
// Roger coefficients over (M, alpha) (8 terms x 3 loads x 3 motions = 72 values,
// 16 x 18 grid) and the static polars over (M, alpha, delta) (3 loads, 16 x 18 x 4 grid), with
// Mach, alpha and delta varying every call like bench_step. The model is bench_step's (bench_model.hpp).
// Usage: bench_schedule [calls=1000000]   (under valgrind --tool=callgrind: Ir / calls per lookup)
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <numbers>
#include <utility>
#include <vector>

#include "aerorom/model_table.hpp"
#include "bench_model.hpp"

using aerorom::bench::bench_model;

int main(int argc, char** argv) {
  const long calls = argc > 1 ? std::atol(argv[1]) : 1000000;
  const aerorom::ModelTable table(bench_model());
  std::vector<double> coef(table.coefficient_count()), fs(table.static_count());
  // the query points, precomputed so that only the lookups are timed (100 points per cycle)
  const long np = 997;  // prime: the sequence does not line up with the cycle
  std::vector<double> M(np), A(np), D(np);
  const double w = 2 * std::numbers::pi / 100;
  for (long j = 0; j < np; ++j) {
    const double t = static_cast<double>(j);
    M[j] = 0.5 + 0.15 * std::sin(w * t);
    A[j] = 4 + 5 * std::cos(w * t);
    D[j] = 0.0075 * (1 + std::sin(2 * w * t));
  }
  struct Clock {
    std::chrono::steady_clock::time_point w;
    std::clock_t c;
    static Clock now() { return {std::chrono::steady_clock::now(), std::clock()}; }
  };
  auto per_call = [&](const Clock& a, const Clock& b) {
    return std::pair{std::chrono::duration<double, std::nano>(b.w - a.w).count() / static_cast<double>(calls),
                     1e9 * static_cast<double>(b.c - a.c) / CLOCKS_PER_SEC / static_cast<double>(calls)};
  };
  double sink = 0;
  auto c0 = Clock::now();
  for (long j = 0, k = 0; j < calls; ++j, k = k + 1 == np ? 0 : k + 1) {
    table.coefficients(M[k], A[k], coef);
    sink += coef[7];
  }
  auto c1 = Clock::now();
  const auto [co_wall, co_cpu] = per_call(c0, c1);
  c0 = Clock::now();
  for (long j = 0, k = 0; j < calls; ++j, k = k + 1 == np ? 0 : k + 1) {
    table.static_loads(M[k], A[k], D[k], fs);
    sink += fs[1];
  }
  c1 = Clock::now();
  const auto [st_wall, st_cpu] = per_call(c0, c1);
  std::printf("bench_schedule: 16x18 grid, 72 coefficients; static polars 16x18x4, 3 loads; %ld calls each\n", calls);
  std::printf("  ns per call                  wall     cpu\n");
  std::printf("  ModelTable::coefficients  %7.1f %7.1f\n", co_wall, co_cpu);
  std::printf("  ModelTable::static_loads  %7.1f %7.1f\n", st_wall, st_cpu);
  std::printf("  both                      %7.1f %7.1f   (goal < 300)\n", co_wall + st_wall, co_cpu + st_cpu);
  std::printf("  [checksum %.6g]\n", sink);
  return 0;
}
