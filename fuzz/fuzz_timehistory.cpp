// libFuzzer targets: the time-history readers. One source, built once per reader
// (AEROROM_FUZZ_READER = 0 our CSV + polar CSV, 1 OpenFOAM ESI / Foundation, 2 SU2). Each input is
// read with the reader alone, then as a run of a fixed case (read_run: conventions, plausibility,
// motion checks) and turned into generalized motions and section kinematics.
#include <cstddef>
#include <cstdint>
#include <string>

#include "aerorom/case.hpp"
#include "aerorom/error.hpp"
#include "aerorom/timehistory.hpp"
#include "fuzz_common.hpp"

namespace {

using namespace aerorom;

void check_history(const TimeHistory& th) {
  const std::size_t n = th.time_s.size();
  if (n == 0) fuzz::finding("a time history without samples was accepted");
  if (th.loads.size() != th.load.size()) fuzz::finding("load names and columns differ in number");
  for (const auto* v : {&th.alpha_deg, &th.plunge_c, &th.delta})
    if (v->size() != n) fuzz::finding("a motion column of the wrong length");
  if (!th.mach.empty() && th.mach.size() != n) fuzz::finding("a Mach column of the wrong length");
  for (const auto& v : th.load)
    if (v.size() != n) fuzz::finding("a load column of the wrong length");
  for (std::size_t i = 1; i < n; ++i)
    if (!(th.time_s[i] > th.time_s[i - 1])) fuzz::finding("time not strictly increasing was accepted");
  fuzz::check_finite(th.time_s, "time_s");
  fuzz::check_finite(th.alpha_deg, "alpha_deg");
  fuzz::check_finite(th.plunge_c, "plunge_c");
  fuzz::check_finite(th.delta, "delta");
  fuzz::check_finite(th.mach, "mach");
  for (const auto& v : th.load) fuzz::check_finite(v, "load");
}

Case fixed_case(const std::string& path, std::size_t size) {
  Case c;
  c.manifest_path = "fuzz_case.json";
  c.name = "fuzz";
  c.chord_m = 0.5;
  c.speed_of_sound_mps = 340;
  c.control_surface = size % 3 == 0   ? ControlSurfaceType::none
                      : size % 3 == 1 ? ControlSurfaceType::microflap
                                      : ControlSurfaceType::plain_flap;
  if (c.control_surface != ControlSurfaceType::none) c.control_x_c = 0.9;
  c.loads = {Load::cl, Load::cm, Load::cd};
  CaseRun r;
  r.file = r.path = path;
  r.mach = 0.5;
  r.alpha_deg = 2;
  r.k = 0.1;
  r.motion = size % 2 ? MotionKind::pitch : MotionKind::plunge;
  r.amplitude_deg = 1.0;
  r.amplitude_c = 0.01;
#if AEROROM_FUZZ_READER == 0
  r.format = RunFormat::csv;
#elif AEROROM_FUZZ_READER == 1
  r.format = size % 2 ? RunFormat::openfoam : RunFormat::openfoam_foundation;
#else
  r.format = RunFormat::su2;
  if (size % 5 == 0) r.time_step_s = 1e-3;
#endif
  c.runs.push_back(r);
  return c;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static fuzz::InputFile file;
  const std::string& path = file.set(data, size);
  const Case c = fixed_case(path, size);
  try {
#if AEROROM_FUZZ_READER == 0
    check_history(read_csv_history(path, c.control_surface));
#elif AEROROM_FUZZ_READER == 1
    check_history(read_openfoam(path));
#else
    check_history(read_su2_history(path, c.runs[0].time_step_s));
#endif
  } catch (const Error& e) {
    fuzz::check_message(e);
  }
#if AEROROM_FUZZ_READER == 0
  try {
    const Polar p = read_polar_csv(path);
    if (p.loads.size() != p.load.size()) fuzz::finding("polar load names and columns differ in number");
    fuzz::check_finite(p.alpha_deg, "polar alpha_deg");
    for (const auto& v : p.load) {
      if (v.size() != p.alpha_deg.size()) fuzz::finding("a polar load column of the wrong length");
      fuzz::check_finite(v, "polar load");
    }
  } catch (const Error& e) {
    fuzz::check_message(e);
  }
#endif
  try {
    const TimeHistory th = read_run(c.runs[0], c);
    check_history(th);
    const GeneralizedMotions g = generalized_motions(th, c, c.runs[0].pitch_axis_c);
    for (const auto& h : g.h) fuzz::check_finite(h, "generalized motion");
    const SectionKinematics k = section_kinematics(th, c, c.runs[0].pitch_axis_c);
    for (const auto* v : {&k.U, &k.alpha, &k.alphadot, &k.hdot, &k.delta, &k.deltadot})
      fuzz::check_finite(*v, "section kinematics");
  } catch (const Error& e) {
    fuzz::check_message(e);
  }
  return 0;
}
