// ns per SectionRom step (target <= 1 us, bench/README.md): 6 poles, 3 loads (cl cm cd), 3 motions
// (W0 W1 D0, microflap), seed-size grid 16 Mach x 18 alpha, PCHIP schedule lookup and static
// polar lookup included, alpha and Mach varying every step so the schedule is exercised.
// Usage: bench_step [steps=2000000]
#include <chrono>
#include <ctime>
#include <utility>
#include <vector>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <numbers>

#include "aerorom/model_table.hpp"
#include "aerorom/rom.hpp"
#include "bench_model.hpp"

using aerorom::bench::bench_model;

int main(int argc, char** argv) {
  const long steps = argc > 1 ? std::atol(argv[1]) : 2000000;
  auto table = std::make_shared<const aerorom::ModelTable>(bench_model());
  aerorom::SectionRom rom(table);
  aerorom::SectionInputs in;
  aerorom::SectionLoads out;
  const double dt = 1e-5, w = 2 * std::numbers::pi * 20;  // 20 Hz (1/rev-like), step dt * 50: 100 steps per cycle
  in.U = 0.5 * 340.3;
  rom.reset(in);
  double sink = 0;
  auto run = [&](long n, long offset) {
    for (long j = 0; j < n; ++j) {
      const double t = static_cast<double>(j + offset) * dt * 50;  // 100 steps per 20 Hz cycle
      const double c = std::cos(w * t), s = std::sin(w * t);
      in.U = 340.3 * (0.5 + 0.15 * s);                  // Mach 0.35..0.65 (rotor-like 1/rev)
      in.alpha = (4 + 5 * c) * std::numbers::pi / 180;  // -1..9 deg, crosses alpha cells
      in.alphadot = -5 * std::numbers::pi / 180 * w * s;
      in.hdot = 0.5 * s;
      in.delta = 0.0075 * (1 + std::sin(2 * w * t));
      in.deltadot = 0.0075 * 2 * w * std::cos(2 * w * t);
      rom.step(dt * 50, in, out);
      sink += out.f[0];
    }
  };
  // wall and process-CPU time (CPU time is the better number on a shared, loaded machine)
  struct Clock {
    std::chrono::steady_clock::time_point w;
    std::clock_t c;
    static Clock now() { return {std::chrono::steady_clock::now(), std::clock()}; }
  };
  auto per_step = [&](const Clock& a, const Clock& b, long n) {
    return std::pair{std::chrono::duration<double, std::nano>(b.w - a.w).count() / static_cast<double>(n),
                     1e9 * static_cast<double>(b.c - a.c) / CLOCKS_PER_SEC / static_cast<double>(n)};
  };
  run(steps / 10, 0);  // warm-up
  auto c0 = Clock::now();
  run(steps, steps / 10);
  auto c1 = Clock::now();
  const auto [ns_wall, ns_cpu] = per_step(c0, c1, steps);
  // the input generation (sin/cos) alone, subtracted to report the net step cost
  double sink2 = 0;
  c0 = Clock::now();
  for (long j = 0; j < steps; ++j) {
    const double t = static_cast<double>(j) * dt * 50;
    sink2 += std::cos(w * t) + std::sin(w * t) + std::sin(2 * w * t) + std::cos(2 * w * t) + std::sin(w * t) * 1e-3;
  }
  c1 = Clock::now();
  const auto [in_wall, in_cpu] = per_step(c0, c1, steps);
  // the two table lookups of a step alone (ModelTable: coefficients over (M, alpha), static polars over (M, alpha, delta))
  std::vector<double> coef(table->coefficient_count()), fs(table->static_count());
  const long nq = steps / 4;
  c0 = Clock::now();
  for (long j = 0; j < nq; ++j) {
    const double t = static_cast<double>(j) * dt * 50, s = std::sin(w * t);
    table->coefficients(0.5 + 0.15 * s, 4 + 5 * std::cos(w * t), coef);
    sink2 += coef[7];
  }
  c1 = Clock::now();
  const auto [co_wall, co_cpu] = per_step(c0, c1, nq);
  c0 = Clock::now();
  for (long j = 0; j < nq; ++j) {
    const double t = static_cast<double>(j) * dt * 50, s = std::sin(w * t);
    table->static_loads(0.5 + 0.15 * s, 4 + 5 * std::cos(w * t), 0.0075 * (1 + s), fs);
    sink2 += fs[1];
  }
  c1 = Clock::now();
  const auto [st_wall, st_cpu] = per_step(c0, c1, nq);
  // constant conditions (the section reuses the previous lookups)
  in.U = 170;
  in.alpha = 0.05;
  in.alphadot = in.hdot = in.deltadot = 0;
  in.delta = 0.005;
  c0 = Clock::now();
  for (long j = 0; j < steps; ++j) {
    rom.step(dt * 50, in, out);
    sink += out.f[1];
  }
  c1 = Clock::now();
  const auto [cst_wall, cst_cpu] = per_step(c0, c1, steps);

  std::printf("bench_step: 6 poles, 3 loads, 3 motions, 16x18 grid (+4 delta for the polars), %ld steps\n", steps);
  std::printf("  ns per step                       wall     cpu\n");
  std::printf("  SectionRom::step, varying M/alpha %7.1f %7.1f   (target <= 1000; input generation subtracted)\n",
              ns_wall - in_wall, ns_cpu - in_cpu);
  std::printf("    of which ModelTable::coefficients %7.1f %7.1f\n", co_wall - in_wall / 4, co_cpu - in_cpu / 4);
  std::printf("    of which ModelTable::static_loads %7.1f %7.1f\n", st_wall - in_wall / 4, st_cpu - in_cpu / 4);
  std::printf("  SectionRom::step, constant inputs %7.1f %7.1f   (lookups reused)\n", cst_wall, cst_cpu);
  std::printf("  [checksum %.6g]\n", sink + 1e-300 * sink2);
  return 0;
}
