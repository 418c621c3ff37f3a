#include "aerorom/theory.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "aerorom/error.hpp"

using namespace aerorom;

// Tabulated values of Theodorsen's function (Bisplinghoff, Ashley & Halfman, Table 5-1), 4 digits.
constexpr double kTableTol = 1e-4;

TEST(Theory, TheodorsenMatchesTable) {
  EXPECT_EQ(theodorsen(0.0), cplx(1.0, 0.0));
  EXPECT_NEAR(theodorsen(0.1).real(), 0.8319, kTableTol);
  EXPECT_NEAR(theodorsen(0.1).imag(), -0.1723, kTableTol);
  EXPECT_NEAR(theodorsen(0.2).real(), 0.7276, kTableTol);
  EXPECT_NEAR(theodorsen(0.2).imag(), -0.1886, kTableTol);
  EXPECT_NEAR(theodorsen(1.0).real(), 0.5394, kTableTol);
  EXPECT_NEAR(theodorsen(1.0).imag(), -0.1003, kTableTol);
  EXPECT_THROW(theodorsen(-1.0), Error);
}

TEST(Theory, ThinAirfoilQuasiSteadyLimits) {
  constexpr double pi = std::numbers::pi;
  EXPECT_NEAR(std::abs(thin_airfoil_q(0, Load::cl, Motion::W0) - 2 * pi), 0, 1e-15);
  EXPECT_NEAR(std::abs(thin_airfoil_q(0, Load::cm, Motion::W1) + pi / 4), 0, 1e-15);
  EXPECT_NEAR(std::abs(thin_airfoil_q(0.1, Load::cm, Motion::W0) - cplx(0, -pi / 40)), 0, 1e-15);
  EXPECT_THROW(thin_airfoil_q(0.1, Load::cd, Motion::W0), Error);
}
