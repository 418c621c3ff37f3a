// Fit benchmark: seed-size grid, 16 Mach x 18 alpha, 10 k, 3 loads x 3 motions,
// 6 poles, grid-shared refinement. Target <= 5 s on 2 cores. Also the same fit with fixed Bode
// poles and with per-point pole sets. Data: a smooth synthetic model built in memory (Theodorsen
// with Prandtl-Glauert scaling, a Mach-dependent lag and alpha variation; not of Roger form).
// Usage: bench_fit [threads=2] [repeats=3]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>

#include "aerorom/theory.hpp"
#include "aerorom/rfa.hpp"

namespace {
constexpr double kPi = 3.14159265358979323846;
using aerorom::cplx;

using aerorom::theodorsen;

aerorom::Spectra synthetic() {
  using namespace aerorom;
  Spectra s;
  s.case_name = "bench-seed-grid";
  for (int i = 0; i < 16; ++i) s.mach.push_back(0.05 + 0.05 * i);
  for (int j = 0; j < 18; ++j) s.alpha_deg.push_back(-2.0 + j);
  s.k.push_back(0.0);
  for (int q = 1; q <= 10; ++q) s.k.push_back(0.02 * q);
  s.loads = {Load::cl, Load::cm, Load::cd};
  s.motions = {Motion::W0, Motion::W1, Motion::D0};
  s.Q = NdArray<cplx>({16, 18, s.k.size(), 3, 3});
  s.uncertainty = NdArray<double>(s.Q.shape, 1e-4);
  for (std::size_t i = 0; i < 16; ++i)
    for (std::size_t j = 0; j < 18; ++j) {
      const double M = s.mach[i], a = s.alpha_deg[j];
      const double pg = 1.0 / std::sqrt(1.0 - M * M), fa = 1.0 - 0.01 * a - 0.002 * a * a;
      for (std::size_t q = 0; q < s.k.size(); ++q) {
        const double k = s.k[q];
        const cplx ik(0, k), C = theodorsen(k * (1.0 + 0.5 * M)), Cf = theodorsen(1.7 * k);
        s.Q(i, j, q, 0, 0) = pg * fa * (2 * kPi * C + kPi * ik);
        s.Q(i, j, q, 0, 1) = pg * fa * (2 * kPi * C + kPi / 2 * ik);
        s.Q(i, j, q, 0, 2) = 0.8 * pg * fa * Cf + 0.1 * ik;
        s.Q(i, j, q, 1, 0) = -kPi / 4 * ik * pg + 0.01 * a * C;
        s.Q(i, j, q, 1, 1) = -kPi / 4 - 3 * kPi / 16 * ik * pg;
        s.Q(i, j, q, 1, 2) = -0.12 * pg * Cf - 0.02 * ik;
        s.Q(i, j, q, 2, 0) = 0.02 * (1.0 + 0.1 * a) * C * pg;
        s.Q(i, j, q, 2, 1) = 0.005 * (1.0 + 0.05 * a) * ik;
        s.Q(i, j, q, 2, 2) = 0.004 * (1.0 + 0.1 * std::abs(a)) * Cf;
      }
    }
  return s;
}

struct Run {
  double best = 1e300, cpu = 1e300;  // wall and process CPU seconds (best of the repeats)
  aerorom::FitSummary sum;
};

Run time_fit(const aerorom::Spectra& s, const aerorom::FitOptions& o, int repeats) {
  Run r;
  for (int i = 0; i < repeats; ++i) {
    auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    aerorom::fit(s, o, &r.sum);
    r.cpu = std::min(r.cpu, static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC);
    r.best = std::min(r.best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return r;
}
}  // namespace

int main(int argc, char** argv) {
  const int threads = argc > 1 ? std::atoi(argv[1]) : 2;
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 3;
  const aerorom::Spectra s = synthetic();
  const double npts = static_cast<double>(s.mach.size() * s.alpha_deg.size());
  aerorom::FitOptions o;
  o.n_poles = 6;
  o.threads = threads;
  o.keep_spectra = false;
  std::printf(
      "bench_fit: %zu Mach x %zu alpha = %.0f points, %zu k (incl. 0), %zu loads x %zu motions, 6 poles, "
      "%d threads, best of %d\n",
      s.mach.size(), s.alpha_deg.size(), npts, s.k.size(), s.loads.size(), s.motions.size(), threads, repeats);
  auto report = [&](const char* what, const Run& r) {
    std::printf(
        "  %-24s %7.3f s wall (%6.3f s CPU)  %7.3f ms/point  cost %.4g -> %.4g  max rel err %.3g -> %.3g  %d it  %s\n",
        what, r.best, r.cpu, 1e3 * r.best / npts, r.sum.initial_cost, r.sum.final_cost, r.sum.initial_max_rel_error,
        r.sum.final_max_rel_error, r.sum.iterations, r.sum.termination.c_str());
    if (!r.sum.final_poles.empty()) {
      std::printf("  %-24s poles", "");
      for (double g : r.sum.final_poles.front()) std::printf(" %.4g", g);
      std::printf("%s\n", r.sum.final_poles.size() > 1 ? " (first point)" : "");
    }
  };
  o.refine = false;
  report("fixed Bode poles", time_fit(s, o, repeats));
  o.refine = true;
  o.sharing = aerorom::PoleSharing::grid;
  Run g = time_fit(s, o, repeats);
  report("grid-shared refinement", g);
  o.sharing = aerorom::PoleSharing::point;
  report("per-point refinement", time_fit(s, o, repeats));
  std::printf("  target: grid-shared refinement <= 5 s on 2 cores: %s\n", g.best <= 5.0 ? "met" : "NOT met");
  return 0;
}
