// `aerorom freq model.h5 --mach M --alpha A --k LIST -o q.csv`: fitted Q~(ik) at any (M, alpha),
// scheduled between grid points by PCHIP of the coefficients; --bode adds magnitude and phase.
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <memory>
#include <numbers>

#include "aerorom/error.hpp"
#include "aerorom/model.hpp"
#include "aerorom/model_table.hpp"
#include "aerorom/safety.hpp"
#include "cli.hpp"

namespace {
struct Options {
  std::string model, output, klist;
  double mach = 0, alpha = 0;
  bool bode = false;
};

constexpr const char* kExample = "0.02,0.05,... or start:stop:step";
double number(const std::string& tok, const std::string& list) {
  return aerorom::cli::parse_number(tok, list, "--k", kExample);
}

// "0.02,0.05,0.1" or "start:stop:step" (stop included when it falls on the step within 1e-9).
std::vector<double> parse_k(const std::string& s) {
  std::vector<double> k;
  if (s.find(':') != std::string::npos) {
    std::vector<std::string> tok;
    for (std::size_t pos = 0; pos <= s.size();) {
      const std::size_t e = std::min(s.find(':', pos), s.size());
      tok.push_back(s.substr(pos, e - pos));
      pos = e + 1;
    }
    if (tok.size() != 3)
      throw aerorom::InputError("command line", "--k", aerorom::quoted(s) + ": a range is start:stop:step");
    const double a = number(tok[0], s), b = number(tok[1], s), h = number(tok[2], s);
    if (!(h > 0) || b < a)
      throw aerorom::InputError("command line", "--k", aerorom::quoted(s) + ": need step > 0 and stop >= start");
    const double n = std::floor((b - a) / h + 1e-9);
    if (n > 1e6)
      throw aerorom::InputError("command line", "--k", aerorom::quoted(s) + ": more than a million frequencies");
    for (int i = 0; i <= static_cast<int>(n); ++i) k.push_back(a + i * h);
  } else {
    k = aerorom::cli::parse_number_list(s, "--k", kExample);
  }
  for (double v : k)
    aerorom::check_range(v, aerorom::Range::closed(0, 100), "command line", "--k",
                         "a reduced frequency k = omega b / U (0.02,0.05,... or start:stop:step)");
  return k;
}

const bool registered = aerorom::cli::register_command(
    "freq", "Fitted Q~(ik) of a model at any (Mach, alpha), as CSV k,load,motion,re,im (--bode: + magnitude, phase)",
    [](aerorom::cli::Command& sub, const aerorom::cli::Common& c) {
      auto o = std::make_shared<Options>();
      sub.add_option("model", o->model, "model table from `aerorom fit` (.h5)")->required();
      sub.add_option("--mach", o->mach, "Mach number (scheduled by PCHIP between grid points)")->required();
      sub.add_option("--alpha", o->alpha, "mean angle of attack, deg")->required();
      sub.add_option("--k", o->klist, "reduced frequencies: 0.02,0.05,... or start:stop:step")->required();
      sub.add_option("-o,--output", o->output, "CSV file to write")->required();
      sub.add_flag("--bode", o->bode, "Bode-plot data: add columns mag (|Q~|) and phase_deg (arg Q~, degrees)");
      return [o, &c]() {
        const std::vector<double> k = parse_k(o->klist);
        aerorom::check_range(o->mach, aerorom::Range::closed(0, 0.99), "command line", "--mach",
                             "a subsonic Mach number");
        aerorom::check_range(o->alpha, aerorom::Range::closed(-180, 180), "command line", "--alpha", "degrees");
        const aerorom::ModelData m = aerorom::read_model(o->model);
        aerorom::check_output(o->output);
        const aerorom::FrequencyResponse r = aerorom::frequency_response(m, o->mach, o->alpha, k);
        std::string text = o->bode ? "k,load,motion,re,im,mag,phase_deg\n" : "k,load,motion,re,im\n";
        for (std::size_t q = 0; q < k.size(); ++q)
          for (std::size_t l = 0; l < r.loads.size(); ++l)
            for (std::size_t h = 0; h < r.motions.size(); ++h) {
              const aerorom::cplx v = r.Q(q, l, h);
              if (!std::isfinite(v.real()) || !std::isfinite(v.imag()))
                throw aerorom::NumericError(fmt::format("Q~ of {} to {} at k = {:g} is not finite; nothing written",
                                                        aerorom::name(r.loads[l]), aerorom::name(r.motions[h]), k[q]));
              text += fmt::format("{:.17g},{},{},{:.17g},{:.17g}", k[q], aerorom::name(r.loads[l]),
                                  aerorom::name(r.motions[h]), v.real(), v.imag());
              if (o->bode) text += fmt::format(",{:.17g},{:.17g}", std::abs(v), std::arg(v) * 180.0 / std::numbers::pi);
              text += "\n";
            }
        aerorom::write_text_safely(o->output, text);
        const std::string warn = r.clamped
                                     ? fmt::format(
                                           "(M, alpha) = ({:g}, {:g}) is outside the model grid; clamped to its edge",
                                           o->mach, o->alpha)
                                     : "";
        if (c.json) {
          aerorom::cli::print_json({{"status", r.clamped ? "warning" : "ok"},
                                    {"output", o->output},
                                    {"mach", o->mach},
                                    {"alpha_deg", o->alpha},
                                    {"k", k},
                                    {"poles", r.poles},
                                    {"clamped", r.clamped},
                                    {"warnings", r.clamped ? nlohmann::json{warn} : nlohmann::json::array()}});
        } else {
          if (r.clamped) std::fprintf(stderr, "aerorom freq: warning: %s\n", warn.c_str());
          if (!c.quiet)
            std::printf("wrote %s (%zu k x %zu loads x %zu motions)\n", o->output.c_str(), k.size(), r.loads.size(),
                        r.motions.size());
        }
        return 0;
      };
    });
}  // namespace
