#include "aerorom/theory.hpp"

#include <cmath>
#include <numbers>

#include "aerorom/error.hpp"

namespace aerorom {

cplx theodorsen(double k) {
  if (!(k >= 0)) throw Error("theodorsen: reduced frequency must be >= 0");
  if (k == 0) return 1.0;
  const cplx h0(std::cyl_bessel_j(0.0, k), -std::cyl_neumann(0.0, k));
  const cplx h1(std::cyl_bessel_j(1.0, k), -std::cyl_neumann(1.0, k));
  return h1 / (h1 + cplx(0, 1) * h0);
}

cplx thin_airfoil_q(double k, Load load, Motion motion) {
  constexpr double pi = std::numbers::pi;
  const cplx C = theodorsen(k), ik(0, k);
  if (load == Load::cl && motion == Motion::W0) return 2 * pi * C + pi * ik;
  if (load == Load::cl && motion == Motion::W1) return 2 * pi * C + pi / 2 * ik;
  if (load == Load::cm && motion == Motion::W0) return -pi / 4 * ik;
  if (load == Load::cm && motion == Motion::W1) return -pi / 4 - 3 * pi / 16 * ik;
  throw Error("thin_airfoil_q: thin-airfoil theory here covers cl, cm for W0, W1 only");
}

}  // namespace aerorom
