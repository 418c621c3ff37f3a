// `aerorom eval model.h5 --motion MOTION.csv -o loads.csv`: ROM response to a recorded motion.
#include <cstdio>
#include <memory>

#include "aerorom/rom.hpp"
#include "aerorom/safety.hpp"
#include "cli.hpp"

namespace {
const bool registered = aerorom::cli::register_command(
    "eval", "ROM loads for a recorded motion (CSV time_s, alpha_deg, plunge_c, [flap_deg|microflap_c], [mach])",
    [](aerorom::cli::Command& sub, const aerorom::cli::Common& c) {
      auto o = std::make_shared<aerorom::EvalOptions>();
      auto linear = std::make_shared<bool>(false);
      auto strict = std::make_shared<bool>(false);
      sub.add_option("model", o->model_path, "aerorom-model/1 table (.h5)")->required();
      sub.add_option("--motion", o->motion_path, "Motion CSV")->required();
      sub.add_option("-o,--output", o->output_path, "Loads CSV to write (time_s, cl, cm, cd[, chm], out_of_grid)")
          ->required();
      sub.add_option("--mach", o->mach, "Mach number when the motion file has no mach column");
      sub.add_option("--pitch-axis", o->pitch_axis_c, "Pitch axis of the recorded motion, x/c (default 0.25)");
      sub.add_flag("--linear", *linear, "Linear static form C0 h instead of the static polars");
      sub.add_flag("--strict-grid", *strict, "Fail when the motion leaves the model grid (default: clamp and flag)");
      return [o, linear, strict, &c, &sub]() {
        using aerorom::Range;
        if (sub.count("--mach"))
          aerorom::check_range(o->mach, Range::closed(0.01, 0.99), "command line", "--mach", "a subsonic Mach number");
        aerorom::note_input(o->model_path);
        aerorom::note_input(o->motion_path);
        aerorom::check_output(o->output_path);
        aerorom::check_range(o->pitch_axis_c, Range::closed(-2, 3), "command line", "--pitch-axis",
                             "x/c from the leading edge");
        if (*linear) o->rom.static_form = aerorom::StaticForm::linear;
        if (*strict) o->rom.out_of_grid = aerorom::OutOfGrid::error;
        const auto s = aerorom::eval_motion(*o);
        if (c.json) aerorom::cli::print_json(nlohmann::json::parse(s.json()));
        else if (!c.quiet)
          std::printf("eval: %s -> %s (%s)\n", o->motion_path.c_str(), o->output_path.c_str(), s.message.c_str());
        return 0;
      };
    });
}  // namespace
