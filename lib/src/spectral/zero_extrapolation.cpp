// Weighted a + b k^2 extrapolation of Re Q to k = 0 (zero_extrapolation.hpp).
#include "spectral/zero_extrapolation.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "aerorom/error.hpp"

namespace aerorom::spectral {
namespace {
constexpr double kSigmaFloor = 1e-3;  // sigma floor, fraction of the largest sigma of the points
}

ZeroValue extrapolate_real_to_zero(std::span<const double> k, std::span<const double> re,
                                   std::span<const double> sigma) {
  if (k.empty() || re.size() != k.size() || sigma.size() != k.size())
    throw Error("extrapolate_real_to_zero: need as many k, values and sigmas, at least one");
  const std::size_t n = std::min(kZeroFitPoints, k.size());
  if (n == 1) return {re[0], sigma[0]};
  double smax = 0;
  for (std::size_t i = 0; i < n; ++i) smax = std::max(smax, std::isfinite(sigma[i]) ? sigma[i] : 0.0);
  // a non-finite sigma counts as the largest finite one
  const auto finite_sigma = [&](std::size_t i) { return std::isfinite(sigma[i]) ? sigma[i] : smax; };
  const auto N = static_cast<Eigen::Index>(n);
  Eigen::MatrixXd A(N, 2);
  Eigen::VectorXd w(N);  // sqrt of the weights, 1 / sigma
  for (Eigen::Index i = 0; i < N; ++i) {
    const auto u = static_cast<std::size_t>(i);
    A(i, 0) = 1.0;
    A(i, 1) = k[u] * k[u];
    w(i) = smax > 0 ? 1.0 / std::max(finite_sigma(u), kSigmaFloor * smax) : 1.0;
  }
  // a = c^T y with c^T = first row of (W A)^+ W: solve (W A) X = W for X (2 x n).
  const Eigen::MatrixXd WA = w.asDiagonal() * A;
  const Eigen::MatrixXd X = WA.colPivHouseholderQr().solve(Eigen::MatrixXd(w.asDiagonal()));
  ZeroValue z;
  double var = 0;
  for (Eigen::Index i = 0; i < N; ++i) {
    const auto u = static_cast<std::size_t>(i);
    z.value += X(0, i) * re[u];
    var += std::pow(X(0, i) * finite_sigma(u), 2);
  }
  z.sigma = std::sqrt(var);
  return z;
}

}  // namespace aerorom::spectral
