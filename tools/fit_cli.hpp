// Fit flags shared by `aerorom fit` and `aerorom build` (binds aerorom::FitOptions), and the
// printing of a FitSummary.
#pragma once
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <memory>
#include <string>
#include <string_view>

#include "aerorom/error.hpp"
#include "aerorom/options.hpp"
#include "aerorom/rfa.hpp"
#include "cli.hpp"

namespace aerorom::cli {

struct FitFlags {
  FitOptions fit;
  std::string sharing = "grid";
  std::string pole_list;
  bool fixed_poles = false, no_spectra = false, no_restarts = false;
};

inline void add_fit_flags(aerorom::cli::Command& sub, FitFlags& f) {
  // help of the options table (default and range included)
  const auto help = [](std::string_view name) { return option_help(fit_options_table(), name); };
  // No default_val: n_poles stays 0 (the default order, FitOptions::n_poles) unless given.
  sub.add_option("--poles", f.fit.n_poles,
                 "Number of lag poles (Bode-style start, then refined); n poles need n + 1 data frequencies. "
                 "Default: on spectra with uncertainties, the fewest poles up to 6 (capped to K - 1 for K data "
                 "frequencies) putting 95 % of the entries within 2 sigma of the data; without uncertainties 6, "
                 "capped to K - 1 (a warning says when either falls short)")
      ->check(in_range(1, 30));
  sub.add_option("--pole-list", f.pole_list, "Explicit initial poles, comma-separated (e.g. 0.015,0.05,0.11,0.35)");
  sub.add_option("--pole-sharing", f.sharing, "grid: one pole set for the whole grid; point: one set per (M, alpha)")
      ->check(one_of({"grid", "point"}))
      ->default_val(f.sharing);
  sub.add_option("--target-error", f.fit.target_error,
                 "Automatic order: the fewest poles (1..10) with max relative error <= E everywhere");
  sub.add_option("--target-within-2sigma", f.fit.target_within_2sigma,
                 "Automatic order on the data noise: the fewest poles putting at least this share of the entries "
                 "within 2 sigma of the data (e.g. 0.95)")
      ->check(in_range(0.0, 1.0));
  sub.add_option("--gamma-min", f.fit.gamma_min,
                 "Lower pole bound (> 0 keeps the model damped). Default: kmin / 8 of the data band")
      ->check(positive());
  sub.add_option("--gamma-max", f.fit.gamma_max, "Upper pole bound. Default: 10 kmax of the data band")
      ->check(positive());
  sub.add_option("--min-pole-ratio", f.fit.min_pole_ratio, help("min_pole_ratio"))->default_val(f.fit.min_pole_ratio);
  sub.add_option("--merge-pole-ratio", f.fit.merge_pole_ratio,
                 "Refined consecutive poles closer than this ratio are a near-duplicate pair: one is dropped when the "
                 "cost then rises by at most --merge-cost-factor. 0: automatic (1.1 x --min-pole-ratio); 1: never "
                 "merge; else > 1")
      ->default_val(f.fit.merge_pole_ratio);
  sub.add_option("--merge-cost-factor", f.fit.merge_cost_factor,
                 "A near-duplicate pole is dropped when the cost with one pole less is at most this factor (>= 1) x "
                 "the cost before")
      ->default_val(f.fit.merge_cost_factor);
  sub.add_flag("--no-restarts", f.no_restarts,
               "Refine from the Bode poles only (default: also from two log-spaced starts, the best kept)");
  sub.add_option("--restart-cost-factor", f.fit.restart_cost_factor,
                 "Restarts whose cost is within this factor (>= 1) of the lowest compete on the max relative error "
                 "(the smallest wins); 1: the lowest cost only")
      ->default_val(f.fit.restart_cost_factor);
  sub.add_option("--constrain-k", f.fit.constrain_k, "Data frequencies where Q~ = Q exactly (comma-separated)")
      ->delimiter(',');
  sub.add_flag("--fixed-poles", f.fixed_poles, "Do not refine the poles (fixed Bode start or --pole-list)");
  sub.add_option("--noise-fraction", f.fit.noise_fraction,
                 "Values whose uncertainty exceeds this fraction of their entry's scale are weighted by it "
                 "(0: scale weights only)")
      ->default_val(f.fit.noise_fraction)
      ->check(in_range(0.0, 0.999));
  sub.add_flag("--use-uncertainty", f.fit.use_uncertainty, help("use_uncertainty"));
  sub.add_flag("--reduce-poles", f.fit.reduce_poles,
               "When the data frequencies determine fewer poles than asked, reduce and warn instead of failing");
  sub.add_option("--max-iterations", f.fit.max_iterations, help("max_iterations"))->default_val(f.fit.max_iterations);
  sub.add_option("--threads", f.fit.threads, help("threads"))->default_val(f.fit.threads);
  sub.add_flag("--no-spectra", f.no_spectra, "Do not store the fitted spectra in the model file");
}

/// Finish binding after parsing (string flags -> options) and validate.
inline void finish_fit_flags(FitFlags& f) {
  f.fit.sharing = f.sharing == "point" ? PoleSharing::point : PoleSharing::grid;
  f.fit.refine = !f.fixed_poles;
  f.fit.keep_spectra = !f.no_spectra;
  f.fit.restarts = !f.no_restarts;
  auto factor = [](double v, const char* flag, const char* what) {  // range checks naming the flag
    if (!std::isfinite(v) || !(v >= 1)) throw InputError("command line", flag, fmt::format("{:g}: {}", v, what));
  };
  if (f.fit.merge_pole_ratio != 0)
    factor(f.fit.merge_pole_ratio, "--merge-pole-ratio",
           "must be 0 (automatic), 1 (never merge) or a finite ratio > 1");
  factor(f.fit.merge_cost_factor, "--merge-cost-factor", "must be a finite factor >= 1");
  factor(f.fit.restart_cost_factor, "--restart-cost-factor", "must be a finite factor >= 1 (1: the lowest cost only)");
  f.fit.pole_list.clear();
  std::size_t pos = 0;
  while (!f.pole_list.empty() && pos <= f.pole_list.size()) {
    const std::size_t e = std::min(f.pole_list.find(',', pos), f.pole_list.size());
    const std::string tok = f.pole_list.substr(pos, e - pos);
    try {
      std::size_t used = 0;
      const double v = std::stod(tok, &used);
      if (used != tok.size()) throw std::invalid_argument(tok);
      f.fit.pole_list.push_back(v);
    } catch (const std::exception&) {
      throw InputError("command line", "--pole-list",
                       "\"" + tok + "\" is not a number (expected e.g. 0.015,0.05,0.35)");
    }
    pos = e + 1;
  }
  f.fit.validate();
}

inline void print_fit_summary(const Common& c, const FitSummary& sum, const Spectra& s, const std::string& output,
                              nlohmann::json extra = nlohmann::json::object()) {
  if (c.json) {
    nlohmann::json j = nlohmann::json::parse(sum.json(s));
    j["output"] = output;
    for (auto& [k, v] : extra.items()) j[k] = v;
    print_json(j);
    return;
  }
  for (auto& w : sum.warnings) std::fprintf(stderr, "aerorom: warning: %s\n", w.c_str());
  if (!c.quiet) std::printf("%swrote %s\n", sum.text(s).c_str(), output.c_str());
}

}  // namespace aerorom::cli
