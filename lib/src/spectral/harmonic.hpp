// Harmonic analysis of one periodic run (design §6), on plain sample vectors.
// Convention: signal(t) ~ mean + Re(sum_n X_n e^{i n w t}), so X_n = a_n - i b_n for
// a_n cos(n w t) + b_n sin(n w t). Time steps need not be uniform (least-squares fits, not DFTs).
#pragma once
#include <array>
#include <span>
#include <string>
#include <vector>

#include "aerorom/types.hpp"

namespace aerorom::spectral {

inline constexpr int kHarmonics = 5;  // fundamental + harmonics 2..5

struct HarmonicOptions {
  double cycle_tolerance = 0.02;  // relative cycle-to-cycle change of the load fundamentals
  bool allow_transient = false;   // last two cycles disagree: warning instead of NumericError
  bool fit_transient = true;      // fit and remove c*exp(-(t - t0)/tau) from each load
  int min_cycles = 2;             // fewer whole cycles: InputError
};

/// Complex amplitudes of one signal over the kept cycles.
struct SignalAmplitude {
  double mean = 0;
  std::array<cplx, kHarmonics> X{};  // X[0] = fundamental, X[n-1] = harmonic n
  double sigma_fit = 0;              // 1-sigma of |X[0] error| from the residual noise of the fit
  double sigma_scatter = 0;          // standard error of X[0] from cycle-to-cycle scatter
  double sigma = 0;                  // combined: max(sigma_fit, sigma_scatter) (scatter already holds the noise)
  double residual_rms = 0;           // rms of the fit residual
  bool transient_removed = false;
  double transient_amplitude = 0, transient_tau = 0;  // c and tau of the removed term (s)
};

struct RunAnalysis {
  int cycles_total = 0;
  int cycles_used = 0;
  double cycle_residual = 0;   // max relative change between consecutive kept cycles
  double last_two_change = 0;  // relative change between the last two cycles
  bool periodic = true;
  bool transient_fitted = false;
  double nonlinearity = 0;  // max over loads of |harmonics 2..5| / |fundamental|
  std::vector<SignalAmplitude> motions, loads;
  std::string note;
};

/// Analyse one run. `file` is used in error messages. t must be strictly increasing (the readers
/// check this). Throws InputError (too few cycles / samples per cycle) and NumericError (not
/// periodic, unless allow_transient).
RunAnalysis analyze_run(const std::string& file, std::span<const double> t, double omega,
                        const std::vector<std::span<const double>>& motions,
                        const std::vector<std::span<const double>>& loads, const HarmonicOptions& opt);

/// Least-squares fit of mean + sum_{n<=nh} (a_n cos n w t + b_n sin n w t) over all samples given
/// (exposed for tests). Returns {mean, X_1..X_nh} and the rms residual.
struct HarmonicFit {
  double mean = 0;
  std::vector<cplx> X;
  double residual_rms = 0;
};
HarmonicFit fit_harmonics(std::span<const double> t, std::span<const double> y, double omega, int nh);

}  // namespace aerorom::spectral
