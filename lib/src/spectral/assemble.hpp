// Least-squares assembly of Q at one (M, alpha, k) from the runs there (design §6):
// Q H_r = U F_r for every run r, solved per load row, with a rank / conditioning check and a
// propagated 1-sigma uncertainty per entry (formula: schemas/spectra.md).
#pragma once
#include <string>
#include <vector>

#include "aerorom/types.hpp"

namespace aerorom::spectral {

/// One run's contribution at a grid point.
struct PointRun {
  std::string file;           // for messages
  std::string motion;         // manifest motion kind, for messages
  std::vector<cplx> H;        // fundamental of each generalized motion (m/s), per point motion
  std::vector<cplx> UF;       // U times the fundamental of each load (m/s), per load
  std::vector<double> sigma;  // 1-sigma of |UF| per load
};

struct PointSolution {
  std::vector<cplx> Q;        // [load][motion], row-major
  std::vector<double> sigma;  // [load][motion]
  double condition = 0;       // 2-norm condition of the column-equilibrated motion matrix
};

/// `where` names the grid point ("M = 0.5, alpha = 2 deg, k = 0.1"). Throws NumericError naming
/// the point, its runs and the undetermined motion columns when the runs cannot determine Q.
PointSolution solve_point(const std::string& where, const std::vector<PointRun>& runs, std::size_t nloads,
                          const std::vector<Motion>& motions, double max_condition);

}  // namespace aerorom::spectral
