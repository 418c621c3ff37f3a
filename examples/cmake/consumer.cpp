// C++ consumer of an installed aerorom: load a model table, query the scheduled Q~(ik) and step
// one blade section through a pitch oscillation. Usage: consumer MODEL.h5
// With CONSUMER_TOOLCHAIN, also calls a toolchain function (the Bode initial poles of the fit).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <vector>

#include "aerorom/model_table.hpp"
#include "aerorom/rom.hpp"
#include "aerorom/version.h"
#ifdef CONSUMER_TOOLCHAIN
#include "aerorom/rfa.hpp"
#endif

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s MODEL.h5\n", argv[0]);
    return 2;
  }
  try {
    auto table = std::make_shared<const aerorom::ModelTable>(argv[1]);
    const std::vector<double> k{0.1};
    const auto fr = aerorom::frequency_response(*table, 0.4, 2.0, k);
    std::printf("aerorom %s: %zu poles, Q_cl,W0(0.1i) = %.6f%+.6fi\n", AEROROM_VERSION_STRING, table->n_poles(),
                fr.Q(0, 0, 0).real(), fr.Q(0, 0, 0).imag());
    aerorom::SectionRom rom(table);
    const double a = table->data().speed_of_sound_mps, U = 0.4 * a, b = 0.5 * table->data().chord_m;
    const double omega = 0.1 * U / b, dt = 2 * std::numbers::pi / omega / 200, d2r = std::numbers::pi / 180;
    aerorom::SectionLoads L;
    double cl_min = 1e9, cl_max = -1e9;
    for (int j = 1; j <= 600; ++j) {
      const double t = j * dt;
      const aerorom::SectionInputs in{
          U, (4 + 2 * std::sin(omega * t)) * d2r, 2 * d2r * omega * std::cos(omega * t), 0, 0, 0};
      rom.step(dt, in, L);
      if (j > 400) cl_min = std::min(cl_min, L[aerorom::Load::cl]), cl_max = std::max(cl_max, L[aerorom::Load::cl]);
    }
    std::printf("cl over the last cycle: %.4f .. %.4f\n", cl_min, cl_max);
#ifdef CONSUMER_TOOLCHAIN
    std::printf("toolchain: %zu Bode poles\n", aerorom::bode_poles(3, 0.02, 0.2).size());
#endif
    try {
      aerorom::ModelTable bad("does-not-exist.h5");
    } catch (const aerorom::Error& e) {
      std::printf("missing file -> aerorom::Error\n");
    }
    return 0;
  } catch (const aerorom::Error& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 1;
  }
}
