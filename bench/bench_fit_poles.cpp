// Pole-placement benchmark: the grid-shared fit of a reference-size grid, 16 Mach (0.05..0.8) x
// 18 alpha (-4..20 deg, through stall) x 10 k (0.02..0.2), loads cl cm cd x motions W0 W1, with
// the default fit options. Reports where the refined poles sit against their bounds and what the
// fit summary says about each pole at a bound.
//
// Data: synthetic spectra in memory, not of Roger form. Attached flow: Theodorsen's C(k) with
// Prandtl-Glauert scaling and a slower circulatory lag at high Mach (C at k (1 + 0.8 M^2)).
// Stall: a Kirchhoff separation point f(alpha) = 1 - 0.95 / (1 + exp(-(|alpha| - alpha_s) / 1.5))
// with alpha_s = 14 - 10 M deg; static cl = 2 pi beta^-1 alpha ((1 + sqrt f) / 2)^2, the difference
// between the local static slope and the attached slope lagged as 1 / (1 + ik tau_f), tau_f = 5
// semichords (a pole at 0.2), plus a deep-stall vortex term lagged at 0.05. cd: a quadratic polar
// plus the separation drag, zero first-harmonic response at alpha = 0 (noise only there). Gaussian
// noise of 2e-4 on W0 and 2e-4 x 0.1 / k on W1 (the rate column's 1/k amplification), with the
// matching uncertainties.
// Variant "slow": the same plus a lag at gamma = 0.001 on cl/W0 (below the automatic gamma_min of
// kmin / 8 = 0.0025): there the data ask for a pole at the bound.
// Usage: bench_fit_poles [threads=2] [variant=base|slow]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

#include "aerorom/rfa.hpp"
#include "aerorom/theory.hpp"

namespace {
constexpr double kPi = 3.14159265358979323846;
using aerorom::cplx;

struct Flow {
  double slope_static, slope_attached;  // per rad, with Prandtl-Glauert
  double alpha_rad, sep;                // sep: 1 - f, the separated share
};

Flow flow(double M, double alpha_deg) {
  const double pg = 1.0 / std::sqrt(1.0 - M * M), as = 14.0 - 10.0 * M;
  auto cl_static = [&](double a) {
    const double f = 1.0 - 0.95 / (1.0 + std::exp(-(std::abs(a) - as) / 1.5));
    const double r = (1.0 + std::sqrt(f)) / 2;
    return 2 * kPi * pg * a * kPi / 180 * r * r;
  };
  const double h = 1e-4;  // deg
  const double f = 1.0 - 0.95 / (1.0 + std::exp(-(std::abs(alpha_deg) - as) / 1.5));
  const double r = (1.0 + std::sqrt(f)) / 2;
  return {(cl_static(alpha_deg + h) - cl_static(alpha_deg - h)) / (2 * h * kPi / 180), 2 * kPi * pg * r * r,
          alpha_deg * kPi / 180, 1.0 - f};
}

aerorom::Spectra synthetic(bool slow) {
  using namespace aerorom;
  Spectra s;
  s.case_name = slow ? "bench-pole-placement-slow" : "bench-pole-placement";
  for (int i = 0; i < 16; ++i) s.mach.push_back(0.05 + 0.05 * i);
  for (int j = 0; j < 18; ++j) s.alpha_deg.push_back(-4.0 + 24.0 * j / 17.0);
  s.k.push_back(0.0);
  for (int q = 1; q <= 10; ++q) s.k.push_back(0.02 * q);
  s.loads = {Load::cl, Load::cm, Load::cd};
  s.motions = {Motion::W0, Motion::W1};
  s.Q = NdArray<cplx>({16, 18, s.k.size(), 3, 2});
  s.uncertainty = NdArray<double>(s.Q.shape, 0.0);
  std::mt19937 gen(11);
  std::normal_distribution<double> nd(0.0, 1.0);
  constexpr double kNoise = 2e-4, kTauF = 5.0, kVortex = 0.05, kSlow = 0.001;
  for (std::size_t i = 0; i < 16; ++i)
    for (std::size_t j = 0; j < 18; ++j) {
      const double M = s.mach[i], a = s.alpha_deg[j], pg = 1.0 / std::sqrt(1.0 - M * M);
      const Flow fl = flow(M, a);
      const double dsep = fl.slope_static - fl.slope_attached;  // separation's share of the slope
      const double vortex = 0.3 * fl.sep * fl.sep;              // deep-stall vortex lift, per rad
      for (std::size_t q = 0; q < s.k.size(); ++q) {
        const double k = s.k[q];
        const cplx ik(0, k), C = theodorsen(k * (1.0 + 0.8 * M * M));
        const cplx lag_f = 1.0 / (1.0 + ik * kTauF), lag_v = kVortex / (ik + kVortex);
        const cplx sep_l = dsep * lag_f + vortex * (lag_v - 1.0);
        cplx q_cl0 = fl.slope_attached * C + sep_l + kPi * ik;
        if (slow) q_cl0 += 0.05 * fl.slope_attached * (kSlow / (ik + kSlow) - 1.0);
        const cplx q_cl1 = fl.slope_attached * C + kPi / 2 * ik;
        const cplx q_cm0 = -kPi / 4 * ik * pg - 0.12 * sep_l;
        const cplx q_cm1 = -kPi / 4 - 3 * kPi / 16 * ik * pg;
        const cplx q_cd0 = 2 * 0.4 * fl.alpha_rad * C + fl.alpha_rad * sep_l;
        const cplx q_cd1 = 0.05 * fl.alpha_rad * ik;
        const cplx v[3][2] = {{q_cl0, q_cl1}, {q_cm0, q_cm1}, {q_cd0, q_cd1}};
        for (std::size_t l = 0; l < 3; ++l)
          for (std::size_t h = 0; h < 2; ++h) {
            const double sg = q == 0 ? 0.0 : (h == 0 ? kNoise : kNoise * 0.1 / k);
            s.Q(i, j, q, l, h) = v[l][h] + cplx(sg * nd(gen), sg * nd(gen)) / std::sqrt(2.0);
            s.uncertainty(i, j, q, l, h) = sg;
          }
      }
    }
  return s;
}
}  // namespace

int main(int argc, char** argv) {
  const int threads = argc > 1 ? std::atoi(argv[1]) : 2;
  const std::string variant = argc > 2 ? argv[2] : "base";
  if (threads < 1 || threads > 256 || (variant != "base" && variant != "slow")) {
    std::fprintf(stderr, "usage: bench_fit_poles [threads=2] [variant=base|slow]\n");
    return 2;
  }
  const aerorom::Spectra s = synthetic(variant == "slow");
  aerorom::FitOptions o;
  o.threads = threads;
  {
    aerorom::FitSummary sum;
    const auto t0 = std::chrono::steady_clock::now();
    aerorom::fit(s, o, &sum);
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const auto [lo, hi] = sum.poles_at_bounds();
    std::printf("variant %s, default options (%d threads): %zu poles in [%.4g, %.4g], %s, %d iterations, %.2f s\n",
                variant.c_str(), threads, sum.final_poles.at(0).size(), sum.gamma_min, sum.gamma_max,
                sum.termination.c_str(), sum.iterations, sec);
    std::printf("  poles:");
    for (double g : sum.final_poles.at(0)) std::printf(" %.4g", g);
    std::printf("\n  at gamma_min %zu, at gamma_max %zu; within 2 sigma %.1f %%, max relative error %.3g\n", lo, hi,
                100 * sum.within_2sigma, sum.final_max_rel_error);
    for (const auto& [e, c] : sum.noise_only) std::printf("  noise only: %s at %zu grid points\n", e.c_str(), c);
    for (const auto& [l, c] : sum.quasi_steady) std::printf("  quasi-steady: %s at %zu grid points\n", l.c_str(), c);
    for (const auto& t : sum.notes) std::printf("  note: %s\n", t.c_str());
    for (const auto& t : sum.warnings) std::printf("  warning: %s\n", t.c_str());
  }
  return 0;
}
