// libFuzzer target: the C API step (aerorom.h) against a fixed small table (the synthetic
// microflap model of the rom tests). The input is section options and then a sequence of
// calls (step, reset, loads) with raw or scaled doubles. Two sections are driven: A receives every
// call, B only the calls A accepted. A rejected call must leave A exactly as it was, so A and B
// always hold bit-identical loads; accepted loads are finite and statuses are the documented ones.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>

#include "aerorom/aerorom.h"
#include "aerorom/model.hpp"
#include "fuzz_common.hpp"
#include "rom/rom_test_models.hpp"

namespace {

using aerorom::fuzz::finding;

aerorom_model* fixed_model() {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("aerorom-fuzz-capi-" + std::to_string(::getpid()) + ".h5")).string();
  aerorom::write_model(path, aerorom::romtest::synthetic_model());
  aerorom_model* m = nullptr;
  const int rc = aerorom_model_open(path.c_str(), &m);
  std::filesystem::remove(path);
  if (rc != AEROROM_OK) finding("the fixed model does not open", aerorom_last_error());
  return m;
}

struct Reader {
  const std::uint8_t* p;
  std::size_t n;
  bool take(void* out, std::size_t k) {
    if (n < k) return false;
    std::memcpy(out, p, k);
    p += k;
    n -= k;
    return true;
  }
  double raw() {
    double v = 0;
    take(&v, sizeof v);
    return v;
  }
  double scaled(double unit, bool is_signed) {
    std::uint16_t u = 0;
    take(&u, sizeof u);
    return is_signed ? static_cast<std::int16_t>(u) * unit : u * unit;
  }
};

// dt and inputs of one call: raw doubles (NaN, Inf, subnormal, huge) or 16-bit values scaled to
// the ranges a solver passes (dt up to 65 ms, U up to 655 m/s, alpha +-3.3 rad, ...).
void read_call(Reader& r, bool raw, double& dt, aerorom_inputs& in) {
  if (raw) {
    dt = r.raw();
    in = {r.raw(), r.raw(), r.raw(), r.raw(), r.raw(), r.raw()};
    return;
  }
  dt = r.scaled(1e-6, false);
  in.U = r.scaled(1e-2, false);
  in.alpha = r.scaled(1e-4, true);
  in.alphadot = r.scaled(1e-3, true);
  in.hdot = r.scaled(1e-3, true);
  in.delta = r.scaled(1e-6, true);
  in.deltadot = r.scaled(1e-4, true);
}

std::string describe(int op, double dt, const aerorom_inputs& in, const aerorom_loads& l) {
  char b[512];
  std::snprintf(b, sizeof b,
                "call %d dt %.17g U %.17g alpha %.17g alphadot %.17g hdot %.17g delta %.17g deltadot %.17g"
                " -> cl %g cm %g cd %g chm %g oog %d",
                op & 3, dt, in.U, in.alpha, in.alphadot, in.hdot, in.delta, in.deltadot, l.cl, l.cm, l.cd, l.chm,
                l.out_of_grid);
  return b;
}

void check_loads(const aerorom_loads& l, const std::string& call) {
  for (double v : {l.cl, l.cm, l.cd, l.chm})
    if (!std::isfinite(v)) finding("non-finite load from an accepted call", call);
  constexpr int kAll = AEROROM_OOG_MACH | AEROROM_OOG_ALPHA | AEROROM_OOG_POLAR_MACH | AEROROM_OOG_POLAR_ALPHA |
                       AEROROM_OOG_POLAR_DELTA | AEROROM_OOG_POLAR_POST_STALL;
  if (l.out_of_grid & ~kAll) finding("out_of_grid bits outside AEROROM_OOG_*", call);
}

void check_rejected(int rc) {
  if (rc != AEROROM_E_INPUT && rc != AEROROM_E_RANGE && rc != AEROROM_E_NUMERIC)
    finding("undocumented status of a rejected call", aerorom_last_error());
  const std::string m = aerorom_last_error();
  if (m.empty() || m.size() > 4096) finding("missing or overlong error message", m);
}

bool identical(const aerorom_loads& x, const aerorom_loads& y) {  // bit patterns, padding ignored
  return std::memcmp(&x.cl, &y.cl, sizeof x.cl) == 0 && std::memcmp(&x.cm, &y.cm, sizeof x.cm) == 0 &&
         std::memcmp(&x.cd, &y.cd, sizeof x.cd) == 0 && std::memcmp(&x.chm, &y.chm, sizeof x.chm) == 0 &&
         x.out_of_grid == y.out_of_grid;
}

void same_state(const aerorom_section* a, const aerorom_section* b) {
  aerorom_loads la{}, lb{};
  if (aerorom_section_loads(a, &la) != AEROROM_OK || aerorom_section_loads(b, &lb) != AEROROM_OK)
    finding("aerorom_section_loads failed", aerorom_last_error());
  if (!identical(la, lb)) finding("a rejected call changed the section");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static aerorom_model* model = fixed_model();
  Reader r{data, size};
  std::uint8_t flags = 0;
  r.take(&flags, 1);
  aerorom_section_options o;
  aerorom_section_options_init(&o, sizeof o);
  o.linear_static_form = flags & 1;
  o.out_of_grid_error = (flags >> 1) & 1;
  if (flags & 4) o.semichord_m = r.raw();
  if (flags & 8) o.speed_of_sound_mps = r.raw();
  aerorom_section *a = nullptr, *b = nullptr;
  if (const int rc = aerorom_section_create(model, &o, &a); rc != AEROROM_OK) {
    check_rejected(rc);
    return 0;
  }
  if (aerorom_section_create(model, &o, &b) != AEROROM_OK) finding("a second identical section was refused");
  const aerorom_inputs rest{170, 0.0, 0.0, 0.0, 0.0, 0.0};  // outside the grid for some speeds of sound
  const int ra = aerorom_section_reset(a, &rest);
  if (aerorom_section_reset(b, &rest) != ra) finding("twin sections disagree on a reset");
  if (ra != AEROROM_OK) check_rejected(ra);
  for (int calls = 0; calls < 256 && r.n > 0; ++calls) {
    std::uint8_t op = 0;
    r.take(&op, 1);
    double dt = 0;
    aerorom_inputs in{};
    read_call(r, op & 4, dt, in);
    aerorom_loads la{}, lb{};
    int rc = AEROROM_OK;
    if ((op & 3) == 2) rc = aerorom_section_reset(a, &in);
    else if ((op & 3) == 3) rc = aerorom_section_loads(a, &la);
    else rc = aerorom_section_step(a, dt, &in, &la);
    if (rc != AEROROM_OK) {
      check_rejected(rc);
      same_state(a, b);
      continue;
    }
    int rb = AEROROM_OK;
    if ((op & 3) == 2) rb = aerorom_section_reset(b, &in);
    else if ((op & 3) == 3) rb = aerorom_section_loads(b, &lb);
    else rb = aerorom_section_step(b, dt, &in, &lb);
    if (rb != AEROROM_OK) finding("a call accepted by one section was refused by its twin", aerorom_last_error());
    if ((op & 3) != 2) {
      check_loads(la, describe(op, dt, in, la));
      if (!identical(la, lb)) finding("twin sections give different loads");
    }
  }
  aerorom_section_destroy(a);
  aerorom_section_destroy(b);
  return 0;
}
