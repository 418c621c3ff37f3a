// ingest: case manifest -> Spectra (design §6). Options in, Summary out.
#pragma once
#include <string>

#include "aerorom/options.hpp"
#include "aerorom/progress.hpp"
#include "aerorom/spectra.hpp"

namespace aerorom {

struct IngestOptions {
  // Periodicity: relative change between consecutive whole cycles (of the load amplitude)
  // below which cycles are taken as periodic. Default 2 %.
  double cycle_tolerance = 0.02;
  // When the last two cycles differ by more than the tolerance: error (false) or warn (true).
  bool allow_transient = false;
  // Fit and remove a smoothly decaying start transient before the cycle comparison.
  bool fit_transient = true;
  // Minimum whole cycles a run must hold.
  int min_cycles = 2;
  // Worker threads (0 = hardware concurrency).
  int threads = 0;
  // Largest acceptable condition number of the motion matrix at a grid point.
  double max_condition = 1e6;
  ProgressFn progress;    // may be empty
  void validate() const;  // throws Error naming the field (ingest_options_table)
};

/// The options table of IngestOptions (aerorom/options.hpp): names, help, ranges; validate() uses it.
const OptionTable<IngestOptions>& ingest_options_table();

struct IngestSummary {
  Status status = Status::ok;
  std::string message;
  std::size_t runs = 0, grid_points = 0;
  std::size_t bytes_read = 0;
  double seconds = 0;
  std::vector<std::string> warnings;
};

/// Read every run of the case, analyse it and assemble the spectra. Throws InputError /
/// NumericError on bad input (naming file, run and field); warnings go to the summary.
Spectra ingest(const std::string& manifest_path, const IngestOptions& opt, IngestSummary* summary);

}  // namespace aerorom
