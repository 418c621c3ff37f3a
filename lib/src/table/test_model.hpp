// Test fixture (tests only): a small, fully populated ModelData with known smooth content.
#pragma once
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "aerorom/model.hpp"

namespace aerorom::table_testing {

/// Coefficient value used by make_test_model: smooth in (M, alpha), distinct per index.
inline double test_coefficient(double M, double a_deg, std::size_t t, std::size_t l, std::size_t h) {
  return (1.0 + 0.1 * static_cast<double>(t) + 0.01 * static_cast<double>(l * 4 + h)) * (1.0 + M * M) *
             std::cos(0.05 * a_deg) +
         0.02 * static_cast<double>(t + l + h) * a_deg;
}
inline double test_static(double M, double a_deg, double d, std::size_t l) {
  const double a = a_deg * M_PI / 180;
  const double beta = std::sqrt(1 - M * M);
  return (l == 0 ? 2 * M_PI * a / beta : l == 1 ? -0.01 * a : 0.008 + 0.1 * a * a) + (l + 1) * 10 * d;
}

/// Spectra on the model's grid, loads and motions at the data frequencies k (k[0] = 0): Q zero,
/// uncertainty `sigma`, condition 3; the caller fills Q.
inline Spectra spectra_on_grid(const ModelData& m, std::vector<double> k, double sigma = 1e-4) {
  Spectra sp;
  sp.mach = m.mach;
  sp.alpha_deg = m.alpha_deg;
  sp.k = std::move(k);
  sp.loads = m.loads;
  sp.motions = m.motions;
  const std::vector<std::size_t> shape{sp.mach.size(), sp.alpha_deg.size(), sp.k.size(), sp.loads.size(),
                                       sp.motions.size()};
  sp.Q = NdArray<cplx>(shape);
  sp.uncertainty = NdArray<double>(shape, sigma);
  sp.condition = NdArray<double>({sp.mach.size(), sp.alpha_deg.size(), sp.k.size()}, 3.0);
  return sp;
}

/// The frame of a test model (tests of table and rom): a microflap at 0.94 c, the (M, alpha)
/// grid, loads cl cm cd, motions W0 W1 D0, one grid-shared pole set at every point, and zero
/// coefficients and error maps of the matching shapes; the caller fills the values.
inline ModelData model_frame(std::string case_name, std::string airfoil, double chord_m, double speed_of_sound_mps,
                             std::vector<double> mach, std::vector<double> alpha_deg,
                             const std::vector<double>& poles) {
  ModelData m;
  m.case_name = std::move(case_name);
  m.airfoil = std::move(airfoil);
  m.control_surface = aerorom::ControlSurfaceType::microflap;
  m.control_x_c = 0.94;
  m.chord_m = chord_m;
  m.speed_of_sound_mps = speed_of_sound_mps;
  m.mach = std::move(mach);
  m.alpha_deg = std::move(alpha_deg);
  m.loads = {Load::cl, Load::cm, Load::cd};
  m.motions = {Motion::W0, Motion::W1, Motion::D0};
  m.sharing = PoleSharing::grid;
  m.n_poles = static_cast<int>(poles.size());
  const std::size_t nM = m.mach.size(), nA = m.alpha_deg.size(), nP = poles.size(), nL = 3, nH = 3;
  m.poles = NdArray<double>({nM, nA, nP});
  for (std::size_t i = 0; i < nM; ++i)
    for (std::size_t j = 0; j < nA; ++j)
      for (std::size_t p = 0; p < nP; ++p) m.poles(i, j, p) = poles[p];
  m.coefficients = NdArray<double>({nM, nA, nP + 2, nL, nH});
  m.max_rel_error = NdArray<double>({nM, nA, nL, nH});
  m.rms_rel_error = NdArray<double>({nM, nA, nL, nH});
  return m;
}

inline ModelData make_test_model(bool with_spectra = true) {
  ModelData m = model_frame("unit-test", "NACA 0012", 0.27, 340.3, {0.3, 0.45, 0.6, 0.7}, {-2, 0, 2, 5, 10},
                            {0.015, 0.09, 0.35});
  const std::size_t nM = 4, nA = 5, nP = 3, nL = 3, nH = 3;
  for (std::size_t i = 0; i < nM; ++i)
    for (std::size_t j = 0; j < nA; ++j) {
      for (std::size_t t = 0; t < nP + 2; ++t)
        for (std::size_t l = 0; l < nL; ++l)
          for (std::size_t h = 0; h < nH; ++h)
            m.coefficients(i, j, t, l, h) = test_coefficient(m.mach[i], m.alpha_deg[j], t, l, h);
      for (std::size_t l = 0; l < nL; ++l)
        for (std::size_t h = 0; h < nH; ++h) {
          m.max_rel_error(i, j, l, h) = 1e-4 * static_cast<double>(1 + i + 2 * j + l + h);
          m.rms_rel_error(i, j, l, h) = 0.4 * m.max_rel_error(i, j, l, h);
        }
    }
  m.max_rel_error(2, 3, 1, 0) = 0.031;  // the worst entry: M = 0.6, alpha = 5, cm / W0
  auto& s = m.statics;
  s.mach = m.mach;
  s.alpha_deg = {-4, -2, 0, 2, 4, 6, 8, 10, 12};
  s.delta = {0.0, 0.0075, 0.015};
  s.loads = {Load::cl, Load::cm, Load::cd};
  s.values = NdArray<double>({nM, s.alpha_deg.size(), s.delta.size(), 3});
  for (std::size_t i = 0; i < nM; ++i)
    for (std::size_t j = 0; j < s.alpha_deg.size(); ++j)
      for (std::size_t d = 0; d < s.delta.size(); ++d)
        for (std::size_t l = 0; l < 3; ++l)
          s.values(i, j, d, l) = test_static(s.mach[i], s.alpha_deg[j], s.delta[d], l);
  m.provenance = {{"fit_options", R"({"poles":3,"pole_sharing":"grid"})"},
                  {"source_manifest", "sample_cfd/case.json"},
                  {"source_manifest_sha256", std::string(64, 'a')},
                  {"fit_termination", "CONVERGENCE"}};
  if (with_spectra) {
    Spectra sp = spectra_on_grid(m, {0, 0.05, 0.1, 0.2});
    for (std::size_t n = 0; n < sp.Q.size(); ++n)
      sp.Q.data[n] = cplx(0.1 * static_cast<double>(n % 17), -0.01 * static_cast<double>(n % 5));
    sp.created = "2024-05-01T12:00:00Z";
    sp.ingest_options = R"({"tolerance":0.02})";
    sp.source_manifest = "sample_cfd/case.json";
    sp.source_manifest_sha256 = std::string(64, 'a');
    m.spectra = sp;
  }
  return m;
}

}  // namespace aerorom::table_testing
