// `aerorom ingest CASE.json -o spectra.h5`: CFD time histories -> Q(ik) spectra + static polars.
#include <cstdio>
#include <filesystem>
#include <memory>

#include "aerorom/error.hpp"
#include "aerorom/ingest.hpp"
#include "aerorom/safety.hpp"
#include "cli.hpp"

namespace {
struct Options {
  std::string manifest, output;
  aerorom::IngestOptions ingest;
  bool no_transient_fit = false;
};
const bool registered = aerorom::cli::register_command(
    "ingest", "Read a case's CFD runs and write the Q(ik) spectra + static polars (aerorom-spectra/1)",
    [](aerorom::cli::Command& sub, const aerorom::cli::Common& c) {
      auto o = std::make_shared<Options>();
      sub.add_option("case", o->manifest, "case manifest (aerorom-case/1 JSON)")->required();
      sub.add_option("-o,--output", o->output, "spectra file to write (.h5)")->required();
      // Help texts, defaults and ranges from the options table (validation uses the same table).
      const auto help = [](std::string_view name) {
        return aerorom::cli::option_help(aerorom::ingest_options_table(), name);
      };
      sub.add_flag("--allow-transient", o->ingest.allow_transient, help("allow_transient"));
      sub.add_option("--cycle-tolerance", o->ingest.cycle_tolerance, help("cycle_tolerance"));
      sub.add_flag("--no-transient-fit", o->no_transient_fit, "Only cut start transients, never fit and remove them");
      sub.add_option("--min-cycles", o->ingest.min_cycles, help("min_cycles"));
      sub.add_option("--max-condition", o->ingest.max_condition, help("max_condition"));
      sub.add_option("--threads", o->ingest.threads, help("threads"));
      return [o, &c]() {
        o->ingest.fit_transient = !o->no_transient_fit;
        using aerorom::Range;
        aerorom::check_range(o->ingest.cycle_tolerance, Range{0, 1, true, true}, "command line", "--cycle-tolerance");
        aerorom::check_range(o->ingest.min_cycles, Range::closed(2, 1e6), "command line", "--min-cycles");
        aerorom::check_range(o->ingest.max_condition, Range{1, 1e300, true, false}, "command line", "--max-condition");
        aerorom::check_range(o->ingest.threads, Range::closed(0, 4096), "command line", "--threads", "0 = all cores");
        o->ingest.validate();
        aerorom::note_input(o->manifest);
        aerorom::check_output(o->output);  // before the work, not after it
        aerorom::ProgressBar bar("ingest", aerorom::cli::show_progress(c));
        o->ingest.progress = bar.fn();
        aerorom::IngestSummary sum;
        auto spectra = aerorom::ingest(o->manifest, o->ingest, &sum);
        bar.finish();
        aerorom::write_spectra(o->output, spectra);
        const double mb = static_cast<double>(sum.bytes_read) / 1e6;
        const double mbs = sum.seconds > 0 ? mb / sum.seconds : 0.0;
        if (c.json) {
          aerorom::cli::print_json({{"status", std::string(aerorom::name(sum.status))},
                                    {"message", sum.message},
                                    {"output", o->output},
                                    {"runs", sum.runs},
                                    {"grid_points", sum.grid_points},
                                    {"bytes_read", sum.bytes_read},
                                    {"seconds", sum.seconds},
                                    {"mb_per_s", mbs},
                                    {"runs_per_s", sum.seconds > 0 ? static_cast<double>(sum.runs) / sum.seconds : 0.0},
                                    {"warnings", sum.warnings}});
        } else {
          for (auto& w : sum.warnings) std::fprintf(stderr, "aerorom ingest: warning: %s\n", w.c_str());
          if (!c.quiet)
            std::printf("%s\nwrote %s (%.1f MB read in %.2f s, %.0f MB/s)\n", sum.message.c_str(), o->output.c_str(),
                        mb, sum.seconds, mbs);
        }
        return 0;
      };
    });
}  // namespace
