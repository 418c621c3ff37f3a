#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "aerorom/timehistory.hpp"

using namespace aerorom;

namespace {

constexpr double kPi = std::numbers::pi;
// Second-order differences: |error| <= (omega h)^2 / 3 * omega at the one-sided ends and
// (omega h)^2 / 6 * omega inside. 400 samples per period: (2 pi / 400)^2 / 3 = 8.2e-5.
constexpr double kRateTol400 = 9e-5;
// Identities that hold in exact arithmetic, evaluated in double: a few ulps of the magnitudes.
constexpr double kRoundoffTol = 1e-12;

Case make_case(const std::string& cs = "none") {
  Case c;
  c.chord_m = 0.5;
  c.speed_of_sound_mps = 340;
  c.control_surface = parse_control_surface(cs).value();
  c.control_x_c = cs == "none" ? 0 : 0.9;
  return c;
}

TimeHistory sampled(std::size_t n, double dt) {
  TimeHistory th;
  th.file = "test";
  for (std::size_t i = 0; i < n; ++i) th.time_s.push_back(static_cast<double>(i) * dt);
  th.alpha_deg.assign(n, 0);
  th.plunge_c.assign(n, 0);
  th.delta.assign(n, 0);
  th.mach.assign(n, 0.5);
  return th;
}

double max_rate_error(std::size_t per_period, bool jitter) {
  const double w = 3.0, T = 2 * kPi / w, h = T / static_cast<double>(per_period);
  std::vector<double> t, f;
  for (std::size_t i = 0; i <= 2 * per_period; ++i) {
    const double x = static_cast<double>(i);
    t.push_back((x + (jitter ? 0.3 * std::sin(1.7 * x) : 0.0)) * h);
    f.push_back(std::sin(w * t.back() + 0.4));
  }
  auto d = time_derivative(t, f);
  double e = 0;
  for (std::size_t i = 0; i < t.size(); ++i) e = std::max(e, std::abs(d[i] - w * std::cos(w * t[i] + 0.4)) / w);
  return e;
}

}  // namespace

TEST(IngestMotion, DerivativeOfSinusoidUniformAndNonUniform) {
  EXPECT_LT(max_rate_error(400, false), kRateTol400);
  // Jittered grid (steps vary by up to +-60 %): same order, larger constant.
  EXPECT_LT(max_rate_error(400, true), 4 * kRateTol400);
  // Second order: halving the step divides the error by ~4 (uniform grid). On the jittered grid
  // the jitter pattern changes with the count, so only "at least second order" is checked.
  const double r = max_rate_error(200, false) / max_rate_error(400, false);
  EXPECT_GT(r, 3.5);
  EXPECT_LT(r, 4.5);
  EXPECT_GT(max_rate_error(200, true) / max_rate_error(400, true), 3.5);
}

TEST(IngestMotion, DerivativeExactForQuadratics) {
  std::vector<double> t, f;
  for (int i = 0; i < 9; ++i) {
    t.push_back(0.1 * i + 0.03 * std::sin(2.0 * i));
    f.push_back(3 + 2 * t.back() - 5 * t.back() * t.back());
  }
  auto d = time_derivative(t, f);
  for (std::size_t i = 0; i < t.size(); ++i) EXPECT_NEAR(d[i], 2 - 10 * t[i], kRoundoffTol * 10) << i;
}

TEST(IngestMotion, PlungeHandComputed) {
  // Plunge y = A c sin(w t) up: the quarter chord moves down at hdot = -A c w cos(w t), so
  // W0 = U alpha + hdot with alpha = 3 deg; W1 = 0.
  const std::size_t n = 801;
  const double w = 50, dt = 2 * kPi / w / 400, A = 0.01;
  auto th = sampled(n, dt);
  for (std::size_t i = 0; i < n; ++i) {
    th.alpha_deg[i] = 3;
    th.plunge_c[i] = A * std::sin(w * th.time_s[i]);
  }
  auto c = make_case();
  auto g = generalized_motions(th, c, 0.25);
  ASSERT_EQ(g.motions, (std::vector<Motion>{Motion::W0, Motion::W1}));
  const double U = 0.5 * 340;
  EXPECT_DOUBLE_EQ(g.U[7], U);
  for (std::size_t i = 0; i < n; i += 37) {
    const double w0 = U * 3 * kPi / 180 - A * c.chord_m * w * std::cos(w * th.time_s[i]);
    EXPECT_NEAR(g.h[0][i], w0, kRateTol400 * A * c.chord_m * w) << i;
    EXPECT_NEAR(g.h[1][i], 0, kRoundoffTol);
  }
}

TEST(IngestMotion, PitchAboutHalfChordIsPitchAboutQuarterChordPlusPlunge) {
  const std::size_t n = 401;
  const double w = 40, dt = 2 * kPi / w / 200;
  auto a = sampled(n, dt), b = sampled(n, dt);
  for (std::size_t i = 0; i < n; ++i) {
    const double al = 4 + 1.5 * std::sin(w * a.time_s[i]);
    a.alpha_deg[i] = b.alpha_deg[i] = al;
    // Pitch about x_a = 0.5: the quarter chord sits 0.25 c ahead of the axis, so it rises by
    // 0.25 c alpha: the same as pitch about c/4 with plunge_c = (0.5 - 0.25) * alpha[rad].
    b.plunge_c[i] = 0.25 * al * kPi / 180;
    a.mach[i] = b.mach[i] = 0.4 + 0.1 * std::cos(w * a.time_s[i]);  // varying U
  }
  auto c = make_case();
  auto ga = generalized_motions(a, c, 0.5), gb = generalized_motions(b, c, 0.25);
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_NEAR(ga.h[0][i], gb.h[0][i], kRoundoffTol * std::abs(gb.h[0][i]) + 1e-12) << i;
    EXPECT_NEAR(ga.h[1][i], gb.h[1][i], 1e-12) << i;
    EXPECT_DOUBLE_EQ(ga.U[i], a.mach[i] * 340);
  }
  // Hand value: nose-up pitch rate about the half chord makes the quarter chord move UP, so
  // hdot (down +) = -(0.5 - 0.25) c alphadot; W1 = b alphadot.
  const std::size_t i = 100;
  const double adot = 1.5 * kPi / 180 * w * std::cos(w * a.time_s[i]);
  const double alpha = (4 + 1.5 * std::sin(w * a.time_s[i])) * kPi / 180;
  EXPECT_NEAR(ga.h[0][i], ga.U[i] * alpha - 0.25 * 0.5 * adot, 2 * kRateTol400 * 0.125 * std::abs(adot) + 1e-9);
  EXPECT_NEAR(ga.h[1][i], 0.25 * adot, 4 * kRateTol400 * 0.25 * 1.5 * kPi / 180 * w);
}

TEST(IngestMotion, FlapAndMicroflap) {
  const std::size_t n = 401;
  const double w = 30, dt = 2 * kPi / w / 400;
  auto th = sampled(n, dt);
  for (std::size_t i = 0; i < n; ++i) th.delta[i] = 2 + 3 * std::sin(w * th.time_s[i]);
  auto flap = generalized_motions(th, make_case("plain_flap"), 0.25);
  ASSERT_EQ(flap.motions, (std::vector<Motion>{Motion::W0, Motion::W1, Motion::D0, Motion::D1}));
  const double U = 170, b = 0.25;
  for (std::size_t i = 0; i < n; i += 50) {
    EXPECT_NEAR(flap.h[2][i], U * th.delta[i] * kPi / 180, kRoundoffTol * U);
    EXPECT_NEAR(flap.h[3][i], b * 3 * kPi / 180 * w * std::cos(w * th.time_s[i]), kRateTol400 * b * 3 * kPi / 180 * w);
  }
  auto micro = generalized_motions(th, make_case("microflap"), 0.25);
  ASSERT_EQ(micro.motions, (std::vector<Motion>{Motion::W0, Motion::W1, Motion::D0}));
  EXPECT_NEAR(micro.h[2][10], U * th.delta[10], kRoundoffTol * U);  // microflap: height / c as is
}

// Section kinematics on quadratic motions (second differences are exact for quadratics, and the
// derivative of a linear rate is exact too): alpha = 2 + 3 t^2 deg, plunge = 0.01 t^2 c,
// plain flap 1 - t^2 deg, Mach 0.4 + 0.1 t, on a non-uniform grid; pitch axis 0.4 c.
TEST(IngestMotion, SectionKinematicsExactOnQuadratics) {
  const Case c = make_case("plain_flap");
  TimeHistory th = sampled(9, 0.01);
  for (std::size_t i = 0; i < th.time_s.size(); ++i) {
    th.time_s[i] += 0.002 * static_cast<double>(i % 3);  // non-uniform, still increasing
    const double t = th.time_s[i];
    th.alpha_deg[i] = 2 + 3 * t * t;
    th.plunge_c[i] = 0.01 * t * t;
    th.delta[i] = 1 - t * t;
    th.mach[i] = 0.4 + 0.1 * t;
  }
  const double xa = 0.4, chord = c.chord_m, rad = kPi / 180;
  const SectionKinematics k = section_kinematics(th, c, xa);
  for (std::size_t i = 0; i < th.time_s.size(); ++i) {
    const double t = th.time_s[i];
    EXPECT_NEAR(k.U[i], (0.4 + 0.1 * t) * 340, kRoundoffTol * 340);
    EXPECT_NEAR(k.Udot[i], 34, 1e-9);
    EXPECT_NEAR(k.alpha[i], (2 + 3 * t * t) * rad, kRoundoffTol);
    EXPECT_NEAR(k.alphadot[i], 6 * t * rad, 1e-9);
    EXPECT_NEAR(k.alphaddot[i], 6 * rad, 1e-7);
    // downward velocity of the quarter chord: -c plunge' - (x_a - 1/4) c alpha'
    EXPECT_NEAR(k.hdot[i], -chord * 0.02 * t - (xa - 0.25) * chord * 6 * t * rad, 1e-9);
    EXPECT_NEAR(k.hddot[i], -chord * 0.02 - (xa - 0.25) * chord * 6 * rad, 1e-7);
    EXPECT_NEAR(k.delta[i], (1 - t * t) * rad, kRoundoffTol);
    EXPECT_NEAR(k.deltadot[i], -2 * t * rad, 1e-9);
    EXPECT_NEAR(k.deltaddot[i], -2 * rad, 1e-7);
  }
  // Without a control surface delta and its rates are zero; a microflap keeps fractions of c.
  const SectionKinematics none = section_kinematics(th, make_case("none"), xa);
  EXPECT_EQ(none.delta[3], 0.0);
  EXPECT_EQ(none.deltadot[3], 0.0);
  const SectionKinematics micro = section_kinematics(th, make_case("microflap"), xa);
  EXPECT_NEAR(micro.delta[3], th.delta[3], kRoundoffTol);
}

// A plain flap's D0 or D1 run imposes that flap motion alone (imposed_flap_motions); a
// microflap run and every other run move all the flap motions the surface has.
TEST(IngestMotion, PlainFlapGeneralizedMotionRunsImposeOneFlapMotion) {
  const Case flap = make_case("plain_flap"), micro = make_case("microflap");
  const auto all = motion_kinematics(flap, 0.25);
  ASSERT_EQ(all.motions.size(), 4u);
  const auto d0 = motion_kinematics(flap, 0.25, MotionKind::D0);
  const auto d1 = motion_kinematics(flap, 0.25, MotionKind::D1);
  EXPECT_EQ(d0.position[2], all.position[2]);  // D0 = U delta kept
  EXPECT_EQ(d0.rate[3], (std::array<double, 3>{0, 0, 0}));
  EXPECT_EQ(d1.rate[3], all.rate[3]);  // D1 = b deltadot kept
  EXPECT_EQ(d1.position[2], (std::array<double, 3>{0, 0, 0}));
  for (std::size_t j = 0; j < 2; ++j) EXPECT_EQ(d0.rate[j], all.rate[j]) << "W" << j;  // W0, W1 untouched
  for (MotionKind m : {MotionKind::flap, MotionKind::pitch, MotionKind::general}) {
    const auto i = imposed_flap_motions(flap, m);
    EXPECT_TRUE(i.D0 && i.D1) << name(m);
  }
  const auto i = imposed_flap_motions(micro, MotionKind::D0);
  EXPECT_TRUE(i.D0 && i.D1);
  EXPECT_EQ(motion_kinematics(micro, 0.25, MotionKind::D0).position[2], motion_kinematics(micro, 0.25).position[2]);
}
