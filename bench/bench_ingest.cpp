// Ingest throughput (MB/s, runs/s) next to `cat` of the same files and the numpy script a user
// would write instead (bench/ingest_numpy.py). See bench/README.md.
//   bench_ingest [CASE.json] [--threads N] [--no-numpy]
// Default case: sample_cfd/seed_grid/case.json (scripts/gen_sample_cfd.py --seed-grid); when it is
// absent, a synthetic grid of CSV files is generated in /tmp/aerorom_bench_ingest.
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <string>
#include <thread>

#include <sys/resource.h>

#include "aerorom/error.hpp"
#include "aerorom/ingest.hpp"

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string a;
  in >> a;
  return a.empty() ? "?" : a;
}
// CPU seconds (user + system) of this process (RUSAGE_SELF) or of its waited-for children.
double cpu(int who, bool sys_only = false) {
  rusage u{};
  getrusage(who, &u);
  auto sec = [](timeval v) { return static_cast<double>(v.tv_sec) + 1e-6 * static_cast<double>(v.tv_usec); };
  return sys_only ? sec(u.ru_stime) : sec(u.ru_utime) + sec(u.ru_stime);
}

// Synthetic grid: nM Mach x nA alpha x 10 k x (pitch, plunge), 4 cycles x 400 steps, start
// transient and noise; steady runs at every (M, alpha). Loads: a simple lagged linear response.
std::string generate(const fs::path& dir, int nM, int nA) {
  const auto manifest = dir / "case.json";
  if (fs::exists(manifest)) return manifest.string();
  fs::create_directories(dir / "runs");
  const double chord = 0.5, a = 340.0, b = chord / 2, A = std::numbers::pi / 180;
  std::mt19937 g(1);
  std::normal_distribution<double> noise(0.0, 1e-5);
  std::string runs;
  auto add = [&](const std::string& s) { runs += (runs.empty() ? "" : ",\n") + s; };
  std::string buf;
  for (int iM = 0; iM < nM; ++iM)
    for (int iA = 0; iA < nA; ++iA) {
      const double M = 0.3 + 0.4 * iM / std::max(nM - 1, 1), a0 = -2 + 12.0 * iA / std::max(nA - 1, 1), U = M * a;
      for (int ik = 0; ik <= 10; ++ik) {
        for (int mo = 0; mo < (ik ? 2 : 1); ++mo) {
          const bool steady = ik == 0, pitch = mo == 0;
          const double k = 0.02 * ik, w = steady ? 1.0 : k * U / b, T = 2 * std::numbers::pi / w;
          const std::string f = steady ? fmt::format("runs/M{:.3f}_a{:.2f}_steady.csv", M, a0)
                                       : fmt::format("runs/M{:.3f}_a{:.2f}_k{:.2f}_{}.csv", M, a0, k,
                                                     pitch ? "pitch" : "plunge");
          buf = "time_s,alpha_deg,plunge_c,cl,cm,cd\n";
          const int n = steady ? 400 : 1600;
          const std::complex<double> C = 1.0 - 0.5 * std::complex<double>(0, k) / (std::complex<double>(0, k) + 0.15);
          for (int i = 0; i < n; ++i) {
            const double t = steady ? i * 1e-3 : i * T / 400;
            const double alpha = a0 + (!steady && pitch ? std::sin(w * t) : 0.0);
            const double plunge = !steady && !pitch ? U * A / w * std::cos(w * t) / chord : 0.0;
            const double cl0 = 2 * std::numbers::pi * a0 * A;
            const double dyn = steady ? 0.0
                                      : std::real(2 * std::numbers::pi * C * A *
                                                  std::exp(std::complex<double>(0, w * t - std::numbers::pi / 2)));
            const double tr = steady ? 0.0 : 0.01 * std::exp(-t / (0.4 * T));
            fmt::format_to(std::back_inserter(buf), "{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}\n", t, alpha, plunge,
                           cl0 + dyn + tr + noise(g), -0.01 * dyn + noise(g), 0.008 + 0.01 * cl0 * cl0 + noise(g));
          }
          std::ofstream(dir / f) << buf;
          add(steady ? fmt::format(R"({{"file": "{}", "mach": {}, "alpha_deg": {}, "motion": "steady"}})", f, M, a0)
                     : fmt::format(R"({{"file": "{}", "mach": {}, "alpha_deg": {}, "k": {}, "motion": "{}"}})", f, M,
                                   a0, k, pitch ? "pitch" : "plunge"));
        }
      }
    }
  std::ofstream(manifest) << fmt::format(
      R"({{"format": "aerorom-case/1", "name": "bench-synthetic", "airfoil": "synthetic", "chord_m": {}, "speed_of_sound_mps": {}, "loads": ["cl", "cm", "cd"], "runs": [
{}]}})",
      chord, a, runs);
  return manifest.string();
}
}  // namespace

int main(int argc, char** argv) {
  std::string manifest;
  int threads = 0;
  bool numpy = true;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--threads" && i + 1 < argc) threads = std::atoi(argv[++i]);
    else if (a == "--no-numpy") numpy = false;
    else manifest = a;
  }
  if (manifest.empty()) {
    manifest = "sample_cfd/seed_grid/case.json";
    if (!fs::exists(manifest)) {
      std::fprintf(stderr,
                   "%s not found (make it with scripts/gen_sample_cfd.py --seed-grid); generating a synthetic grid\n",
                   manifest.c_str());
      manifest = generate("/tmp/aerorom_bench_ingest", 8, 6);
    }
  }
  const fs::path dir = fs::path(manifest).parent_path();
  // Every data file of the case, for `cat`.
  const auto list = fs::temp_directory_path() / "aerorom_bench_ingest_files.txt";
  std::system(fmt::format("find '{}' -type f \\( -name '*.csv' -o -name '*.dat' \\) -print0 > '{}'", dir.string(),
                          list.string())
                  .c_str());
  const std::string cat = fmt::format("xargs -0 -a '{}' cat > /dev/null", list.string());
  std::system(cat.c_str());  // warm the page cache: every tool below reads from memory
  auto t0 = Clock::now();
  double c0 = cpu(RUSAGE_CHILDREN), s0 = cpu(RUSAGE_CHILDREN, true);
  std::system(cat.c_str());
  const double t_cat = since(t0), c_cat = cpu(RUSAGE_CHILDREN) - c0, s_cat = cpu(RUSAGE_CHILDREN, true) - s0;

  aerorom::IngestOptions opt;
  opt.threads = threads;
  aerorom::IngestSummary sum;
  try {
    t0 = Clock::now();
    c0 = cpu(RUSAGE_SELF);
    s0 = cpu(RUSAGE_SELF, true);
    auto s = aerorom::ingest(manifest, opt, &sum);
    (void)s;
  } catch (const aerorom::Error& e) {
    std::fprintf(stderr, "ingest failed: %s\n", e.what());
    return 1;
  }
  const double t_ing = since(t0), c_ing = cpu(RUSAGE_SELF) - c0, s_ing = cpu(RUSAGE_SELF, true) - s0;
  const unsigned nt = threads > 0 ? static_cast<unsigned>(threads) : std::max(1u, std::thread::hardware_concurrency());
  const double mb = static_cast<double>(sum.bytes_read) / 1e6;
  // On a shared machine wall time includes waiting for the CPU; CPU time does not. "Idle" is the
  // projection bytes / (CPU / threads): what the same work gives when every thread has a core
  // (assumes the threads stay busy in parallel, as they do on a many-run grid).
  std::printf("case        %s\n", manifest.c_str());
  std::printf("data        %.1f MB in %zu runs, %zu grid points; %u threads; load average at start %s\n", mb, sum.runs,
              sum.grid_points, nt, load_average().c_str());
  std::printf("%-10s %8s %9s %9s %8s %10s %10s\n", "", "wall s", "MB/s", "CPU s", "of sys", "MB/CPU-s", "idle MB/s");
  std::printf("%-10s %8.3f %9.0f %9.3f %8.3f %10.0f %10s\n", "cat", t_cat, mb / t_cat, c_cat, s_cat, mb / c_cat, "");
  std::printf(
      "%-10s %8.3f %9.0f %9.3f %8.3f %10.0f %10.0f   %.0f runs/s wall, %.0f runs/s idle (target >= 300 MB/s on 2 "
      "cores)\n",
      "ingest", t_ing, mb / t_ing, c_ing, s_ing, mb / c_ing, mb * nt / c_ing, static_cast<double>(sum.runs) / t_ing,
      static_cast<double>(sum.runs) * nt / c_ing);
  if (numpy) {
    const auto out = fs::temp_directory_path() / "aerorom_bench_numpy.json";
    const char* src = std::getenv("AEROROM_SOURCE_DIR");
    const std::string script = fmt::format("{}/bench/ingest_numpy.py", src ? src : ".");
    t0 = Clock::now();
    c0 = cpu(RUSAGE_CHILDREN);
    s0 = cpu(RUSAGE_CHILDREN, true);
    const int rc = std::system(
        fmt::format("/usr/bin/python3 '{}' '{}' > '{}'", script, manifest, out.string()).c_str());
    const double t_np = since(t0), c_np = cpu(RUSAGE_CHILDREN) - c0, s_np = cpu(RUSAGE_CHILDREN, true) - s0;
    if (rc != 0) {
      std::printf("numpy       failed (exit %d; run from the source dir or set AEROROM_SOURCE_DIR)\n", rc);
    } else {
      // numpy runs on one core: its idle wall time is its CPU time.
      std::printf(
          "%-10s %8.3f %9.0f %9.3f %8.3f %10.0f %10.0f   ingest faster by %.1fx wall, %.1fx per CPU-s, %.1fx idle "
          "(target >= 3x)\n",
          "numpy", t_np, mb / t_np, c_np, s_np, mb / c_np, mb / c_np, t_np / t_ing, c_np / c_ing, c_np / (c_ing / nt));
    }
  }
  return 0;
}
