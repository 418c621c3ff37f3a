// SectionRom: scheduled Roger state space of one section (see aerorom/rom.hpp for the equations).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "aerorom/error.hpp"
#include "aerorom/rom.hpp"

namespace aerorom {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
// Below this gamma*ds the exponential-integrator weight (1 - e^{-z})/z is taken from its
// two-term series 1 - z/2 (relative error z^2/6 < 1e-17).
constexpr double kSmallZ = 1e-8;

void check_finite(const std::vector<double>& v, const std::string& what) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      throw InputError("model table", what, fmt::format("value {} is not finite", i));
}

void check_axis(const std::vector<double>& a, const std::string& what) {
  if (a.empty()) throw InputError("model table", what, "axis is empty");
  check_finite(a, what);
  for (std::size_t i = 1; i < a.size(); ++i)
    if (!(a[i] > a[i - 1]))
      throw InputError("model table", what, fmt::format("axis not strictly increasing at index {}", i));
}

}  // namespace

RomModel::RomModel(ModelData m) : data_(std::move(m)) {
  const auto& d = data_;
  check_axis(d.mach, "mach");
  check_axis(d.alpha_deg, "alpha_deg");
  if (d.loads.empty()) throw InputError("model table", "loads", "no loads");
  if (d.motions.empty()) throw InputError("model table", "motions", "no motions");
  if (d.n_poles < 0) throw InputError("model table", "n_poles", "negative pole count");
  const std::size_t nM = d.mach.size(), nA = d.alpha_deg.size(), nP = n_poles(), nT = n_terms(),
                    nL = n_loads(), nH = n_motions();
  const std::vector<std::size_t> cshape{nM, nA, nT, nL, nH}, pshape{nM, nA, nP};
  if (d.coefficients.shape != cshape)
    throw InputError("model table", "coefficients",
                     fmt::format("shape must be [mach {}][alpha {}][term {}][load {}][motion {}]", nM, nA, nT, nL, nH));
  if (nP > 0 && d.poles.shape != pshape)
    throw InputError("model table", "poles", fmt::format("shape must be [mach {}][alpha {}][pole {}]", nM, nA, nP));
  check_finite(d.coefficients.data, "coefficients");
  for (std::size_t i = 0; i < d.poles.data.size(); ++i)
    if (!(d.poles.data[i] > 0) || !std::isfinite(d.poles.data[i]))
      throw InputError("model table", "poles", fmt::format("pole value {} must be finite and > 0 (damped lag state)", i));
  for (auto mo : d.motions)
    if (std::count(d.motions.begin(), d.motions.end(), mo) != 1)
      throw InputError("model table", "motions", fmt::format("motion {} listed twice", name(mo)));

  // Coefficients + poles: one vector per grid point.
  const std::size_t w = coefficient_width(), nc = nT * nL * nH;
  std::vector<double> vals(nM * nA * w);
  for (std::size_t i = 0; i < nM * nA; ++i) {
    std::copy_n(d.coefficients.data.begin() + static_cast<std::ptrdiff_t>(i * nc), nc, vals.begin() + static_cast<std::ptrdiff_t>(i * w));
    for (std::size_t p = 0; p < nP; ++p) vals[i * w + nc + p] = d.poles.data[i * nP + p];
  }
  coef_grid_ = PchipGrid({d.mach, d.alpha_deg}, w, std::move(vals));

  // Static polars, reordered to the model's load order.
  const auto& s = d.statics;
  check_axis(s.mach, "statics/mach");
  check_axis(s.alpha_deg, "statics/alpha_deg");
  check_axis(s.delta, "statics/delta");
  const std::size_t sM = s.mach.size(), sA = s.alpha_deg.size(), sD = s.delta.size(), sL = s.loads.size();
  if (s.values.shape != std::vector<std::size_t>{sM, sA, sD, sL})
    throw InputError("model table", "statics/values",
                     fmt::format("shape must be [mach {}][alpha {}][delta {}][load {}]", sM, sA, sD, sL));
  check_finite(s.values.data, "statics/values");
  std::vector<std::size_t> src(nL);
  for (std::size_t l = 0; l < nL; ++l) {
    auto it = std::find(s.loads.begin(), s.loads.end(), d.loads[l]);
    if (it == s.loads.end())
      throw InputError("model table", "statics/loads",
                       fmt::format("no static polar for load {} (every model load needs one)", name(d.loads[l])));
    src[l] = static_cast<std::size_t>(it - s.loads.begin());
  }
  std::vector<double> sv(sM * sA * sD * nL);
  for (std::size_t i = 0; i < sM * sA * sD; ++i)
    for (std::size_t l = 0; l < nL; ++l) sv[i * nL + l] = s.values.data[i * sL + src[l]];
  statics_has_delta_ = sD > 1;
  if (statics_has_delta_) static_grid_ = PchipGrid({s.mach, s.alpha_deg, s.delta}, nL, std::move(sv));
  else static_grid_ = PchipGrid({s.mach, s.alpha_deg}, nL, std::move(sv));
  delta_scale_ = d.control_surface == "plain_flap" ? kRadToDeg : 1.0;
}

std::shared_ptr<const RomModel> RomModel::load(const std::string& path) {
  return std::make_shared<const RomModel>(read_model(path));
}

unsigned RomModel::coefficients(double mach, double alpha_deg, std::span<double> out) const {
  const double q[2] = {mach, alpha_deg};
  const auto loc = coef_grid_.locate(q);
  coef_grid_.eval(loc, out);
  unsigned f = 0;
  if (loc.clamped & 1u) f |= kOutOfGridMach;
  if (loc.clamped & 2u) f |= kOutOfGridAlpha;
  return f;
}

unsigned RomModel::static_loads(double mach, double alpha_deg, double delta, std::span<double> out) const {
  const double q[3] = {mach, alpha_deg, delta};
  const auto loc = static_grid_.locate(std::span<const double>(q, statics_has_delta_ ? 3 : 2));
  static_grid_.eval(loc, out);
  unsigned f = 0;
  if (loc.clamped & 1u) f |= kOutOfGridPolarMach;
  if (loc.clamped & 2u) f |= kOutOfGridPolarAlpha;
  if (loc.clamped & 4u) f |= kOutOfGridPolarDelta;
  // Without a delta axis the polar holds one delta value: a different delta is out of its grid.
  if (!statics_has_delta_ && delta != data_.statics.delta.front()) f |= kOutOfGridPolarDelta;
  return f;
}

void SectionRom::Options::validate() const {
  if (!(semichord_m >= 0) || !std::isfinite(semichord_m))
    throw Error(fmt::format("SectionRom option semichord_m = {}: must be >= 0 (0 = from the model's chord)", semichord_m));
  if (!(speed_of_sound_mps >= 0) || !std::isfinite(speed_of_sound_mps))
    throw Error(fmt::format("SectionRom option speed_of_sound_mps = {}: must be >= 0 (0 = from the model)", speed_of_sound_mps));
}

SectionRom::SectionRom(std::shared_ptr<const RomModel> model) : SectionRom(std::move(model), Options{}) {}

SectionRom::SectionRom(std::shared_ptr<const RomModel> model, Options options)
    : model_(std::move(model)), opt_(options) {
  if (!model_) throw Error("SectionRom: no model given");
  opt_.validate();
  const auto& d = model_->data();
  b_ = opt_.semichord_m > 0 ? opt_.semichord_m : 0.5 * d.chord_m;
  a_ = opt_.speed_of_sound_mps > 0 ? opt_.speed_of_sound_mps : d.speed_of_sound_mps;
  if (!(b_ > 0) || !std::isfinite(b_))
    throw Error("SectionRom: the model has no chord_m; set Options::semichord_m");
  if (!(a_ > 0) || !std::isfinite(a_))
    throw Error("SectionRom: the model has no speed_of_sound_mps; set Options::speed_of_sound_mps");
  const std::size_t nL = model_->n_loads(), nH = model_->n_motions(), nP = model_->n_poles(),
                    w = model_->coefficient_width();
  for (std::size_t m = 0; m < nH; ++m) {
    motion_kind_.push_back(static_cast<int>(d.motions[m]));
    if (d.motions[m] == Motion::W0) iW0_ = static_cast<int>(m);
    if (d.motions[m] == Motion::D0) iD0_ = static_cast<int>(m);
  }
  for (auto l : d.loads) load_kind_.push_back(static_cast<int>(l));
  x_.assign(nP * nL, 0.0);
  coef_prev_.assign(w, 0.0);
  coef_.assign(w, 0.0);
  coef_tmp_.assign(w, 0.0);
  h_prev_.assign(nH, 0.0);
  h_.assign(nH, 0.0);
  dh_.assign(nH, 0.0);
  hdot_.assign(nH, 0.0);
  fs_.assign(nL, 0.0);
  decay_.assign(nP, 0.0);
  phi_.assign(nP, 0.0);
  gamma_.assign(nP, 0.0);
}

void SectionRom::check_inputs(const SectionInputs& in) const {
  if (!std::isfinite(in.U) || !(in.U > 0))
    throw InputError("", "SectionRom inputs: U", fmt::format("freestream speed {} m/s must be finite and > 0", in.U));
  if (!std::isfinite(in.alpha) || !std::isfinite(in.alphadot) || !std::isfinite(in.hdot) ||
      !std::isfinite(in.delta) || !std::isfinite(in.deltadot))
    throw InputError("", "SectionRom inputs", "alpha, alphadot, hdot, delta and deltadot must be finite");
}

void SectionRom::motions(const SectionInputs& in, std::span<double> h) const {
  for (std::size_t m = 0; m < motion_kind_.size(); ++m) {
    switch (static_cast<Motion>(motion_kind_[m])) {
      case Motion::W0: h[m] = in.U * in.alpha + in.hdot; break;
      case Motion::W1: h[m] = b_ * in.alphadot; break;
      case Motion::D0: h[m] = in.U * in.delta; break;
      case Motion::D1: h[m] = b_ * in.deltadot; break;
    }
  }
}

void SectionRom::motion_rates(const SectionInputs& in, const SectionAccelerations& acc, std::span<double> hdot) const {
  for (std::size_t m = 0; m < motion_kind_.size(); ++m) {
    switch (static_cast<Motion>(motion_kind_[m])) {
      case Motion::W0: hdot[m] = acc.Udot * in.alpha + in.U * in.alphadot + acc.hddot; break;
      case Motion::W1: hdot[m] = b_ * acc.alphaddot; break;
      case Motion::D0: hdot[m] = acc.Udot * in.delta + in.U * in.deltadot; break;
      case Motion::D1: hdot[m] = b_ * acc.deltaddot; break;
    }
  }
}

unsigned SectionRom::schedule(const SectionInputs& in, std::span<double> coef) {
  const double mach = in.U / a_;
  const double alpha = opt_.schedule_on_effective_alpha ? (in.alpha + in.hdot / in.U) : in.alpha;
  const unsigned f = model_->coefficients(mach, alpha * kRadToDeg, coef);
  if (f != 0 && opt_.out_of_grid == OutOfGridPolicy::error)
    throw OutOfGridError(fmt::format("ROM schedule query Mach {:.6g}, alpha {:.6g} deg is outside the model grid "
                                     "(Mach {:g}..{:g}, alpha {:g}..{:g} deg)",
                                     mach, alpha * kRadToDeg, model_->data().mach.front(), model_->data().mach.back(),
                                     model_->data().alpha_deg.front(), model_->data().alpha_deg.back()));
  return f;
}

void SectionRom::output(std::span<const double> x, const SectionInputs& in, std::span<const double> coef,
                        std::span<const double> h, std::span<const double> hdot, unsigned flags, SectionLoads& out) {
  const std::size_t nL = model_->n_loads(), nH = model_->n_motions(), nP = model_->n_poles();
  const bool nonlinear = opt_.static_form == StaticForm::nonlinear;
  if (nonlinear) {
    const double alpha_eff = iW0_ >= 0 ? h[static_cast<std::size_t>(iW0_)] / in.U : in.alpha;
    const double delta = iD0_ >= 0 ? h[static_cast<std::size_t>(iD0_)] / in.U * model_->delta_scale() : 0.0;
    const double delta_q = model_->has_delta_axis() || iD0_ >= 0 ? delta : model_->data().statics.delta.front();
    const unsigned fs_flags = model_->static_loads(in.U / a_, alpha_eff * kRadToDeg, delta_q, fs_);
    if (fs_flags != 0 && opt_.out_of_grid == OutOfGridPolicy::error)
      throw OutOfGridError(fmt::format("static polar query Mach {:.6g}, alpha {:.6g} deg, delta {:.6g} is outside "
                                       "the polar grid",
                                       in.U / a_, alpha_eff * kRadToDeg, delta_q));
    flags |= fs_flags;
  }
  const double inv_U = 1.0 / in.U, bU = b_ / in.U;
  out.f.fill(0.0);
  const double* C0 = coef.data();
  const double* C1 = C0 + nL * nH;
  for (std::size_t l = 0; l < nL; ++l) {
    double uf = 0;
    for (std::size_t m = 0; m < nH; ++m) {
      if (!(nonlinear && (static_cast<int>(m) == iW0_ || static_cast<int>(m) == iD0_))) uf += C0[l * nH + m] * h[m];
      uf += bU * C1[l * nH + m] * hdot[m];
    }
    for (std::size_t n = 0; n < nP; ++n) uf += x[n * nL + l];
    out.f[static_cast<std::size_t>(load_kind_[l])] = (nonlinear ? fs_[l] : 0.0) + uf * inv_U;
  }
  out.out_of_grid = flags;
}

void SectionRom::reset(const SectionInputs& in) {
  check_inputs(in);
  flags_prev_ = schedule(in, coef_prev_);
  motions(in, h_prev_);
  U_prev_ = in.U;
  std::fill(x_.begin(), x_.end(), 0.0);
  started_ = true;
}

void SectionRom::step(double dt, const SectionInputs& in, SectionLoads& out, const SectionAccelerations* acc) {
  if (!std::isfinite(dt) || !(dt > 0))
    throw InputError("", "SectionRom::step: dt", fmt::format("time step {} s must be finite and > 0", dt));
  if (!started_) reset(in);
  check_inputs(in);
  const std::size_t nL = model_->n_loads(), nH = model_->n_motions(), nP = model_->n_poles(),
                    nc = model_->n_terms() * nL * nH;
  const unsigned flags = schedule(in, coef_);
  motions(in, h_);
  for (std::size_t m = 0; m < nH; ++m) dh_[m] = h_[m] - h_prev_[m];

  // Exact lag-state update for h linear in reduced time over the step.
  const double ds = 0.5 * (U_prev_ + in.U) * dt / b_;
  for (std::size_t n = 0; n < nP; ++n) {
    const double g = 0.5 * (coef_prev_[nc + n] + coef_[nc + n]);
    const double z = g * ds;
    decay_[n] = std::exp(-z);
    phi_[n] = z < kSmallZ ? 1.0 - 0.5 * z : -std::expm1(-z) / z;
  }
  for (std::size_t n = 0; n < nP; ++n) {
    const double* Cp = coef_prev_.data() + (n + 2) * nL * nH;
    const double* Cn = coef_.data() + (n + 2) * nL * nH;
    for (std::size_t l = 0; l < nL; ++l) {
      double src = 0;
      for (std::size_t m = 0; m < nH; ++m) src += (Cp[l * nH + m] + Cn[l * nH + m]) * dh_[m];
      double& xs = x_[n * nL + l];
      xs = decay_[n] * xs + phi_[n] * 0.5 * src;
    }
  }

  if (acc) motion_rates(in, *acc, hdot_);
  else
    for (std::size_t m = 0; m < nH; ++m) hdot_[m] = dh_[m] / dt;
  output(x_, in, coef_, h_, hdot_, flags, out);

  coef_prev_.swap(coef_);
  h_prev_.swap(h_);
  U_prev_ = in.U;
  flags_prev_ = flags;
}

void SectionRom::set_states(std::span<const double> x) {
  if (x.size() != x_.size())
    throw Error(fmt::format("SectionRom::set_states: {} values given, the section has {} states", x.size(), x_.size()));
  for (double v : x)
    if (!std::isfinite(v)) throw Error("SectionRom::set_states: non-finite state value");
  std::copy(x.begin(), x.end(), x_.begin());
}

void SectionRom::derivatives(std::span<const double> x, const SectionInputs& in, const SectionAccelerations& acc,
                             std::span<double> xdot) {
  check_inputs(in);
  const std::size_t nL = model_->n_loads(), nH = model_->n_motions(), nP = model_->n_poles(),
                    nc = model_->n_terms() * nL * nH;
  if (x.size() < n_states() || xdot.size() < n_states())
    throw Error(fmt::format("SectionRom::derivatives: state spans must hold {} values", n_states()));
  schedule(in, coef_tmp_);
  motion_rates(in, acc, hdot_);
  const double Ub = in.U / b_;
  for (std::size_t n = 0; n < nP; ++n) {
    const double* C = coef_tmp_.data() + (n + 2) * nL * nH;
    const double lam = Ub * coef_tmp_[nc + n];
    for (std::size_t l = 0; l < nL; ++l) {
      double src = 0;
      for (std::size_t m = 0; m < nH; ++m) src += C[l * nH + m] * hdot_[m];
      xdot[n * nL + l] = -lam * x[n * nL + l] + src;
    }
  }
}

void SectionRom::loads(std::span<const double> x, const SectionInputs& in, const SectionAccelerations& acc,
                       SectionLoads& out) {
  check_inputs(in);
  if (x.size() < n_states())
    throw Error(fmt::format("SectionRom::loads: state span must hold {} values", n_states()));
  const unsigned flags = schedule(in, coef_tmp_);
  motions(in, h_);
  motion_rates(in, acc, hdot_);
  output(x, in, coef_tmp_, h_, hdot_, flags, out);
}

}  // namespace aerorom
