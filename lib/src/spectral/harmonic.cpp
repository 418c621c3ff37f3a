#include "spectral/harmonic.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include "aerorom/error.hpp"

namespace aerorom::spectral {
namespace {

constexpr int kP = 1 + 2 * kHarmonics;  // columns of the harmonic basis: mean, (cos, sin) x 5
// Loads whose fundamental is below this fraction of the largest load fundamental are compared
// against that floor (a load with ~no response, e.g. cd in a linear run, must not fail the
// periodicity check or blow up the nonlinearity index on noise alone).
constexpr double kScaleFloor = 0.1;
// A load's start transient is fitted only when its oldest whole cycle differs from the newest by
// more than cycle_tolerance * kTransientGate (otherwise there is nothing visible to remove).
constexpr double kTransientGate = 0.05;
// The fitted transient is kept only when it is statistically significant: the drop of the residual
// sum of squares over the residual variance (an F statistic with 2 extra parameters) above this.
constexpr double kTransientF = 50.0;
// Candidate decay times: kTauGrid values log-spaced over [T / 20, record span], then a golden-section
// refinement of kTauRefine steps in log tau around the best grid value.
constexpr int kTauGrid = 12;
// A removal may not worsen the agreement of the cycles already periodic without it by more than this factor.
constexpr double kTransientKeepSlack = 1.5;
constexpr int kTauRefine = 40;  // golden-section steps: tau to ~1e-8 (flat optimum)
// Samples per cycle needed for 5 harmonics with some redundancy.
constexpr int kMinSamplesPerCycle = 4 * kP;

// Phase factors and decay factors are formed by recurrences on the median step h, with the
// deviation of each sample from the uniform grid corrected by a cubic Taylor term (exact to
// ~x^4/24 < 5e-18 for |x| <= kSmallArg) and an exact std:: call at every kResync-th sample, so the
// rounding drift of the recurrence stays at ~kResync ulps. Samples further off the uniform grid
// (non-uniform steps) use the exact call.
constexpr double kSmallArg = 1e-4;
constexpr std::size_t kResync = 64;
// Decay factors below this are zero to double precision next to the O(1) start of the transient.
constexpr double kDecayCut = 1e-18;

using Mat = Eigen::Matrix<double, Eigen::Dynamic, kP>;
using Vec = Eigen::Matrix<double, kP, 1>;
using Gram = Eigen::Matrix<double, kP, kP>;

using MatMap = Eigen::Map<Mat>;

// Basis rows [1, cos wt, sin wt, ..., cos 5wt, sin 5wt] for samples [i0, i1) of t into B
// (i1 - i0 rows); h = median step.
void fill_basis(std::span<const double> t, std::size_t i0, std::size_t i1, double w, double h, MatMap B) {
  const cplx rot = std::polar(1.0, w * h);
  cplx p;
  std::size_t ia = i0;
  for (std::size_t i = i0; i < i1; ++i) {
    cplx z1;
    if ((i - i0) % kResync == 0) {
      ia = i;
      p = z1 = std::polar(1.0, w * t[i]);
    } else {
      p *= rot;
      const double x = w * ((t[i] - t[ia]) - static_cast<double>(i - ia) * h);
      if (std::abs(x) <= kSmallArg) z1 = p * cplx(1 - 0.5 * x * x, x - x * x * x / 6);
      else z1 = std::polar(1.0, w * t[i]);
    }
    const auto r = static_cast<Eigen::Index>(i - i0);
    const double c1 = z1.real(), s1 = z1.imag();
    double c = c1, sn = s1;
    B(r, 0) = 1.0;
    for (int n = 1; n <= kHarmonics; ++n) {
      B(r, 2 * n - 1) = c;
      B(r, 2 * n) = sn;
      const double cn = c * c1 - sn * s1, snn = sn * c1 + c * s1;
      c = cn;
      sn = snn;
    }
  }
}
Mat basis(std::span<const double> t, std::size_t i0, std::size_t i1, double w, double h) {
  Mat B(static_cast<Eigen::Index>(i1 - i0), kP);
  fill_basis(t, i0, i1, w, h, MatMap(B.data(), B.rows(), kP));
  return B;
}

// Decay factors e_i = exp(-(t_i - t_0)/tau) on one record, for many tau. Each block of kResync
// samples starts at an anchor a with an exact exp; inside it e_i = e_a r^(i-a) exp(-x_i), r =
// exp(-h/tau), with x_i = dev_i / tau and dev_i = (t_i - t_a) - (i - a) h the sample's offset from
// the uniform grid (written once per record; cubic Taylor term for exp(-x_i)). Samples with
// |dev_i| > kSmallArg tau_min (non-uniform steps) take the exact exp.
struct DecayGrid {
  std::span<const double> t;
  double h = 0;
  std::vector<double> dev;
  std::vector<std::size_t> far;  // samples that need the exact exp
  DecayGrid(std::span<const double> t_, double h_, double tau_min) : t(t_), h(h_), dev(t_.size()) {
    for (std::size_t i = 0; i < t.size(); ++i) {
      const std::size_t a = i - i % kResync;
      dev[i] = (t[i] - t[a]) - static_cast<double>(i - a) * h;
      if (std::abs(dev[i]) > kSmallArg * tau_min) far.push_back(i);
    }
  }
  // Fills e(0..n) and returns the count before the first factor below kDecayCut (the rest is zero
  // to double precision).
  Eigen::Index operator()(Eigen::Index n, double tau, Eigen::VectorXd& e) const {
    e.resize(n);
    const double inv = 1 / tau, r = std::exp(-h * inv);
    std::array<double, kResync> rk;
    rk[0] = 1;
    for (std::size_t k = 1; k < kResync; ++k) rk[k] = rk[k - 1] * r;
    const auto N = static_cast<std::size_t>(n);
    std::size_t end = N;
    for (std::size_t a = 0; a < N; a += kResync) {
      const double ea = std::exp(-(t[a] - t[0]) * inv);
      if (ea < kDecayCut) {
        end = a;
        break;
      }
      const std::size_t m = std::min(kResync, N - a);
      double* ep = e.data() + a;
      const double* dp = dev.data() + a;
      for (std::size_t k = 0; k < m; ++k) {
        const double x = dp[k] * inv;
        ep[k] = ea * rk[k] * (1 - x * (1 - x * (0.5 - x * (1.0 / 6))));
      }
    }
    for (std::size_t i : far) {
      if (i >= end) break;
      e(static_cast<Eigen::Index>(i)) = std::exp(-(t[i] - t[0]) * inv);
    }
    // factors fall with i: the cut is the first one below kDecayCut
    std::size_t lo = end >= kResync ? end - kResync : 0;
    while (lo < end && e(static_cast<Eigen::Index>(lo)) >= kDecayCut) ++lo;
    return static_cast<Eigen::Index>(lo);
  }
};

// Closed forms for the transient search on a uniform grid t_i = t0 + i h (i < n): with the decay
// factors e_i = r^i, r = exp(-h/tau), the basis projection B'e and e.e are geometric sums, so a
// candidate tau costs O(1) for them and O(n) only for the signals' e.y. The search uses them only
// to rank candidate tau; the chosen tau is evaluated again exactly (DecayGrid + basis), so the
// grid's small deviations from uniform (time written with 7 digits) do not reach the result.
struct UniformGrid {
  double h = 0;
  std::size_t n = 0;
  // Per harmonic k = 0..5 (theta = k w h): e^{i k w t0}, sin(theta/2), sin(theta), and the same
  // for n theta; only the decay rate changes from one candidate tau to the next.
  struct Trig {
    cplx phase;
    double s1h, s1, snh, sn;
  };
  std::array<Trig, kHarmonics + 1> trig{};
  UniformGrid(double t0, double h_, std::size_t n_, double omega) : h(h_), n(n_) {
    const auto nn = static_cast<double>(n);
    for (int k = 0; k <= kHarmonics; ++k) {
      const double th = k * omega * h;
      trig[static_cast<std::size_t>(k)] = {std::polar(1.0, k * omega * t0), std::sin(0.5 * th), std::sin(th),
                                           std::sin(0.5 * nn * th), std::sin(nn * th)};
    }
  }
  // sum_{i<n} (r e^{i theta_k})^i e^{i k w t0} with log r = lr < 0; the 1 - q factors are written
  // without cancellation near q = 1 (-expm1, 2 sin^2).
  void sums(double lr, std::array<cplx, kHarmonics + 1>& out) const {
    const double ln = static_cast<double>(n) * lr;
    const double r = std::exp(lr), m1 = -std::expm1(lr), rn = std::exp(ln), mn = -std::expm1(ln);
    for (std::size_t k = 0; k <= kHarmonics; ++k) {
      const Trig& g = trig[k];
      const cplx num(mn + 2 * rn * g.snh * g.snh, -rn * g.sn), den(m1 + 2 * r * g.s1h * g.s1h, -r * g.s1);
      out[k] = g.phase * num / den;
    }
  }
  // sum_{i<n} r^(2i)
  double sum_squares(double lr) const { return std::expm1(2 * static_cast<double>(n) * lr) / std::expm1(2 * lr); }
};
// Relative deviation |t_i - (t0 + i h)| / h up to which a record counts as uniform.
constexpr double kUniformTol = 1e-3;
std::optional<UniformGrid> uniform_grid(std::span<const double> t, double omega) {
  const std::size_t n = t.size();
  if (n < 2) return std::nullopt;
  const double h = (t[n - 1] - t[0]) / static_cast<double>(n - 1);
  for (std::size_t i = 0; i < n; ++i)
    if (std::abs(t[i] - (t[0] + static_cast<double>(i) * h)) > kUniformTol * h) return std::nullopt;
  return UniformGrid(t[0], h, n, omega);
}
// sum_i r^i y_i, in blocks of kResync samples (a table of r^k times the block's anchor r^a).
double geometric_dot(double r, std::span<const double> y) {
  Eigen::Matrix<double, kResync, 1> rk;
  rk(0) = 1;
  for (Eigen::Index k = 1; k < static_cast<Eigen::Index>(kResync); ++k) rk(k) = rk(k - 1) * r;
  const double step = rk(kResync - 1) * r;
  double acc = 0, ea = 1;
  std::size_t a = 0;
  for (; a + kResync <= y.size() && ea >= kDecayCut; a += kResync, ea *= step)
    acc += ea * rk.dot(Eigen::Map<const Eigen::Matrix<double, kResync, 1>>(y.data() + a));
  if (a < y.size() && ea >= kDecayCut) {
    const auto m = static_cast<Eigen::Index>(y.size() - a);
    acc += ea * rk.head(m).dot(Eigen::Map<const Eigen::VectorXd>(y.data() + a, m));
  }
  return acc;
}

// Gram matrix R'R of basis rows R = [1, cos p, sin p, ..., cos 5p, sin 5p] (p = w t_i) from the
// power sums S_k = sum_i e^{i k p_i}, k = 0..10, by the product formulas (cos mp cos np =
// (cos(m-n)p + cos(m+n)p) / 2, ...): 31 flops per row instead of the 66 of the symmetric product,
// and exact for any time steps. S_1..S_5 are column sums of R; S_{5+j} = sum z^5 z^j.
template <class Rows>
Gram gram_of_rows(const Rows& R) {
  constexpr int K = 2 * kHarmonics;
  std::array<cplx, K + 1> S{};
  S[0] = static_cast<double>(R.rows());
  if (R.rows() > 0) {
    for (int k = 1; k <= kHarmonics; ++k) S[static_cast<std::size_t>(k)] = {R.col(2 * k - 1).sum(), R.col(2 * k).sum()};
    const auto c5 = R.col(2 * kHarmonics - 1).array(), s5 = R.col(2 * kHarmonics).array();
    for (int j = 1; j <= kHarmonics; ++j) {
      const auto cj = R.col(2 * j - 1).array(), sj = R.col(2 * j).array();
      S[static_cast<std::size_t>(kHarmonics + j)] = {(c5 * cj - s5 * sj).sum(), (s5 * cj + c5 * sj).sum()};
    }
  }
  // S_{-k} = conj(S_k)
  auto at = [&](int k) { return k >= 0 ? S[static_cast<std::size_t>(k)] : std::conj(S[static_cast<std::size_t>(-k)]); };
  Gram G;
  G(0, 0) = S[0].real();
  for (int m = 1; m <= kHarmonics; ++m) {
    G(0, 2 * m - 1) = G(2 * m - 1, 0) = at(m).real();
    G(0, 2 * m) = G(2 * m, 0) = at(m).imag();
    for (int n = 1; n <= kHarmonics; ++n) {
      const cplx d = at(m - n), p = at(m + n);
      G(2 * m - 1, 2 * n - 1) = 0.5 * (d.real() + p.real());                    // cos m cos n
      G(2 * m, 2 * n) = 0.5 * (d.real() - p.real());                            // sin m sin n
      G(2 * m - 1, 2 * n) = G(2 * n, 2 * m - 1) = 0.5 * (p.imag() - d.imag());  // cos m sin n
    }
  }
  return G;
}

// A window [i0, i1) of the record: its rows of the whole-record basis and its Gram matrix.
struct RecordWindow {
  std::size_t i0 = 0, i1 = 0;
  const MatMap* B = nullptr;  // whole-record basis (rows 0..N)
  Gram G;
  Eigen::LDLT<Gram> ldlt;
  Gram Ginv;
  auto rows() const { return B->middleRows(static_cast<Eigen::Index>(i0), static_cast<Eigen::Index>(i1 - i0)); }
  void factor() {
    ldlt.compute(G);
    Ginv = ldlt.solve(Gram::Identity());
  }
  void build(const MatMap& whole, std::size_t a, std::size_t b, bool factorize = true) {
    i0 = a;
    i1 = b;
    B = &whole;
    G = gram_of_rows(rows());
    if (factorize) factor();
  }
  Eigen::Map<const Eigen::VectorXd> view(std::span<const double> y) const {
    return {y.data() + i0, static_cast<Eigen::Index>(i1 - i0)};
  }
  Vec By(std::span<const double> y) const { return rows().transpose() * view(y); }
};

// One signal projected on a window: b = B'y and s = sum (y_i - c)^2, centred on a value c of the
// signal (its last sample unless given). The residual sum of squares of the window's fit beta is
// then s - (beta - c e0)'(b - c G e0) (column 0 of the basis is 1), without a pass over the
// samples, and the centring keeps its digits for mean-dominated signals (cd, cl at high alpha).
// Projections of disjoint windows with the same c add.
struct Proj {
  Vec b = Vec::Zero();
  double s = 0, c = 0;
  Proj() = default;
  Proj(const RecordWindow& w, std::span<const double> y) : Proj(w, y, y.empty() ? 0.0 : y.back()) {}
  Proj(const RecordWindow& w, std::span<const double> y, double c_) : b(w.By(y)), c(c_) {
    s = (w.view(y).array() - c).square().sum();
  }
  Proj& operator+=(const Proj& o) {
    b += o.b;
    s += o.s;
    return *this;
  }
  double rss(const RecordWindow& w, const Vec& beta) const {
    Vec bc = beta;
    bc(0) -= c;
    return std::max(s - bc.dot(b - c * w.G.col(0)), 0.0);
  }
};

cplx fundamental(const Vec& beta, int n = 1) { return {beta(2 * n - 1), -beta(2 * n)}; }

double median_step(std::span<const double> t) {
  std::vector<double> d(t.size() - 1);
  for (std::size_t i = 0; i + 1 < t.size(); ++i) d[i] = t[i + 1] - t[i];
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  return d[d.size() / 2];
}

struct Transient {
  double c = 0, tau = 0, drss = 0;
};

// Best c * exp(-(t - t0)/tau) added to the harmonic basis over the whole record, for each of the
// signals ys (beta0: their harmonic fits over the window): a log-spaced tau grid, then a
// golden-section refinement per signal. On a uniform grid the candidates are ranked by the closed
// forms above and each signal's winner is evaluated exactly once; otherwise every candidate is
// exact (decay vectors of a grid tau shared by all signals, golden-section taus memoised).
std::vector<Transient> fit_transient_terms(const DecayGrid& decay, const std::optional<UniformGrid>& ug,
                                           const RecordWindow& w, const std::vector<std::span<const double>>& ys,
                                           const std::vector<Vec>& beta0, double tau_lo, double tau_hi) {
  const std::size_t S = ys.size();
  const auto n = static_cast<Eigen::Index>(w.i1 - w.i0);
  Eigen::VectorXd e;
  // Terms of one tau independent of the signal: its basis projection g = B'e and the Schur
  // complement d = e.e - g' G^-1 g.
  struct Basis1 {
    Eigen::Index nz = 0;
    Vec g;
    double d = 0;
  };
  auto prepare = [&](double tau) {  // exact; leaves the decay vector in e
    Basis1 b;
    b.nz = decay(n, tau, e);
    const auto eh = e.head(b.nz);
    b.g = w.rows().topRows(b.nz).transpose() * eh;
    b.d = eh.squaredNorm() - b.g.dot(w.Ginv * b.g);
    return b;
  };
  auto prepare_uniform = [&](double tau) {
    Basis1 b;
    const double lr = -ug->h / tau;
    std::array<cplx, kHarmonics + 1> z;
    ug->sums(lr, z);
    b.g(0) = z[0].real();
    for (int k = 1; k <= kHarmonics; ++k) {
      b.g(2 * k - 1) = z[static_cast<std::size_t>(k)].real();
      b.g(2 * k) = z[static_cast<std::size_t>(k)].imag();
    }
    b.d = ug->sum_squares(lr) - b.g.dot(w.Ginv * b.g);
    return b;
  };
  auto result = [&](const Basis1& b, double tau, double ey, std::size_t s) {
    if (!(b.d > 0)) return Transient{};
    const double num = ey - b.g.dot(beta0[s]);
    return Transient{num / b.d, tau, num * num / b.d};
  };
  auto eval_exact = [&](const Basis1& b, double tau, std::size_t s) {
    return result(b, tau, e.head(b.nz).dot(w.view(ys[s]).head(b.nz)), s);
  };
  auto eval_uniform = [&](const Basis1& b, double tau, std::size_t s) {
    return result(b, tau, geometric_dot(std::exp(-ug->h / tau), ys[s].subspan(w.i0, w.i1 - w.i0)), s);
  };
  const double r = std::log(tau_hi / tau_lo);
  std::vector<Transient> best(S);
  std::vector<int> ib(S, 0);
  for (int k = 0; k < kTauGrid; ++k) {
    const double tau = tau_lo * std::exp(r * k / (kTauGrid - 1));
    const Basis1 b = ug ? prepare_uniform(tau) : prepare(tau);
    for (std::size_t s = 0; s < S; ++s) {
      auto tr = ug ? eval_uniform(b, tau, s) : eval_exact(b, tau, s);
      if (tr.drss > best[s].drss) best[s] = tr, ib[s] = k;
    }
  }
  // Golden-section evaluations: closed form on a uniform grid; otherwise exact, memoised by tau
  // for every signal at once (signals whose refinements visit the same tau share its decay vector).
  std::vector<std::pair<double, std::vector<Transient>>> memo;
  auto eval1 = [&](double tau, std::size_t s) {
    if (ug) return eval_uniform(prepare_uniform(tau), tau, s);
    for (const auto& [tm, trs] : memo)
      if (tm == tau) return trs[s];
    const Basis1 b = prepare(tau);
    std::vector<Transient> trs(S);
    for (std::size_t q = 0; q < S; ++q) trs[q] = eval_exact(b, tau, q);
    memo.emplace_back(tau, std::move(trs));
    return memo.back().second[s];
  };
  for (std::size_t s = 0; s < S; ++s) {
    // golden section in log tau on the bracket around the best grid value
    double a = std::log(tau_lo) + r * std::max(ib[s] - 1, 0) / (kTauGrid - 1);
    double b = std::log(tau_lo) + r * std::min(ib[s] + 1, kTauGrid - 1) / (kTauGrid - 1);
    constexpr double g = 0.6180339887498949;
    double x1 = b - g * (b - a), x2 = a + g * (b - a);
    Transient f1 = eval1(std::exp(x1), s), f2 = eval1(std::exp(x2), s);
    for (int it = 0; it < kTauRefine; ++it) {
      if (f1.drss > f2.drss) {
        b = x2, x2 = x1, f2 = f1, x1 = b - g * (b - a), f1 = eval1(std::exp(x1), s);
      } else {
        a = x1, x1 = x2, f1 = f2, x2 = a + g * (b - a), f2 = eval1(std::exp(x2), s);
      }
    }
    for (const auto& f : {f1, f2})
      if (f.drss > best[s].drss) best[s] = f;
    // the winner of the closed-form ranking, evaluated exactly
    if (ug && best[s].tau > 0) {
      const double tau = best[s].tau;
      best[s] = eval_exact(prepare(tau), tau, s);
    }
  }
  return best;
}

// The whole cycles of one record, counted from its end (cycle j covers [t_hi - (j+1) T, t_hi - j T),
// 0 = the last; t_hi = t_end + dt/2, a sample standing for the interval around it), on one basis
// over the whole record: every window is a block of its rows. The basis storage (N x 11 doubles,
// above malloc's mmap threshold for long records) is reused per thread, so runs after the first
// fault in no fresh pages.
class CycleSet {
 public:
  using Projections = std::vector<Proj>;  // one signal's projection on every cycle

  CycleSet(const std::string& file, std::span<const double> t, double omega, const HarmonicOptions& opt)
      : t_(t),
        period_(2 * std::numbers::pi / omega),
        dt_(median_step(t)),
        B_(basis_storage(t.size()), static_cast<Eigen::Index>(t.size()), kP) {
    const std::size_t N = t.size();
    const double t_hi = t[N - 1] + 0.5 * dt_;
    span_ = t[N - 1] - t[0] + dt_;
    n_ = static_cast<int>(std::floor(span_ / period_ + 1e-6));
    if (n_ < opt.min_cycles)
      throw InputError(
          file, "time_s",
          fmt::format("the record spans {:.3g} s = {:.2f} periods of T = {:.4g} s (k and Mach of the run); "
                      "at least {} whole cycles are needed",
                      span_, span_ / period_, period_, opt.min_cycles));
    auto index_at = [&](double tc) {
      return static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), tc) - t.begin());
    };
    // The start-up cycle (the oldest whole one, with the partial cycle before it) holds what a start
    // transient faster than the candidate decay times leaves, unresolved: it is left out of every
    // fit when at least min_cycles remain without it.
    if (n_ > opt.min_cycles) start_up_ = true, --n_;
    edge_.resize(static_cast<std::size_t>(n_) + 1);
    for (int j = 0; j <= n_; ++j) edge_[static_cast<std::size_t>(j)] = j == 0 ? N : index_at(t_hi - j * period_);
    first_ = start_up_ ? edge_.back() : 0;
    for (int j = 0; j < n_; ++j) {
      auto n = edge(j) - edge(j + 1);
      if (n < static_cast<std::size_t>(kMinSamplesPerCycle))
        throw InputError(
            file, "time_s",
            fmt::format("cycle {} from the end holds {} samples; at least {} per cycle are needed to resolve "
                        "5 harmonics",
                        j + 1, n, kMinSamplesPerCycle));
    }
    fill_basis(t, 0, N, omega, dt_, B_);
    cyc_.resize(static_cast<std::size_t>(n_));
    for (int j = 0; j < n_; ++j) cyc_[static_cast<std::size_t>(j)].build(B_, edge(j + 1), edge(j));
  }
  int count() const { return n_; }  // whole cycles analysed (the start-up cycle excluded)
  bool start_up_excluded() const { return start_up_; }
  /// First sample analysed: 0, or the first after the start-up cycle.
  std::size_t first() const { return first_; }
  double period() const { return period_; }
  double dt() const { return dt_; }
  double span() const { return span_; }
  std::span<const double> time() const { return t_; }
  /// First sample of cycle j - 1 (edge(0) = N, edge(count()) = first sample of the oldest cycle).
  std::size_t edge(int j) const { return edge_[static_cast<std::size_t>(j)]; }
  const MatMap& basis() const { return B_; }
  const RecordWindow& cycle(int j) const { return cyc_[static_cast<std::size_t>(j)]; }

  Projections project(std::span<const double> y) const {
    Projections c(static_cast<std::size_t>(n_));
    for (int j = 0; j < n_; ++j) c[static_cast<std::size_t>(j)] = Proj(cycle(j), y);
    return c;
  }
  /// Fundamental of the fit over each cycle on its own.
  std::vector<cplx> fundamentals(const Projections& c) const {
    std::vector<cplx> X(static_cast<std::size_t>(n_));
    for (int j = 0; j < n_; ++j)
      X[static_cast<std::size_t>(j)] = fundamental(cycle(j).ldlt.solve(c[static_cast<std::size_t>(j)].b));
    return X;
  }
  /// Projection on the union of the last m cycles.
  static Proj sum(const Projections& c, int m) {
    Proj v = c[0];
    for (int j = 1; j < m; ++j) v += c[static_cast<std::size_t>(j)];
    return v;
  }
  /// The union of the last m cycles: its Gram matrix is the sum of theirs.
  RecordWindow last(int m) const {
    RecordWindow w;
    w.i0 = edge(m);
    w.i1 = edge(0);
    w.B = &B_;
    w.G.setZero();
    for (int j = 0; j < m; ++j) w.G += cycle(j).G;
    w.factor();
    return w;
  }

 private:
  static double* basis_storage(std::size_t N) {
    thread_local std::vector<double> store;
    if (store.size() < N * kP) store.resize(std::max(N * kP, 2 * store.size()));
    return store.data();
  }
  std::span<const double> t_;
  double period_, dt_, span_ = 0;
  int n_ = 0;
  bool start_up_ = false;
  std::size_t first_ = 0;
  std::vector<std::size_t> edge_;
  MatMap B_;
  std::vector<RecordWindow> cyc_;
};

// Each load's projections on the cycles and its per-cycle fundamentals, with the load's
// relative scale for cycle comparisons.
struct LoadCycles {
  std::vector<CycleSet::Projections> proj;
  std::vector<std::vector<cplx>> X;
  // Loads whose fundamental is below kScaleFloor of the largest are compared against that floor.
  std::vector<double> scales() const {
    double big = 0;
    for (const auto& x : X) big = std::max(big, std::abs(x[0]));
    std::vector<double> s(X.size());
    for (std::size_t l = 0; l < X.size(); ++l) s[l] = std::max({std::abs(X[l][0]), kScaleFloor * big, 1e-300});
    return s;
  }
};

// Relative change between consecutive cycles of one load (j = 0: the last two).
std::vector<double> cycle_changes(const std::vector<cplx>& X, double scale) {
  std::vector<double> c(X.size() - 1);
  for (std::size_t j = 0; j + 1 < X.size(); ++j) c[j] = std::abs(X[j] - X[j + 1]) / scale;
  return c;
}

// The loads after the optional start-transient removal (the signal to analyse, and a cleaned copy
// where a transient was removed).
struct CleanLoads {
  std::vector<std::vector<double>> cleaned;
  std::vector<std::span<const double>> signal;
  std::vector<SignalAmplitude> amplitude;  // transient fields only
};

// Start-transient removal on the loads whose cycles show one. A removal is kept only when it is
// significant (F test) and does not make the cycles that are already periodic without it agree
// less well (a non-exponential settling must not be "corrected" into a bias).
void remove_start_transients(const CycleSet& cs, double omega, const std::vector<std::span<const double>>& loads,
                             const HarmonicOptions& opt, LoadCycles& lc, CleanLoads& out, RunAnalysis& ra) {
  const int Nc = cs.count();
  const std::size_t L = loads.size(), N = cs.time().size();
  const double T = cs.period();
  auto sc = lc.scales();
  std::vector<double> overall(static_cast<std::size_t>(Nc) - 1, 0.0);
  for (std::size_t l = 0; l < L; ++l) {
    auto c = cycle_changes(lc.X[l], sc[l]);
    for (std::size_t j = 0; j < c.size(); ++j) overall[j] = std::max(overall[j], c[j]);
  }
  int m_raw = 1;
  if (overall.empty() || overall[0] <= opt.cycle_tolerance)
    while (m_raw < Nc && overall[static_cast<std::size_t>(m_raw) - 1] <= opt.cycle_tolerance) ++m_raw;
  auto worst = [&](const std::vector<double>& c) {
    double w_ = 0;
    for (int j = 0; j + 1 < m_raw; ++j) w_ = std::max(w_, c[static_cast<std::size_t>(j)]);
    return w_;
  };
  std::vector<std::size_t> cand;
  for (std::size_t l = 0; l < L; ++l) {
    const double change = std::abs(lc.X[l][0] - lc.X[l][static_cast<std::size_t>(Nc) - 1]) / sc[l];
    if (change > opt.cycle_tolerance * kTransientGate) cand.push_back(l);
  }
  if (cand.empty()) return;
  // The analysed samples = the partial cycle before the oldest whole one (none once the start-up
  // cycle is excluded) + every whole cycle: Gram matrices add. The transient c exp(-(t - t_a)/tau)
  // starts at the first analysed sample t_a.
  const std::size_t i0 = cs.first();
  RecordWindow start;
  start.build(cs.basis(), i0, cs.edge(Nc), false);
  RecordWindow whole;
  whole.i0 = i0;
  whole.i1 = N;
  whole.B = &cs.basis();
  whole.G = start.G;
  for (int j = 0; j < Nc; ++j) whole.G += cs.cycle(j).G;
  whole.factor();
  std::vector<std::span<const double>> ys;
  std::vector<Vec> beta0;
  std::vector<Proj> whole_proj;
  for (auto l : cand) {
    ys.push_back(loads[l]);
    Proj pw = CycleSet::sum(lc.proj[l], Nc);
    if (start.i1 > start.i0) pw += Proj(start, loads[l], pw.c);
    beta0.push_back(whole.ldlt.solve(pw.b));
    whole_proj.push_back(pw);
  }
  const auto ta = cs.time().subspan(i0);
  const DecayGrid decay(ta, cs.dt(), T / 20);
  const double span = ta.back() - ta.front() + cs.dt();
  const auto trs = fit_transient_terms(decay, uniform_grid(ta, omega), whole, ys, beta0, T / 20, span);
  Eigen::VectorXd e;
  for (std::size_t q = 0; q < cand.size(); ++q) {
    const std::size_t l = cand[q];
    const Transient& tr = trs[q];
    const auto n = static_cast<double>(N - i0);
    const double rss0 = whole_proj[q].rss(whole, beta0[q]);
    const double rss1 = std::max(rss0 - tr.drss, 0.0);
    const double var1 = rss1 / std::max(n - kP - 2, 1.0);
    if (!(tr.drss > kTransientF * var1) || !(tr.drss > 1e-24 * n * sc[l] * sc[l])) continue;
    std::vector<double> y(loads[l].begin(), loads[l].end());
    const auto nz = static_cast<std::size_t>(decay(static_cast<Eigen::Index>(N - i0), tr.tau, e));
    for (std::size_t i = 0; i < nz; ++i) y[i0 + i] -= tr.c * e(static_cast<Eigen::Index>(i));
    auto c = cs.project(y);
    auto X = cs.fundamentals(c);
    if (worst(cycle_changes(X, sc[l])) > kTransientKeepSlack * worst(cycle_changes(lc.X[l], sc[l])) + 1e-12) continue;
    lc.proj[l] = std::move(c);
    out.cleaned[l] = std::move(y);
    out.signal[l] = out.cleaned[l];
    lc.X[l] = std::move(X);
    out.amplitude[l].transient_removed = true;
    out.amplitude[l].transient_amplitude = tr.c * std::exp((ta.front() - cs.time().front()) / tr.tau);  // at t0
    out.amplitude[l].transient_tau = tr.tau;
    ra.transient_fitted = true;
  }
}

// Periodicity: the relative change between consecutive cycles from the end; returns how many of the
// last cycles agree within the tolerance (1 when the last two do not, or an error).
int periodic_cycles(const std::string& file, const CycleSet& cs, const LoadCycles& lc, const HarmonicOptions& opt,
                    RunAnalysis& ra) {
  const int Nc = cs.count();
  auto sc = lc.scales();
  std::vector<double> change(static_cast<std::size_t>(Nc) - 1, 0.0);
  for (std::size_t j = 0; j + 1 < static_cast<std::size_t>(Nc); ++j)
    for (std::size_t l = 0; l < lc.X.size(); ++l)
      change[j] = std::max(change[j], std::abs(lc.X[l][j] - lc.X[l][j + 1]) / sc[l]);
  ra.last_two_change = change.empty() ? 0.0 : change[0];
  int m = 1;
  if (!change.empty() && change[0] > opt.cycle_tolerance) {
    if (!opt.allow_transient)
      throw NumericError(fmt::format(
          "{}: the run never becomes periodic: its last two cycles differ by {:.2f} % of the load amplitude "
          "(tolerance {:.2f} %); run the CFD longer, raise cycle_tolerance, or set allow_transient",
          file, 100 * change[0], 100 * opt.cycle_tolerance));
    ra.periodic = false;
    ra.cycle_residual = change[0];
    ra.note = fmt::format(
        "never periodic: last two cycles differ by {:.2f} % (allowed by allow_transient; last cycle used)",
        100 * change[0]);
  } else {
    while (m < Nc && change[static_cast<std::size_t>(m) - 1] <= opt.cycle_tolerance) {
      ra.cycle_residual = std::max(ra.cycle_residual, change[static_cast<std::size_t>(m) - 1]);
      ++m;
    }
  }
  return m;
}

// Mean, harmonics and 1-sigma of one signal over the kept window (the last m cycles); by / percycle:
// the signal's per-cycle projections and fundamentals when formed (loads), else projected here.
SignalAmplitude kept_amplitude(const CycleSet& cs, const RecordWindow& kept, int m, std::span<const double> y,
                               const CycleSet::Projections* by, const std::vector<cplx>* percycle, SignalAmplitude a) {
  const int Nc = cs.count();
  const double nk = static_cast<double>(kept.i1 - kept.i0);
  const Proj pk = by ? CycleSet::sum(*by, m) : Proj(kept, y);
  const Vec beta = kept.ldlt.solve(pk.b);
  a.mean = beta(0);
  for (int n = 1; n <= kHarmonics; ++n) a.X[static_cast<std::size_t>(n) - 1] = fundamental(beta, n);
  const double rss = pk.rss(kept, beta);
  a.residual_rms = std::sqrt(rss / nk);
  const double var = rss / std::max(nk - kP, 1.0);
  a.sigma_fit = std::sqrt(var * (kept.Ginv(1, 1) + kept.Ginv(2, 2)));
  if (percycle) {
    const auto& X = *percycle;
    if (m >= 2) {
      cplx mean = 0;
      for (int j = 0; j < m; ++j) mean += X[static_cast<std::size_t>(j)];
      mean /= static_cast<double>(m);
      double s2 = 0;
      for (int j = 0; j < m; ++j) s2 += std::norm(X[static_cast<std::size_t>(j)] - mean);
      a.sigma_scatter = std::sqrt(s2 / (m - 1) / m);
    } else if (Nc >= 2) {
      a.sigma_scatter = std::abs(X[0] - X[1]);
    }
  }
  a.sigma = std::max(a.sigma_fit, a.sigma_scatter);
  return a;
}

}  // namespace

HarmonicFit fit_harmonics(std::span<const double> t, std::span<const double> y, double omega, int nh) {
  if (nh < 1 || nh > kHarmonics) throw Error(fmt::format("fit_harmonics: nh = {} outside 1..{}", nh, kHarmonics));
  if (t.size() != y.size() || t.size() < static_cast<std::size_t>(kP))
    throw Error("fit_harmonics: need equally long t and y with at least 11 samples");
  const int p = 1 + 2 * nh;
  Mat B = basis(t, 0, t.size(), omega, median_step(t));
  Eigen::MatrixXd Bp = B.leftCols(p);
  Eigen::Map<const Eigen::VectorXd> yv(y.data(), static_cast<Eigen::Index>(y.size()));
  Eigen::VectorXd beta = Bp.colPivHouseholderQr().solve(yv);
  HarmonicFit f;
  f.mean = beta(0);
  for (int n = 1; n <= nh; ++n) f.X.emplace_back(beta(2 * n - 1), -beta(2 * n));
  f.residual_rms = std::sqrt((yv - Bp * beta).squaredNorm() / static_cast<double>(y.size()));
  return f;
}

RunAnalysis analyze_run(const std::string& file, std::span<const double> t, double omega,
                        const std::vector<std::span<const double>>& motions,
                        const std::vector<std::span<const double>>& loads, const HarmonicOptions& opt) {
  const std::size_t N = t.size();
  if (N < 2) throw InputError(file, "", "fewer than two samples: nothing to analyse");
  if (!(omega > 0) || !std::isfinite(omega))
    throw InputError(file, "", fmt::format("oscillatory run needs a positive frequency (omega = {})", omega));
  for (auto& s : motions)
    if (s.size() != N) throw Error(file + ": motion signal length differs from the time column");
  for (auto& s : loads)
    if (s.size() != N) throw Error(file + ": load signal length differs from the time column");
  const CycleSet cs(file, t, omega, opt);
  const int Nc = cs.count();
  RunAnalysis ra;
  ra.cycles_total = Nc + (cs.start_up_excluded() ? 1 : 0);
  const std::size_t L = loads.size();
  // Per-cycle projections of every load, formed once: the cycle fits, the whole-record fit (+ the
  // partial cycle at the start) and the kept window's fit (the last m cycles) all use them.
  LoadCycles lc;
  lc.proj.resize(L);
  lc.X.resize(L);
  for (std::size_t l = 0; l < L; ++l) lc.proj[l] = cs.project(loads[l]), lc.X[l] = cs.fundamentals(lc.proj[l]);
  CleanLoads cl{std::vector<std::vector<double>>(L), {loads.begin(), loads.end()}, std::vector<SignalAmplitude>(L)};
  if (opt.fit_transient && Nc >= 2) remove_start_transients(cs, omega, loads, opt, lc, cl, ra);
  const int m = periodic_cycles(file, cs, lc, opt, ra);
  ra.cycles_used = m;
  const RecordWindow kept = cs.last(m);
  for (auto& s : motions) ra.motions.push_back(kept_amplitude(cs, kept, m, s, nullptr, nullptr, {}));
  for (std::size_t l = 0; l < L; ++l)
    ra.loads.push_back(kept_amplitude(cs, kept, m, cl.signal[l], &lc.proj[l], &lc.X[l], cl.amplitude[l]));
  double big = 0;
  for (auto& a : ra.loads) big = std::max(big, std::abs(a.X[0]));
  for (auto& a : ra.loads) {
    double h = 0;
    for (int n = 2; n <= kHarmonics; ++n) h += std::norm(a.X[static_cast<std::size_t>(n) - 1]);
    const double den = std::max({std::abs(a.X[0]), kScaleFloor * big, 1e-300});
    ra.nonlinearity = std::max(ra.nonlinearity, std::sqrt(h) / den);
  }
  return ra;
}

}  // namespace aerorom::spectral
