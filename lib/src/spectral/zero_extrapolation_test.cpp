// Q(0) of the rate columns: weighted a + b k^2 extrapolation (zero_extrapolation.hpp).
#include "spectral/zero_extrapolation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "aerorom/error.hpp"
#include "aerorom/theory.hpp"

namespace aerorom::spectral {
namespace {
constexpr double kPi = std::numbers::pi;
// Exact a + b k^2 data are reproduced to round-off.
constexpr double kExactTol = 1e-12;
// Exact thin-airfoil Re Q_cl,W1 = 2 pi Re C(k) is not analytic in k at 0 (Re C ~ 1 - pi |k| / 2):
// the even-in-k model carries a truncation bias, measured -4.3 % at k = 0.02, 0.05, 0.1 (the
// sample case's lowest three) and -3.2 % at 0.02, 0.04, 0.06. (The old two-point linear rule
// follows the |k| cusp better on exact data, but amplified the noise of the lowest k.)
constexpr double kThinAirfoilRelTol = 0.05;

double re_q(double k, Load l) { return thin_airfoil_q(k, l, Motion::W1).real(); }

TEST(SpectralZeroExtrapolation, ThinAirfoilRateColumns) {
  for (const std::vector<double>& ks : {std::vector<double>{0.02, 0.05, 0.1}, std::vector<double>{0.02, 0.04, 0.06}}) {
    std::vector<double> cl, cm, sg(ks.size(), 1e-4);
    for (double k : ks) cl.push_back(re_q(k, Load::cl)), cm.push_back(re_q(k, Load::cm));
    const auto zl = extrapolate_real_to_zero(ks, cl, sg), zm = extrapolate_real_to_zero(ks, cm, sg);
    std::printf("[ Q(0) ] k = %g, %g, %g: Q_cl,W1(0) = %.6f (2 pi = %.6f, rel error %.3g), Q_cm,W1(0) = %.9f\n", ks[0],
                ks[1], ks[2], zl.value, 2 * kPi, zl.value / (2 * kPi) - 1, zm.value);
    EXPECT_NEAR(zl.value, 2 * kPi, kThinAirfoilRelTol * 2 * kPi);
    EXPECT_NEAR(zm.value, -kPi / 4, kExactTol);  // Re Q_cm,W1 = -pi/4 at every k
  }
}

TEST(SpectralZeroExtrapolation, QuadraticReproducedAndSigmaPropagated) {
  const std::vector<double> k{0.02, 0.05, 0.1, 0.2};  // the 4th point is beyond the 3 used
  const double a = 7.5, b = -30.0;
  std::vector<double> y, s{0.3, 0.1, 0.05, 1e-6};
  for (double v : k) y.push_back(a + b * v * v);
  y[3] += 100;  // ignored
  const auto z = extrapolate_real_to_zero(k, y, s);
  EXPECT_NEAR(z.value, a, kExactTol * std::abs(a));
  // sigma = sqrt([(A^T W A)^-1]_00), W = diag(1 / s^2), over the lowest three points
  double s0 = 0, s2 = 0, s4 = 0;
  for (int i = 0; i < 3; ++i) {
    const double w = 1 / (s[i] * s[i]), k2 = k[i] * k[i];
    s0 += w, s2 += w * k2, s4 += w * k2 * k2;
  }
  EXPECT_NEAR(z.sigma, std::sqrt(s4 / (s0 * s4 - s2 * s2)), kExactTol * z.sigma);
  // Two points: through both; one point: the value itself.
  const auto z2 = extrapolate_real_to_zero(std::span(k).first(2), std::span(y).first(2), std::span(s).first(2));
  EXPECT_NEAR(z2.value, a, kExactTol * std::abs(a));
  const double c1 = k[1] * k[1] / (k[1] * k[1] - k[0] * k[0]), c2 = -k[0] * k[0] / (k[1] * k[1] - k[0] * k[0]);
  EXPECT_NEAR(z2.sigma, std::hypot(c1 * s[0], c2 * s[1]), kExactTol);
  const auto z1 = extrapolate_real_to_zero(std::span(k).first(1), std::span(y).first(1), std::span(s).first(1));
  EXPECT_EQ(z1.value, y[0]);
  EXPECT_EQ(z1.sigma, s[0]);
  // Zero sigmas (exact data): equal weights, zero propagated sigma.
  const std::vector<double> zs(4, 0.0);
  const auto ze = extrapolate_real_to_zero(k, y, zs);
  EXPECT_NEAR(ze.value, a, kExactTol * std::abs(a));
  EXPECT_EQ(ze.sigma, 0.0);
  EXPECT_THROW(extrapolate_real_to_zero({}, {}, {}), Error);
  EXPECT_THROW(extrapolate_real_to_zero(k, std::span(y).first(2), s), Error);
}

TEST(SpectralZeroExtrapolation, NoisyLowestPointIsDownWeighted) {
  // The sample case's failure: the lowest-k W1 value is poorly determined (separating W1 from W0
  // amplifies errors ~1/k). Lowest point off by 2 (its 1-sigma 2.3), the others accurate.
  const std::vector<double> k{0.02, 0.05, 0.1};
  const double a = 7.58, b = -20.0;
  std::vector<double> y;
  for (double v : k) y.push_back(a + b * v * v);
  y[0] -= 2.0;
  const std::vector<double> sig{2.3, 0.9, 0.45};
  const auto z = extrapolate_real_to_zero(k, y, sig);
  const auto u = extrapolate_real_to_zero(k, y, std::vector<double>{1.0, 1.0, 1.0});  // unweighted
  const double lin = (k[1] * y[0] - k[0] * y[1]) / (k[1] - k[0]);                     // the old rule
  std::printf("[ Q(0) ] noisy lowest k: weighted %.4f +- %.3f, unweighted %.4f, two-point linear %.4f (true %.2f)\n",
              z.value, z.sigma, u.value, lin, a);
  // Weighted, the bad point moves Q(0) by 2 x its coefficient (0.21 here: measured error 0.42, vs
  // 1.33 unweighted and 3.3 with the old two-point rule). Bound:
  constexpr double kDownWeightedTol = 0.5;
  EXPECT_LT(std::abs(z.value - a), kDownWeightedTol);
  EXPECT_LT(std::abs(z.value - a), 0.5 * std::abs(u.value - a));
  EXPECT_LT(std::abs(z.value - a), 0.25 * std::abs(lin - a));
  EXPECT_LT(std::abs(z.value - a), 2 * z.sigma);  // the error is within the propagated uncertainty
}

}  // namespace
}  // namespace aerorom::spectral
