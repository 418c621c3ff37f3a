// Cost functions of the Roger pole refinement (variable projection, design §4): the per-point
// residuals with an analytic Golub-Pereyra Jacobian or Ceres autodiff through the dense solve,
// the pole-distinctness penalty, and the error measures of a pole set.
#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <memory>
#include <optional>

#include "aerorom/error.hpp"
#include "rfa/fit_internal.hpp"
#include "rfa/fit_setup.hpp"

namespace aerorom::fitting {
namespace {

constexpr double kRankTol = 1e-11;  // relative column-pivoted-QR rank threshold (scaled columns)
// Width of the distinctness penalty's smooth corner, as a share of log(min_pole_ratio).
constexpr double kPenaltySoftness = 0.03;

struct PointCost {
  const Setup* S;
  const Point* P;
  int n;
  template <class T>
  bool operator()(T const* const* par, T* res) const {
    std::vector<T> g(static_cast<std::size_t>(n));
    for (int j = 0; j < n; ++j) g[static_cast<std::size_t>(j)] = exp(S->log_gamma(par[0][j]));
    Mat<T> R;
    solve_roger_point<T>(*S, *P, P->Wr, g.data(), n, nullptr, &R);
    Eigen::Map<Mat<T>>(res, R.rows(), R.cols()) = R;
    for (Eigen::Index i = 0; i < R.size(); ++i)
      if (!ceres::isfinite(res[i])) return false;  // coalesced poles: reject the step
    return true;
  }
};

/// Analytic variable-projection Jacobian (Golub-Pereyra) where no extra constraints apply. With
/// one weight per entry (uniform) one factorisation A = Q1 R serves every entry; with per-value
/// weights each fitted entry e has its own, of A_e = diag(w_e) A. With r_e = (I - P_e) w_e y_e and
/// dA_e/dp_j = w_e a_j' e_{1+j}^T (only column 1+j depends on pole j):
///   dr_e/dp_j = -[ (I - P_e) w_e a_j' C_{1+j,e} + Q1 R^-T e_{1+j} ((w_e a_j') . r_e) ].
/// Entries with zero weights (outside the group, noise only) contribute zero residuals.
class PointCostVP final : public ceres::CostFunction {
 public:
  PointCostVP(const Setup* S, const Point* P, int n) : S_(S), P_(P), n_(n) {
    set_num_residuals(static_cast<int>(2 * S->k.size() * S->E));
    mutable_parameter_block_sizes()->push_back(n);
  }
  bool Evaluate(double const* const* par, double* res, double** jac) const override {
    const int K = static_cast<int>(S_->k.size()), m = 2 * K, E = static_cast<int>(S_->E);
    std::vector<double> g(static_cast<std::size_t>(n_));
    for (int j = 0; j < n_; ++j) g[static_cast<std::size_t>(j)] = std::exp(S_->log_gamma(par[0][j]));
    const Eigen::MatrixXd A = point_design<double>(S_->k, *P_, g.data(), n_);
    Eigen::MatrixXd dA(m, n_);
    for (int i = 0; i < K; ++i) {
      const double k = S_->k[static_cast<std::size_t>(i)];
      for (int j = 0; j < n_; ++j) {
        const double gj = g[static_cast<std::size_t>(j)], den = k * k + gj * gj;
        const double dl = S_->dlog_gamma(par[0][j]);                   // d log g / dp
        dA(i, j) = -2 * gj * gj * k * k / (den * den) * dl;            // g d/dg (k^2 / den)
        dA(K + i, j) = gj * k * (k * k - gj * gj) / (den * den) * dl;  // g d/dg (k g / den)
      }
    }
    Eigen::Map<Eigen::MatrixXd> out(res, m, E);
    using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    std::optional<Eigen::Map<RowMat>> J;
    if (jac && jac[0]) J.emplace(jac[0], m * E, n_);
    if (P_->uniform) {
      // every entry's weight is one number: solve unweighted, scale residuals and derivatives
      const Eigen::RowVectorXd w = P_->Wr.row(0);
      solve_block(A, dA, P_->Y, w, 0, out, J ? &*J : nullptr);
    } else {
      for (int e = 0; e < E; ++e) {
        const Eigen::VectorXd w = P_->Wr.col(e);
        if ((w.array() == 0).all()) {
          out.col(e).setZero();
          if (J) J->middleRows(static_cast<Eigen::Index>(e) * m, m).setZero();
          continue;
        }
        solve_block(w.asDiagonal() * A, w.asDiagonal() * dA, w.cwiseProduct(P_->Y.col(e)), Eigen::RowVectorXd::Ones(1),
                    e, out, J ? &*J : nullptr);
      }
    }
    if (!out.allFinite()) return false;
    return !J || J->allFinite();
  }

 private:
  // Residual columns e0.. of the targets Y (m x c) for the design A (derivatives dA): the
  // projection residual scaled per column by w, and its Jacobian rows when J is given.
  template <class Out, class Jac>
  void solve_block(const Eigen::MatrixXd& A, const Eigen::MatrixXd& dA, const Eigen::MatrixXd& Y,
                   const Eigen::RowVectorXd& w, int e0, Out& out, Jac* J) const {
    const auto m = A.rows(), p = A.cols(), c = Y.cols();
    const int off = P_->offset();
    Eigen::HouseholderQR<Eigen::MatrixXd> qr(A);
    const Eigen::MatrixXd Q1 = qr.householderQ() * Eigen::MatrixXd::Identity(m, p);
    const auto R = qr.matrixQR().topLeftCorner(p, p).triangularView<Eigen::Upper>();
    const Eigen::MatrixXd C = R.solve(Q1.transpose() * Y);
    const Eigen::MatrixXd r = Y - A * C;
    out.middleCols(e0, c) = r * w.asDiagonal();
    if (!J) return;
    for (int j = 0; j < n_; ++j) {
      const Eigen::VectorXd v = dA.col(j);
      const Eigen::VectorXd Pv = v - Q1 * (Q1.transpose() * v);
      const Eigen::VectorXd u = Q1 * R.transpose().solve(Eigen::VectorXd::Unit(p, off + 1 + j));
      const Eigen::RowVectorXd sdot = v.transpose() * r;
      const Eigen::MatrixXd d = -(Pv * C.row(off + 1 + j) + u * sdot) * w.asDiagonal();
      J->block(static_cast<Eigen::Index>(e0) * m, j, m * c, 1) = Eigen::Map<const Eigen::VectorXd>(d.data(), m * c);
    }
  }

  const Setup* S_;
  const Point* P_;
  int n_;
};

/// Penalty keeping consecutive poles at least min_ratio apart: a smoothed hinge on the log gap,
/// w / log r * s softplus(v / s) with v = log r - (log g_{j+1} - log g_j) and s = kPenaltySoftness
/// log r. A plain hinge max(0, v) has a Jacobian that jumps where a pair presses against the minimum
/// ratio (v = 0): the Gauss-Newton model flips there from step to step, the trust region shrinks and
/// the refinement crawls to the iteration limit. The softplus is smooth and differs from the hinge
/// by at most s log 2 (2 % of log r at the default softness), where the pair sits at the minimum ratio.
struct DistinctCost {
  const Setup* S;
  int n;
  double log_ratio, w;
  template <class T>
  bool operator()(T const* const* par, T* res) const {
    const double s = kPenaltySoftness * log_ratio;
    for (int j = 0; j + 1 < n; ++j) {
      const T z = (T(log_ratio) - (S->log_gamma(par[0][j + 1]) - S->log_gamma(par[0][j]))) / T(s);
      const T softplus = z > T(0.0) ? z + log(T(1.0) + exp(-z)) : log(T(1.0) + exp(z));
      res[j] = T(w / log_ratio * s) * softplus;
    }
    return true;
  }
};

/// Analytic VP Jacobian where it applies (no extra constraints), autodiff otherwise.
}  // namespace

ceres::CostFunction* make_point_cost(const Setup& S, const Point& P, int n, bool force_autodiff) {
  if (S.cons.empty() && !force_autodiff) return new PointCostVP(&S, &P, n);
  auto* cf = new ceres::DynamicAutoDiffCostFunction<PointCost, kStride>(new PointCost{&S, &P, n});
  cf->AddParameterBlock(n);
  cf->SetNumResiduals(static_cast<int>(2 * S.k.size() * S.E));
  return cf;
}

double data_cost(const Setup& S, const Point& P, const std::vector<double>& g) {
  Mat<double> R;
  solve_roger_point<double>(S, P, P.Wr, g.data(), static_cast<int>(g.size()), nullptr, &R);
  return 0.5 * R.squaredNorm();
}

/// Rank of the final LS matrix (columns scaled to unit norm).
void check_rank(const Setup& S, const Point& P, const std::vector<double>& g, double mach, double alpha) {
  const int n = static_cast<int>(g.size());
  Eigen::MatrixXd A = point_design<double>(S.k, P, g.data(), n);
  for (Eigen::Index j = 0; j < A.cols(); ++j) A.col(j).normalize();
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
  qr.setThreshold(kRankTol);
  if (qr.rank() < A.cols())
    throw NumericError(
        fmt::format("the least-squares matrix for {} poles ({}) is rank deficient (rank {} of {}) at M = {:g}, "
                    "alpha = {:g} deg: the poles are too close together or the data frequencies ({}) cannot "
                    "separate them; use fewer poles or a pole_list with well-separated poles",
                    n, klist(g), qr.rank(), A.cols(), mach, alpha, klist(S.k)));
}

/// Reports Ceres iterations of the grid refinement as progress (done = iteration, total = limit).

double point_max_error(const Setup& S, const Point& P, const std::vector<double>& g) {
  Mat<double> R;
  solve_roger_point<double>(S, P, P.W, g.data(), static_cast<int>(g.size()), nullptr, &R);
  // relative error |Q~ - Q| / scale: undo the row weights of the residual
  const int K = static_cast<int>(S.k.size());
  double mx = 0;
  for (int e = 0; e < static_cast<int>(S.E); ++e)
    for (int q = 0; q < K && P.in[static_cast<std::size_t>(e)]; ++q) {
      const double re = R(q, e) / P.W(q, e), im = R(K + q, e) / P.W(K + q, e);
      mx = std::max(mx, std::hypot(re, im) / P.scale(e));
    }
  return mx;
}

// The refinement's own coefficients (weights Wr) and the error relative to each steering entry's
// scale, max over the data k > 0; noise-only and outside entries are skipped.
double point_steering_max_error(const Setup& S, const Point& P, const std::vector<double>& g) {
  const int n = static_cast<int>(g.size()), K = static_cast<int>(S.k.size());
  Mat<double> C, R;
  solve_roger_point<double>(S, P, P.Wr, g.data(), n, &C, &R);
  const Eigen::MatrixXd D = P.Y - point_design<double>(S.k, P, g.data(), n) * C;
  double mx = 0;
  for (int e = 0; e < static_cast<int>(S.E); ++e) {
    const auto ue = static_cast<std::size_t>(e);
    if (!P.in[ue] || P.noise_only[ue]) continue;
    for (int q = 0; q < K; ++q) mx = std::max(mx, std::hypot(D(q, e), D(K + q, e)) / P.scale(e));
  }
  return mx;
}

// Share of a point's entries (k > 0, with an uncertainty in the spectra) whose fit error is
// within 2 sigma: (within, counted).
std::pair<std::size_t, std::size_t> point_within_2sigma(const Setup& S, const Spectra& s, const Point& P,
                                                        const std::vector<double>& g) {
  if (s.uncertainty.shape != s.Q.shape) return {0, 0};
  Mat<double> R;
  solve_roger_point<double>(S, P, P.W, g.data(), static_cast<int>(g.size()), nullptr, &R);
  const int K = static_cast<int>(S.k.size());
  const std::size_t nh = s.motions.size();
  std::size_t within = 0, n = 0;
  for (int e = 0; e < static_cast<int>(S.E); ++e)
    for (int q = 0; q < K && P.in[static_cast<std::size_t>(e)]; ++q) {
      const double sg = s.uncertainty(P.iM, P.iA, static_cast<std::size_t>(q) + 1, static_cast<std::size_t>(e) / nh,
                                      static_cast<std::size_t>(e) % nh);
      if (!(sg > 0)) continue;
      const double re = R(q, e) / P.W(q, e), im = R(K + q, e) / P.W(K + q, e);
      ++n;
      within += std::hypot(re, im) <= 2 * sg;
    }
  return {within, n};
}

ceres::CostFunction* make_distinct_cost(const Setup& S, int n, double log_ratio, double w) {
  auto* cf = new ceres::DynamicAutoDiffCostFunction<DistinctCost, kStride>(new DistinctCost{&S, n, log_ratio, w});
  cf->AddParameterBlock(n);
  cf->SetNumResiduals(n - 1);
  return cf;
}

}  // namespace aerorom::fitting

namespace aerorom::detail {
using namespace fitting;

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
}  // namespace aerorom::detail
