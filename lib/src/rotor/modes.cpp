// Rotating modes of the uniform blade: Galerkin on non-rotating cantilever modes (bending) and
// on the clamped-free torsion modes, generalized symmetric eigenproblems K a = omega^2 M a.
#include <Eigen/Eigenvalues>
#include <cmath>
#include <fmt/format.h>
#include <numbers>

#include "aerorom/rotor.hpp"
#include "rotor/beam.hpp"

namespace aerorom {

void BladeStructure::validate() const {
  auto positive = [](double v, const char* f) {
    if (!(v > 0) || !std::isfinite(v)) throw Error(fmt::format("rotor blade: {} must be > 0 (got {})", f, v));
  };
  positive(EI_flap, "EI_flap");
  positive(EI_lag, "EI_lag");
  positive(GJ, "GJ");
  positive(I_MB2 + I_MB3, "I_MB2 + I_MB3");
  if (!(I_MB2 >= 0) || !(I_MB3 >= 0)) throw Error("rotor blade: I_MB2 and I_MB3 must be >= 0");
  if (!(offset >= 0 && offset < 0.5))
    throw Error(fmt::format("rotor blade: offset must be in [0, 0.5) (got {})", offset));
  if (basis < 9 || basis > 30) throw Error(fmt::format("rotor blade: basis must be in [9, 30] (got {})", basis));
  if (flap_modes < 1 || flap_modes > basis || lag_modes < 1 || lag_modes > basis || torsion_modes < 1 ||
      torsion_modes > basis)
    throw Error("rotor blade: flap_modes, lag_modes and torsion_modes must be in [1, basis]");
  if (!(damping_ratio >= 0 && damping_ratio < 1))
    throw Error(fmt::format("rotor blade: damping_ratio must be in [0, 1) (got {})", damping_ratio));
}

namespace {
// Lowest `keep` eigenpairs of K a = lambda M a; columns mass-normalised, sign: positive tip slope/value.
void solve(const Eigen::MatrixXd& K, const Eigen::MatrixXd& M, int keep, std::vector<double>& freq,
           Eigen::MatrixXd& coef) {
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(K, M);
  if (es.info() != Eigen::Success) throw NumericError("rotor blade: modal eigenproblem failed");
  freq.clear();
  coef = es.eigenvectors().leftCols(keep);
  for (int i = 0; i < keep; ++i) {
    const double l = es.eigenvalues()[i];
    if (!(l > 0)) throw NumericError(fmt::format("rotor blade: rotating mode {} is unstable (omega^2 = {})", i + 1, l));
    freq.push_back(std::sqrt(l));
  }
}
}  // namespace

BladeModes blade_modes(const BladeStructure& s) {
  s.validate();
  BladeModes m;
  m.betas = rotor::cantilever_betas(s.basis);
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(s.basis, s.basis);
  solve(rotor::rotating_beam_stiffness(s.basis, s.EI_flap, s.offset, false), I, s.flap_modes, m.flap, m.flap_coef);
  solve(rotor::rotating_beam_stiffness(s.basis, s.EI_lag, s.offset, true), I, s.lag_modes, m.lag, m.lag_coef);
  // Torsion on sqrt(2) sin(k_j x), k_j = (2j-1) pi / 2: int psi_i' psi_j' = k_j^2 delta_ij, and the
  // propeller moment Omega^2 (I_MB3 - I_MB2) phi.
  m.I_m = s.I_MB2 + s.I_MB3;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(s.basis, s.basis);
  for (int j = 0; j < s.basis; ++j) {
    const double k = (2 * j + 1) * std::numbers::pi / 2;
    K(j, j) = s.GJ * k * k + (s.I_MB3 - s.I_MB2);
  }
  solve(K, m.I_m * I, s.torsion_modes, m.torsion, m.torsion_coef);
  // Sign convention: positive tip value.
  auto flip = [](Eigen::MatrixXd& c, const Eigen::VectorXd& tip) {
    for (Eigen::Index i = 0; i < c.cols(); ++i)
      if (tip[i] < 0) c.col(i) *= -1;
  };
  flip(m.flap_coef, m.flap_shape(1, 0));
  flip(m.lag_coef, m.lag_shape(1, 0));
  flip(m.torsion_coef, m.torsion_shape(1, 0));
  return m;
}

namespace {
Eigen::VectorXd bending(const std::vector<double>& betas, const Eigen::MatrixXd& coef, double x, int d) {
  Eigen::VectorXd phi(static_cast<Eigen::Index>(betas.size()));
  for (std::size_t j = 0; j < betas.size(); ++j)
    phi[static_cast<Eigen::Index>(j)] = rotor::CantileverMode(betas[j]).eval(x, d);
  return coef.transpose() * phi;
}
}  // namespace

Eigen::VectorXd BladeModes::flap_shape(double x, int d) const { return bending(betas, flap_coef, x, d); }
Eigen::VectorXd BladeModes::lag_shape(double x, int d) const { return bending(betas, lag_coef, x, d); }
Eigen::VectorXd BladeModes::torsion_shape(double x, int d) const {
  // d = 0: Phi, d = 1: Phi'
  Eigen::VectorXd psi(torsion_coef.rows());
  for (Eigen::Index j = 0; j < psi.size(); ++j) {
    const double k = (2 * static_cast<double>(j) + 1) * std::numbers::pi / 2;
    psi[j] = std::sqrt(2.0) * (d == 0 ? std::sin(k * x) : k * std::cos(k * x));
  }
  return torsion_coef.transpose() * psi;
}

std::vector<double> uniform_cantilever_frequencies(double rotation, int basis) {
  // Scale: EI = 1, m = 1, L = 1; centrifugal tension Omega^2 (1 - x^2) / 2.
  Eigen::MatrixXd K0 = rotor::rotating_beam_stiffness(basis, 1.0, 0, false);
  Eigen::MatrixXd Kc = rotor::rotating_beam_stiffness(basis, 1e-300, 0, false);  // tension part only
  Eigen::MatrixXd K = K0 + (rotation * rotation - 1) * Kc;
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(K, Eigen::MatrixXd::Identity(basis, basis));
  std::vector<double> f;
  for (int i = 0; i < basis; ++i) f.push_back(std::sqrt(es.eigenvalues()[i]));
  return f;
}

}  // namespace aerorom
