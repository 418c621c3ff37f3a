// libFuzzer target: the case-manifest reader (parse_case). The manifest sits in tests/data, so
// that runs naming the files there pass the file checks and the fuzzer reaches the run checks.
#include <cstddef>
#include <cstdint>
#include <string>

#include "aerorom/case.hpp"
#include "aerorom/error.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace aerorom;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const Case c = parse_case(text, AEROROM_FUZZ_DATA_DIR "/fuzz_case.json");
    if (c.runs.empty()) fuzz::finding("a manifest without runs was accepted");
    for (const auto& r : c.runs) {
      if (is_oscillatory(r.motion) && !r.k) fuzz::finding("an oscillatory run without k was accepted", r.file);
      if (!(r.mach > 0 && r.mach < 1)) fuzz::finding("a run Mach outside (0, 1) was accepted", r.file);
    }
    if (!(c.chord_m > 0) || !(c.speed_of_sound_mps > 0)) fuzz::finding("a non-positive chord or speed of sound");
  } catch (const Error& e) {
    fuzz::check_message(e);
  }
  return 0;
}
