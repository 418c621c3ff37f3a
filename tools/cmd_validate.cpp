// `aerorom validate model.h5 CASE.json -o report/`: ROM vs CFD metrics, gnuplot plots, index.html.
#include <cstdio>
#include <memory>

#include "aerorom/error.hpp"
#include "aerorom/report.hpp"
#include "cli.hpp"

namespace {
struct Options {
  std::string model, manifest;
  aerorom::ValidateOptions v;
  bool no_plots = false, linear = false, out_of_grid_error = false;
};
const bool registered = aerorom::cli::register_command(
    "validate",
    "Run the ROM through a case's CFD motions and report the errors against the CFD and the quasi-steady baseline "
    "(metrics.json, plots, index.html)",
    [](aerorom::cli::Command& sub, const aerorom::cli::Common& c) {
      auto o = std::make_shared<Options>();
      sub.add_option("model", o->model, "model table (aerorom-model/1 .h5)")->required();
      sub.add_option("case", o->manifest, "case manifest (aerorom-case/1 JSON)")->required();
      sub.add_option("-o,--output", o->v.output_dir, "report directory")->required();
      sub.add_option("--cycles", o->v.cycles, "compare over the last N whole cycles")->default_val(o->v.cycles);
      sub.add_option("--bode-points", o->v.bode_points, "grid points with Bode plots")->default_val(o->v.bode_points);
      sub.add_option("--warn-nrmse", o->v.warn_nrmse_pct, "warning status above this NRMSE (%)")
          ->default_val(o->v.warn_nrmse_pct);
      sub.add_option("--plot-runs", o->v.plot_runs, "runs with plots, largest NRMSE first (-1: every run)")
          ->default_val(o->v.plot_runs);
      sub.add_flag("--svg", o->v.svg, "every plot as SVG instead of PNG");
      sub.add_option("--gnuplot", o->v.gnuplot, "gnuplot executable")->default_val(o->v.gnuplot);
      sub.add_flag("--no-plots", o->no_plots, "metrics.json and the table only (no gnuplot)");
      sub.add_flag("--linear", o->linear, "linear static form C0 h instead of the static polars");
      sub.add_flag("--out-of-grid-error", o->out_of_grid_error,
                   "fail when a run leaves the model grid (default clamp)");
      return [o, &c]() {
        o->v.plots = !o->no_plots;
        if (o->linear) o->v.rom.static_form = aerorom::StaticForm::linear;
        if (o->out_of_grid_error) o->v.rom.out_of_grid = aerorom::OutOfGrid::error;
        o->v.validate();
        aerorom::ProgressBar bar("validate", aerorom::cli::show_progress(c));
        const auto r = aerorom::validate_files(o->model, o->manifest, o->v, bar.fn());
        bar.finish();
        if (c.json) {
          auto j = nlohmann::json::parse(r.json());
          aerorom::cli::print_json({{"status", j["status"]},
                                    {"message", j["message"]},
                                    {"warnings", j["warnings"]},
                                    {"output_dir", r.output_dir},
                                    {"summary", j["summary"]}});
        } else if (!c.quiet) {
          std::printf("%s\n", r.message.c_str());
        }
        return r.status == aerorom::Status::error ? 1 : 0;
      };
    });
}  // namespace
