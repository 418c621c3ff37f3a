// Harmonic analysis on plain vectors: exact recovery, cycle selection, transient removal, errors.
#include "spectral/harmonic.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "aerorom/error.hpp"

using namespace aerorom;
using namespace aerorom::spectral;

namespace {
constexpr double kPi = std::numbers::pi;
// Pure harmonics are fitted exactly by least squares: only round-off remains (acceptance: 1e-9).
constexpr double kExactRelTol = 1e-9;

std::vector<double> jittered_time(int cycles, int per_cycle, double T, unsigned seed) {
  std::mt19937 g(seed);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  const double dt = T / per_cycle;
  std::vector<double> t;
  for (int i = 0; i < cycles * per_cycle; ++i) t.push_back(1.7 + dt * (i + (i ? u(g) : 0.0)));
  return t;
}
std::vector<double> synth(const std::vector<double>& t, double w, double mean, const std::vector<cplx>& X) {
  std::vector<double> y(t.size(), mean);
  for (std::size_t i = 0; i < t.size(); ++i)
    for (std::size_t n = 0; n < X.size(); ++n)
      y[i] += std::real(X[n] * std::exp(cplx(0, static_cast<double>(n + 1) * w * t[i])));
  return y;
}
}  // namespace

TEST(SpectralHarmonic, PureHarmonicsRecoveredOnNonUniformSteps) {
  const double w = 2 * kPi * 3.1, T = 2 * kPi / w;
  auto t = jittered_time(4, 400, T, 7);
  const std::vector<cplx> Xm{{0.4, -1.3}};
  const std::vector<cplx> Xl{{0.12, -0.05}, {3e-3, 1e-3}, {-2e-3, 5e-4}, {1e-4, -7e-4}, {2e-4, 3e-4}};
  auto m = synth(t, w, 0.0, Xm);
  auto l = synth(t, w, 0.31, Xl);
  auto ra = analyze_run("pure.csv", t, w, {m}, {l}, {});
  EXPECT_EQ(ra.cycles_total, 4);
  EXPECT_EQ(ra.cycles_used, 3);  // the start-up cycle is left out
  EXPECT_TRUE(ra.periodic);
  EXPECT_FALSE(ra.transient_fitted);
  EXPECT_LE(std::abs(ra.motions[0].X[0] - Xm[0]), kExactRelTol * std::abs(Xm[0]));
  EXPECT_NEAR(ra.loads[0].mean, 0.31, kExactRelTol);
  for (std::size_t n = 0; n < Xl.size(); ++n)
    EXPECT_LE(std::abs(ra.loads[0].X[n] - Xl[n]), kExactRelTol * std::abs(Xl[0])) << "harmonic " << n + 1;
  double h = 0;
  for (std::size_t n = 1; n < Xl.size(); ++n) h += std::norm(Xl[n]);
  EXPECT_NEAR(ra.nonlinearity, std::sqrt(h) / std::abs(Xl[0]), kExactRelTol);
  // fit_harmonics on its own
  auto f = fit_harmonics(t, l, w, 5);
  EXPECT_LE(std::abs(f.X[0] - Xl[0]), kExactRelTol * std::abs(Xl[0]));
  EXPECT_LE(f.residual_rms, kExactRelTol * std::abs(Xl[0]));
}

TEST(SpectralHarmonic, DecayingTransientIsFittedAndRemoved) {
  const double w = 2 * kPi, T = 1.0;
  // Uniform steps (the search ranks tau by closed-form geometric sums) and steps 0.3 % off
  // uniform (above the 0.1 % limit of that path: every candidate evaluated exactly): both
  // recover the same transient.
  for (const double jitter : {0.0, 3e-3}) {
    SCOPED_TRACE(jitter);
    std::vector<double> t;
    const double t0 = 1.3;  // a record that does not start at t = 0
    for (int i = 0; i < 1600; ++i) t.push_back(t0 + (i + (i % 2 ? jitter : 0.0)) * T / 400);
    const cplx X{0.1, -0.04};
    auto l = synth(t, w, 0.05, {X});
    for (std::size_t i = 0; i < t.size(); ++i) l[i] += 0.03 * std::exp(-(t[i] - t0) / (0.4 * T));
    auto m = synth(t, w, 0.0, {cplx(0, -1)});
    auto ra = analyze_run("transient.csv", t, w, {m}, {l}, {});
    EXPECT_TRUE(ra.transient_fitted);
    EXPECT_EQ(ra.cycles_used, 3);  // the start-up cycle is left out
    // the exponential is in the model class; tau is found by a bounded golden-section search
    // (~1e-4 relative), which leaves an amplitude error of this order
    constexpr double kTransientTol = 1e-6;
    EXPECT_LE(std::abs(ra.loads[0].X[0] - X), kTransientTol * std::abs(X));
    EXPECT_NEAR(ra.loads[0].transient_tau, 0.4, 1e-4);
    EXPECT_NEAR(ra.loads[0].transient_amplitude, 0.03, 1e-6);
  }
  std::vector<double> t;
  for (int i = 0; i < 1600; ++i) t.push_back(i * T / 400);
  const cplx X{0.1, -0.04};
  auto l = synth(t, w, 0.05, {X});
  for (std::size_t i = 0; i < t.size(); ++i) l[i] += 0.03 * std::exp(-t[i] / (0.4 * T));
  auto m = synth(t, w, 0.0, {cplx(0, -1)});
  // without the fit, the transient leaks into the amplitude of the cycles after the start-up one
  HarmonicOptions no;
  no.fit_transient = false;
  auto rb = analyze_run("transient.csv", t, w, {m}, {l}, no);
  EXPECT_FALSE(rb.transient_fitted);
  EXPECT_LE(rb.cycles_used, 3);
  EXPECT_GT(std::abs(rb.loads[0].X[0] - X), 1e-4 * std::abs(X));
}

TEST(SpectralHarmonic, DriftingStartCyclesAreDropped) {
  const double w = 2 * kPi;
  std::vector<double> t, l, m;
  for (int i = 0; i < 6 * 200; ++i) {
    const double ti = i / 200.0;
    t.push_back(ti);
    // amplitude settles linearly over the first two cycles (not an exponential: not removable)
    const double a = 1.0 + 0.2 * std::max(0.0, 2.0 - ti);
    l.push_back(a * std::sin(w * ti));
    m.push_back(std::sin(w * ti));
  }
  auto ra = analyze_run("drift.csv", t, w, {m}, {l}, {});
  EXPECT_TRUE(ra.periodic);
  EXPECT_EQ(ra.cycles_total, 6);
  EXPECT_EQ(ra.cycles_used, 4);  // cycles 3..6 are periodic
  EXPECT_LE(ra.cycle_residual, 1e-9);
  EXPECT_NEAR(std::abs(ra.loads[0].X[0]), 1.0, 1e-9);
}

TEST(SpectralHarmonic, NeverPeriodicIsAnErrorUnlessAllowed) {
  const double w = 2 * kPi;
  std::vector<double> t, l, m;
  for (int i = 0; i < 800; ++i) {
    const double ti = i / 200.0;
    t.push_back(ti);
    l.push_back((1.0 + 0.1 * ti) * std::sin(w * ti));  // growing: never periodic
    m.push_back(std::sin(w * ti));
  }
  try {
    analyze_run("grow.csv", t, w, {m}, {l}, {});
    FAIL() << "expected NumericError";
  } catch (const NumericError& e) {
    EXPECT_NE(std::string(e.what()).find("grow.csv"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("never becomes periodic"), std::string::npos);
  }
  HarmonicOptions o;
  o.allow_transient = true;
  auto ra = analyze_run("grow.csv", t, w, {m}, {l}, o);
  EXPECT_FALSE(ra.periodic);
  EXPECT_EQ(ra.cycles_used, 1);
  EXPECT_GT(ra.cycle_residual, 0.02);
  EXPECT_FALSE(ra.note.empty());
  // a settable tolerance accepts the drift
  o.allow_transient = false;
  o.cycle_tolerance = 0.2;
  EXPECT_TRUE(analyze_run("grow.csv", t, w, {m}, {l}, o).periodic);
}

TEST(SpectralHarmonic, TooFewCyclesIsAnInputErrorNamingTheFile) {
  const double w = 2 * kPi;
  std::vector<double> t, l;
  for (int i = 0; i < 300; ++i) t.push_back(i / 200.0), l.push_back(std::sin(w * i / 200.0));
  try {
    analyze_run("short.csv", t, w, {l}, {l}, {});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "short.csv");
    EXPECT_NE(e.problem().find("whole cycles"), std::string::npos);
  }
}
