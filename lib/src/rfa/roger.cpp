// Roger basis, Bode-style initial poles and the scheduled frequency response of a model table.
#include <algorithm>
#include <cmath>

#include "aerorom/error.hpp"
#include "aerorom/rfa.hpp"
#include "aerorom/schedule.hpp"

namespace aerorom {

std::vector<cplx> roger_basis(double k, std::span<const double> poles) {
  std::vector<cplx> b(poles.size() + 2);
  const cplx s(0.0, k);
  b[0] = 1.0;
  b[1] = s;
  for (std::size_t n = 0; n < poles.size(); ++n) b[2 + n] = s / (s + poles[n]);
  return b;
}

cplx roger_eval(double k, std::span<const double> poles, std::span<const double> coeffs) {
  if (coeffs.size() != poles.size() + 2)
    throw Error("roger_eval: " + std::to_string(coeffs.size()) + " coefficients given for " +
                std::to_string(poles.size()) + " poles (need poles + 2)");
  const cplx s(0.0, k);
  cplx q = coeffs[0] + coeffs[1] * s;
  for (std::size_t n = 0; n < poles.size(); ++n) q += coeffs[2 + n] * s / (s + poles[n]);
  return q;
}

std::vector<double> bode_poles(int n, double kmin, double kmax) {
  if (n < 1) throw Error("bode_poles: the number of poles must be >= 1 (got " + std::to_string(n) + ")");
  if (!(kmin > 0) || !(kmax > kmin))
    throw Error("bode_poles: the data band needs 0 < kmin < kmax (got " + std::to_string(kmin) + ", " +
                std::to_string(kmax) + ")");
  constexpr double kBelow = 0.75;  // pole below the band: 0.75 kmin (reference: 0.015 for 0.02)
  constexpr double kAbove = 1.75;  // pole above the band: 1.75 kmax (reference: 0.35 for 0.2)
  if (n == 1) return {std::sqrt(kmin * kmax)};
  std::vector<double> p;
  p.push_back(kBelow * kmin);
  const double h = (kmax - kmin) / (n - 1);
  for (int j = 1; j <= n - 2; ++j) p.push_back(kmin + j * h);
  p.push_back(kAbove * kmax);
  return p;
}

namespace {
// Tensor-product PCHIP of one series v[iM][iA] at (mach, alpha); single-node axes are constant.
double schedule2(std::span<const double> mach, std::span<const double> alpha,
                 const std::vector<double>& v, double qm, double qa) {
  const std::size_t nm = mach.size(), na = alpha.size();
  std::vector<double> u(nm);
  for (std::size_t i = 0; i < nm; ++i) {
    std::span<const double> row(v.data() + i * na, na);
    u[i] = na == 1 ? row[0] : pchip_eval(alpha, row, qa);
  }
  return nm == 1 ? u[0] : pchip_eval(mach, u, qm);
}
}  // namespace

FrequencyResponse frequency_response(const ModelData& m, double mach, double alpha_deg,
                                     std::span<const double> k) {
  const std::size_t nm = m.mach.size(), na = m.alpha_deg.size();
  const std::size_t nl = m.loads.size(), nh = m.motions.size();
  const std::size_t np = static_cast<std::size_t>(m.n_poles);
  if (nm == 0 || na == 0) throw Error("frequency_response: the model has an empty grid");
  if (m.coefficients.shape != std::vector<std::size_t>{nm, na, np + 2, nl, nh} ||
      m.poles.shape != std::vector<std::size_t>{nm, na, np})
    throw Error("frequency_response: model arrays do not match its grid, loads, motions and poles");
  FrequencyResponse r;
  r.k.assign(k.begin(), k.end());
  r.loads = m.loads;
  r.motions = m.motions;
  r.clamped = mach < m.mach.front() || mach > m.mach.back() || alpha_deg < m.alpha_deg.front() ||
              alpha_deg > m.alpha_deg.back();
  std::vector<double> series(nm * na);
  auto gather = [&](auto&& at) {
    for (std::size_t i = 0; i < nm; ++i)
      for (std::size_t j = 0; j < na; ++j) series[i * na + j] = at(i, j);
    return schedule2(m.mach, m.alpha_deg, series, mach, alpha_deg);
  };
  r.poles.resize(np);
  for (std::size_t n = 0; n < np; ++n) r.poles[n] = gather([&](std::size_t i, std::size_t j) { return m.poles(i, j, n); });
  NdArray<double> c({np + 2, nl, nh});
  for (std::size_t t = 0; t < np + 2; ++t)
    for (std::size_t l = 0; l < nl; ++l)
      for (std::size_t h = 0; h < nh; ++h)
        c(t, l, h) = gather([&](std::size_t i, std::size_t j) { return m.coefficients(i, j, t, l, h); });
  r.Q = NdArray<cplx>({k.size(), nl, nh});
  std::vector<double> ce(np + 2);
  for (std::size_t l = 0; l < nl; ++l)
    for (std::size_t h = 0; h < nh; ++h) {
      for (std::size_t t = 0; t < np + 2; ++t) ce[t] = c(t, l, h);
      for (std::size_t q = 0; q < k.size(); ++q) r.Q(q, l, h) = roger_eval(k[q], r.poles, ce);
    }
  return r;
}

}  // namespace aerorom
