// Programmatic model tables with known poles, coefficients and static polars, for the rom tests
// (section_rom_test.cpp, capi_test.cpp). Test-only header.
#pragma once
#include <array>
#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "aerorom/model.hpp"
#include "table/test_model.hpp"

namespace aerorom::romtest {

constexpr double kPi = std::numbers::pi;

/// Analytic, bilinear-in-(M, alpha), linear-in-delta static polars of the synthetic model:
/// f_s[l] = a_l(M) + s_l(M) alpha_rad + d_l(M) delta_c. PCHIP reproduces them exactly
/// (linear data along every axis), so the tests can compare with these formulas.
inline double polar_offset(int l, double M) { return std::array{0.1, -0.02, 0.008}[l] * (1 + 0.5 * M); }
inline double polar_slope(int l, double M) { return std::array{2 * kPi, -0.1, 0.05}[l] / std::sqrt(1 - M * M); }
inline double polar_dslope(int l, double M) { return std::array{12.0, -2.5, 0.6}[l] * (1 + M); }
inline double polar(int l, double M, double alpha_rad, double delta_c) {
  return polar_offset(l, M) + polar_slope(l, M) * alpha_rad + polar_dslope(l, M) * delta_c;
}

/// Synthetic microflap model: Mach {0.3, 0.5}, alpha {-4, 0, 4, 8} deg, loads cl cm cd, motions
/// W0 W1 D0, 3 grid-shared poles. Coefficients vary with (M, alpha); the C0 columns of W0 and D0
/// equal the polar slopes (C0 = Q(0), as the fit imposes), so the nonlinear and linear forms
/// share their linearisation at alpha = delta = 0.
inline ModelData synthetic_model(std::vector<double> poles = {0.05, 0.2, 0.6}) {
  ModelData m = table_testing::model_frame("synthetic", "test", 0.5, 340.0, {0.3, 0.5}, {-4, 0, 4, 8}, poles);
  const std::size_t nM = 2, nA = 4, nP = poles.size(), nT = nP + 2;
  constexpr std::size_t nL = 3, nH = 3;
  for (std::size_t i = 0; i < nM; ++i)
    for (std::size_t j = 0; j < nA; ++j) {
      for (std::size_t t = 0; t < nT; ++t)
        for (std::size_t l = 0; l < nL; ++l)
          for (std::size_t h = 0; h < nH; ++h) {
            double c;
            if (t == 0 && h == 0) c = polar_slope(static_cast<int>(l), m.mach[i]);
            else if (t == 0 && h == 2) c = polar_dslope(static_cast<int>(l), m.mach[i]);
            else {
              // deterministic "random" base value in [-1, 1], scheduled with M and alpha
              const double base = std::sin(1.7 + 3.1 * static_cast<double>(t) + 1.3 * static_cast<double>(l) +
                                           0.7 * static_cast<double>(h) + 0.1 * static_cast<double>(t * l * h));
              c = base * (1 + 0.3 * m.mach[i]) * (1 + 0.02 * m.alpha_deg[j]);
            }
            m.coefficients(i, j, t, l, h) = c;
          }
    }
  auto& s = m.statics;
  s.mach = {0.3, 0.5};
  s.alpha_deg = {-6, -3, 0, 3, 6, 9};
  s.delta = {0, 0.01, 0.02};
  s.loads = {Load::cd, Load::cl, Load::cm};  // deliberately not the model order
  s.values = NdArray<double>({2, 6, 3, 3});
  for (std::size_t i = 0; i < 2; ++i)
    for (std::size_t j = 0; j < 6; ++j)
      for (std::size_t d = 0; d < 3; ++d)
        for (std::size_t l = 0; l < 3; ++l) {
          const int load = static_cast<int>(s.loads[l]);  // cl=0, cm=1, cd=2
          s.values(i, j, d, l) = polar(load, s.mach[i], s.alpha_deg[j] * kPi / 180, s.delta[d]);
        }
  return m;
}

/// Q~(ik) of the Roger model at one grid point: Q[l][h].
inline std::vector<std::vector<std::complex<double>>> roger_q(const ModelData& m, std::size_t iM, std::size_t iA,
                                                              double k) {
  const std::size_t nL = m.loads.size(), nH = m.motions.size(), nP = static_cast<std::size_t>(m.n_poles);
  std::vector<std::vector<std::complex<double>>> q(nL, std::vector<std::complex<double>>(nH));
  const std::complex<double> ik(0, k);
  for (std::size_t l = 0; l < nL; ++l)
    for (std::size_t h = 0; h < nH; ++h) {
      std::complex<double> v = m.coefficients(iM, iA, 0, l, h) + m.coefficients(iM, iA, 1, l, h) * ik;
      for (std::size_t p = 0; p < nP; ++p) v += ik / (ik + m.poles(iM, iA, p)) * m.coefficients(iM, iA, p + 2, l, h);
      q[l][h] = v;
    }
  return q;
}

}  // namespace aerorom::romtest
