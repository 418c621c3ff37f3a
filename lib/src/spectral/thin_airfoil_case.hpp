// Test fixture: a case manifest with exact thin-airfoil time histories (aerorom/theory.hpp) written
// as CSV runs, for end-to-end tests of ingest -> fit -> frequency response. Steady runs at
// alpha0 - 2, alpha0, alpha0 + 2 deg (cl = 2 pi alpha, cm = 0 about c/4); pitch (1 deg about c/4)
// and plunge (1 deg effective: |hdot| = U x 1 deg) at each k; cd constant plus noise (a flat
// plate in potential flow); an optional start transient on the loads and Gaussian noise.
#pragma once
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "aerorom/theory.hpp"

namespace aerorom::testing {

enum class StartTransient { none, fast, slow };

struct ThinAirfoilCase {
  double mach = 0.05, sound = 340.0, chord = 1.0, alpha0 = 2.0;  // deg
  std::vector<double> k = {0.02, 0.04, 0.06, 0.08, 0.1, 0.12, 0.14, 0.16, 0.18, 0.2};
  int cycles = 4, steps = 400;  // per run; steps per cycle
  double noise = 0;             // 1-sigma of the Gaussian noise on every load sample
  StartTransient start = StartTransient::none;
  bool with_cd = true;
  double cd = 0.01;
  // Extra pitch runs (amplitude, deg) at every k, stacked with the 1 deg runs at the same point.
  std::vector<double> extra_pitch_amplitudes;
  unsigned seed = 7;

  /// Writes the runs and `case.json` into dir (created, emptied first); returns the manifest path.
  std::string write(const std::filesystem::path& dir) const {
    namespace fs = std::filesystem;
    constexpr double kPi = std::numbers::pi, kDeg = kPi / 180;
    fs::remove_all(dir);
    fs::create_directories(dir);
    const double U = mach * sound, b = chord / 2;
    std::mt19937 gen(seed);
    std::normal_distribution<double> nd(0.0, 1.0);
    auto eps = [&] { return noise > 0 ? noise * nd(gen) : 0.0; };
    std::string runs;
    auto add = [&](const std::string& json) { runs += (runs.empty() ? "" : ",\n") + json; };
    const std::string head = with_cd ? "time_s,alpha_deg,plunge_c,cl,cm,cd\n" : "time_s,alpha_deg,plunge_c,cl,cm\n";
    auto row = [&](double t, double alpha, double plunge, double cl, double cm) {
      std::string r = fmt::format("{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}", t, alpha, plunge, cl + eps(), cm + eps());
      if (with_cd) r += fmt::format(",{:.17g}", cd + eps());
      return r + "\n";
    };
    for (double a : {alpha0 - 2, alpha0, alpha0 + 2}) {
      const std::string f = fmt::format("steady_a{:g}.csv", a);
      std::ofstream o(dir / f);
      o << head;
      for (int i = 0; i < 200; ++i) o << row(i * 1e-3, a, 0, 2 * kPi * a * kDeg, 0);
      add(fmt::format(R"({{"file": "{}", "mach": {}, "alpha_deg": {}, "motion": "steady"}})", f, mach, a));
    }
    std::vector<std::pair<bool, double>> kinds = {{true, 1.0}, {false, 1.0}};
    for (double amp : extra_pitch_amplitudes) kinds.emplace_back(true, amp);
    for (double k : this->k) {
      const double w = k * U / b, T = 2 * kPi / w, dt = T / steps;
      const cplx qlw0 = thin_airfoil_q(k, Load::cl, Motion::W0), qlw1 = thin_airfoil_q(k, Load::cl, Motion::W1);
      const cplx qmw0 = thin_airfoil_q(k, Load::cm, Motion::W0), qmw1 = thin_airfoil_q(k, Load::cm, Motion::W1);
      for (auto [pitch, amp] : kinds) {
        const double A = amp * kDeg;
        // pitch: alpha = alpha0 + A sin wt, W0 = U A (-i), W1 = b A w; plunge: hdot = U A sin wt
        const cplx H0 = U * A * cplx(0, -1), H1 = pitch ? cplx(b * A * w, 0) : cplx(0);
        const std::string f = fmt::format("k{:.3f}_{}{:g}.csv", k, pitch ? "pitch" : "plunge", amp);
        std::ofstream o(dir / f);
        o << head;
        for (int i = 0; i < cycles * steps; ++i) {
          const double t = i * dt;
          const cplx e = std::exp(cplx(0, w * t));
          const double alpha = alpha0 + (pitch ? amp * std::sin(w * t) : 0.0);
          const double plunge = pitch ? 0.0 : U * A / w * std::cos(w * t) / chord;
          double tr_l = 0, tr_m = 0;
          if (start == StartTransient::fast) {      // an impulsive start: a spike over a few time steps,
            tr_l = 0.05 * std::exp(-t / (2 * dt));  // small enough to pass the cycle-to-cycle check
            tr_m = -0.01 * std::exp(-t / (2 * dt));
          } else if (start == StartTransient::slow) {  // settling over about a cycle
            tr_l = 0.02 * std::exp(-t / (0.5 * T));
            tr_m = -0.004 * std::exp(-t / (0.3 * T));
          }
          const double cl = 2 * kPi * alpha0 * kDeg + std::real((qlw0 * H0 + qlw1 * H1) * e) / U + tr_l;
          const double cm = std::real((qmw0 * H0 + qmw1 * H1) * e) / U + tr_m;
          o << row(t, alpha, plunge, cl, cm);
        }
        add(fmt::format(R"({{"file": "{}", "mach": {}, "alpha_deg": {}, "k": {}, "motion": "{}"}})", f, mach, alpha0, k,
                        pitch ? "pitch" : "plunge"));
      }
    }
    const auto manifest = dir / "case.json";
    std::ofstream m(manifest);
    m << fmt::format(R"({{"format": "aerorom-case/1", "name": "thin-airfoil", "airfoil": "flat plate", "chord_m": {},
  "speed_of_sound_mps": {}, "loads": [{}], "runs": [
{}]}})",
                     chord, sound, with_cd ? R"("cl", "cm", "cd")" : R"("cl", "cm")", runs);
    return manifest.string();
  }

  /// One harmonic of an unseen pitch motion about c/4: amp_deg sin(order w t + phase_rad).
  struct Harmonic {
    int order = 1;
    double amp_deg = 0, phase_rad = 0;
  };
  /// Writes the pitch motion alpha = alpha0 + sum_j harmonic_j (fundamental k, `cycles` cycles of
  /// `steps_per_cycle` steps) as a "general" run `general.csv` with its exact periodic
  /// thin-airfoil loads (the superposition of the harmonics' responses; cd constant, no noise,
  /// no start transient), and a validation manifest `validation.json` naming it, into dir (which
  /// must exist). Returns the manifest path.
  std::string write_general(const std::filesystem::path& dir, double k, const std::vector<Harmonic>& harmonics,
                            int steps_per_cycle) const {
    constexpr double kPi = std::numbers::pi, kDeg = kPi / 180;
    const double U = mach * sound, b = chord / 2, w = k * U / b, dt = 2 * kPi / w / steps_per_cycle;
    std::ofstream o(dir / "general.csv");
    o << (with_cd ? "time_s,alpha_deg,plunge_c,cl,cm,cd\n" : "time_s,alpha_deg,plunge_c,cl,cm\n");
    for (int i = 0; i <= cycles * steps_per_cycle; ++i) {
      const double t = i * dt;
      double alpha = alpha0, cl = 2 * kPi * alpha0 * kDeg, cm = 0;
      for (const auto& h : harmonics) {
        const double wj = h.order * w, kj = h.order * k, A = h.amp_deg * kDeg;
        alpha += h.amp_deg * std::sin(wj * t + h.phase_rad);
        // A sin(wj t + phi) = Re(-i A e^{i phi} e^{i wj t}): W0 = U alpha, W1 = b alphadot
        const cplx ph = std::exp(cplx(0, h.phase_rad)), e = std::exp(cplx(0, wj * t));
        const cplx H0 = U * A * cplx(0, -1) * ph, H1 = b * A * wj * ph;
        cl += std::real(
                  (thin_airfoil_q(kj, Load::cl, Motion::W0) * H0 + thin_airfoil_q(kj, Load::cl, Motion::W1) * H1) * e) /
              U;
        cm += std::real(
                  (thin_airfoil_q(kj, Load::cm, Motion::W0) * H0 + thin_airfoil_q(kj, Load::cm, Motion::W1) * H1) * e) /
              U;
      }
      o << fmt::format("{:.17g},{:.17g},0,{:.17g},{:.17g}", t, alpha, cl, cm);
      o << (with_cd ? fmt::format(",{:.17g}\n", cd) : std::string("\n"));
    }
    const auto manifest = dir / "validation.json";
    std::ofstream m(manifest);
    m << fmt::format(R"({{"format": "aerorom-case/1", "name": "thin-airfoil-validation", "airfoil": "flat plate",
  "chord_m": {}, "speed_of_sound_mps": {}, "loads": [{}], "runs": [
{{"file": "general.csv", "mach": {}, "alpha_deg": {}, "k": {}, "motion": "general"}}]}})",
                     chord, sound, with_cd ? R"("cl", "cm", "cd")" : R"("cl", "cm")", mach, alpha0, k);
    return manifest.string();
  }
};

}  // namespace aerorom::testing
