// The benchmark model shared by bench_step and bench_schedule: 6 poles, 3 loads (cl cm cd),
// 3 motions (W0 W1 D0, microflap), seed-size grid 16 Mach x 18 alpha, static polars over
// (M, alpha, delta) with 4 deltas. Smooth synthetic values (no fit), so lookups are realistic.
#pragma once

#include <cmath>
#include <cstddef>

#include "aerorom/model.hpp"

namespace aerorom::bench {

inline ModelData bench_model() {
  ModelData m;
  m.case_name = "bench";
  m.control_surface = aerorom::ControlSurfaceType::microflap;
  m.chord_m = 0.27;
  m.speed_of_sound_mps = 340.3;
  for (int i = 0; i < 16; ++i) m.mach.push_back(0.3 + 0.4 * i / 15.0);
  for (int j = 0; j < 18; ++j) m.alpha_deg.push_back(-2 + 12.0 * j / 17.0);
  m.loads = {Load::cl, Load::cm, Load::cd};
  m.motions = {Motion::W0, Motion::W1, Motion::D0};
  m.n_poles = 6;
  const std::size_t nM = 16, nA = 18, nP = 6, nT = 8;
  const double poles[6] = {0.01, 0.03, 0.07, 0.12, 0.2, 0.35};
  m.poles = NdArray<double>({nM, nA, nP});
  m.coefficients = NdArray<double>({nM, nA, nT, 3, 3});
  for (std::size_t i = 0; i < nM; ++i)
    for (std::size_t j = 0; j < nA; ++j) {
      for (std::size_t p = 0; p < nP; ++p) m.poles(i, j, p) = poles[p];
      for (std::size_t t = 0; t < nT; ++t)
        for (std::size_t l = 0; l < 3; ++l)
          for (std::size_t h = 0; h < 3; ++h)
            m.coefficients(i, j, t, l, h) = std::sin(1.0 + t + 2.0 * l + 3.0 * h + 0.1 * i + 0.05 * j);
    }
  auto& s = m.statics;
  s.mach = m.mach;
  s.alpha_deg = m.alpha_deg;
  s.delta = {0, 0.005, 0.01, 0.015};
  s.loads = m.loads;
  s.values = NdArray<double>({nM, nA, 4, 3});
  for (std::size_t i = 0; i < nM; ++i)
    for (std::size_t j = 0; j < nA; ++j)
      for (std::size_t d = 0; d < 4; ++d)
        for (std::size_t l = 0; l < 3; ++l)
          s.values(i, j, d, l) = std::tanh(0.1 * s.alpha_deg[j]) * (1 + 0.1 * l) /
                                     std::sqrt(1 - s.mach[i] * s.mach[i]) +
                                 5 * s.delta[d];
  m.max_rel_error = NdArray<double>({nM, nA, 3, 3});
  m.rms_rel_error = NdArray<double>({nM, nA, 3, 3});
  return m;
}

}  // namespace aerorom::bench
