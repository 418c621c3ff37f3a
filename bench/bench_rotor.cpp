// Rotor solver timing on the example (examples/rotor/bo105.json): wall time of one trimmed
// periodic solution (propulsive trim from the default start, target <= 2 s on 2 cores), and the
// cost per station-step of the coupled system (wall time / (revolutions x steps x stations); one
// step is four RK4 stages, each with one ROM derivative + load evaluation per station).
// Usage: bench_rotor [CONFIG=examples/rotor/bo105.json] [MU=0.15] [NAME=FILE ...]
// (tables are built from the config's manifests first unless given as NAME=FILE; not timed)
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "aerorom/model_table.hpp"
#include "aerorom/rotor.hpp"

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
  if (std::getenv("BENCH_ROTOR_LOG")) {
    o.log = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
    o.per_revolution = [](int rev, double change) { std::fprintf(stderr, "  rev %d change %.3e\n", rev, change); };
  }
  const auto cfg = aerorom::read_rotor_config(path);
  const auto tables = aerorom::load_rotor_tables(cfg, overrides);
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  const auto s = aerorom::solve_rotor(cfg, tables, o);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;  // the machine is shared: CPU time too
  const double station_steps = static_cast<double>(s.revolutions) * o.steps_per_rev * static_cast<double>(s.stations.size());
  std::printf("mu %.2f: trimmed %s in %d iterations, %d revolutions x %d steps x %zu stations\n", o.mu,
              s.converged ? "yes" : "NO", s.trim_iterations, s.revolutions, o.steps_per_rev, s.stations.size());
  std::printf("trimmed periodic solution: %.2f s wall, %.2f s CPU\n", wall, cpu);
  std::printf("per revolution: %.1f ms CPU; per station-step (4 RK4 stages): %.0f ns CPU\n", 1e3 * cpu / s.revolutions,
              1e9 * cpu / station_steps);
  return s.converged ? 0 : 1;
}
