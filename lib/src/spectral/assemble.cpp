#include "spectral/assemble.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>

#include "aerorom/error.hpp"

namespace aerorom::spectral {
namespace {
// A motion column takes part in an undetermined direction when its component in a null
// (or near-null) right singular vector exceeds this.
constexpr double kNullComponent = 0.3;
// An over-determined point's misfit enters the uncertainty only when the runs disagree beyond
// their own noise: a chi-square test at this confidence (a consistent stack, e.g. two pitch
// amplitudes of a linear system, then keeps the lower uncertainty its extra runs give).
constexpr double kMisfitConfidence = 0.999;

std::string run_list(const std::vector<PointRun>& runs) {
  std::string s;
  for (auto& r : runs) s += fmt::format("{}{} ({})", s.empty() ? "" : ", ", r.file, r.motion);
  return s.empty() ? "none" : s;
}
std::string join_motions(const std::vector<std::size_t>& idx, const std::vector<Motion>& motions) {
  std::string s;
  for (std::size_t i = 0; i < idx.size(); ++i)
    s += fmt::format("{}{}", i == 0 ? "" : (i + 1 == idx.size() ? " and " : ", "), name(motions[idx[i]]));
  return s;
}
}  // namespace

PointSolution solve_point(const std::string& where, const std::vector<PointRun>& runs, std::size_t nloads,
                          const std::vector<Motion>& motions, double max_condition) {
  using CMat = Eigen::MatrixXcd;
  const auto R = static_cast<Eigen::Index>(runs.size());
  const auto m = static_cast<Eigen::Index>(motions.size());
  CMat H(R, m);
  for (Eigen::Index r = 0; r < R; ++r)
    for (Eigen::Index j = 0; j < m; ++j) H(r, j) = runs[static_cast<std::size_t>(r)].H[static_cast<std::size_t>(j)];
  // Column equilibration: the condition number then measures how well the motion set separates
  // the columns, not the ratio of their units (W1 ~ k W0 for pitch).
  Eigen::VectorXd scale(m);
  std::vector<std::size_t> unexcited;
  for (Eigen::Index j = 0; j < m; ++j) {
    scale(j) = H.col(j).norm();
    if (!(scale(j) > 0)) unexcited.push_back(static_cast<std::size_t>(j));
  }
  if (!unexcited.empty())
    throw NumericError(
        fmt::format("the motions at {} cannot determine Q: no run there moves {} (runs: {}); add a run that excites {}",
                    where, join_motions(unexcited, motions), run_list(runs), unexcited.size() > 1 ? "them" : "it"));
  CMat Hs = H * scale.cwiseInverse().asDiagonal();
  Eigen::JacobiSVD<CMat> svd(Hs, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const auto& sv = svd.singularValues();
  const Eigen::Index nsv = sv.size();
  const double smax = nsv ? sv(0) : 0.0;
  PointSolution out;
  out.condition = (R < m || nsv == 0 || !(sv(nsv - 1) > 0)) ? INFINITY : smax / sv(nsv - 1);
  if (!(out.condition <= max_condition)) {
    // Null directions: right singular vectors beyond the numerical rank.
    std::vector<std::size_t> involved;
    const CMat& V = svd.matrixV();
    for (Eigen::Index c = 0; c < m; ++c) {
      const bool small = c >= nsv || !(sv(c) * max_condition > smax);
      if (!small) continue;
      for (Eigen::Index j = 0; j < m; ++j)
        if (std::abs(V(j, c)) > kNullComponent &&
            std::find(involved.begin(), involved.end(), static_cast<std::size_t>(j)) == involved.end())
          involved.push_back(static_cast<std::size_t>(j));
    }
    std::sort(involved.begin(), involved.end());
    std::string why = R < m ? fmt::format("{} run{} for {} motion columns", R, R == 1 ? "" : "s", m)
                            : fmt::format("condition number {:.3g} > {:.3g}", out.condition, max_condition);
    throw NumericError(fmt::format(
        "the motions at {} cannot determine every column of Q ({}): runs {} cannot separate {}; add a run with "
        "a different motion there (e.g. plunge alongside pitch gives W0 and W1)",
        where, why, run_list(runs), join_motions(involved, motions)));
  }
  // Pseudo-inverse of H: P = D^-1 V S^-1 U^H (m x R).
  CMat P = scale.cwiseInverse().asDiagonal() * svd.matrixV().leftCols(nsv) * sv.cwiseInverse().asDiagonal() *
           svd.matrixU().leftCols(nsv).adjoint();
  // (H^H H)^-1 diagonal, for the residual-based term of overdetermined points.
  Eigen::VectorXd covdiag = (P * P.adjoint()).diagonal().real();
  const auto L = static_cast<Eigen::Index>(nloads);
  out.Q.assign(static_cast<std::size_t>(L * m), {});
  out.sigma.assign(static_cast<std::size_t>(L * m), 0.0);
  for (Eigen::Index l = 0; l < L; ++l) {
    Eigen::VectorXcd f(R);
    Eigen::VectorXd s(R);
    for (Eigen::Index r = 0; r < R; ++r) {
      f(r) = runs[static_cast<std::size_t>(r)].UF[static_cast<std::size_t>(l)];
      s(r) = runs[static_cast<std::size_t>(r)].sigma[static_cast<std::size_t>(l)];
    }
    Eigen::VectorXcd q = P * f;
    double resvar = 0;
    if (R > m) {
      // E|r|^2 of the residual r = (I - H P) f from the runs' own noise, against the actual
      // |r|^2: 2 (R - m) |r|^2 / E|r|^2 ~ chi-square with 2 (R - m) degrees of freedom
      const double rss = (H * q - f).squaredNorm();
      const CMat Mres = CMat::Identity(R, R) - H * P;
      const double expected = (Mres.cwiseAbs2() * s.cwiseAbs2()).sum();
      const double dof = 2.0 * static_cast<double>(R - m);
      const double limit = boost::math::quantile(boost::math::chi_squared(dof), kMisfitConfidence) / dof;
      if (expected > 0 ? rss > limit * expected : rss > 0) resvar = rss / static_cast<double>(R - m);
    }
    for (Eigen::Index j = 0; j < m; ++j) {
      double v = 0;
      for (Eigen::Index r = 0; r < R; ++r) v += std::norm(P(j, r)) * s(r) * s(r);
      v += resvar * covdiag(j);
      out.Q[static_cast<std::size_t>(l * m + j)] = q(j);
      out.sigma[static_cast<std::size_t>(l * m + j)] = std::sqrt(v);
    }
  }
  return out;
}

}  // namespace aerorom::spectral
