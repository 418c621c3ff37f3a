// Generalized motions (design §3): W0 = U alpha + hdot, W1 = b alphadot, D0 = U delta,
// D1 = b deltadot, from recorded pitch / plunge / control-surface signals.
#include <algorithm>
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
// With q = (alpha_deg, plunge_c, delta):
//   W0 = U alpha + hdot:  position (rad/deg, 0, 0), rate (-(x_a - 0.25) c rad/deg, -c, 0)
//   W1 = b alphadot:      rate (b rad/deg, 0, 0)
//   D0 = U delta:         position (0, 0, s)       s = rad/deg (plain flap) or 1 (microflap: height/c)
//   D1 = b deltadot:      rate (0, 0, b s)         (plain flap only)
ImposedFlapMotions imposed_flap_motions(const Case& c, MotionKind run_motion) {
  ImposedFlapMotions m;
  if (c.control_surface != ControlSurfaceType::plain_flap) return m;
  if (run_motion == MotionKind::D0) m.D1 = false;
  if (run_motion == MotionKind::D1) m.D0 = false;
  return m;
}

MotionKinematics motion_kinematics(const Case& c, double pitch_axis_c, MotionKind run_motion) {
  if (!(c.chord_m > 0) || !(c.speed_of_sound_mps > 0)) throw Error("case chord and speed of sound must be > 0");
  constexpr double kDegToRad = std::numbers::pi / 180.0;
  const double chord = c.chord_m, b = chord / 2;
  MotionKinematics k;
  k.motions = {Motion::W0, Motion::W1};
  k.position = {{kDegToRad, 0, 0}, {0, 0, 0}};
  k.rate = {{-(pitch_axis_c - 0.25) * chord * kDegToRad, -chord, 0}, {b * kDegToRad, 0, 0}};
  if (c.control_surface != ControlSurfaceType::none) {
    const bool flap = c.control_surface == ControlSurfaceType::plain_flap;
    const double s = flap ? kDegToRad : 1.0;
    k.motions.push_back(Motion::D0);
    k.position.push_back({0, 0, s});
    k.rate.push_back({0, 0, 0});
    if (flap) {
      k.motions.push_back(Motion::D1);
      k.position.push_back({0, 0, 0});
      k.rate.push_back({0, 0, b * s});
    }
    const ImposedFlapMotions imposed = imposed_flap_motions(c, run_motion);
    if (!imposed.D0) k.position[2] = k.rate[2] = {0, 0, 0};
    if (flap && !imposed.D1) k.position[3] = k.rate[3] = {0, 0, 0};
  }
  return k;
}

std::vector<cplx> motion_amplitudes(const MotionKinematics& k, const std::array<cplx, 3>& X, double omega, double U) {
  const cplx iw(0, omega);
  std::vector<cplx> h(k.motions.size());
  for (std::size_t j = 0; j < h.size(); ++j)
    for (std::size_t d = 0; d < 3; ++d) h[j] += (U * k.position[j][d] + iw * k.rate[j][d]) * X[d];
  return h;
}

// A signal of a time history must have one sample per time sample.
static void check_samples(const TimeHistory& th, const std::vector<double>& v, const char* what) {
  if (v.size() != th.time_s.size())
    throw Error(fmt::format("{}: {} has {} samples, time has {}", th.file, what, v.size(), th.time_s.size()));
}

GeneralizedMotions generalized_motions(const TimeHistory& th, const Case& c, double pitch_axis_c) {
  const std::size_t n = th.time_s.size();
  check_samples(th, th.alpha_deg, "alpha_deg");
  check_samples(th, th.plunge_c, "plunge_c");
  check_samples(th, th.mach, "mach");
  if (!(c.chord_m > 0) || !(c.speed_of_sound_mps > 0))
    throw Error(fmt::format("{}: case chord and speed of sound must be > 0", th.file));
  const MotionKinematics k = motion_kinematics(c, pitch_axis_c);
  const bool has_delta = k.motions.size() > 2;
  if (has_delta) check_samples(th, th.delta, "delta");

  GeneralizedMotions g;
  g.U.resize(n);
  for (std::size_t i = 0; i < n; ++i) g.U[i] = th.mach[i] * c.speed_of_sound_mps;
  const std::array<const std::vector<double>*, 3> q{&th.alpha_deg, &th.plunge_c, &th.delta};
  std::array<std::vector<double>, 3> qdot;
  for (std::size_t d = 0; d < 3; ++d) {
    bool needed = false;
    for (const auto& r : k.rate) needed = needed || r[d] != 0;
    if (needed) qdot[d] = time_derivative(th.time_s, *q[d]);
  }
  g.motions = k.motions;
  g.h.assign(k.motions.size(), std::vector<double>(n, 0.0));
  for (std::size_t j = 0; j < k.motions.size(); ++j) {
    auto& h = g.h[j];
    for (std::size_t d = 0; d < 3; ++d) {
      const double p = k.position[j][d], r = k.rate[j][d];
      if (p != 0)
        for (std::size_t i = 0; i < n; ++i) h[i] += g.U[i] * (p * (*q[d])[i]);
      if (r != 0)
        for (std::size_t i = 0; i < n; ++i) h[i] += r * qdot[d][i];
    }
  }
  return g;
}

SectionKinematics section_kinematics(const TimeHistory& th, const Case& c, double pitch_axis_c, MotionKind run_motion) {
  const std::size_t n = th.time_s.size();
  check_samples(th, th.alpha_deg, "alpha_deg");
  check_samples(th, th.plunge_c, "plunge_c");
  check_samples(th, th.mach, "mach");
  const MotionKinematics k = motion_kinematics(c, pitch_axis_c);
  const bool has_delta = k.motions.size() > 2;
  if (has_delta) check_samples(th, th.delta, "delta");
  // W0 = U alpha + hdot: its position row gives alpha per recorded unit, its rate row hdot;
  // D0 = U delta: its position row gives delta per recorded unit.
  const double a_per_q = k.position[0][0];
  const std::array<double, 3>& hdot_rate = k.rate[0];
  const double d_per_q = has_delta ? k.position[2][2] : 0.0;
  const auto& t = th.time_s;
  const auto qa_dot = time_derivative(t, th.alpha_deg), qa_ddot = time_derivative(t, qa_dot);
  const auto qp_dot = time_derivative(t, th.plunge_c), qp_ddot = time_derivative(t, qp_dot);
  std::vector<double> qd_dot(n, 0.0), qd_ddot(n, 0.0);
  if (has_delta) {
    qd_dot = time_derivative(t, th.delta);
    qd_ddot = time_derivative(t, qd_dot);
  }
  SectionKinematics s;
  s.U.resize(n);
  for (std::size_t i = 0; i < n; ++i) s.U[i] = th.mach[i] * c.speed_of_sound_mps;
  s.Udot = time_derivative(t, s.U);
  s.alpha.resize(n), s.alphadot.resize(n), s.alphaddot.resize(n), s.hdot.resize(n), s.hddot.resize(n);
  s.delta.resize(n), s.deltadot.resize(n), s.deltaddot.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    s.alpha[i] = a_per_q * th.alpha_deg[i];
    s.alphadot[i] = a_per_q * qa_dot[i];
    s.alphaddot[i] = a_per_q * qa_ddot[i];
    s.hdot[i] = hdot_rate[0] * qa_dot[i] + hdot_rate[1] * qp_dot[i];
    s.hddot[i] = hdot_rate[0] * qa_ddot[i] + hdot_rate[1] * qp_ddot[i];
    s.delta[i] = has_delta ? d_per_q * th.delta[i] : 0.0;
    s.deltadot[i] = d_per_q * qd_dot[i];
    s.deltaddot[i] = d_per_q * qd_ddot[i];
  }
  const ImposedFlapMotions imposed = imposed_flap_motions(c, run_motion);
  if (!imposed.D1)
    std::fill(s.deltadot.begin(), s.deltadot.end(), 0.0), std::fill(s.deltaddot.begin(), s.deltaddot.end(), 0.0);
  if (!imposed.D0) std::fill(s.delta.begin(), s.delta.end(), 0.0);
  return s;
}

}  // namespace aerorom
