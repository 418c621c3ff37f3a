// Internal: periodic response of the blade by revolution marching with Anderson acceleration of
// the revolution map y -> P(y) (the slow lightly damped lag and torsion modes converge in a few
// revolutions instead of hundreds), and the recorded last revolution.
#pragma once
#include <Eigen/Dense>
#include <functional>
#include <string>
#include <vector>

#include "rotor/blade.hpp"

namespace aerorom::rotor {

struct RevolutionRecord {
  std::vector<State> y;      // state at the start of each step
  std::vector<Record> rec;   // rhs record at the start of each step
  std::vector<Loads6> root;  // root loads of the blade
};

struct PeriodicResult {
  double change = 0;  // max |P(y) - y| over the blade's modal states (q, q') of the recorded revolution
  int revolutions = 0;
  bool converged = false;
};

/// Sensitivity of the revolution map P to the blade's modal states (q, q'): the columns
/// dP / dq_j of every state (n x 2 n_modes), and the factorisation of I - (its modal rows). The
/// aerodynamic lag states decay within a revolution, so P barely depends on their start values:
/// a Newton step on the modal states with this matrix converges the periodic response in a few
/// revolutions. The matrix changes little with the controls and the blade state; one, taken at
/// the start state of the first solve, serves a whole trim and every re-trim after it.
struct Monodromy {
  Eigen::MatrixXd M;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;
  bool valid() const { return M.size() > 0; }
};

/// One revolution from y (unrecorded): returns P(y) in y.
void revolution_map(BladeModel& b, State& y, int steps);

/// March from y until the revolution-to-revolution change is below `tol` (or max_revs); `y`
/// returns the state after the recorded revolution, `out` the recorded revolution. Anderson
/// acceleration of the revolution map, or with a valid `mono` of its Newton step.
PeriodicResult periodic_response(BladeModel& b, State& y, int steps, double tol, int max_revs, RevolutionRecord& out,
                                 const std::function<void(int, double)>& per_rev, const Monodromy* mono = nullptr);

}  // namespace aerorom::rotor
