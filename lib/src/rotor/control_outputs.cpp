// Summaries and CSV files of the control loop: the `sweep` table and the `hhc` object, sweep.csv,
// hhc.csv, hhc_inputs.csv, hhc_hub.csv, hhc_deflection.csv (each written atomically). Surfaces
// are numbered from 1 in the CSV files (their names, user text, appear only in the JSON).
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <numbers>
#include <nlohmann/json.hpp>

#include "aerorom/hhc.hpp"
#include "aerorom/safety.hpp"
#include "core/options_json.hpp"

namespace aerorom {
namespace {
const char* const kLoad[6] = {"FHX", "FHY", "FHZ", "MHX", "MHY", "MHZ"};

nlohmann::json hub_json(const RotorVibration& v, int nb, double fu, double mu) {
  nlohmann::json h = nlohmann::json::object();
  for (std::size_t i = 0; i < 6; ++i)
    h[fmt::format("{}{}", kLoad[i], nb)] = {{"cos", v.hub[i].c},
                                            {"sin", v.hub[i].s},
                                            {"amplitude", v.hub[i].amplitude()},
                                            {"amplitude_SI", v.hub[i].amplitude() * (i < 3 ? fu : mu)}};
  return h;
}

std::string hub_header(int nb) {
  std::string o;
  for (const char* l : kLoad) o += fmt::format(",{0}{1}c,{0}{1}s", l, nb);
  return o;
}
std::string hub_row(const RotorVibration& v) {
  std::string o;
  for (const auto& h : v.hub) o += fmt::format(",{:.8e},{:.8e}", h.c, h.s);
  return o;
}

std::string input_name(const RotorHhcSummary& s, int surface, int h, int c) {
  return fmt::format("s{}_d{}{}", surface + 1, s.inputs.harmonics[static_cast<std::size_t>(h)], c == 0 ? 'c' : 's');
}

// The options of a sweep or a loop: their tables' values (an unset optional is null: automatic),
// the harmonics and the control limits.
nlohmann::json sweep_options_json(const PhaseSweepOptions& o) {
  nlohmann::json j = options_json(phase_sweep_options_table(), o);
  j["harmonics"] = o.harmonics;
  j["limits"] = options_json(control_limits_table(), o.limits);
  return j;
}
nlohmann::json hhc_options_json(const RotorHhcOptions& o) {
  nlohmann::json j = options_json(rotor_hhc_options_table(), o);
  j["harmonics"] = o.harmonics;
  j["law"] = o.law == rotor::HhcLaw::classical ? "classical" : "relaxed";
  j["saturation"] = o.saturation == rotor::HhcSaturation::optimize ? "optimize" : "truncate";
  j["limits"] = options_json(control_limits_table(), o.limits);
  return j;
}
}  // namespace

std::string PhaseSweepSummary::json() const {
  nlohmann::json pts = nlohmann::json::array();
  for (const auto& p : points)
    pts.push_back({{"n", p.n},
                   {"phase_deg", p.phase_deg},
                   {"FHZ4", p.v.hub[2].amplitude()},
                   {"FHZ4_N", p.v.hub[2].amplitude() * force_unit_N},
                   {"reduction_pct", p.reduction_pct},
                   {"J", p.v.J},
                   {"trimmed", p.v.converged},
                   {"residual_max_over_CW", p.v.residual_max},
                   {"hub", hub_json(p.v, blades, force_unit_N, moment_unit_Nm)}});
  nlohmann::json best_j = nlohmann::json::array();
  for (const auto& b : best)
    best_j.push_back({{"n", b.n}, {"phase_deg", b.phase_deg}, {"FHZ4", b.FHZ4}, {"reduction_pct", b.reduction_pct}});
  return nlohmann::json{
      {"status", std::string(name(status))},
      {"message", message},
      {"amplitude", amplitude},
      {"phase_step_deg", phase_step_deg},
      {"baseline",
       {{"FHZ4", baseline.hub[2].amplitude()},
        {"J", baseline.J},
        {"hub", hub_json(baseline, blades, force_unit_N, moment_unit_Nm)}}},
      {"offset", {{"FHZ4", offset.hub[2].amplitude()}, {"J", offset.J}, {"trimmed", offset.converged}}},
      {"points", pts},
      {"best", best_j},
      {"solves", solves},
      {"untrimmed", untrimmed},
      {"seconds", seconds},
      {"options", sweep_options_json(options)}}
      .dump();
}

std::string RotorHhcSummary::json() const {
  const auto& u = loop.u.back();
  nlohmann::json inputs_j = nlohmann::json::array();
  for (int sidx = 0; sidx < static_cast<int>(surfaces.size()); ++sidx)
    for (int h = 0; h < static_cast<int>(inputs.harmonics.size()); ++h) {
      const auto cmd = rotor::hhc_harmonic(inputs, u, sidx, h);
      inputs_j.push_back({{"surface", surfaces[static_cast<std::size_t>(sidx)]},
                          {"n", cmd.n},
                          {"cos", cmd.c},
                          {"sin", cmd.s},
                          {"amplitude", cmd.amplitude},
                          {"phase_deg", cmd.phase_deg}});
    }
  nlohmann::json sat = nlohmann::json::array();
  for (const auto& c : loop.clips)
    sat.push_back({{"update", c.update},
                   {"surface", surfaces[static_cast<std::size_t>(c.surface)]},
                   {"harmonic", c.harmonic},
                   {"requested", c.requested},
                   {"commanded", c.commanded},
                   {"what", c.describe()}});
  nlohmann::json lim = nlohmann::json::array();
  for (std::size_t i = 0; i < surfaces.size(); ++i)
    lim.push_back({{"surface", surfaces[i]},
                   {"kind", std::string(name(kinds[i]))},
                   {"offset", inputs.surfaces[i].offset},
                   {"authority", inputs.surfaces[i].authority},
                   {"peak", rotor::hhc_peak(inputs, u, static_cast<int>(i))}});
  return nlohmann::json{{"status", std::string(name(loop.status))},
                        {"message", loop.message},
                        {"law", loop.law == rotor::HhcLaw::classical ? "classical" : "relaxed"},
                        {"J_baseline", loop.J_baseline()},
                        {"J_controlled", loop.J_final()},
                        {"reduction_pct", loop.reduction_pct()},
                        {"J_undeflected", J_undeflected},
                        {"input_weight", input_weight},
                        {"input_weight_requested", input_weight_requested ? nlohmann::json(*input_weight_requested)
                                                                          : nlohmann::json("automatic")},
                        {"J", loop.J},
                        {"updates", loop.updates},
                        {"converged", loop.converged},
                        {"evaluations", loop.evaluations},
                        {"identifications", loop.identifications},
                        {"untrimmed", untrimmed},
                        {"seconds", seconds},
                        {"inputs", inputs_j},
                        {"limits", lim},
                        {"saturated", loop.saturated()},
                        {"saturation_events", sat},
                        {"hub_baseline", hub_json(updates.front(), blades, force_unit_N, moment_unit_Nm)},
                        {"hub_controlled", hub_json(updates.back(), blades, force_unit_N, moment_unit_Nm)},
                        {"options", hhc_options_json(options)}}
      .dump();
}

void write_sweep_csv(const PhaseSweepSummary& s, const std::string& dir) {
  std::string o = fmt::format("n,phase_deg,FHZ{0},FHZ{0}_N,reduction_pct,J,trimmed,residual_max_over_CW{1}\n", s.blades,
                              hub_header(s.blades));
  auto row = [&](int n, double p, const RotorVibration& v, double red) {
    o += fmt::format("{},{:g},{:.8e},{:.6g},{:.4f},{:.8e},{},{:.3e}{}\n", n, p, v.hub[2].amplitude(),
                     v.hub[2].amplitude() * s.force_unit_N, red, v.J, v.converged ? 1 : 0, v.residual_max, hub_row(v));
  };
  row(0, 0, s.baseline, 0);  // n = 0: the baseline (no sweep deflection)
  for (const auto& p : s.points) row(p.n, p.phase_deg, p.v, p.reduction_pct);
  std::filesystem::create_directories(dir);
  write_text_safely((std::filesystem::path(dir) / "sweep.csv").string(), o);
}

void write_hhc_csv(const RotorHhcSummary& s, const std::string& dir) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  const fs::path d(dir);
  const int ns = static_cast<int>(s.surfaces.size()), nh = static_cast<int>(s.inputs.harmonics.size());
  std::string o = "update,J,reduction_pct,trimmed";
  for (int sf = 0; sf < ns; ++sf)
    for (int h = 0; h < nh; ++h) o += fmt::format(",{},{}", input_name(s, sf, h, 0), input_name(s, sf, h, 1));
  o += hub_header(s.blades) + "\n";
  for (std::size_t k = 0; k < s.loop.J.size(); ++k) {
    const double red = s.loop.J_baseline() > 0 ? 100 * (1 - s.loop.J[k] / s.loop.J_baseline()) : 0.0;
    o += fmt::format("{},{:.8e},{:.4f},{}", k, s.loop.J[k], red, s.updates[k].converged ? 1 : 0);
    for (Eigen::Index i = 0; i < s.loop.u[k].size(); ++i) o += fmt::format(",{:.8e}", s.loop.u[k][i]);
    o += hub_row(s.updates[k]) + "\n";
  }
  write_text_safely((d / "hhc.csv").string(), o);
  const auto& u = s.loop.u.back();
  o = "surface,n,cos,sin,amplitude,phase_deg\n";
  for (int sf = 0; sf < ns; ++sf)
    for (int h = 0; h < nh; ++h) {
      const auto c = rotor::hhc_harmonic(s.inputs, u, sf, h);
      o += fmt::format("{},{},{:.8e},{:.8e},{:.8e},{:.4f}\n", sf + 1, c.n, c.c, c.s, c.amplitude, c.phase_deg);
    }
  write_text_safely((d / "hhc_inputs.csv").string(), o);
  o = "load,baseline,controlled,baseline_SI,controlled_SI,unit_SI\n";
  for (std::size_t i = 0; i < 6; ++i) {
    const double unit = i < 3 ? s.force_unit_N : s.moment_unit_Nm;
    const double a = s.updates.front().hub[i].amplitude(), b = s.updates.back().hub[i].amplitude();
    o += fmt::format("{}{},{:.8e},{:.8e},{:.6g},{:.6g},{}\n", kLoad[i], s.blades, a, b, a * unit, b * unit,
                     i < 3 ? "N" : "N m");
  }
  write_text_safely((d / "hhc_hub.csv").string(), o);
  o = "psi_deg";
  for (int sf = 0; sf < ns; ++sf) o += fmt::format(",delta_s{}", sf + 1);
  o += "\n";
  for (int k = 0; k <= 360; ++k) {
    o += fmt::format("{}", k);
    for (int sf = 0; sf < ns; ++sf)
      o += fmt::format(",{:.8e}", rotor::hhc_deflection(s.inputs, u, sf, k * std::numbers::pi / 180));
    o += "\n";
  }
  write_text_safely((d / "hhc_deflection.csv").string(), o);
}

}  // namespace aerorom
