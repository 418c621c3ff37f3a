// Internals of the fit exposed to its unit tests only.
#pragma once
#include <vector>

#include "aerorom/rfa.hpp"

namespace aerorom::detail {
/// Largest difference between the analytic variable-projection Jacobian and the Ceres autodiff
/// Jacobian through the dense solve (relative to the largest Jacobian entry), and between their
/// residuals, over every grid point of `s` at the given poles.
double jacobian_mismatch(const Spectra& s, const FitOptions& o, const std::vector<double>& poles);
}  // namespace aerorom::detail
