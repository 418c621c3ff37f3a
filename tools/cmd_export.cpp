// `aerorom export c81|openfast model.h5 -o FILE`: static polars (and the UA block) for downstream codes.
#include <cstdio>
#include <memory>

#include "aerorom/error.hpp"
#include "aerorom/export.hpp"
#include "aerorom/model.hpp"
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
      sub.add_option("format", o->format, "c81 | openfast")->required()->check(aerorom::cli::one_of({"c81", "openfast"}));
      sub.add_option("model", o->model, "model table (aerorom-model/1 .h5)")->required();
      sub.add_option("-o,--output", o->output, "file to write (.c81 / .dat)")->required();
      sub.add_option("--mach", o->openfast.mach, "openfast: Mach of the table (PCHIP between grid Machs)");
      sub.add_option("--delta", o->delta, "control deflection to export at (a node of the static polars' delta axis)")
          ->default_val(0.0);
      sub.add_option("--name", o->c81.airfoil_name, "c81: airfoil name (default: the model's airfoil)");
      sub.add_option("--reynolds", o->openfast.reynolds_millions,
                     "openfast: Reynolds number in millions (default: the model table's; else estimated, with a warning)")
          ->default_val(0.0);
      sub.add_option("--cd-max", o->openfast.cd_max, "flat-plate drag at 90 deg of the polar extension")
          ->default_val(o->openfast.cd_max);
      sub.add_option("--margin", o->openfast.margin_deg, "linear continuation of the polars past the data (deg)")
          ->default_val(o->openfast.margin_deg);
      sub.add_option("--step", o->openfast.step_deg, "openfast: alpha spacing outside the table's range (deg)")
          ->default_val(o->openfast.step_deg);
      return [o, &c]() {
        o->c81.delta = o->openfast.delta = o->delta;
        o->c81.extension = aerorom::PolarExtension{o->openfast.margin_deg, o->openfast.cd_max};
        if (o->format == "c81") o->c81.validate();
        else o->openfast.validate();
        using aerorom::Range;
        aerorom::check_range(o->delta, Range::closed(-90, 90), "command line", "--delta");
        aerorom::check_range(o->openfast.reynolds_millions, Range::non_negative(1e4), "command line", "--reynolds",
                             "millions; 0 = from chord, Mach and sea-level air");
        aerorom::check_range(o->openfast.cd_max, Range{0, 10, true, false}, "command line", "--cd-max");
        aerorom::check_range(o->openfast.step_deg, Range{0, 90, true, false}, "command line", "--step");
        const aerorom::ModelData m = aerorom::read_model(o->model);
        aerorom::check_output(o->output);
        if (o->format == "openfast" && !m.mach.empty())
          aerorom::check_range(o->openfast.mach, Range::closed(m.mach.front(), m.mach.back()), "command line", "--mach",
                               "the model's Mach grid (an export outside it would hold edge data under another label)");
        const aerorom::ExportSummary s = o->format == "c81" ? aerorom::export_c81(m, o->output, o->c81)
                                                            : aerorom::export_openfast(m, o->output, o->openfast);
        if (!c.quiet)
          for (const auto& w : s.warnings) std::fprintf(stderr, "aerorom export: warning: %s\n", w.c_str());
        if (c.json) aerorom::cli::print_json(s.json());
        else if (!c.quiet) std::printf("%s\n", s.message.c_str());
        return 0;
      };
    });
}  // namespace
