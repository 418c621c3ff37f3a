// Q(0) of the rate columns (W1, D1) from the lowest data frequencies (schemas/spectra.md, "k = 0").
#pragma once
#include <cstddef>
#include <span>

namespace aerorom::spectral {

/// Data points used: the lowest min(kZeroFitPoints, available) data k.
inline constexpr std::size_t kZeroFitPoints = 3;

struct ZeroValue {
  double value = 0;  // Re Q(0)
  double sigma = 0;  // propagated 1-sigma
};

/// Re Q(0) from Re Q at data frequencies k (ascending, > 0) with 1-sigma uncertainties:
/// the weighted least-squares fit Re Q(ik) ~ a + b k^2 (Re Q(ik) is even in k for a real
/// system) over the lowest min(3, n) points, weights 1 / sigma^2, returning a and its
/// propagated sigma sqrt(sum c_i^2 sigma_i^2), a = sum c_i y_i. One point: a = y_1 (b = 0).
/// Sigmas are floored at 1e-3 x the largest of the points (a zero sigma would pin the fit);
/// all zero: equal weights. Throws aerorom::Error on empty or mismatched input.
ZeroValue extrapolate_real_to_zero(std::span<const double> k, std::span<const double> re,
                                   std::span<const double> sigma);

}  // namespace aerorom::spectral
