// libFuzzer target: the model-table and spectra readers (HDF5). Each input is opened as a file;
// an accepted model is scheduled at a few points (coefficients, poles, static polars, Q~(ik)) and
// stepped by a SectionRom, and every value must be finite.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "aerorom/error.hpp"
#include "aerorom/model.hpp"
#include "aerorom/model_table.hpp"
#include "aerorom/rom.hpp"
#include "aerorom/spectra.hpp"
#include "fuzz_common.hpp"

namespace {

using namespace aerorom;

void exercise(const ModelData& d) {
  auto t = std::make_shared<const ModelTable>(d);
  std::vector<double> c(t->coefficient_count()), p(t->n_poles()), s(t->static_count());
  std::vector<cplx> q(t->n_loads() * t->n_motions());
  const double M0 = d.mach.front(), M1 = d.mach.back(), A0 = d.alpha_deg.front(), A1 = d.alpha_deg.back();
  for (const auto& [M, a] : std::array<std::array<double, 2>, 4>{
           {{M0, A0}, {0.5 * (M0 + M1), 0.5 * (A0 + A1)}, {M1, A1}, {M1 + 0.1, A0 - 30}}}) {
    t->coefficients(M, a, c);
    t->poles(M, a, p);
    if (t->static_count()) t->static_loads(M, a, 0.0, s);
    t->frequency_response(M, a, 0.2, q.data());
    fuzz::check_finite(c, "scheduled coefficient");
    fuzz::check_finite(p, "scheduled pole");
    fuzz::check_finite(s, "static load");
    for (const cplx& v : q)
      if (!std::isfinite(v.real()) || !std::isfinite(v.imag())) fuzz::finding("non-finite Q~(ik)");
  }
  SectionRom rom(t);
  const double U = 0.5 * (M0 + M1) * d.speed_of_sound_mps;
  SectionInputs in{U, 0.01, 0.0, 0.0, 0.0, 0.0};
  rom.reset(in);
  SectionLoads out;
  for (int i = 0; i < 8; ++i) {
    in.alpha = 0.01 + 0.02 * std::sin(0.5 * i);
    in.alphadot = 0.01 * std::cos(0.5 * i) / 1e-3;
    rom.step(1e-3, in, out);
    for (double v : out.f)
      if (!std::isfinite(v)) fuzz::finding("non-finite section load from an accepted table");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static fuzz::InputFile file;
  const std::string& path = file.set(data, size);
  try {
    exercise(read_model(path));
  } catch (const Error& e) {
    fuzz::check_message(e);
  }
  try {
    const Spectra sp = read_spectra(path);
    for (const cplx& v : sp.Q.data)
      if (!std::isfinite(v.real()) || !std::isfinite(v.imag())) fuzz::finding("non-finite spectrum accepted");
  } catch (const Error& e) {
    fuzz::check_message(e);
  }
  return 0;
}
