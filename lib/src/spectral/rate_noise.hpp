// Noise amplification of the rate columns (W1, D1) at the lowest data k, for the reports of fit and
// inspect: W1 is separated from W0 through ~1/k (pitch and plunge differ by ik W1), so the runs'
// W0 error shows in W1 amplified ~1/kmin. Header only (spectra in, figures out).
#pragma once
#include <fmt/format.h>

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "aerorom/spectra.hpp"

namespace aerorom::spectral {

struct RateNoise {
  std::string entry, reference;  // "cl/W1", "cl/W0"
  double k = 0;                  // the lowest data k > 0
  double ratio = 0;              // max over the grid of sigma(entry) / sigma(reference) at k
};

/// Per load and rate column present with its static column; empty without uncertainties.
inline std::vector<RateNoise> rate_noise(const Spectra& s) {
  std::vector<RateNoise> out;
  if (s.uncertainty.shape != s.Q.shape || s.k.size() < 2) return out;
  auto col = [&](Motion m) {
    return static_cast<std::size_t>(std::find(s.motions.begin(), s.motions.end(), m) - s.motions.begin());
  };
  for (auto [rate, stat] : {std::pair{Motion::W1, Motion::W0}, std::pair{Motion::D1, Motion::D0}}) {
    const std::size_t hr = col(rate), hs = col(stat);
    if (hr == s.motions.size() || hs == s.motions.size()) continue;
    for (std::size_t l = 0; l < s.loads.size(); ++l) {
      double ratio = 0;
      for (std::size_t i = 0; i < s.mach.size(); ++i)
        for (std::size_t a = 0; a < s.alpha_deg.size(); ++a)
          if (const double d = s.uncertainty(i, a, 1, l, hs); d > 0)
            ratio = std::max(ratio, s.uncertainty(i, a, 1, l, hr) / d);
      if (ratio > 0)
        out.push_back({fmt::format("{}/{}", name(s.loads[l]), name(rate)),
                       fmt::format("{}/{}", name(s.loads[l]), name(stat)), s.k[1], ratio});
    }
  }
  return out;
}

/// One report line: "cl/W1 noise at k = 0.02: 48 x that of cl/W0 (~1/k = 50: ...)".
inline std::string rate_noise_line(const RateNoise& r) {
  return fmt::format(
      "{} noise at k = {:g}: {:.3g} x that of {} (~1/k = {:.3g}: the runs' error, amplified by the "
      "separation of the rate column; larger motion amplitudes or more cycles lower it)",
      r.entry, r.k, r.ratio, r.reference, 1 / r.k);
}

}  // namespace aerorom::spectral
