// Targets and weights of the Roger fit (design §4): the spectra validated and each grid point
// prepared for the least-squares solves (C0 imposed, entry scales, noise-aware weights).
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "aerorom/error.hpp"
#include "rfa/fit_setup.hpp"

namespace aerorom::fitting {
namespace {

constexpr double kKMatchTol = 1e-9;         // constrain_k must equal a data k to this (absolute)
constexpr double kUncertaintyFloor = 1e-3;  // sigma floor, fraction of the entry scale
// Default weights: an entry whose data are mostly noise (its largest |Q| within a few sigma of its
// own measurement uncertainty, e.g. cd at alpha = 0) must not steer the shared poles. The weight
// scale of an entry is max(max_k |Q_ij|, kNoiseSigmas * rms_k sigma_ij).
constexpr double kNoiseSigmas = 3.0;
constexpr double kZeroScale = 1e-12;             // entry scale below this x the point's largest: "zero entry"
constexpr double kAutoGammaMinFactor = 1.0 / 8;  // automatic gamma_min = kmin / 8 (FitOptions)
constexpr double kAutoGammaMaxFactor = 10.0;     // automatic gamma_max = 10 kmax

// Noise-only entries: |Q| within kNoiseOnlySigmas of their 1-sigma of zero at every data k > 0.
void mark_noise_only(const Spectra& s, const FitOptions& o, Point& P) {
  const std::size_t nh = s.motions.size(), K = s.k.size() - 1;
  P.noise_only.assign(static_cast<std::size_t>(P.Y.cols()), 0);
  if (!o.noise_only_fixed_poles || s.uncertainty.shape != s.Q.shape) return;
  for (std::size_t e = 0; e < P.noise_only.size(); ++e) {
    bool noise = true;
    for (std::size_t q = 1; q <= K && noise; ++q) {
      const double sg = s.uncertainty(P.iM, P.iA, q, e / nh, e % nh);
      noise = sg > 0 && std::abs(s.Q(P.iM, P.iA, q, e / nh, e % nh)) <= kNoiseOnlySigmas * sg;
    }
    P.noise_only[e] = noise;
  }
}

// The groups of one grid point: the entries with C0 imposed and, when free_rate_c0, the rate
// columns (W1, D1) with C0 free; each with zero weights outside it (and, in the refinement, on
// its noise-only entries).
void split_groups(const Spectra& s, const FitOptions& o, Point P, std::vector<Point>& out) {
  const std::size_t nh = s.motions.size(), E = static_cast<std::size_t>(P.Y.cols());
  const auto K = P.Y.rows() / 2;
  std::vector<char> rate(E, 0);
  // C0 is freed on the analytic variable-projection path only (one weight per entry, no extra
  // constraints); elsewhere it stays imposed.
  // Noise-only entries keep their static part only (their fitted dynamic coefficients are
  // discarded): one weight for all their k.
  for (std::size_t e = 0; e < E; ++e)
    if (P.noise_only[e])
      P.W.col(static_cast<Eigen::Index>(e)).setConstant(1.0 / P.wscale(static_cast<Eigen::Index>(e)));
  bool can_free = o.free_rate_c0 && !o.use_uncertainty && o.constrain_k.empty();
  for (std::size_t e = 0; e < E; ++e) {
    rate[e] = can_free && (s.motions[e % nh] == Motion::W1 || s.motions[e % nh] == Motion::D1);
    if (rate[e])
      can_free = (P.W.col(static_cast<Eigen::Index>(e)).array() == P.W(0, static_cast<Eigen::Index>(e))).all();
  }
  if (!can_free) std::fill(rate.begin(), rate.end(), 0);
  for (const bool free : {false, true}) {
    Point G = P;
    G.free_c0 = free;
    G.in.assign(E, 0);
    for (std::size_t e = 0; e < E; ++e) G.in[e] = rate[e] == free;
    if (std::find(G.in.begin(), G.in.end(), 1) == G.in.end()) continue;
    G.Wr = G.W;
    for (std::size_t e = 0; e < E; ++e) {
      const auto c = static_cast<Eigen::Index>(e);
      if (!G.in[e]) G.W.col(c).setZero(), G.Wr.col(c).setZero();
      if (G.noise_only[e]) G.Wr.col(c).setZero();
      if (free) G.Y.col(c).head(K).array() += G.C0(c);  // Re Q itself: C0 is fitted
    }
    // uniform: every entry's weight is the same at every k (one unweighted solve serves all
    // entries, and the analytic variable-projection Jacobian applies)
    G.uniform = !o.use_uncertainty;
    for (Eigen::Index e = 0; e < G.W.cols() && G.uniform; ++e) G.uniform = (G.W.col(e).array() == G.W(0, e)).all();
    out.push_back(std::move(G));
  }
}

}  // namespace

std::string klist(const std::vector<double>& k) {
  std::string s;
  for (std::size_t i = 0; i < k.size(); ++i) s += (i ? ", " : "") + fmt::format("{:g}", k[i]);
  return s;
}

Setup prepare(const Spectra& s, const FitOptions& o) {
  const std::string src = s.source_manifest.empty() ? "spectra of case '" + s.case_name + "'" : s.source_manifest;
  const std::size_t nm = s.mach.size(), na = s.alpha_deg.size(), nk = s.k.size();
  const std::size_t nl = s.loads.size(), nh = s.motions.size();
  if (nm == 0 || na == 0 || nl == 0 || nh == 0)
    throw InputError(src, "spectra grid", "empty Mach, alpha, load or motion axis");
  if (nk < 2 || s.k[0] != 0.0)
    throw InputError(src, "spectra k axis", "need k[0] = 0 (Q(0)) and at least one k > 0, got k = " + klist(s.k));
  for (std::size_t i = 1; i < nk; ++i)
    if (!(s.k[i] > s.k[i - 1]))
      throw InputError(src, "spectra k axis", "k must be strictly ascending, got k = " + klist(s.k));
  if (s.Q.shape != std::vector<std::size_t>{nm, na, nk, nl, nh})
    throw InputError(src, "Q", "shape does not match [mach][alpha][k][load][motion]");
  if (o.use_uncertainty && s.uncertainty.shape != s.Q.shape)
    throw InputError(src, "uncertainty", "shape does not match Q (needed by use_uncertainty)");
  Setup S;
  S.k.assign(s.k.begin() + 1, s.k.end());
  S.gmin = o.gamma_min ? *o.gamma_min : kAutoGammaMinFactor * S.k.front();
  S.gmax = o.gamma_max ? *o.gamma_max : kAutoGammaMaxFactor * S.k.back();
  if (!(S.gmax > S.gmin))
    throw Error(
        fmt::format("fit options: gamma_min/gamma_max: need gamma_min < gamma_max, got {:g} ({}) and {:g} ({}); "
                    "the automatic bounds are kmin / 8 and 10 kmax of the data band {:g}..{:g}",
                    S.gmin, o.gamma_min ? "given" : "automatic", S.gmax, o.gamma_max ? "given" : "automatic",
                    S.k.front(), S.k.back()));
  S.lg_min = std::log(S.gmin);
  S.lg_span = std::log(S.gmax) - S.lg_min;
  S.E = nl * nh;
  for (double kc : o.constrain_k) {
    auto it = std::find_if(S.k.begin(), S.k.end(), [&](double v) { return std::abs(v - kc) <= kKMatchTol; });
    if (it == S.k.end())
      throw InputError("fit options", "constrain_k",
                       fmt::format("k = {:g} is not a data frequency (k > 0) of the spectra: {}", kc, klist(S.k)));
    int idx = static_cast<int>(it - S.k.begin());
    if (std::find(S.cons.begin(), S.cons.end(), idx) == S.cons.end()) S.cons.push_back(idx);
  }
  const std::size_t K = S.k.size();
  for (std::size_t i = 0; i < nm; ++i)
    for (std::size_t j = 0; j < na; ++j) {
      Point P;
      P.iM = i;
      P.iA = j;
      P.Y.resize(static_cast<Eigen::Index>(2 * K), static_cast<Eigen::Index>(S.E));
      P.W.resize(P.Y.rows(), P.Y.cols());
      P.C0.resize(static_cast<Eigen::Index>(S.E));
      P.scale.resize(static_cast<Eigen::Index>(S.E));
      for (std::size_t l = 0; l < nl; ++l)
        for (std::size_t h = 0; h < nh; ++h) {
          const auto e = static_cast<Eigen::Index>(l * nh + h);
          double mx = 0;
          for (std::size_t q = 0; q < nk; ++q) {
            const cplx v = s.Q(i, j, q, l, h);
            if (!std::isfinite(v.real()) || !std::isfinite(v.imag()))
              throw InputError(src,
                               fmt::format("Q at M = {:g}, alpha = {:g} deg, k = {:g}, {}/{}", s.mach[i],
                                           s.alpha_deg[j], s.k[q], name(s.loads[l]), name(s.motions[h])),
                               "value is NaN or Inf");
            mx = std::max(mx, std::abs(v));
          }
          P.scale(e) = mx;
          P.C0(e) = s.Q(i, j, 0, l, h).real();
          for (std::size_t q = 0; q < K; ++q) {
            const cplx v = s.Q(i, j, q + 1, l, h);
            P.Y(static_cast<Eigen::Index>(q), e) = v.real() - P.C0(e);
            P.Y(static_cast<Eigen::Index>(K + q), e) = v.imag();
          }
        }
      const double big = P.scale.maxCoeff();
      for (Eigen::Index e = 0; e < P.scale.size(); ++e)
        if (P.scale(e) <= kZeroScale * big) P.scale(e) = big > 0 ? big : 1.0;
      const bool have_sigma = s.uncertainty.size() == s.Q.size();
      P.wscale = P.scale;
      for (std::size_t l = 0; l < nl; ++l)
        for (std::size_t h = 0; h < nh; ++h) {
          const auto e = static_cast<Eigen::Index>(l * nh + h);
          double wscale = P.scale(e);
          if (have_sigma && K > 0) {
            double ss = 0;
            for (std::size_t q = 0; q < K; ++q) {
              const double sig = s.uncertainty(i, j, q + 1, l, h);
              ss += std::isfinite(sig) ? sig * sig : 0.0;
            }
            wscale = std::max(wscale, kNoiseSigmas * std::sqrt(ss / static_cast<double>(K)));
          }
          P.wscale(e) = wscale;
          for (std::size_t q = 0; q < K; ++q) {
            double w = 1.0 / wscale;
            if (have_sigma && o.noise_fraction > 0) {
              // a value noisier than noise_fraction x the entry scale counts by its uncertainty
              const double sig = s.uncertainty(i, j, q + 1, l, h);
              if (std::isfinite(sig)) w = 1.0 / std::max(wscale, sig / o.noise_fraction);
            }
            if (o.use_uncertainty) {
              const double sig = s.uncertainty(i, j, q + 1, l, h);
              w = 1.0 / std::max(std::isfinite(sig) ? sig : 0.0, kUncertaintyFloor * P.scale(e));
            }
            P.W(static_cast<Eigen::Index>(q), e) = w;
            P.W(static_cast<Eigen::Index>(K + q), e) = w;
          }
        }
      P.grid = i * na + j;
      mark_noise_only(s, o, P);
      split_groups(s, o, std::move(P), S.points);
    }
  S.n_grid = nm * na;
  return S;
}

int max_poles(const Setup& S) { return max_poles_for(S.k.size()); }

std::string too_many(int n, const Setup& S) {
  if (max_poles(S) < 1)
    return fmt::format(
        "{} poles need at least {} data frequencies (k > 0); the spectra have {} (k = {}): a Roger fit "
        "with lag poles needs at least 2",
        n, n + 1, S.k.size(), klist(S.k));
  return fmt::format(
      "{} poles need at least {} data frequencies (k > 0); the spectra have {} (k = {}): use n_poles <= {}", n, n + 1,
      S.k.size(), klist(S.k), max_poles(S));
}

}  // namespace aerorom::fitting
