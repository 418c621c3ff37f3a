// Rotor solver timing on the example (examples/rotor/bo105.json): wall time of one trimmed
// periodic solution (propulsive trim from the default start, target <= 2 s on 2 cores), and the
// cost per station-step of the coupled system (CPU time / (revolutions x steps x stations); one
// step is four RK4 stages, each with one ROM derivative + load evaluation per station).
// Usage: bench_rotor [CONFIG=examples/rotor/bo105.json] [MU=0.15] [NAME=FILE ...] [--threads N]
//        [--repeat N] [--log]
// Tables are built from the config's manifests first unless given as NAME=FILE (not timed). The
// solution is repeated N times (default 3; min and median reported). --threads: Jacobian and
// monodromy columns at once (0 = hardware concurrency). --log: trim iterations and revolutions
// on stderr.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

#include "aerorom/model_table.hpp"
#include "aerorom/rotor.hpp"

int main(int argc, char** argv) {
  std::vector<std::string> pos;
  std::map<std::string, std::string> overrides;
  aerorom::RotorOptions o;
  int repeat = 3;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--threads" && i + 1 < argc) {
      o.threads = std::atoi(argv[++i]);
    } else if (a == "--repeat" && i + 1 < argc) {
      repeat = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--log") {
      o.log = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
      o.per_revolution = [](int rev, double change) {
        std::fprintf(stderr, "  revolution %d, change %.3e\n", rev, change);
      };
    } else if (const auto eq = a.find('='); eq != std::string::npos) {
      overrides[a.substr(0, eq)] = a.substr(eq + 1);
    } else {
      pos.push_back(a);
    }
  }
  const std::string path = pos.size() > 0 ? pos[0] : "examples/rotor/bo105.json";
  o.mu = pos.size() > 1 ? std::atof(pos[1].c_str()) : 0.15;
  const auto cfg = aerorom::read_rotor_config(path);
  const auto tables = aerorom::load_rotor_tables(cfg, overrides);
  std::vector<double> wall, cpu;
  aerorom::RotorSolution s;
  for (int r = 0; r < repeat; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();  // process CPU time, all threads
    s = aerorom::solve_rotor(cfg, tables, o);
    wall.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    cpu.push_back(static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC);
  }
  std::sort(wall.begin(), wall.end());
  std::sort(cpu.begin(), cpu.end());
  const std::size_t med = wall.size() / 2;
  const double station_steps = static_cast<double>(s.vibration.revolutions) * o.steps_per_rev *
                               static_cast<double>(s.stations.size());
  std::printf(
      "mu %.2f: trimmed %s in %d iterations (residual %.2e C_W), %d revolutions (all threads) x %d steps x %zu "
      "stations\n",
      o.mu, s.vibration.converged ? "yes" : "NO", s.vibration.trim_iterations, s.vibration.residual_max,
      s.vibration.revolutions, o.steps_per_rev, s.stations.size());
  std::printf("trimmed periodic solution (%d runs): wall min %.3f s, median %.3f s; CPU min %.3f s, median %.3f s\n",
              repeat, wall.front(), wall[med], cpu.front(), cpu[med]);
  std::printf("per revolution: %.2f ms CPU; per station-step (4 RK4 stages): %.0f ns CPU\n",
              1e3 * cpu.front() / s.vibration.revolutions, 1e9 * cpu.front() / station_steps);
  return s.vibration.converged ? 0 : 1;
}
