// Run-time queries of a model table: PCHIP-scheduled coefficients, poles, static polars, Q~(ik).
#include "aerorom/model_table.hpp"

#include <fmt/format.h>

#include <cmath>

namespace aerorom {
namespace {

std::string shape_str(const std::vector<std::size_t>& s) {
  std::string r = "[";
  for (std::size_t i = 0; i < s.size(); ++i) r += (i ? " x " : "") + std::to_string(s[i]);
  return r + "]";
}

void need(const char* what, const std::vector<std::size_t>& got, const std::vector<std::size_t>& want) {
  if (got != want)
    throw Error(fmt::format("ModelTable: {} has shape {}, expected {}", what, shape_str(got), shape_str(want)));
}

/// Apply the out-of-grid policy to one coordinate; true when it must be flagged as clamped.
bool check_axis(const std::vector<double>& axis, double q, const char* name, OutOfGrid policy, bool clamped) {
  if (std::isnan(q)) throw OutOfGridError(fmt::format("ModelTable: {} is NaN", name));
  if (clamped && policy == OutOfGrid::error)
    throw OutOfGridError(fmt::format("ModelTable: {} = {} is outside the table's range [{}, {}] (out-of-grid policy "
                                     "'error'; choose 'clamp' to saturate at the nearest grid edge)",
                                     name, q, axis.front(), axis.back()));
  return clamped;
}

}  // namespace

ModelTable::ModelTable(const std::string& path, OutOfGrid policy) : data_(read_model(path)), policy_(policy) {
  init();
}

ModelTable::ModelTable(ModelData data, OutOfGrid policy) : data_(std::move(data)), policy_(policy) { init(); }

void ModelTable::init() {
  const auto& m = data_;
  if (m.n_poles < 0) throw Error("ModelTable: negative pole count");
  const std::size_t nM = m.mach.size(), nA = m.alpha_deg.size(), nL = m.loads.size(), nH = m.motions.size();
  if (nM == 0 || nA == 0 || nL == 0 || nH == 0) throw Error("ModelTable: empty grid, load or motion list");
  need("coefficients", m.coefficients.shape, {nM, nA, n_terms(), nL, nH});
  need("poles", m.poles.shape, {nM, nA, n_poles()});
  for (double g : m.poles.data)
    if (!(g > 0) || !std::isfinite(g)) throw Error(fmt::format("ModelTable: pole {} is not positive and finite", g));
  coef_ = PchipGrid({m.mach, m.alpha_deg}, coefficient_count(), m.coefficients.data);
  if (n_poles() > 0 && m.sharing == PoleSharing::point) poles_ = PchipGrid({m.mach, m.alpha_deg}, n_poles(), m.poles.data);
  const auto& s = m.statics;
  if (!s.loads.empty()) {
    need("static values", s.values.shape, {s.mach.size(), s.alpha_deg.size(), s.delta.size(), s.loads.size()});
    statics_ = PchipGrid({s.mach, s.alpha_deg, s.delta}, s.loads.size(), s.values.data);
  }
}

PchipGrid::Query ModelTable::locate2(double mach, double alpha_deg, GridFlags& flags) const {
  const double q[2] = {mach, alpha_deg};
  auto Q = coef_.locate(q);
  flags.mach = check_axis(data_.mach, mach, "Mach", policy_, Q.clamped & 1u);
  flags.alpha = check_axis(data_.alpha_deg, alpha_deg, "alpha_deg", policy_, Q.clamped & 2u);
  return Q;
}

GridFlags ModelTable::coefficients(double mach, double alpha_deg, std::span<double> out) const {
  GridFlags f;
  const auto Q = locate2(mach, alpha_deg, f);
  coef_.eval(Q, out);
  return f;
}

GridFlags ModelTable::poles(double mach, double alpha_deg, std::span<double> out) const {
  GridFlags f;
  const auto Q = locate2(mach, alpha_deg, f);
  if (out.size() < n_poles())
    throw Error(fmt::format("ModelTable::poles: output holds {} values, {} needed", out.size(), n_poles()));
  if (poles_.empty()) {
    for (std::size_t n = 0; n < n_poles(); ++n) out[n] = data_.poles.data[n];
  } else {
    poles_.eval(Q, out);
  }
  return f;
}

GridFlags ModelTable::static_loads(double mach, double alpha_deg, double delta, std::span<double> out) const {
  if (statics_.empty()) throw Error("ModelTable: this table holds no static polars");
  const double q[3] = {mach, alpha_deg, delta};
  const auto Q = statics_.locate(q);
  const auto& s = data_.statics;
  GridFlags f;
  f.mach = check_axis(s.mach, mach, "Mach (static polars)", policy_, Q.clamped & 1u);
  f.alpha = check_axis(s.alpha_deg, alpha_deg, "alpha_deg (static polars)", policy_, Q.clamped & 2u);
  f.delta = check_axis(s.delta, delta, "delta (static polars)", policy_, Q.clamped & 4u);
  statics_.eval(Q, out);
  return f;
}

GridFlags ModelTable::frequency_response(double mach, double alpha_deg, double k, cplx* Q_out) const {
  if (!std::isfinite(k)) throw OutOfGridError("ModelTable::frequency_response: k is not finite");
  GridFlags f;
  const auto Q = locate2(mach, alpha_deg, f);
  const std::size_t nE = n_loads() * n_motions();  // <= 16 (4 loads x 4 motions)
  const cplx ik(0.0, k);
  double c0[16], c1[16];
  coef_.eval(Q, 0, nE, c0);
  coef_.eval(Q, nE, nE, c1);
  for (std::size_t e = 0; e < nE; ++e) Q_out[e] = c0[e] + ik * c1[e];
  for (std::size_t n = 0; n < n_poles(); ++n) {
    const double gamma = poles_.empty() ? data_.poles.data[n] : poles_.eval(Q, n);
    const cplx lag = ik / (ik + gamma);
    coef_.eval(Q, (2 + n) * nE, nE, c0);
    for (std::size_t e = 0; e < nE; ++e) Q_out[e] += lag * c0[e];
  }
  return f;
}

}  // namespace aerorom
