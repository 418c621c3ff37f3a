// Acceptance: exact thin-airfoil theory (design §3) through harmonic analysis + assembly.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "aerorom/theory.hpp"
#include "aerorom/error.hpp"
#include "spectral/assemble.hpp"
#include "spectral/harmonic.hpp"

using namespace aerorom;
using namespace aerorom::spectral;

namespace {
constexpr double kPi = std::numbers::pi;
// Acceptance: every Q entry within 1e-3 of max|Q| at each k (noise 1e-5 in cl, start transient).
constexpr double kTheodorsenTol = 1e-3;

// Q[load][motion], loads (cl, cm), motions (W0, W1).
std::array<cplx, 4> thin_airfoil(double k) {
  return {thin_airfoil_q(k, Load::cl, Motion::W0), thin_airfoil_q(k, Load::cl, Motion::W1),
          thin_airfoil_q(k, Load::cm, Motion::W0), thin_airfoil_q(k, Load::cm, Motion::W1)};
}

struct Synth {
  double U = 0.3 * 340.0, b = 0.5;
  double A = kPi / 180;  // 1 deg effective amplitude
  double noise = 1e-5;
  unsigned seed = 1;
};

// One run: pitch (about c/4) or plunge; returns its PointRun after harmonic analysis.
PointRun run(const Synth& s, double k, bool pitch, unsigned seed) {
  const double w = k * s.U / s.b, T = 2 * kPi / w;
  const auto Q = thin_airfoil(k);
  const cplx H0 = s.U * s.A * cplx(0, -1);               // W0 = U A sin wt (both runs)
  const cplx H1 = pitch ? cplx(s.b * s.A * w, 0) : 0.0;  // W1 = b A w cos wt (pitch only)
  std::mt19937 g(seed);
  std::normal_distribution<double> n(0.0, s.noise);
  std::vector<double> t, w0, w1, cl, cm;
  for (int i = 0; i < 4 * 400; ++i) {
    const double ti = i * T / 400;
    const cplx e = std::exp(cplx(0, w * ti));
    t.push_back(ti);
    w0.push_back(std::real(H0 * e));
    w1.push_back(std::real(H1 * e));
    cl.push_back(0.11 + std::real((Q[0] * H0 + Q[1] * H1) * e) / s.U + 0.02 * std::exp(-ti / (0.5 * T)) + n(g));
    cm.push_back(-0.004 + std::real((Q[2] * H0 + Q[3] * H1) * e) / s.U - 0.005 * std::exp(-ti / (0.3 * T)) +
                 (s.noise > 1e-5 ? n(g) : 0.0));
  }
  const std::string file = pitch ? "pitch.csv" : "plunge.csv";
  auto ra = analyze_run(file, t, w, {w0, w1}, {cl, cm}, {});
  PointRun pr{file, pitch ? "pitch" : "plunge", {}, {}, {}};
  for (auto& m : ra.motions) pr.H.push_back(m.X[0]);
  for (auto& l : ra.loads) pr.UF.push_back(s.U * l.X[0]), pr.sigma.push_back(s.U * l.sigma);
  if (!pitch) pr.H[1] = 0.0;  // exact zero column entry, as a recorded plunge gives
  return pr;
}
}  // namespace

TEST(SpectralTheodorsen, PitchPlusPlungeRecoversThinAirfoilQ) {
  Synth s;
  for (int ik = 1; ik <= 10; ++ik) {
    const double k = 0.02 * ik;
    auto sol = solve_point("k test", {run(s, k, true, 10 + ik), run(s, k, false, 100 + ik)}, 2,
                           {Motion::W0, Motion::W1}, 1e6);
    const auto Q = thin_airfoil(k);
    double qmax = 0;
    for (auto q : Q) qmax = std::max(qmax, std::abs(q));
    for (std::size_t e = 0; e < 4; ++e)
      EXPECT_LE(std::abs(sol.Q[e] - Q[e]), kTheodorsenTol * qmax) << "k = " << k << " entry " << e;
    EXPECT_GT(sol.condition, 1.0);
    EXPECT_LT(sol.condition, 1e3);
  }
}

TEST(SpectralTheodorsen, UncertaintyCoversTheErrorWithLargerNoise) {
  Synth s;
  s.noise = 3e-4;
  std::vector<double> ratio;
  for (unsigned seed = 0; seed < 12; ++seed)
    for (int ik = 1; ik <= 10; ik += 3) {
      const double k = 0.02 * ik;
      auto sol = solve_point("k test", {run(s, k, true, 1000 * seed + ik), run(s, k, false, 1000 * seed + 500 + ik)}, 2,
                             {Motion::W0, Motion::W1}, 1e6);
      const auto Q = thin_airfoil(k);
      for (std::size_t e = 0; e < 4; ++e) ratio.push_back(std::abs(sol.Q[e] - Q[e]) / sol.sigma[e]);
    }
  std::sort(ratio.begin(), ratio.end());
  const double covered = static_cast<double>(
                             std::count_if(ratio.begin(), ratio.end(), [](double r) { return r <= 3; })) /
                         static_cast<double>(ratio.size());
  // 3 sigma must cover nearly all entries (Rayleigh: P(|e| > 3 sigma) ~ 1e-4; allow for the
  // noisy 4-cycle scatter estimate), and sigma must not be a vacuous over-estimate.
  constexpr double kMinCoverage = 0.95;
  constexpr double kMedianRatioLo = 0.15, kMedianRatioHi = 1.5;
  EXPECT_GE(covered, kMinCoverage);
  const double median = ratio[ratio.size() / 2];
  EXPECT_GT(median, kMedianRatioLo);
  EXPECT_LT(median, kMedianRatioHi);
}

TEST(SpectralAssemble, PitchAloneCannotSeparateW0AndW1) {
  Synth s;
  try {
    solve_point("M = 0.3, alpha = 0 deg, k = 0.1", {run(s, 0.1, true, 3)}, 2, {Motion::W0, Motion::W1}, 1e6);
    FAIL() << "expected NumericError";
  } catch (const NumericError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("M = 0.3, alpha = 0 deg, k = 0.1"), std::string::npos) << m;
    EXPECT_NE(m.find("pitch.csv"), std::string::npos) << m;
    EXPECT_NE(m.find("W0 and W1"), std::string::npos) << m;
    EXPECT_NE(m.find("plunge"), std::string::npos) << m;
  }
  // two pitch runs are just as unable: their H rows are parallel
  try {
    solve_point("p", {run(s, 0.1, true, 3), run(s, 0.1, true, 4)}, 2, {Motion::W0, Motion::W1}, 1e6);
    FAIL() << "expected NumericError";
  } catch (const NumericError& e) {
    EXPECT_NE(std::string(e.what()).find("condition number"), std::string::npos) << e.what();
  }
}

// An over-determined point (pitch at two amplitudes and plunge): runs that agree within their
// noise keep the propagated uncertainty; a second pitch amplitude whose response is off by 100 x
// its noise (a nonlinear response) raises sigma of every entry it enters to cover the misfit.
TEST(SpectralAssemble, MisfitOfAStackEntersSigmaOnlyBeyondTheNoise) {
  Synth s;
  const std::vector<Motion> mo = {Motion::W0, Motion::W1};
  Synth big = s;
  big.A *= 2;
  std::vector<PointRun> runs = {run(s, 0.1, true, 3), run(big, 0.1, true, 4), run(s, 0.1, false, 5)};
  const PointSolution ok = solve_point("p", runs, 2, mo, 1e6);
  // propagated only: sum_r |P_jr|^2 sigma_r^2 (what the runs' noise gives)
  const PointSolution pair = solve_point("p", {runs[0], runs[2]}, 2, mo, 1e6);
  for (std::size_t e = 0; e < 4; ++e) EXPECT_LE(ok.sigma[e], 1.1 * pair.sigma[e]) << e;
  EXPECT_LT(ok.sigma[1], 0.9 * pair.sigma[1]);  // cl/W1: the larger pitch run adds information
  runs[1].UF[0] *= 1.0 + 100 * runs[1].sigma[0] / std::abs(runs[1].UF[0]);  // cl of the 2-deg run off
  const PointSolution off = solve_point("p", runs, 2, mo, 1e6);
  const auto exact = thin_airfoil(0.1);
  EXPECT_GT(off.sigma[1], 10 * ok.sigma[1]);
  EXPECT_LE(std::abs(off.Q[1] - exact[1]), 3 * off.sigma[1]);  // the misfit is covered
  EXPECT_EQ(off.sigma[2], ok.sigma[2]);                        // cm: the runs still agree
}
