// Exact thin-airfoil theory (design §3): the reference every fit and test is checked against.
#pragma once
#include "aerorom/types.hpp"

namespace aerorom {

/// Theodorsen's lift-deficiency function C(k) = H1(k) / (H1(k) + i H0(k)), Hankel functions of
/// the second kind (H_n = J_n - i Y_n); C(0) = 1. k >= 0.
cplx theodorsen(double k);

/// Thin-airfoil transfer entries (U f = Q h, design §3) for loads cl, cm and motions W0, W1:
/// Q_cl,W0 = 2 pi C + pi ik, Q_cl,W1 = 2 pi C + pi/2 ik, Q_cm,W0 = -pi/4 ik,
/// Q_cm,W1 = -pi/4 - 3 pi/16 ik. Other (load, motion) pairs throw aerorom::Error.
cplx thin_airfoil_q(double k, Load load, Motion motion);

}  // namespace aerorom
