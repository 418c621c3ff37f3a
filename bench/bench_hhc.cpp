// Closed-loop HHC timing on the example (examples/rotor/bo105.json): wall and CPU time of the
// baseline trimmed solution plus the closed loop with the default control options (classical law,
// 2..5/rev inputs, T by finite differences about the u = 0 point, every plant evaluation a
// warm-started re-trim), target <= 30 s on 2 cores.
// Usage: bench_hhc [CONFIG=examples/rotor/bo105.json] [MU=0.15] [NAME=FILE ...]
// (tables are built from the config's manifests first unless given as NAME=FILE; not timed)
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>

#include "aerorom/hhc.hpp"
#include "aerorom/model_table.hpp"

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : "examples/rotor/bo105.json";
  aerorom::RotorOptions o;
  o.mu = argc > 2 ? std::atof(argv[2]) : 0.15;
  std::map<std::string, std::string> overrides;
  for (int i = 3; i < argc; ++i) {
    const std::string a = argv[i];
    const auto eq = a.find('=');
    if (eq != std::string::npos) overrides[a.substr(0, eq)] = a.substr(eq + 1);
  }
  const auto cfg = aerorom::read_rotor_config(path);
  const auto tables = aerorom::load_rotor_tables(cfg, overrides);
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  aerorom::RotorSolver solver(cfg, tables, o);
  const auto base = solver.solve();
  const double base_wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto h = aerorom::rotor_hhc(cfg, tables, o, aerorom::RotorHhcOptions{}, base, solver.warm_start());
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;  // the machine is shared: CPU time too
  std::printf("%s at mu %.2f: %zu surface(s), %d inputs\n", cfg.name.c_str(), o.mu, cfg.surfaces.size(),
              h.inputs.size());
  std::printf("%s\n", h.loop.message.c_str());
  std::printf(
      "baseline %.2f s wall; baseline + closed loop: %.2f s wall, %.2f s CPU, %d plant evaluations (%.2f s CPU each)\n",
      base_wall, wall, cpu, h.loop.evaluations, cpu / (h.loop.evaluations + 1));
  return base.vibration.converged && h.untrimmed == 0 ? 0 : 1;
}
