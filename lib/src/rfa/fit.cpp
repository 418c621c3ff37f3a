// Roger fit engine (design §4): constrained weighted linear least squares per (load, motion)
// entry for fixed poles (R3.4-3.11), Ceres refinement of the poles by variable projection.
//
// Variable projection: for given poles gamma the linear coefficients c(gamma) are the
// (constrained) least-squares solution, and Ceres minimises r(gamma) = W (y - A(gamma) c(gamma)).
// The Jacobian is exact: Ceres autodiff (Jets) through the small dense Householder solves.
// Poles are log-parameterised and bounded smoothly: log gamma = log gamma_min + log(gamma_max /
// gamma_min) sigmoid(p), p unbounded (Ceres box bounds on log gamma were tried: steps projected
// onto an active bound wreck the trust-region ratio and stall the refinement).
#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <memory>
#include <mutex>
#include <thread>

#include "aerorom/error.hpp"
#include "aerorom/rfa.hpp"
#include "core/util.hpp"
#include "rfa/fit_internal.hpp"

namespace aerorom {
namespace {

constexpr double kKMatchTol = 1e-9;         // constrain_k must equal a data k to this (absolute)
constexpr double kUncertaintyFloor = 1e-3;  // sigma floor, fraction of the entry scale
// Default weights: an entry whose data are mostly noise (its largest |Q| within a few sigma of its
// own measurement uncertainty, e.g. cd at alpha = 0) must not steer the shared poles. The weight
// scale of an entry is max(max_k |Q_ij|, kNoiseSigmas * rms_k sigma_ij).
constexpr double kNoiseSigmas = 3.0;
constexpr double kZeroScale = 1e-12;        // entry scale below this x the point's largest: "zero entry"
constexpr double kRankTol = 1e-11;          // relative column-pivoted-QR rank threshold (scaled columns)
constexpr double kPenaltyGain = 10.0;       // pole-distinctness penalty, x sqrt(2 initial cost)
constexpr int kStride = 6;                  // Jet width of the dynamic autodiff
constexpr double kAutoGammaMinFactor = 1.0 / 8;  // automatic gamma_min = kmin / 8 (FitOptions)
constexpr double kAutoGammaMaxFactor = 10.0;     // automatic gamma_max = 10 kmax
constexpr double kAtBoundRatio = 1.06;           // a pole within this ratio of a bound is "at" it (report)
// Extrapolation check: the lag terms' sum |Q~ - C0 - C1 ik| at kExtrapolationPoints log-spaced k in
// (kmax, kExtrapolationSpan kmax] (rotor harmonics reach a few times the data band); above
// kExtrapolationWarn x the entry's weight scale (its largest data value, or its noise) the
// summary warns.
constexpr int kExtrapolationPoints = 8;
constexpr double kExtrapolationSpan = 5.0;
constexpr double kExtrapolationWarn = 3.0;

template <class T>
using Mat = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;

/// One grid point, prepared for the least-squares fits.
struct Point {
  std::size_t iM = 0, iA = 0;
  Eigen::MatrixXd Y;      // 2K x E targets: rows 0..K-1 Re Q - C0, rows K..2K-1 Im Q
  Eigen::MatrixXd W;      // 2K x E weights of the residual rows
  Eigen::VectorXd C0;     // E
  Eigen::VectorXd scale;  // E  max_k |Q_ij|
  Eigen::VectorXd wscale; // E  the weight scale max(scale, kNoiseSigmas rms_k sigma_ij)
  bool uniform = true;    // W(:, e) constant per column: one factorisation serves every entry
};

struct Setup {
  std::vector<double> k;   // data k > 0
  std::vector<int> cons;   // indices into k of the equality constraints
  std::size_t E = 0;       // entries = loads x motions
  std::vector<Point> points;
  double gmin = 0, gmax = 0;  // pole bounds (automatic ones resolved from the data band)
  // Pole parameterisation: log gamma = lg_min + lg_span * sigmoid(p), p unbounded, so
  // gamma_min < gamma < gamma_max smoothly (no active-bound projections in the trust region).
  double lg_min = 0, lg_span = 1;
  template <class T>
  T log_gamma(const T& p) const { return T(lg_min) + T(lg_span) / (T(1.0) + exp(-p)); }
  double dlog_gamma(double p) const {  // d log gamma / dp
    const double sg = 1.0 / (1.0 + std::exp(-p));
    return lg_span * sg * (1.0 - sg);
  }
  double to_param(double g) const {
    const double sg = std::clamp((std::log(g) - lg_min) / lg_span, 1e-9, 1.0 - 1e-9);
    return std::log(sg / (1.0 - sg));
  }
};

/// Solve the (constrained) weighted LS of one point for poles g[0..n). C: (n+1) x E, R: 2K x E
/// weighted residuals. Works for double and Jets.
template <class T>
void solve_point(const Setup& S, const Point& P, const T* g, int n, Mat<T>* Cout, Mat<T>* R) {
  const int K = static_cast<int>(S.k.size());
  const int m = 2 * K, p = n + 1;
  const int E = static_cast<int>(S.E);
  Mat<T> A(m, p);
  for (int i = 0; i < K; ++i) {
    const double k = S.k[static_cast<std::size_t>(i)];
    A(i, 0) = T(0.0);
    A(K + i, 0) = T(k);
    for (int j = 0; j < n; ++j) {
      T den = k * k + g[j] * g[j];
      A(i, 1 + j) = T(k * k) / den;
      A(K + i, 1 + j) = (k * g[j]) / den;
    }
  }
  const int q = 2 * static_cast<int>(S.cons.size());
  Mat<T> Y = P.Y.cast<T>();
  Mat<T> C(p, E);
  // Nullspace of the constraint rows B c = d: B^T = Q [Rb; 0], c = Q1 Rb^-T d + N z.
  Mat<T> Q1, N, Rb;
  if (q > 0) {
    Mat<T> Bt(p, q);
    for (int c = 0; c < static_cast<int>(S.cons.size()); ++c) {
      Bt.col(2 * c) = A.row(S.cons[static_cast<std::size_t>(c)]).transpose();
      Bt.col(2 * c + 1) = A.row(K + S.cons[static_cast<std::size_t>(c)]).transpose();
    }
    Eigen::HouseholderQR<Mat<T>> qb(Bt);
    Mat<T> Qf = qb.householderQ();
    Q1 = Qf.leftCols(q);
    N = Qf.rightCols(p - q);
    Rb = qb.matrixQR().topLeftCorner(q, q).template triangularView<Eigen::Upper>();
  }
  auto solve = [&](const Mat<T>& Aw, const Mat<T>& Yw, const Mat<T>& D) -> Mat<T> {
    if (q == 0) return Eigen::HouseholderQR<Mat<T>>(Aw).solve(Yw);
    Mat<T> cp = Q1 * Rb.transpose().template triangularView<Eigen::Lower>().solve(D);
    Mat<T> AN = Aw * N;
    Mat<T> z = Eigen::HouseholderQR<Mat<T>>(AN).solve(Yw - Aw * cp);
    return cp + N * z;
  };
  auto dvals = [&](const Mat<T>& Ycols) {
    Mat<T> D(q, Ycols.cols());
    for (int c = 0; c < static_cast<int>(S.cons.size()); ++c) {
      D.row(2 * c) = Ycols.row(S.cons[static_cast<std::size_t>(c)]);
      D.row(2 * c + 1) = Ycols.row(K + S.cons[static_cast<std::size_t>(c)]);
    }
    return D;
  };
  if (P.uniform) {
    C = solve(A, Y, dvals(Y));
  } else {
    for (int e = 0; e < E; ++e) {
      Mat<T> w = P.W.col(e).cast<T>();
      Mat<T> Aw = w.asDiagonal() * A;
      Mat<T> Yw = w.cwiseProduct(Y.col(e));
      C.col(e) = solve(Aw, Yw, dvals(Y.col(e)));
    }
  }
  *R = (Y - A * C).cwiseProduct(P.W.cast<T>());
  if (Cout) *Cout = std::move(C);
}

struct PointCost {
  const Setup* S;
  const Point* P;
  int n;
  template <class T>
  bool operator()(T const* const* par, T* res) const {
    std::vector<T> g(static_cast<std::size_t>(n));
    for (int j = 0; j < n; ++j) g[static_cast<std::size_t>(j)] = exp(S->log_gamma(par[0][j]));
    Mat<T> R;
    solve_point<T>(*S, *P, g.data(), n, nullptr, &R);
    Eigen::Map<Mat<T>>(res, R.rows(), R.cols()) = R;
    for (Eigen::Index i = 0; i < R.size(); ++i)
      if (!ceres::isfinite(res[i])) return false;  // coalesced poles: reject the step
    return true;
  }
};

/// Analytic variable-projection Jacobian (Golub-Pereyra) for the common case: no extra
/// constraints, one weight per entry (one factorisation A = Q1 R for every entry). With
/// r_e = w_e (I - P) y_e and dA/dp_j = a_j' e_{1+j}^T (only column 1+j depends on pole j):
///   dr_e/dp_j = -w_e [ (I - P) a_j' C_{1+j,e} + Q1 R^-T e_{1+j} (a_j' . r_e / w_e) ].
class PointCostVP final : public ceres::CostFunction {
 public:
  PointCostVP(const Setup* S, const Point* P, int n) : S_(S), P_(P), n_(n) {
    set_num_residuals(static_cast<int>(2 * S->k.size() * S->E));
    mutable_parameter_block_sizes()->push_back(n);
  }
  bool Evaluate(double const* const* par, double* res, double** jac) const override {
    const int K = static_cast<int>(S_->k.size()), m = 2 * K, p = n_ + 1, E = static_cast<int>(S_->E);
    std::vector<double> g(static_cast<std::size_t>(n_));
    for (int j = 0; j < n_; ++j) g[static_cast<std::size_t>(j)] = std::exp(S_->log_gamma(par[0][j]));
    Eigen::MatrixXd A(m, p), dA(m, n_);
    for (int i = 0; i < K; ++i) {
      const double k = S_->k[static_cast<std::size_t>(i)];
      A(i, 0) = 0;
      A(K + i, 0) = k;
      for (int j = 0; j < n_; ++j) {
        const double gj = g[static_cast<std::size_t>(j)], den = k * k + gj * gj;
        A(i, 1 + j) = k * k / den;
        A(K + i, 1 + j) = k * gj / den;
        const double dl = S_->dlog_gamma(par[0][j]);                   // d log g / dp
        dA(i, j) = -2 * gj * gj * k * k / (den * den) * dl;            // g d/dg (k^2 / den)
        dA(K + i, j) = gj * k * (k * k - gj * gj) / (den * den) * dl;  // g d/dg (k g / den)
      }
    }
    Eigen::HouseholderQR<Eigen::MatrixXd> qr(A);
    const Eigen::MatrixXd Q1 = qr.householderQ() * Eigen::MatrixXd::Identity(m, p);
    const auto R = qr.matrixQR().topLeftCorner(p, p).triangularView<Eigen::Upper>();
    const Eigen::MatrixXd C = R.solve(Q1.transpose() * P_->Y);
    const Eigen::MatrixXd r = P_->Y - A * C;  // unweighted
    const Eigen::RowVectorXd w = P_->W.row(0);
    Eigen::Map<Eigen::MatrixXd> out(res, m, E);
    out = r * w.asDiagonal();
    if (!out.allFinite()) return false;
    if (jac && jac[0]) {
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(jac[0], m * E, n_);
      for (int j = 0; j < n_; ++j) {
        const Eigen::VectorXd v = dA.col(j);
        const Eigen::VectorXd Pv = v - Q1 * (Q1.transpose() * v);
        const Eigen::VectorXd u = Q1 * R.transpose().solve(Eigen::VectorXd::Unit(p, 1 + j));
        const Eigen::RowVectorXd sdot = v.transpose() * r;
        const Eigen::MatrixXd d = -(Pv * C.row(1 + j) + u * sdot) * w.asDiagonal();
        J.col(j) = Eigen::Map<const Eigen::VectorXd>(d.data(), m * E);
      }
      if (!J.allFinite()) return false;
    }
    return true;
  }

 private:
  const Setup* S_;
  const Point* P_;
  int n_;
};

/// Hinge penalty keeping consecutive poles at least min_ratio apart: w * max(0, log r - (p_{j+1} - p_j)).
struct DistinctCost {
  const Setup* S;
  int n;
  double log_ratio, w;
  template <class T>
  bool operator()(T const* const* par, T* res) const {
    for (int j = 0; j + 1 < n; ++j) {
      T v = T(log_ratio) - (S->log_gamma(par[0][j + 1]) - S->log_gamma(par[0][j]));
      res[j] = v > T(0.0) ? T(w / log_ratio) * v : T(0.0);
    }
    return true;
  }
};

/// Analytic VP Jacobian where it applies (no constraints, per-entry weights), autodiff otherwise.
ceres::CostFunction* make_point_cost(const Setup& S, const Point& P, int n, bool force_autodiff = false) {
  if (S.cons.empty() && P.uniform && !force_autodiff) return new PointCostVP(&S, &P, n);
  auto* cf = new ceres::DynamicAutoDiffCostFunction<PointCost, kStride>(new PointCost{&S, &P, n});
  cf->AddParameterBlock(n);
  cf->SetNumResiduals(static_cast<int>(2 * S.k.size() * S.E));
  return cf;
}

double data_cost(const Setup& S, const Point& P, const std::vector<double>& g) {
  Mat<double> R;
  solve_point<double>(S, P, g.data(), static_cast<int>(g.size()), nullptr, &R);
  return 0.5 * R.squaredNorm();
}

std::string klist(const std::vector<double>& k) {
  std::string s;
  for (std::size_t i = 0; i < k.size(); ++i) s += (i ? ", " : "") + fmt::format("{:g}", k[i]);
  return s;
}

/// Rank of the final LS matrix (columns scaled to unit norm).
void check_rank(const Setup& S, const std::vector<double>& g, double mach, double alpha) {
  const int K = static_cast<int>(S.k.size()), n = static_cast<int>(g.size());
  Eigen::MatrixXd A(2 * K, n + 1);
  for (int i = 0; i < K; ++i) {
    const double k = S.k[static_cast<std::size_t>(i)];
    A(i, 0) = 0;
    A(K + i, 0) = k;
    for (int j = 0; j < n; ++j) {
      const double gj = g[static_cast<std::size_t>(j)], den = k * k + gj * gj;
      A(i, 1 + j) = k * k / den;
      A(K + i, 1 + j) = k * gj / den;
    }
  }
  for (int j = 0; j <= n; ++j) A.col(j).normalize();
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
  qr.setThreshold(kRankTol);
  if (qr.rank() < n + 1)
    throw NumericError(fmt::format(
        "the least-squares matrix for {} poles ({}) is rank deficient (rank {} of {}) at M = {:g}, "
        "alpha = {:g} deg: the poles are too close together or the data frequencies ({}) cannot "
        "separate them; use fewer poles or a --pole-list with well-separated poles",
        n, klist(g), qr.rank(), n + 1, mach, alpha, klist(S.k)));
}

/// Reports Ceres iterations of the grid refinement as progress (done = iteration, total = limit).
struct ProgressCallback final : ceres::IterationCallback {
  const ProgressFn* fn;
  int total;
  std::string label;
  ProgressCallback(const ProgressFn* f, int t, std::string l) : fn(f), total(t), label(std::move(l)) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    (*fn)(static_cast<std::size_t>(s.iteration), static_cast<std::size_t>(total), label);
    return ceres::SOLVER_CONTINUE;
  }
};

struct PoleSetResult {
  std::vector<double> poles;
  double initial_cost = 0, final_cost = 0;
  int iterations = 0;
  std::string termination;
  bool kept_start = false;
};

/// Refine one pole set over the given points (grid sharing: all points; point sharing: one).
PoleSetResult refine(const Setup& S, const std::vector<const Point*>& pts, std::vector<double> g0,
                     const FitOptions& o, int threads, bool report = false) {
  PoleSetResult r;
  std::sort(g0.begin(), g0.end());
  for (auto* P : pts) r.initial_cost += data_cost(S, *P, g0);
  r.poles = g0;
  r.final_cost = r.initial_cost;
  if (!o.refine) {
    r.termination = "fixed poles";
    return r;
  }
  const int n = static_cast<int>(g0.size());
  std::vector<double> p(g0.size());
  for (std::size_t j = 0; j < g0.size(); ++j) p[j] = S.to_param(g0[j]);
  ceres::Problem problem;
  for (auto* P : pts) problem.AddResidualBlock(make_point_cost(S, *P, n), nullptr, p.data());
  if (n > 1) {
    const double w = kPenaltyGain * std::sqrt(2 * r.initial_cost) + 1e-12;
    auto* cf = new ceres::DynamicAutoDiffCostFunction<DistinctCost, kStride>(
        new DistinctCost{&S, n, std::log(o.min_pole_ratio), w});
    cf->AddParameterBlock(n);
    cf->SetNumResiduals(n - 1);
    problem.AddResidualBlock(cf, nullptr, p.data());
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = o.max_iterations;
  so.function_tolerance = o.function_tolerance;
  so.parameter_tolerance = o.parameter_tolerance;
  so.gradient_tolerance = o.gradient_tolerance;
  so.num_threads = threads;
  so.logging_type = ceres::SILENT;
  std::unique_ptr<ProgressCallback> cb;
  if (report && o.progress) {
    cb = std::make_unique<ProgressCallback>(&o.progress, o.max_iterations, fmt::format("refining {} poles", n));
    so.callbacks.push_back(cb.get());
  }
  ceres::Solver::Summary sum;
  ceres::Solve(so, &problem, &sum);
  r.iterations = static_cast<int>(sum.iterations.size()) - 1;
  r.termination = ceres::TerminationTypeToString(sum.termination_type);
  std::vector<double> g(g0.size());
  for (std::size_t j = 0; j < g.size(); ++j) g[j] = std::exp(S.log_gamma(p[j]));
  std::sort(g.begin(), g.end());
  double c = 0;
  bool finite = true;
  for (auto* P : pts) c += data_cost(S, *P, g);
  for (double v : g) finite = finite && std::isfinite(v);
  int accepted = 0;  // successful steps after iteration 0
  for (std::size_t i = 1; i < sum.iterations.size(); ++i) accepted += sum.iterations[i].step_is_successful;
  if (accepted > 0 && finite && std::isfinite(c) && c < r.initial_cost) {
    r.poles = g;
    r.final_cost = c;
  } else {
    r.kept_start = c > r.initial_cost || !finite || !std::isfinite(c);  // never end above the start
  }
  return r;
}

/// Validate the spectra and prepare the points (weights, targets).
Setup prepare(const Spectra& s, const FitOptions& o) {
  const std::string src = s.source_manifest.empty() ? "spectra of case '" + s.case_name + "'" : s.source_manifest;
  const std::size_t nm = s.mach.size(), na = s.alpha_deg.size(), nk = s.k.size();
  const std::size_t nl = s.loads.size(), nh = s.motions.size();
  if (nm == 0 || na == 0 || nl == 0 || nh == 0)
    throw InputError(src, "spectra grid", "empty Mach, alpha, load or motion axis");
  if (nk < 2 || s.k[0] != 0.0)
    throw InputError(src, "spectra k axis", "need k[0] = 0 (Q(0)) and at least one k > 0, got k = " + klist(s.k));
  for (std::size_t i = 1; i < nk; ++i)
    if (!(s.k[i] > s.k[i - 1])) throw InputError(src, "spectra k axis", "k must be strictly ascending, got k = " + klist(s.k));
  if (s.Q.shape != std::vector<std::size_t>{nm, na, nk, nl, nh})
    throw InputError(src, "Q", "shape does not match [mach][alpha][k][load][motion]");
  if (o.use_uncertainty && s.uncertainty.shape != s.Q.shape)
    throw InputError(src, "uncertainty", "shape does not match Q (needed by use_uncertainty)");
  Setup S;
  S.k.assign(s.k.begin() + 1, s.k.end());
  S.gmin = o.gamma_min > 0 ? o.gamma_min : kAutoGammaMinFactor * S.k.front();
  S.gmax = o.gamma_max > 0 ? o.gamma_max : kAutoGammaMaxFactor * S.k.back();
  if (!(S.gmax > S.gmin))
    throw Error(fmt::format("fit options: gamma_min/gamma_max: need gamma_min < gamma_max, got {:g} ({}) and {:g} ({}); "
                            "the automatic bounds are kmin / 8 and 10 kmax of the data band {:g}..{:g}",
                            S.gmin, o.gamma_min > 0 ? "given" : "automatic", S.gmax, o.gamma_max > 0 ? "given" : "automatic",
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
              throw InputError(src, fmt::format("Q at M = {:g}, alpha = {:g} deg, k = {:g}, {}/{}", s.mach[i],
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
      // uniform: every entry's weight is the same at every k (one unweighted solve serves all
      // entries, and the analytic variable-projection Jacobian applies)
      P.uniform = !o.use_uncertainty;
      for (Eigen::Index e = 0; e < P.W.cols() && P.uniform; ++e)
        P.uniform = (P.W.col(e).array() == P.W(0, e)).all();
      S.points.push_back(std::move(P));
    }
  return S;
}

/// Largest number of poles the data determine (FitOptions::n_poles): n + 1 <= K.
int max_poles(const Setup& S) { return max_poles_for(S.k.size()); }

std::string too_many(int n, const Setup& S) {
  if (max_poles(S) < 1)
    return fmt::format("{} poles need at least {} data frequencies (k > 0); the spectra have {} (k = {}): a Roger fit "
                       "with lag poles needs at least 2",
                       n, n + 1, S.k.size(), klist(S.k));
  return fmt::format("{} poles need at least {} data frequencies (k > 0); the spectra have {} (k = {}): use --poles <= {}",
                     n, n + 1, S.k.size(), klist(S.k), max_poles(S));
}

struct Trial {
  int n = 0;
  std::vector<std::vector<double>> initial_poles, final_poles;  // per pole set
  std::vector<std::vector<double>> point_poles;                 // per point (final)
  double initial_cost = 0, final_cost = 0;
  int iterations = 0;
  std::string termination;
  std::vector<std::string> warnings;
  double initial_max_error = 0;
};

double point_max_error(const Setup& S, const Point& P, const std::vector<double>& g) {
  Mat<double> R;
  solve_point<double>(S, P, g.data(), static_cast<int>(g.size()), nullptr, &R);
  // relative error |Q~ - Q| / scale: undo the row weights of the residual
  const int K = static_cast<int>(S.k.size());
  double mx = 0;
  for (int e = 0; e < static_cast<int>(S.E); ++e)
    for (int q = 0; q < K; ++q) {
      const double re = R(q, e) / P.W(q, e), im = R(K + q, e) / P.W(K + q, e);
      mx = std::max(mx, std::hypot(re, im) / P.scale(e));
    }
  return mx;
}

// Share of a point's entries (k > 0, with an uncertainty in the spectra) whose fit error is
// within 2 sigma: (within, counted).
std::pair<std::size_t, std::size_t> point_within_2sigma(const Setup& S, const Spectra& s, const Point& P,
                                                        const std::vector<double>& g) {
  if (s.uncertainty.shape != s.Q.shape) return {0, 0};
  Mat<double> R;
  solve_point<double>(S, P, g.data(), static_cast<int>(g.size()), nullptr, &R);
  const int K = static_cast<int>(S.k.size());
  const std::size_t nh = s.motions.size();
  std::size_t within = 0, n = 0;
  for (int e = 0; e < static_cast<int>(S.E); ++e)
    for (int q = 0; q < K; ++q) {
      const double sg = s.uncertainty(P.iM, P.iA, static_cast<std::size_t>(q) + 1, static_cast<std::size_t>(e) / nh,
                                      static_cast<std::size_t>(e) % nh);
      if (!(sg > 0)) continue;
      const double re = R(q, e) / P.W(q, e), im = R(K + q, e) / P.W(K + q, e);
      ++n;
      within += std::hypot(re, im) <= 2 * sg;
    }
  return {within, n};
}

Trial run_order(const Setup& S, int n, const std::vector<double>& start, const FitOptions& o) {
  Trial t;
  t.n = n;
  const double kmin = S.k.front(), kmax = S.k.back();
  std::vector<double> g0 = start.empty() ? bode_poles(n, kmin, kmax) : start;
  for (double& v : g0) v = std::clamp(v, S.gmin, S.gmax);
  std::sort(g0.begin(), g0.end());
  for (std::size_t j = 1; j < g0.size(); ++j)
    if (g0[j] < g0[j - 1] * o.min_pole_ratio) {
      if (!start.empty())
        throw Error(fmt::format("fit options: initial poles {} are closer than the minimum ratio {:g} (min_pole_ratio)",
                                klist(g0), o.min_pole_ratio));
      g0[j] = g0[j - 1] * o.min_pole_ratio;  // after clamping to a bound
    }
  const std::size_t np = S.points.size();
  for (const auto& P : S.points) t.initial_max_error = std::max(t.initial_max_error, point_max_error(S, P, g0));
  if (o.sharing == PoleSharing::grid) {
    std::vector<const Point*> pts;
    for (const auto& P : S.points) pts.push_back(&P);
    PoleSetResult r = refine(S, pts, g0, o, std::max(1, o.threads), true);
    t.initial_poles = {g0};
    t.final_poles = {r.poles};
    t.point_poles.assign(np, r.poles);
    t.initial_cost = r.initial_cost;
    t.final_cost = r.final_cost;
    t.iterations = r.iterations;
    t.termination = r.termination;
    if (r.kept_start) t.warnings.push_back("the refinement ended above the initial cost; the initial poles were kept");
    if (o.progress) o.progress(static_cast<std::size_t>(o.max_iterations), static_cast<std::size_t>(o.max_iterations), fmt::format("refining {} poles", n));
  } else {
    // Per-point sets start from the grid-refined set (a warm start: the grid optimum is
    // close to every point's), then each point is refined on its own, in parallel.
    std::vector<const Point*> all;
    for (const auto& P : S.points) all.push_back(&P);
    PoleSetResult gr = refine(S, all, g0, o, std::max(1, o.threads), true);
    const double bode_cost = gr.initial_cost;
    std::vector<PoleSetResult> res(np);
    std::atomic<std::size_t> next{0}, done{0};
    std::mutex err_mu;
    std::exception_ptr err;
    auto worker = [&] {
      for (std::size_t i = next++; i < np; i = next++) {
        try {
          res[i] = refine(S, {&S.points[i]}, gr.poles, o, 1);
        } catch (...) {
          std::lock_guard lk(err_mu);
          if (!err) err = std::current_exception();
        }
        const std::size_t d = ++done;
        if (o.progress) o.progress(d, np, fmt::format("refining {} poles per point", n));
      }
    };
    const int nt = std::max(1, std::min<int>(o.threads, static_cast<int>(np)));
    std::vector<std::thread> th;
    for (int i = 1; i < nt; ++i) th.emplace_back(worker);
    worker();
    for (auto& x : th) x.join();
    if (err) std::rethrow_exception(err);
    std::vector<std::string> terms;
    int kept = 0;
    for (auto& r : res) {
      t.initial_poles.push_back(g0);
      t.final_poles.push_back(r.poles);
      t.point_poles.push_back(r.poles);
      t.final_cost += r.final_cost;
      t.iterations += r.iterations;
      kept += r.kept_start;
      if (std::find(terms.begin(), terms.end(), r.termination) == terms.end()) terms.push_back(r.termination);
    }
    t.initial_cost = bode_cost;
    t.iterations += gr.iterations;
    for (std::size_t i = 0; i < terms.size(); ++i) t.termination += (i ? "," : "") + terms[i];
    if (kept)
      t.warnings.push_back(fmt::format("at {} grid point(s) the refinement ended above the initial cost; the initial poles were kept", kept));
  }
  return t;
}

}  // namespace

namespace detail {
double jacobian_mismatch(const Spectra& s, const FitOptions& o, const std::vector<double>& poles) {
  Setup S = prepare(s, o);
  const int n = static_cast<int>(poles.size());
  std::vector<double> p(poles.size());
  for (std::size_t j = 0; j < p.size(); ++j) p[j] = S.to_param(poles[j]);
  const double* par[] = {p.data()};
  double worst = 0;
  for (const auto& P : S.points) {
    std::unique_ptr<ceres::CostFunction> a(make_point_cost(S, P, n)), b(make_point_cost(S, P, n, true));
    const int nr = a->num_residuals();
    std::vector<double> ra(static_cast<std::size_t>(nr)), rb(ra.size()), ja(ra.size() * p.size()), jb(ja.size());
    double* jpa[] = {ja.data()};
    double* jpb[] = {jb.data()};
    if (!a->Evaluate(par, ra.data(), jpa) || !b->Evaluate(par, rb.data(), jpb)) return HUGE_VAL;
    double scale = 0;
    for (double v : jb) scale = std::max(scale, std::abs(v));
    for (std::size_t i = 0; i < ja.size(); ++i) worst = std::max(worst, std::abs(ja[i] - jb[i]) / scale);
    for (std::size_t i = 0; i < ra.size(); ++i) worst = std::max(worst, std::abs(ra[i] - rb[i]));
  }
  return worst;
}
}  // namespace detail

void FitOptions::validate() const {
  auto bad = [](const std::string& field, const std::string& problem) { throw Error("fit options: " + field + ": " + problem); };
  if (pole_list.empty() && target_error <= 0 && target_within_2sigma <= 0 && (n_poles < 0 || n_poles > 30))
    bad("n_poles", fmt::format("must be in 1..30, or 0 for the default {} capped to the data (got {})", kDefaultPoles, n_poles));
  if (!pole_list.empty() && target_error > 0) bad("pole_list", "cannot be combined with target_error (automatic order)");
  if (!(target_error >= 0) || !std::isfinite(target_error)) bad("target_error", "must be a finite number >= 0");
  if (!(target_within_2sigma >= 0 && target_within_2sigma <= 1))
    bad("target_within_2sigma", fmt::format("must be a share in [0, 1], e.g. 0.95 (got {:g})", target_within_2sigma));
  if (!pole_list.empty() && target_within_2sigma > 0)
    bad("pole_list", "cannot be combined with target_within_2sigma (automatic order)");
  if (max_auto_poles < 1 || max_auto_poles > 30) bad("max_auto_poles", "must be in 1..30");
  if (!(gamma_min >= 0) || !std::isfinite(gamma_min))
    bad("gamma_min", fmt::format("must be > 0, or 0 for automatic (kmin / 8); got {:g}", gamma_min));
  if (!(gamma_max >= 0) || !std::isfinite(gamma_max))
    bad("gamma_max", fmt::format("must be > 0, or 0 for automatic (10 kmax); got {:g}", gamma_max));
  if (gamma_min > 0 && gamma_max > 0 && !(gamma_max > gamma_min))
    bad("gamma_min/gamma_max", fmt::format("need gamma_min < gamma_max (got {:g}, {:g})", gamma_min, gamma_max));
  if (!(min_pole_ratio > 1)) bad("min_pole_ratio", "must be > 1");
  if (!(noise_fraction >= 0 && noise_fraction < 1))
    bad("noise_fraction", fmt::format("must be in [0, 1): a fraction of the entry scale, 0 = scale weights only (got {:g})",
                                      noise_fraction));
  for (double g : pole_list)
    if (!(g > 0) || !std::isfinite(g)) bad("pole_list", fmt::format("poles must be finite and > 0 (got {:g})", g));
  for (double k : constrain_k)
    if (!(k > 0)) bad("constrain_k", fmt::format("constraint frequencies must be > 0 (k = 0 is always imposed); got {:g}", k));
  if (max_iterations < 0) bad("max_iterations", "must be >= 0");
  if (threads < 1) bad("threads", "must be >= 1");
}

nlohmann::json FitOptions::json() const {
  return {{"n_poles", n_poles}, {"pole_list", pole_list},
          {"pole_sharing", sharing == PoleSharing::grid ? "grid" : "point"},
          {"target_error", target_error}, {"target_within_2sigma", target_within_2sigma}, {"max_auto_poles", max_auto_poles},
          {"gamma_min", gamma_min}, {"gamma_max", gamma_max}, {"min_pole_ratio", min_pole_ratio},
          {"refine", refine}, {"noise_fraction", noise_fraction}, {"use_uncertainty", use_uncertainty},
          {"constrain_k", constrain_k},
          {"reduce_poles", reduce_poles}, {"max_iterations", max_iterations}};
}

int max_poles_for(std::size_t n_data_frequencies) { return static_cast<int>(n_data_frequencies) - 1; }

ModelData fit(const Spectra& s, const FitOptions& o, FitSummary* summary) {
  const auto t0 = std::chrono::steady_clock::now();
  o.validate();
  Setup S = prepare(s, o);
  for (double g : o.pole_list)
    if (!(g >= S.gmin && g <= S.gmax))
      throw Error(fmt::format("fit options: pole_list: pole {:g} is outside [gamma_min, gamma_max] = [{:g}, {:g}]{}", g,
                              S.gmin, S.gmax,
                              o.gamma_min > 0 && o.gamma_max > 0
                                  ? ""
                                  : fmt::format(" (automatic bounds kmin / 8, 10 kmax of the data band {:g}..{:g}; "
                                                "set --gamma-min / --gamma-max to widen them)",
                                                S.k.front(), S.k.back())));
  FitSummary sum;
  sum.gamma_min = S.gmin;
  sum.gamma_max = S.gmax;
  const int nmax = max_poles(S);
  const int ncons = 2 * static_cast<int>(S.cons.size());
  auto check_n = [&](int n) {
    if (n + 1 < ncons)
      throw NumericError(fmt::format("{} equality constraints (constrain_k = {}) need at least {} poles; got {}",
                                     S.cons.size(), klist(o.constrain_k), ncons - 1, n));
  };
  Trial best;
  // Default order (no --poles / --pole-list / target): on spectra that carry uncertainties, the
  // fewest poles up to kDefaultPoles (capped to the data) that fit within the data noise
  // (kDefaultWithin2Sigma of the entries within 2 sigma); more poles than that fit the noise and
  // extrapolate wildly above the data band. Without uncertainties: kDefaultPoles, capped.
  const bool by_default = o.pole_list.empty() && o.n_poles == 0 && o.target_error <= 0 && o.target_within_2sigma <= 0;
  bool have_sigma = false;
  if (by_default && s.uncertainty.shape == s.Q.shape)
    for (std::size_t i = 0; i < s.uncertainty.size() && !have_sigma; ++i) have_sigma = s.uncertainty.data[i] > 0;
  const bool noise_default = by_default && have_sigma;
  const double target_2s = noise_default ? FitOptions::kDefaultWithin2Sigma : o.target_within_2sigma;
  if (o.target_error > 0 || target_2s > 0) {
    sum.auto_order = true;
    if (noise_default && nmax < 1) throw NumericError(too_many(1, S));
    const int top = std::min(noise_default ? FitOptions::kDefaultPoles : o.max_auto_poles, nmax);
    bool met = false;
    for (int n = std::max(1, ncons - 1); n <= top; ++n) {
      Trial t = run_order(S, n, {}, o);
      double mx = 0;
      std::size_t within = 0, counted = 0;
      for (std::size_t i = 0; i < S.points.size(); ++i) {
        mx = std::max(mx, point_max_error(S, S.points[i], t.point_poles[i]));
        const auto [w, c] = point_within_2sigma(S, s, S.points[i], t.point_poles[i]);
        within += w, counted += c;
      }
      const double share = counted ? static_cast<double>(within) / static_cast<double>(counted) : 0.0;
      sum.order_trials.push_back({n, mx, share});
      best = std::move(t);
      if ((o.target_error <= 0 || mx <= o.target_error) && (target_2s <= 0 || share >= target_2s)) {
        met = true;
        break;
      }
    }
    if (sum.order_trials.empty()) throw NumericError(too_many(std::max(1, ncons - 1), S));
    if (!met && noise_default) {
      sum.warnings.push_back(fmt::format(
          "default order: no fit with up to {} poles puts {:.0f} % of the entries within 2 sigma of the data (best {:.1f} % "
          "with {}): the model, not the data noise, limits the fit{}",
          top, 100 * target_2s, 100 * sum.order_trials.back().within_2sigma, top,
          top < FitOptions::kDefaultPoles
              ? fmt::format("; the spectra's {} data frequencies allow no more poles (n poles need n + 1)", S.k.size())
              : ""));
    } else if (!met) {
      const auto& last = sum.order_trials.back();
      std::string what;
      if (o.target_error > 0) what = fmt::format("target error {:g} (best {:.3g})", o.target_error, last.max_rel_error);
      if (target_2s > 0)
        what += fmt::format("{}{:.1f} % within 2 sigma (best {:.1f} %)", what.empty() ? "" : " and ", 100 * target_2s,
                            100 * last.within_2sigma);
      sum.warnings.push_back(fmt::format("{} not met with up to {} poles; {}", what, top,
                                         top < o.max_auto_poles ? "the data frequencies allow no more poles" : "raise max_auto_poles"));
    }
  } else {
    int n = !o.pole_list.empty() ? static_cast<int>(o.pole_list.size()) : by_default ? FitOptions::kDefaultPoles : o.n_poles;
    std::vector<double> start = o.pole_list;
    if (by_default && n > nmax) {
      if (nmax < 1) throw NumericError(too_many(1, S));
      sum.warnings.push_back(fmt::format("default {} poles reduced to {}: the spectra have {} data frequencies (k > 0; "
                                         "n poles need n + 1)",
                                         n, nmax, S.k.size()));
      n = nmax;
    } else if (n > nmax) {
      if (!o.reduce_poles || nmax < 1) throw NumericError(too_many(n, S));
      sum.warnings.push_back(too_many(n, S) + "; reduced to " + std::to_string(nmax) + " poles");
      n = nmax;
      if (!start.empty()) start.clear();
    }
    check_n(n);
    best = run_order(S, n, start, o);
  }
  if (best.termination.find("NO_CONVERGENCE") != std::string::npos)
    best.warnings.push_back(fmt::format("the pole refinement stopped at the iteration limit (max_iterations = {}) before "
                                        "converging: the poles improve on the start but may not be optimal",
                                        o.max_iterations));
  for (std::size_t i = 0; i < S.points.size(); ++i)
    check_rank(S, best.point_poles[i], s.mach[S.points[i].iM], s.alpha_deg[S.points[i].iA]);

  // Coefficients and metrics.
  const std::size_t nm = s.mach.size(), na = s.alpha_deg.size(), nl = s.loads.size(), nh = s.motions.size();
  const std::size_t n = static_cast<std::size_t>(best.n), K = S.k.size();
  ModelData m;
  detail::copy_case_identity(s, m);
  m.mach = s.mach;
  m.alpha_deg = s.alpha_deg;
  m.loads = s.loads;
  m.motions = s.motions;
  m.sharing = o.sharing;
  m.n_poles = best.n;
  m.poles = NdArray<double>({nm, na, n});
  m.coefficients = NdArray<double>({nm, na, n + 2, nl, nh});
  m.max_rel_error = NdArray<double>({nm, na, nl, nh});
  m.rms_rel_error = NdArray<double>({nm, na, nl, nh});
  sum.point_max_rel_error = NdArray<double>({nm, na});
  sum.max_sigma_error = NdArray<double>({nm, na, nl, nh});
  const bool has_sigma = s.uncertainty.shape == s.Q.shape;
  std::size_t within = 0;
  for (std::size_t ip = 0; ip < S.points.size(); ++ip) {
    const Point& P = S.points[ip];
    const auto& g = best.point_poles[ip];
    Mat<double> C, R;
    solve_point<double>(S, P, g.data(), static_cast<int>(n), &C, &R);
    for (std::size_t j = 0; j < n; ++j) m.poles(P.iM, P.iA, j) = g[j];
    for (std::size_t l = 0; l < nl; ++l)
      for (std::size_t h = 0; h < nh; ++h) {
        const auto e = static_cast<Eigen::Index>(l * nh + h);
        m.coefficients(P.iM, P.iA, 0, l, h) = P.C0(e);
        for (std::size_t t = 0; t <= n; ++t) m.coefficients(P.iM, P.iA, t + 1, l, h) = C(static_cast<Eigen::Index>(t), e);
        // errors over every k of the spectra (k = 0 included: C0 = Re Q(0), so it is |Im Q(0)|)
        std::vector<double> coef(n + 2);
        for (std::size_t t = 0; t < n + 2; ++t) coef[t] = m.coefficients(P.iM, P.iA, t, l, h);
        double mx = 0, ss = 0;
        for (std::size_t q = 0; q <= K; ++q) {
          const double kq = q == 0 ? 0.0 : S.k[q - 1];
          const double abs_err = std::abs(roger_eval(kq, g, coef) - s.Q(P.iM, P.iA, q, l, h));
          const double err = abs_err / P.scale(e);
          ss += err * err;
          if (err > mx) mx = err;
          if (err > sum.worst.error) sum.worst = {s.mach[P.iM], s.alpha_deg[P.iA], kq, s.loads[l], s.motions[h], err};
          if (const double sg = has_sigma && q > 0 ? s.uncertainty(P.iM, P.iA, q, l, h) : 0.0; sg > 0) {
            const double z = abs_err / sg;
            ++sum.sigma_entries;
            within += z <= 2.0;
            auto& mz = sum.max_sigma_error(P.iM, P.iA, l, h);
            mz = std::max(mz, z);
            if (z > sum.worst_sigma.error) sum.worst_sigma = {s.mach[P.iM], s.alpha_deg[P.iA], kq, s.loads[l], s.motions[h], z};
          }
        }
        // above the data band: the lag terms' sum (Q~ - C0 - C1 ik: the C1 term's linear growth is
        // the apparent-mass physics) against the entry's weight scale (its largest data value, or
        // 3 rms sigma for a noise-only entry)
        const double kmax = S.k.back();
        std::vector<double> lag = coef;
        lag[0] = lag[1] = 0;
        for (int j = 1; j <= kExtrapolationPoints; ++j) {
          const double kx = kmax * std::pow(kExtrapolationSpan, static_cast<double>(j) / kExtrapolationPoints);
          const double gr = std::abs(roger_eval(kx, g, lag)) / P.wscale(e);
          if (gr > sum.extrapolation.error)
            sum.extrapolation = {s.mach[P.iM], s.alpha_deg[P.iA], kx, s.loads[l], s.motions[h], gr};
        }
        m.max_rel_error(P.iM, P.iA, l, h) = mx;
        m.rms_rel_error(P.iM, P.iA, l, h) = std::sqrt(ss / static_cast<double>(K + 1));
        sum.point_max_rel_error(P.iM, P.iA) = std::max(sum.point_max_rel_error(P.iM, P.iA), mx);
      }
  }
  m.statics = s.statics;
  if (o.keep_spectra) m.spectra = s;

  sum.n_poles = best.n;
  sum.termination = best.termination;
  sum.iterations = best.iterations;
  sum.initial_cost = best.initial_cost;
  sum.final_cost = best.final_cost;
  sum.initial_poles = best.initial_poles;
  sum.final_poles = best.final_poles;
  sum.initial_max_rel_error = best.initial_max_error;
  sum.final_max_rel_error = sum.worst.error;
  sum.max_rel_error = m.max_rel_error;
  sum.rms_rel_error = m.rms_rel_error;
  sum.within_2sigma = sum.sigma_entries ? static_cast<double>(within) / static_cast<double>(sum.sigma_entries) : 0.0;
  if (sum.extrapolation.error > kExtrapolationWarn)
    sum.warnings.push_back(fmt::format(
        "above the data band the fit's lag terms reach {:.3g} x the largest data value (or noise) of {}/{} (M = {:g}, alpha = {:g} "
        "deg, k = {:.3g}): pole pairs with large opposite residues fit the data and not beyond; fewer poles "
        "(--target-within-2sigma 0.95) or a lower --gamma-max extrapolate more safely",
        sum.extrapolation.error, name(sum.extrapolation.load), name(sum.extrapolation.motion), sum.extrapolation.mach,
        sum.extrapolation.alpha_deg, sum.extrapolation.k));
  for (auto& w : best.warnings) sum.warnings.push_back(w);
  sum.status = sum.warnings.empty() ? Status::ok : Status::warning;
  sum.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  sum.message = fmt::format("{} poles ({} sharing), cost {:.4g} -> {:.4g}, max relative error {:.3g} -> {:.3g} "
                            "(worst {}/{} at M = {:g}, alpha = {:g} deg, k = {:g})",
                            best.n, o.sharing == PoleSharing::grid ? "grid" : "point", sum.initial_cost, sum.final_cost,
                            sum.initial_max_rel_error, sum.final_max_rel_error, name(sum.worst.load),
                            name(sum.worst.motion), sum.worst.mach, sum.worst.alpha_deg, sum.worst.k);

  m.provenance["software"] = std::string("aerorom ") + AEROROM_VERSION;
  m.provenance["created"] = detail::now_utc_iso8601();
  m.provenance["source_manifest"] = s.source_manifest;
  m.provenance["source_manifest_sha256"] = s.source_manifest_sha256;
  FitOptions used = o;  // as resolved: pole count and bounds actually used
  used.n_poles = best.n;
  used.gamma_min = S.gmin;
  used.gamma_max = S.gmax;
  nlohmann::json oj = used.json();
  oj["n_poles_requested"] = o.n_poles;  // 0: the default, capped to the data
  oj["gamma_min_requested"] = o.gamma_min;  // 0: automatic
  oj["gamma_max_requested"] = o.gamma_max;
  m.provenance["fit_options"] = oj.dump();
  m.provenance["fit_summary"] = nlohmann::json{{"status", std::string(name(sum.status))}, {"message", sum.message},
                                               {"termination", sum.termination}, {"iterations", sum.iterations},
                                               {"initial_cost", sum.initial_cost}, {"final_cost", sum.final_cost}}
                                    .dump();
  if (summary) *summary = std::move(sum);
  return m;
}

// Final poles pressed against a bound (the data ask for a lag outside it; a pair there with
// opposite residues acts like a step near k = 0 or a k^2 term), counted over all pole sets.
std::pair<std::size_t, std::size_t> FitSummary::poles_at_bounds() const {
  std::size_t lo = 0, hi = 0;
  for (const auto& set : final_poles)
    for (double g : set) {
      lo += g <= gamma_min * kAtBoundRatio;
      hi += g >= gamma_max / kAtBoundRatio;
    }
  return {lo, hi};
}

nlohmann::json FitSummary::json(const Spectra& s) const {
  nlohmann::json j;
  j["status"] = std::string(name(status));
  j["message"] = message;
  j["termination"] = termination;
  j["iterations"] = iterations;
  j["n_poles"] = n_poles;
  j["auto_order"] = auto_order;
  j["gamma_min"] = gamma_min;
  j["gamma_max"] = gamma_max;
  auto trials = nlohmann::json::array();
  for (auto& tr : order_trials)
    trials.push_back({{"n_poles", tr.n_poles}, {"max_rel_error", tr.max_rel_error}, {"within_2sigma", tr.within_2sigma}});
  j["order_trials"] = trials;
  j["initial_cost"] = initial_cost;
  j["final_cost"] = final_cost;
  j["initial_max_rel_error"] = initial_max_rel_error;
  j["final_max_rel_error"] = final_max_rel_error;
  j["initial_poles"] = initial_poles;
  j["final_poles"] = final_poles;
  auto worst_json = [](const FitWorst& w, const char* error_key) {
    return nlohmann::json{{"mach", w.mach},
                          {"alpha_deg", w.alpha_deg},
                          {"k", w.k},
                          {"load", std::string(name(w.load))},
                          {"motion", std::string(name(w.motion))},
                          {error_key, w.error}};
  };
  j["worst"] = worst_json(worst, "rel_error");
  j["sigma_entries"] = sigma_entries;
  j["within_2sigma"] = within_2sigma;
  j["worst_sigma"] = worst_json(worst_sigma, "sigma_error");
  j["extrapolation"] = worst_json(extrapolation, "growth");
  const auto [at_lo, at_hi] = poles_at_bounds();
  j["poles_at_bounds"] = {{"gamma_min", at_lo}, {"gamma_max", at_hi}};
  auto pts = nlohmann::json::array();
  const std::size_t nm = s.mach.size(), na = s.alpha_deg.size();
  if (max_rel_error.shape.size() == 4)
    for (std::size_t i = 0; i < nm; ++i)
      for (std::size_t a = 0; a < na; ++a) {
        nlohmann::json p{{"mach", s.mach[i]}, {"alpha_deg", s.alpha_deg[a]}, {"max_rel_error", point_max_rel_error(i, a)}};
        auto ent = nlohmann::json::array();
        for (std::size_t l = 0; l < s.loads.size(); ++l)
          for (std::size_t h = 0; h < s.motions.size(); ++h)
            ent.push_back({{"load", std::string(name(s.loads[l]))}, {"motion", std::string(name(s.motions[h]))},
                           {"max_rel_error", max_rel_error(i, a, l, h)}, {"rms_rel_error", rms_rel_error(i, a, l, h)},
                           {"max_sigma_error", max_sigma_error.shape.size() == 4 ? max_sigma_error(i, a, l, h) : 0.0}});
        p["entries"] = ent;
        pts.push_back(p);
      }
  j["points"] = pts;
  j["warnings"] = warnings;
  j["seconds"] = seconds;
  return j;
}

std::string FitSummary::text(const Spectra& s) const {
  auto poles = [](const std::vector<std::vector<double>>& p) {
    if (p.empty()) return std::string("-");
    std::string r = klist(p.front());
    if (p.size() > 1) r += fmt::format(" (first of {} per-point sets)", p.size());
    return r;
  };
  std::string t = fmt::format("fit: {}\n  {}\n", name(status), message);
  t += fmt::format("  termination: {}, {} iterations, {:.3f} s\n", termination, iterations, seconds);
  if (auto_order) {
    t += "  automatic order:";
    for (auto& tr : order_trials)
      t += fmt::format(" {}:{:.3g}{}", tr.n_poles, tr.max_rel_error,
                       sigma_entries ? fmt::format(" ({:.0f} % in 2 sigma)", 100 * tr.within_2sigma) : "");
    t += "\n";
  }
  t += fmt::format("  initial poles: {}\n  final poles:   {}  (bounds [{:g}, {:g}])\n", poles(initial_poles),
                   poles(final_poles), gamma_min, gamma_max);
  const auto [at_lo, at_hi] = poles_at_bounds();
  if (at_lo + at_hi > 0)
    t += fmt::format("  poles at a bound (within a factor {:g}): {} at gamma_min, {} at gamma_max{}\n", kAtBoundRatio, at_lo,
                     at_hi, at_lo ? fmt::format("; the slowest lag settles over ~1/gamma_min = {:.0f} semichords", 1 / gamma_min)
                                  : "");
  t += fmt::format("  cost: initial {:.6g}  final {:.6g}\n", initial_cost, final_cost);
  t += fmt::format("  max relative error: initial {:.3g}  final {:.3g}\n", initial_max_rel_error, final_max_rel_error);
  t += fmt::format("  worst entry: {}/{} at M = {:g}, alpha = {:g} deg, k = {:g}: {:.3g}\n", name(worst.load),
                   name(worst.motion), worst.mach, worst.alpha_deg, worst.k, worst.error);
  if (sigma_entries > 0)
    t += fmt::format("  error / data uncertainty: {:.1f} % of {} entries within 2 sigma; worst {:.3g} sigma ({}/{} at "
                     "M = {:g}, alpha = {:g} deg, k = {:g}){}\n",
                     100 * within_2sigma, sigma_entries, worst_sigma.error, name(worst_sigma.load), name(worst_sigma.motion),
                     worst_sigma.mach, worst_sigma.alpha_deg, worst_sigma.k,
                     within_2sigma < 0.9 ? ": the model, not the data noise, limits the fit (more poles or data frequencies)"
                                         : "");
  if (max_rel_error.shape.size() == 4) {
    const bool zs = sigma_entries > 0 && max_sigma_error.shape.size() == 4;
    t += zs ? "  per-entry max error over the grid (relative to max |Q|; in data sigmas):\n"
            : "  per-entry max relative error over the grid:\n";
    for (std::size_t l = 0; l < s.loads.size(); ++l)
      for (std::size_t h = 0; h < s.motions.size(); ++h) {
        double mx = 0, rms = 0, mz = 0;
        for (std::size_t i = 0; i < s.mach.size(); ++i)
          for (std::size_t a = 0; a < s.alpha_deg.size(); ++a) {
            mx = std::max(mx, max_rel_error(i, a, l, h));
            rms = std::max(rms, rms_rel_error(i, a, l, h));
            if (zs) mz = std::max(mz, max_sigma_error(i, a, l, h));
          }
        t += fmt::format("    {:>3}/{:<2}  max {:.3g}  rms(worst point) {:.3g}", name(s.loads[l]), name(s.motions[h]), mx, rms);
        t += zs ? fmt::format("  max {:.3g} sigma\n", mz) : "\n";
      }
  }
  for (auto& w : warnings) t += "  warning: " + w + "\n";
  return t;
}

}  // namespace aerorom
