// The options table of IngestOptions (aerorom/options.hpp): validation, CLI help and summaries.
#include "aerorom/ingest.hpp"
#include "aerorom/options.hpp"

namespace aerorom {

const OptionTable<IngestOptions>& ingest_options_table() {
  static const OptionTable<IngestOptions> table{
      {"cycle_tolerance", "Relative cycle-to-cycle change of the load amplitude taken as periodic",
       &IngestOptions::cycle_tolerance, OptionRange::open(0, 1)},
      {"allow_transient", "Warn instead of failing when a run's last two cycles differ by more than the tolerance",
       &IngestOptions::allow_transient},
      {"fit_transient", "Fit and remove a smoothly decaying start transient before the cycle comparison",
       &IngestOptions::fit_transient},
      {"min_cycles", "Whole cycles a run must hold", &IngestOptions::min_cycles, OptionRange::closed(2, 1e6)},
      {"threads", "Worker threads (0 = all cores)", &IngestOptions::threads, OptionRange::closed(0, 4096)},
      {"max_condition", "Largest condition number of a grid point's motion set", &IngestOptions::max_condition,
       OptionRange::above(1)},
  };
  return table;
}

void IngestOptions::validate() const { validate_options(ingest_options_table(), *this, "ingest options"); }

}  // namespace aerorom
