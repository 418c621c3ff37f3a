// Internals of the Roger fit shared by its translation units (weights, cost, refine, fit, summary):
// the prepared grid points, the design matrix and the per-point constrained least-squares solve.
#pragma once
#include <Eigen/Dense>
#include <string>
#include <utility>
#include <vector>

#include "aerorom/rfa.hpp"

namespace ceres {
class CostFunction;
}

namespace aerorom::fitting {

constexpr int kStride = 6;              // Jet width of the dynamic autodiff
constexpr double kAtBoundRatio = 1.06;  // a pole within this ratio of a bound is "at" it (report)
// Bound of the pole parameters in the refinement: sigmoid(-12) = 6e-6 of the log pole range, i.e.
// a pole within 0.005 % of gamma_min / gamma_max (kept off the flat tail of the sigmoid).
constexpr double kMaxParam = 12.0;
// An entry whose |Q| is within this many of its 1-sigma of zero at every data k > 0 is noise only:
// it does not steer the poles (its coefficients are fitted on the final poles).
constexpr double kNoiseOnlySigmas = 4.0;

template <class T>
using Mat = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;

/// One group of entries of a grid point, prepared for the least-squares fits: the entries whose
/// C0 is imposed (Q(0), Roger's constraint on the static columns), or the rate columns (W1, D1)
/// with C0 a free coefficient. Entries outside the group carry zero weights.
struct Point {
  std::size_t iM = 0, iA = 0;
  std::size_t grid = 0;          // index of the grid point (iM * n_alpha + iA): the groups of one point share poles
  bool free_c0 = false;          // C0 a free coefficient (design column of ones on the Re rows)
  std::vector<char> in;          // E: entry in this group
  Eigen::MatrixXd Y;             // 2K x E targets: rows 0..K-1 Re Q - C0 (Re Q when free_c0), rows K..2K-1 Im Q
  Eigen::MatrixXd W;             // 2K x E weights of the residual rows (the final coefficients and the metrics)
  Eigen::MatrixXd Wr;            // 2K x E weights in the pole refinement: W, zero for the noise-only entries
  Eigen::VectorXd C0;            // E
  Eigen::VectorXd scale;         // E  max_k |Q_ij|
  Eigen::VectorXd wscale;        // E  the weight scale max(scale, kNoiseSigmas rms_k sigma_ij)
  std::vector<char> noise_only;  // E: |Q| within kNoiseOnlySigmas sigma of zero at every k > 0
  bool uniform = true;           // W(:, e) constant per column: one factorisation serves every entry
  int offset() const { return free_c0 ? 1 : 0; }  // design column of the C1 term
};

struct Setup {
  std::vector<double> k;      // data k > 0
  std::vector<int> cons;      // indices into k of the equality constraints
  std::size_t E = 0;          // entries = loads x motions
  std::vector<Point> points;  // groups of the grid points, in grid order
  std::size_t n_grid = 0;     // grid points
  double gmin = 0, gmax = 0;  // pole bounds (automatic ones resolved from the data band)
  // Pole parameterisation: log gamma = lg_min + lg_span * sigmoid(p), so gamma_min < gamma <
  // gamma_max smoothly. The sigmoid is evaluated in its overflow-free form on either side of 0,
  // and the refinement bounds p to +-kMaxParam (where sigmoid is flat a pole would otherwise run
  // off to p -> -inf with a vanishing gradient and never come back).
  double lg_min = 0, lg_span = 1;
  template <class T>
  T log_gamma(const T& p) const {
    if (p < T(0.0)) {
      const T e = exp(p);
      return T(lg_min) + T(lg_span) * e / (T(1.0) + e);
    }
    return T(lg_min) + T(lg_span) / (T(1.0) + exp(-p));
  }
  double dlog_gamma(double p) const {  // d log gamma / dp
    const double e = std::exp(-std::abs(p));
    return lg_span * e / ((1.0 + e) * (1.0 + e));
  }
  double to_param(double g) const {
    const double sg = std::clamp((std::log(g) - lg_min) / lg_span, 1e-9, 1.0 - 1e-9);
    return std::clamp(std::log(sg / (1.0 - sg)), -kMaxParam, kMaxParam);
  }
};

/// The real least-squares form of Roger's basis columns 1..n+1 (roger_basis without C0) at the data
/// k: rows 0..K-1 Re, rows K..2K-1 Im; column 0 the C1 term ik, column 1 + j the lag term
/// ik / (ik + g_j) = (k^2 + i k g_j) / (k^2 + g_j^2). For doubles and Ceres Jets.
template <class T>
Mat<T> roger_design(const std::vector<double>& kd, const T* g, int n) {
  const int K = static_cast<int>(kd.size());
  Mat<T> A(2 * K, n + 1);
  for (int i = 0; i < K; ++i) {
    const double k = kd[static_cast<std::size_t>(i)];
    A(i, 0) = T(0.0);
    A(K + i, 0) = T(k);
    for (int j = 0; j < n; ++j) {
      T den = k * k + g[j] * g[j];
      A(i, 1 + j) = T(k * k) / den;
      A(K + i, 1 + j) = (k * g[j]) / den;
    }
  }
  return A;
}

/// roger_design for a point: with a leading column of ones on the Re rows when its C0 is free.
template <class T>
Mat<T> point_design(const std::vector<double>& kd, const Point& P, const T* g, int n) {
  if (!P.free_c0) return roger_design<T>(kd, g, n);
  const int K = static_cast<int>(kd.size());
  Mat<T> A(2 * K, n + 2);
  A.col(0).setConstant(T(0.0));
  A.col(0).head(K).setConstant(T(1.0));
  A.rightCols(n + 1) = roger_design<T>(kd, g, n);
  return A;
}

/// Solve the (constrained) weighted LS of one point for poles g[0..n) with the weights W (P.W or
/// P.Wr). C: (offset + n + 1) x E, R: 2K x E weighted residuals. Works for double and Jets.
template <class T>
void solve_roger_point(const Setup& S, const Point& P, const Eigen::MatrixXd& W, const T* g, int n, Mat<T>* Cout,
                       Mat<T>* R) {
  const int K = static_cast<int>(S.k.size());
  const int p = P.offset() + n + 1;
  const int E = static_cast<int>(S.E);
  const Mat<T> A = point_design<T>(S.k, P, g, n);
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
      if ((W.col(e).array() == 0).all()) {  // not fitted (outside the group, or noise only in the refinement)
        C.col(e).setConstant(T(0.0));
        continue;
      }
      Mat<T> w = W.col(e).cast<T>();
      Mat<T> Aw = w.asDiagonal() * A;
      Mat<T> Yw = w.cwiseProduct(Y.col(e));
      C.col(e) = solve(Aw, Yw, dvals(Y.col(e)));
    }
  }
  *R = (Y - A * C).cwiseProduct(W.cast<T>());
  if (Cout) *Cout = std::move(C);
}

// ---- fit_weights.cpp ----
/// Validate the spectra and prepare the points (weights, targets).
Setup prepare(const Spectra& s, const FitOptions& o);
/// Largest number of poles the data determine (FitOptions::n_poles): n + 1 <= K.
int max_poles(const Setup& S);
/// The message for n poles on too few data frequencies.
std::string too_many(int n, const Setup& S);
/// "0.02, 0.04, ..." for messages.
std::string klist(const std::vector<double>& k);

// ---- fit_cost.cpp ----
/// Analytic VP Jacobian where it applies (no extra constraints), autodiff otherwise.
ceres::CostFunction* make_point_cost(const Setup& S, const Point& P, int n, bool force_autodiff = false);
/// Hinge penalty keeping consecutive poles at least exp(log_ratio) apart, weight w.
ceres::CostFunction* make_distinct_cost(const Setup& S, int n, double log_ratio, double w);
/// 0.5 |weighted residual|^2 of one point for poles g.
double data_cost(const Setup& S, const Point& P, const std::vector<double>& g);
/// Largest relative error |Q~ - Q| / scale of one point's entries at the data k > 0.
double point_max_error(const Setup& S, const Point& P, const std::vector<double>& g);
/// Largest relative error |Q~ - Q| / scale at the data k > 0 over the entries that steer the poles
/// (noise-only entries left out), with the coefficients of the refinement's weights (Wr).
double point_steering_max_error(const Setup& S, const Point& P, const std::vector<double>& g);
/// Share of a point's entries (k > 0, with an uncertainty in the spectra) whose fit error is
/// within 2 sigma: (within, counted).
std::pair<std::size_t, std::size_t> point_within_2sigma(const Setup& S, const Spectra& s, const Point& P,
                                                        const std::vector<double>& g);
/// Throws NumericError when the final least-squares matrix (columns scaled to unit norm) is rank deficient.
void check_rank(const Setup& S, const Point& P, const std::vector<double>& g, double mach, double alpha);

// ---- fit_refine.cpp ----
/// One pole count refined over the grid (grid sharing: one set; point sharing: one per point).
struct Trial {
  int n = 0;
  std::vector<std::vector<double>> initial_poles, final_poles;  // per pole set
  std::vector<std::vector<double>> point_poles;                 // per point (final)
  double initial_cost = 0, final_cost = 0;
  int iterations = 0;
  std::string termination;
  std::vector<std::string> warnings;
  std::vector<std::string> notes;
  std::vector<FitSummary::PoleMerge> merges;
  std::vector<FitSummary::Restart> restarts;  // the grid refinement's starts
  std::string restart_choice;
  std::string stall;  // grid refinement at the iteration limit: why it stopped
  double initial_max_error = 0;
};
Trial run_order(const Setup& S, int n, const std::vector<double>& start, const FitOptions& o);

}  // namespace aerorom::fitting
