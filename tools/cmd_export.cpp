// `aerorom export c81|openfast model.h5 -o FILE`: static polars (and the UA block) for downstream codes.
#include <cstdio>
#include <memory>
#include <string_view>

#include "aerorom/error.hpp"
#include "aerorom/export.hpp"
#include "aerorom/model.hpp"
#include "aerorom/model_table.hpp"
#include "aerorom/options.hpp"
#include "aerorom/safety.hpp"
#include "cli.hpp"

namespace {
struct Options {
  std::string format, model, output;
  aerorom::C81Options c81;
  aerorom::OpenFastOptions openfast;
  double delta = 0;
};
const bool registered = aerorom::cli::register_command(
    "export", "Export a model table: C81 (cl, cd, cm over alpha x Mach) or an OpenFAST AeroDyn airfoil file",
    [](aerorom::cli::Command& sub, const aerorom::cli::Common& c) {
      auto o = std::make_shared<Options>();
      sub.add_option("format", o->format, "c81 | openfast")
          ->required()
          ->check(aerorom::cli::one_of({"c81", "openfast"}));
      sub.add_option("model", o->model, "model table (aerorom-model/1 .h5)")->required();
      sub.add_option("-o,--output", o->output, "file to write (.c81 / .dat)")->required();
      const auto help = [](const auto& table, std::string_view name) { return aerorom::cli::option_help(table, name); };
      const auto& of = aerorom::openfast_options_table();
      const auto& ext = aerorom::polar_extension_options_table();
      sub.add_option("--mach", o->openfast.mach, "openfast: " + help(of, "mach"));
      sub.add_option("--delta", o->delta, help(aerorom::c81_options_table(), "delta"))->default_val(0.0);
      sub.add_option("--name", o->c81.airfoil_name, "c81: " + help(aerorom::c81_options_table(), "airfoil_name"));
      sub.add_option("--reynolds", o->openfast.reynolds_millions, "openfast: " + help(of, "reynolds_millions"))
          ->default_val(0.0);
      sub.add_option("--cd-max", o->openfast.extension.cd_max, help(ext, "cd_max"))
          ->default_val(o->openfast.extension.cd_max);
      sub.add_option("--margin", o->openfast.extension.margin_deg, help(ext, "margin_deg"))
          ->default_val(o->openfast.extension.margin_deg);
      sub.add_option("--step", o->openfast.step_deg, "openfast: " + help(of, "step_deg"))
          ->default_val(o->openfast.step_deg);
      return [o, &c]() {
        o->c81.delta = o->openfast.delta = o->delta;
        o->c81.extension = o->openfast.extension;
        if (o->format == "c81") o->c81.validate();
        else o->openfast.validate();
        using aerorom::Range;
        const aerorom::ModelData m = aerorom::read_model(o->model);
        aerorom::check_output(o->output);
        if (o->format == "openfast" && !m.mach.empty())
          aerorom::check_range(o->openfast.mach, Range::closed(m.mach.front(), m.mach.back()), "command line", "--mach",
                               "the model's Mach grid (an export outside it would hold edge data under another label)");
        const aerorom::ExportSummary s = o->format == "c81" ? aerorom::export_c81(m, o->output, o->c81)
                                                            : aerorom::export_openfast(m, o->output, o->openfast);
        if (!c.quiet)
          for (const auto& w : s.warnings) std::fprintf(stderr, "aerorom export: warning: %s\n", w.c_str());
        if (c.json) aerorom::cli::print_json(nlohmann::json::parse(s.json()));
        else if (!c.quiet) std::printf("%s\n", s.message.c_str());
        return 0;
      };
    });
}  // namespace
