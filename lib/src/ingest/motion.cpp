// Generalized motions (design §3): W0 = U alpha + hdot, W1 = b alphadot, D0 = U delta,
// D1 = b deltadot, from recorded pitch / plunge / control-surface signals.
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "aerorom/error.hpp"
#include "aerorom/timehistory.hpp"

namespace aerorom {

std::vector<double> time_derivative(const std::vector<double>& t, const std::vector<double>& f) {
  const std::size_t n = t.size();
  if (f.size() != n) throw Error("time_derivative: signal and time have different lengths");
  if (n < 3) throw Error(fmt::format("time_derivative: {} samples; at least 3 are needed", n));
  std::vector<double> d(n);
  // Three-point Lagrange derivative on a non-uniform grid, exact for quadratics (second order).
  // Interior, h1 = t_i - t_{i-1}, h2 = t_{i+1} - t_i:
  //   f'_i = -h2/(h1 (h1+h2)) f_{i-1} + (h2-h1)/(h1 h2) f_i + h1/(h2 (h1+h2)) f_{i+1}.
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double h1 = t[i] - t[i - 1], h2 = t[i + 1] - t[i];
    d[i] = -h2 / (h1 * (h1 + h2)) * f[i - 1] + (h2 - h1) / (h1 * h2) * f[i] + h1 / (h2 * (h1 + h2)) * f[i + 1];
  }
  // Ends: one-sided three-point formulas (derivative of the quadratic through the end samples).
  {
    const double h1 = t[1] - t[0], h2 = t[2] - t[1];
    d[0] = -(2 * h1 + h2) / (h1 * (h1 + h2)) * f[0] + (h1 + h2) / (h1 * h2) * f[1] - h1 / (h2 * (h1 + h2)) * f[2];
  }
  {
    const double h1 = t[n - 2] - t[n - 3], h2 = t[n - 1] - t[n - 2];
    d[n - 1] = h2 / (h1 * (h1 + h2)) * f[n - 3] - (h1 + h2) / (h1 * h2) * f[n - 2] +
               (2 * h2 + h1) / (h2 * (h1 + h2)) * f[n - 1];
  }
  return d;
}

// Quarter-chord kinematics. x is measured aft from the leading edge (fraction of c), z up.
// A pitch axis at x_a displaced by z_a = plunge_c c, pitched nose up by alpha: a chord point at
// x is at z(x) = z_a - (x - x_a) c sin(alpha) (points ahead of the axis rise when the nose goes
// up). Linearised (the thin-airfoil setting of the transfer functions) the quarter chord is at
//   z_c4 = z_a + (x_a - 0.25) c alpha        (alpha in rad; a constant mean drops out of rates)
// and its DOWNWARD velocity is
//   hdot = -dz_c4/dt = -c d(plunge_c)/dt - (x_a - 0.25) c alphadot.
// So pitch about x_a equals pitch about c/4 plus a plunge (x_a - 0.25) alpha (fraction of c).
GeneralizedMotions generalized_motions(const TimeHistory& th, const Case& c, double pitch_axis_c) {
  const std::size_t n = th.time_s.size();
  auto check = [&](const std::vector<double>& v, const char* what) {
    if (v.size() != n)
      throw Error(fmt::format("{}: {} has {} samples, time has {}", th.file, what, v.size(), n));
  };
  check(th.alpha_deg, "alpha_deg");
  check(th.plunge_c, "plunge_c");
  check(th.mach, "mach");
  if (!(c.chord_m > 0) || !(c.speed_of_sound_mps > 0))
    throw Error(fmt::format("{}: case chord and speed of sound must be > 0", th.file));
  const double chord = c.chord_m, b = chord / 2;
  constexpr double kDegToRad = std::numbers::pi / 180.0;

  GeneralizedMotions g;
  g.U.resize(n);
  for (std::size_t i = 0; i < n; ++i) g.U[i] = th.mach[i] * c.speed_of_sound_mps;

  std::vector<double> alpha(n);
  for (std::size_t i = 0; i < n; ++i) alpha[i] = th.alpha_deg[i] * kDegToRad;
  const std::vector<double> alphadot = time_derivative(th.time_s, alpha);
  const std::vector<double> plungedot = time_derivative(th.time_s, th.plunge_c);

  std::vector<double> w0(n), w1(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double hdot = -chord * plungedot[i] - (pitch_axis_c - 0.25) * chord * alphadot[i];
    w0[i] = g.U[i] * alpha[i] + hdot;
    w1[i] = b * alphadot[i];
  }
  g.motions = {Motion::W0, Motion::W1};
  g.h = {std::move(w0), std::move(w1)};

  if (c.control_surface != "none") {
    check(th.delta, "delta");
    // Plain flap: delta in rad (file: deg). Microflap: deployment height over chord, as is.
    const double scale = c.control_surface == "plain_flap" ? kDegToRad : 1.0;
    std::vector<double> delta(n), d0(n);
    for (std::size_t i = 0; i < n; ++i) {
      delta[i] = th.delta[i] * scale;
      d0[i] = g.U[i] * delta[i];
    }
    g.motions.push_back(Motion::D0);
    g.h.push_back(std::move(d0));
    if (c.control_surface == "plain_flap") {
      std::vector<double> d1 = time_derivative(th.time_s, delta);
      for (auto& v : d1) v *= b;
      g.motions.push_back(Motion::D1);
      g.h.push_back(std::move(d1));
    }
  }
  return g;
}

}  // namespace aerorom
