// ingest() end to end on CSV files: exact thin-airfoil theory with start transients and noise;
// spectra file round trip; inspect_spectra.
#include "aerorom/theory.hpp"
#include "aerorom/ingest.hpp"

#include <fmt/format.h>
#include <unistd.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <nlohmann/json.hpp>

#include "aerorom/error.hpp"
#include "aerorom/inspect.hpp"

using namespace aerorom;
namespace fs = std::filesystem;

namespace {
constexpr double kPi = std::numbers::pi;
// Acceptance: every Q entry within 1e-3 of max|Q| at each k in 0.02..0.2.
constexpr double kTheodorsenTol = 1e-3;

// [load cl, cm][motion W0, W1]
std::array<std::array<cplx, 2>, 2> thin_airfoil(double k) {
  return {{{thin_airfoil_q(k, Load::cl, Motion::W0), thin_airfoil_q(k, Load::cl, Motion::W1)},
           {thin_airfoil_q(k, Load::cm, Motion::W0), thin_airfoil_q(k, Load::cm, Motion::W1)}}};
}

struct Case {
  fs::path dir;
  std::vector<double> ks;
  double M = 0.4, a = 340.0, chord = 0.6, alpha0 = 2.0;
};

Case write_case(const std::string& tag) {
  Case c;
  c.dir = fs::temp_directory_path() / fmt::format("aerorom_ingest_test_{}_{}", tag, ::getpid());
  fs::remove_all(c.dir);
  fs::create_directories(c.dir);
  const double U = c.M * c.a, b = c.chord / 2, A = kPi / 180;
  std::mt19937 g(42);
  std::normal_distribution<double> noise(0.0, 1e-5);
  std::string runs;
  auto add = [&](const std::string& json) { runs += (runs.empty() ? "" : ",\n") + json; };
  for (double a0 : {0.0, 2.0, 4.0}) {  // steady runs: lift slope 2 pi / rad, cm 0
    const std::string f = fmt::format("steady_a{:g}.csv", a0);
    std::ofstream o(c.dir / f);
    o << "time_s,alpha_deg,plunge_c,cl,cm,cd\n";
    for (int i = 0; i < 100; ++i)
      o << fmt::format("{:.17g},{:.17g},0,{:.17g},0,0.01\n", i * 1e-3, a0, 2 * kPi * a0 * kPi / 180 + noise(g));
    add(fmt::format(R"({{"file": "{}", "mach": {}, "alpha_deg": {}, "motion": "steady"}})", f, c.M, a0));
  }
  for (int ik = 1; ik <= 10; ++ik) {
    const double k = 0.02 * ik, w = k * U / b, T = 2 * kPi / w;
    c.ks.push_back(k);
    const auto Q = thin_airfoil(k);
    for (bool pitch : {true, false}) {
      const cplx H0 = U * A * cplx(0, -1), H1 = pitch ? cplx(b * A * w, 0) : 0.0;
      const std::string f = fmt::format("k{:.2f}_{}.csv", k, pitch ? "pitch" : "plunge");
      std::ofstream o(c.dir / f);
      o << "time_s,alpha_deg,plunge_c,cl,cm,cd\n";
      for (int i = 0; i < 4 * 400; ++i) {
        const double t = i * T / 400;
        const cplx e = std::exp(cplx(0, w * t));
        const double alpha = c.alpha0 + (pitch ? std::sin(w * t) : 0.0);            // deg, 1 deg amplitude
        const double plunge = pitch ? 0.0 : U * A / w * std::cos(w * t) / c.chord;  // hdot = U A sin wt
        const double cl = 2 * kPi * c.alpha0 * kPi / 180 + std::real((Q[0][0] * H0 + Q[0][1] * H1) * e) / U +
                          0.02 * std::exp(-t / (0.5 * T)) + noise(g);
        const double cm = std::real((Q[1][0] * H0 + Q[1][1] * H1) * e) / U - 0.004 * std::exp(-t / (0.3 * T));
        o << fmt::format("{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},0.01\n", t, alpha, plunge, cl, cm);
      }
      add(fmt::format(R"({{"file": "{}", "mach": {}, "alpha_deg": {}, "k": {}, "motion": "{}"}})", f, c.M, c.alpha0, k,
                      pitch ? "pitch" : "plunge"));
    }
  }
  std::ofstream m(c.dir / "case.json");
  m << fmt::format(R"({{"format": "aerorom-case/1", "name": "theodorsen", "airfoil": "flat plate", "chord_m": {},
  "speed_of_sound_mps": {}, "loads": ["cl", "cm", "cd"], "runs": [
{}]}})",
                   c.chord, c.a, runs);
  return c;
}
}  // namespace

TEST(SpectralIngest, TheodorsenThroughCsvFilesWithinAcceptance) {
  auto c = write_case("theodorsen");
  IngestOptions opt;
  opt.threads = 2;
  std::size_t calls = 0;
  std::size_t last_total = 0;
  opt.progress = [&](std::size_t, std::size_t total, const std::string&) {
    ++calls;
    last_total = total;
  };
  IngestSummary sum;
  auto s = ingest((c.dir / "case.json").string(), opt, &sum);
  EXPECT_EQ(calls, 23u);
  EXPECT_EQ(last_total, 23u);
  EXPECT_EQ(sum.status, Status::ok) << sum.message;
  EXPECT_EQ(sum.runs, 23u);
  EXPECT_EQ(sum.grid_points, 10u);
  ASSERT_EQ(s.k.size(), 11u);
  ASSERT_EQ(s.motions, (std::vector<Motion>{Motion::W0, Motion::W1}));
  double worst = 0;
  for (std::size_t ik = 1; ik < s.k.size(); ++ik) {
    const auto Q = thin_airfoil(s.k[ik]);
    double qmax = 0;
    for (auto& r : Q)
      for (auto q : r) qmax = std::max(qmax, std::abs(q));
    for (std::size_t l = 0; l < 2; ++l)
      for (std::size_t m = 0; m < 2; ++m) {
        const double err = std::abs(s.Q(0, 0, ik, l, m) - Q[l][m]) / qmax;
        worst = std::max(worst, err);
        EXPECT_LE(err, kTheodorsenTol) << "k " << s.k[ik] << " load " << l << " motion " << m;
      }
  }
  RecordProperty("worst_relative_error", fmt::format("{:.3g}", worst));
  std::printf("Theodorsen via ingest(): worst |Q - Q_exact| / max|Q| = %.3g (tolerance %.g)\n", worst, kTheodorsenTol);
  for (auto& d : s.runs)
    if (d.k > 0) {
      EXPECT_TRUE(d.transient_fitted) << d.file;
    }
  // Q(0): W0 = lift slope (steady runs, exact polar + 1e-5 noise), W1 extrapolated.
  constexpr double kSlopeTol = 1e-2;  // 1e-5 noise / 2 deg spacing ~ 3e-4 per rad, margin
  EXPECT_NEAR(s.Q(0, 0, 0, 0, 0).real(), 2 * kPi, kSlopeTol);
  EXPECT_EQ(s.Q(0, 0, 0, 0, 1).imag(), 0.0);
  // W1: weighted a + b k^2 fit over k = 0.02, 0.04, 0.06 (zero_extrapolation.hpp); exact values
  // Q_cl,W1(0) = 2 pi (the even-in-k model's truncation bias there is -3.2 %, plus the noise) and
  // Q_cm,W1(0) = -pi/4 (Re Q_cm,W1 is constant: only the noise).
  constexpr double kClW1ZeroRelTol = 0.05;
  constexpr double kCmW1ZeroTol = 5e-3;
  std::printf("Q(0) via ingest(): Q_cl,W1 = %.5f +- %.2g, Q_cm,W1 = %.6f +- %.2g\n", s.Q(0, 0, 0, 0, 1).real(),
              s.uncertainty(0, 0, 0, 0, 1), s.Q(0, 0, 0, 1, 1).real(), s.uncertainty(0, 0, 0, 1, 1));
  EXPECT_NEAR(s.Q(0, 0, 0, 0, 1).real(), 2 * kPi, kClW1ZeroRelTol * 2 * kPi);
  EXPECT_NEAR(s.Q(0, 0, 0, 1, 1).real(), -kPi / 4, kCmW1ZeroTol);
  EXPECT_GT(s.uncertainty(0, 0, 0, 0, 1), 0.0);
  // Round trip through the file.
  const auto h5 = (c.dir / "spectra.h5").string();
  write_spectra(h5, s);
  auto r = read_spectra(h5);
  EXPECT_EQ(r.Q, s.Q);
  EXPECT_EQ(r.uncertainty, s.uncertainty);
  EXPECT_EQ(r.condition, s.condition);
  EXPECT_EQ(r.statics.values, s.statics.values);
  EXPECT_EQ(r.k, s.k);
  EXPECT_EQ(r.loads, s.loads);
  ASSERT_EQ(r.runs.size(), s.runs.size());
  EXPECT_EQ(r.runs[5].file, s.runs[5].file);
  EXPECT_EQ(r.runs[5].cycles_used, s.runs[5].cycles_used);
  EXPECT_EQ(r.source_manifest_sha256, s.source_manifest_sha256);
  EXPECT_FALSE(r.created.empty());
  auto rep = inspect_spectra(h5);
  EXPECT_NE(rep.text.find("worst-conditioned points"), std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(rep.json)["grid"]["k"].size(), 11u);
  EXPECT_EQ(nlohmann::json::parse(rep.json)["least_periodic"].size(), 5u);
  fs::remove_all(c.dir);
}

TEST(SpectralIngest, ReadSpectraRejectsOtherFilesAndMissingDatasets) {
  const auto p = (fs::temp_directory_path() / fmt::format("aerorom_spectra_bad_{}.h5", ::getpid())).string();
  EXPECT_THROW(read_spectra(p + ".none"), InputError);
  Spectra s;
  s.mach = {0.5};
  s.alpha_deg = {0};
  s.k = {0, 0.1};
  s.loads = {Load::cl};
  s.motions = {Motion::W0, Motion::W1};
  s.Q = NdArray<cplx>({1, 1, 2, 1, 2});
  s.uncertainty = NdArray<double>({1, 1, 2, 1, 2});
  s.condition = NdArray<double>({1, 1, 2});
  s.statics.mach = {0.5};
  s.statics.alpha_deg = {0, 1};
  s.statics.delta = {0};
  s.statics.loads = {Load::cl};
  s.statics.values = NdArray<double>({1, 2, 1, 1});
  write_spectra(p, s);
  EXPECT_NO_THROW(read_spectra(p));
  s.k = {0.1, 0.2};  // must start at 0
  write_spectra(p, s);
  try {
    read_spectra(p);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("k = 0"), std::string::npos) << e.what();
  }
  fs::remove(p);
}
