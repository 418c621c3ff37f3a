// The cost of opening a model table, and the share of it spent checking the file's global heaps
// before libhdf5 decodes them (core/h5_heap.cpp: every collection when the file is opened, and
// each variable-length string reference of a dataset before it is read). The table is a
// reference-size one: bench_model's 16 Mach x 18 alpha grid, 6 poles, with embedded spectra over
// 10 reduced frequencies and one run record per CFD run (16 x 18 x 10 x 3 motions, a file name and
// a note each: the strings of the heaps). Target: the heap checks take at most 10 % of the open.
// Usage: bench_table_open [repeats=20] [scratch directory=/tmp]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <algorithm>
#include <filesystem>
#include <string>

#include <fmt/format.h>
#include <unistd.h>

#include "aerorom/model.hpp"
#include "aerorom/model_table.hpp"
#include "bench_model.hpp"
#include "core/h5.hpp"

namespace {

aerorom::ModelData reference_table() {
  using namespace aerorom;
  ModelData m = bench::bench_model();
  Spectra s;
  s.case_name = m.case_name;
  s.control_surface = m.control_surface;
  s.chord_m = m.chord_m;
  s.speed_of_sound_mps = m.speed_of_sound_mps;
  s.ingest_options = "{}";
  s.mach = m.mach;
  s.alpha_deg = m.alpha_deg;
  for (int i = 0; i <= 10; ++i) s.k.push_back(0.02 * i);
  s.loads = m.loads;
  s.motions = m.motions;
  const std::vector<std::size_t> shape{s.mach.size(), s.alpha_deg.size(), s.k.size(), 3, 3};
  s.Q = NdArray<cplx>(shape);
  for (std::size_t n = 0; n < s.Q.size(); ++n) s.Q.data[n] = cplx(std::sin(0.1 * n), std::cos(0.07 * n));
  s.uncertainty = NdArray<double>(shape, 1e-3);
  s.condition = NdArray<double>({s.mach.size(), s.alpha_deg.size(), s.k.size()}, 3.0);
  s.statics = m.statics;
  for (double M : s.mach)
    for (double a : s.alpha_deg)
      for (std::size_t ik = 1; ik < s.k.size(); ++ik)
        for (const char* motion : {"pitch", "plunge", "microflap"}) {
          RunDiagnostics r;
          r.file = fmt::format("runs/M{:.3f}_a{:+.2f}_k{:.2f}_{}/coefficient.dat", M, a, s.k[ik], motion);
          r.motion = motion;
          r.mach = M, r.alpha_deg = a, r.k = s.k[ik];
          r.cycles_total = 8, r.cycles_used = 4;
          r.note = "start-up cycle discarded; last 4 cycles periodic to 0.3 %";
          s.runs.push_back(std::move(r));
        }
  m.spectra = std::move(s);
  return m;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::atoi(argv[1]) : 20;
  const std::filesystem::path dir = argc > 2 ? argv[2] : "/tmp";
  if (repeats < 1) return std::fprintf(stderr, "usage: bench_table_open [repeats >= 1] [dir]\n"), 2;
  const std::string path = (dir / fmt::format("bench_table_open_{}.h5", ::getpid())).string();
  const aerorom::ModelData m = reference_table();
  aerorom::write_model(path, m);
  const auto bytes = std::filesystem::file_size(path);
  double open = 1e300, heaps = 1e300;  // the fastest of the repeats (the least disturbed)
  std::size_t runs = 0;
  for (int r = 0; r < repeats; ++r) {
    auto t0 = std::chrono::steady_clock::now();
    const aerorom::ModelData back = aerorom::read_model(path);
    open = std::min(open, seconds_since(t0));
    runs = back.spectra ? back.spectra->runs.size() : 0;
    const auto f = aerorom::h5::open_read(path);  // opened (and checked once) outside the timing
    t0 = std::chrono::steady_clock::now();
    aerorom::h5::check_global_heaps(f.id(), path);
    heaps = std::min(heaps, seconds_since(t0));
  }
  std::filesystem::remove(path);
  std::printf(
      "model table %.1f MB, %zu run records: read_model %.1f ms, global-heap check %.2f ms (%.1f %% of the "
      "open; target <= 10 %%), best of %d\n",
      static_cast<double>(bytes) / 1e6, runs, 1e3 * open, 1e3 * heaps, 100 * heaps / open, repeats);
  return heaps <= 0.1 * open ? 0 : 1;
}
