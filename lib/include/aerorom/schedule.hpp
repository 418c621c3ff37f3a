// Shape-preserving PCHIP (Fritsch-Carlson; R3.24-3.30) in 1-D and tensor-product 2-D/3-D.
#pragma once
#include <cstddef>
#include <span>
#include <vector>

namespace aerorom {

/// Node slopes d_k: 0 at local extrema / sign changes, weighted harmonic mean otherwise
/// (equal-spacing reduces to 1/d = (1/delta_{k-1} + 1/delta_k)/2), one-sided 3-point ends
/// (shape-preserving, as Fritsch-Carlson / MATLAB pchip).
std::vector<double> pchip_slopes(std::span<const double> x, std::span<const double> y);

/// Where a query falls on an axis: interval i (x[i] <= q <= x[i+1]) and local coordinate;
/// clamped = true when q was outside [x.front(), x.back()] and was clamped.
struct AxisPos {
  std::size_t i = 0;
  double s = 0, h = 1;  // s = q - x[i], h = x[i+1] - x[i]
  bool clamped = false;
};
AxisPos locate(std::span<const double> x, double q);

/// Evaluate the PCHIP interpolant through (x, y) at q (clamped to the axis range).
double pchip_eval(std::span<const double> x, std::span<const double> y, double q);

/// Hermite basis weights at a located position: value = w0*y[i] + w1*y[i+1] + w2*d[i] + w3*d[i+1].
struct HermiteWeights { double w[4]; };
HermiteWeights hermite_weights(const AxisPos& p);

}  // namespace aerorom
