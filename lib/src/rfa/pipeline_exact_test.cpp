// End to end on the user's path with exact data: thin-airfoil time histories (theory.hpp) ->
// ingest() -> fit() -> frequency_response(), against Theodorsen's Q over the data band.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "aerorom/ingest.hpp"
#include "aerorom/model_table.hpp"
#include "aerorom/rfa.hpp"
#include "aerorom/theory.hpp"
#include "spectral/thin_airfoil_case.hpp"

using namespace aerorom;
using aerorom::testing::StartTransient;
using aerorom::testing::ThinAirfoilCase;
namespace fs = std::filesystem;

namespace {
constexpr double kTwoPi = 2 * std::numbers::pi;
// Acceptance: every cl/cm entry of the 6-pole model within 2e-4 of 2 pi over k 0.02..0.2.
constexpr double kBandTol = 2e-4;

struct PathResult {
  double ingest_error = 0;  // max |Q - Q_exact| / 2 pi at the data k > 0 (cl, cm x W0, W1)
  double zero_w1_error = 0; // |Re Q_cl,W1(0) - 2 pi| / 2 pi
  double band_error = 0;    // max |Q~ - Q_exact| / 2 pi over k in [0.02, 0.2] (data k and between)
  std::string worst;
  FitSummary fit;
};

const char* tag(StartTransient s) { return s == StartTransient::none ? "none" : s == StartTransient::fast ? "fast" : "slow"; }

PathResult run_path(const ThinAirfoilCase& c, const std::string& label, int poles) {
  const fs::path dir = fs::temp_directory_path() / ("aerorom_pipeline_exact_" + label);
  const std::string manifest = c.write(dir);
  IngestOptions io;
  io.threads = 2;
  IngestSummary isum;
  const Spectra s = ingest(manifest, io, &isum);
  PathResult r;
  for (std::size_t q = 1; q < s.k.size(); ++q)
    for (std::size_t l = 0; l < 2; ++l)
      for (std::size_t h = 0; h < 2; ++h)
        r.ingest_error = std::max(r.ingest_error, std::abs(s.Q(0, 0, q, l, h) - thin_airfoil_q(s.k[q], s.loads[l], s.motions[h])) / kTwoPi);
  r.zero_w1_error = std::abs(s.Q(0, 0, 0, 0, 1).real() - kTwoPi) / kTwoPi;
  FitOptions fo;
  fo.n_poles = poles;
  const ModelData m = fit(s, fo, &r.fit);
  std::vector<double> kb;
  for (double k = 0.02; k <= 0.2 + 1e-12; k += 0.005) kb.push_back(k);
  const FrequencyResponse fr = frequency_response(m, c.mach, c.alpha0, kb);
  for (std::size_t q = 0; q < kb.size(); ++q)
    for (std::size_t l = 0; l < 2; ++l)
      for (std::size_t h = 0; h < 2; ++h) {
        const double e = std::abs(fr.Q(q, l, h) - thin_airfoil_q(kb[q], fr.loads[l], fr.motions[h])) / kTwoPi;
        if (e > r.band_error)
          r.band_error = e, r.worst = fmt::format("{}/{} at k = {:g}", name(fr.loads[l]), name(fr.motions[h]), kb[q]);
      }
  std::printf("%s: ingest %.3g, Q_cl,W1(0) %.3g, 6-pole band error %.3g (%s); %s, %d iterations; poles %s\n", label.c_str(),
              r.ingest_error, r.zero_w1_error, r.band_error, r.worst.c_str(), r.fit.termination.c_str(), r.fit.iterations,
              fmt::format("{}", fmt::join(r.fit.final_poles.at(0), ", ")).c_str());
  fs::remove_all(dir);
  return r;
}
}  // namespace

class PipelineExact : public ::testing::TestWithParam<StartTransient> {};

// 2e-6 noise, cl/cm/cd with cd constant plus noise, start transients fast / slow / absent,
// default fit options with 6 poles.
TEST_P(PipelineExact, SixPolesWithinTwoE4OverTheBand) {
  ThinAirfoilCase c;
  c.noise = 2e-6;
  c.start = GetParam();
  const PathResult r = run_path(c, std::string("noisy_") + tag(GetParam()), 6);
  EXPECT_LE(r.band_error, kBandTol) << r.worst;
  const auto [lo, hi] = r.fit.poles_at_bounds();
  EXPECT_EQ(lo + hi, 0u) << "poles at a bound";
  EXPECT_EQ(r.fit.termination, "CONVERGENCE");
  RecordProperty("band_error", fmt::format("{:.3g}", r.band_error));
  c.with_cd = false;  // the same without the drag entries
  const PathResult r2 = run_path(c, std::string("nocd_") + tag(GetParam()), 6);
  EXPECT_LE(r2.band_error, kBandTol) << r2.worst;
}

INSTANTIATE_TEST_SUITE_P(Starts, PipelineExact,
                         ::testing::Values(StartTransient::none, StartTransient::fast, StartTransient::slow),
                         [](const auto& i) { return std::string(tag(i.param)); });

// Noise-free runs: the ingested Q at every data k > 0 is exact to 1e-8 of 2 pi whatever the start
// (the start-up transient must not leak into the kept cycles).
TEST_P(PipelineExact, NoiseFreeIngestExactWhateverTheStart) {
  ThinAirfoilCase c;
  c.start = GetParam();
  const PathResult r = run_path(c, std::string("exact_") + tag(GetParam()), 6);
  EXPECT_LE(r.ingest_error, 1e-8);
}
