// Property test over the options tables of the toolchain (the rotor's are in lib/src/rotor):
// every entry of every table refuses a value outside its range, NaN and infinity, naming the
// options struct and the field, and the defaults are accepted. A table entry whose range the
// struct's validate() does not apply, or a message that drops the field's name, fails here.
#include <gtest/gtest.h>

#include "aerorom/export.hpp"
#include "aerorom/ingest.hpp"
#include "aerorom/model_table.hpp"
#include "aerorom/report.hpp"
#include "aerorom/rfa.hpp"
#include "aerorom/rom.hpp"
#include "core/options_testing.hpp"

namespace aerorom {
namespace {

using testing::expect_table_refuses_bad_values;

TEST(OptionsTables, EveryEntryRefusesBadValuesByName) {
  EXPECT_GT(expect_table_refuses_bad_values(
                ingest_options_table(), [](const IngestOptions& o) { o.validate(); }, "ingest options"),
            0);
  EXPECT_GT(expect_table_refuses_bad_values(
                fit_options_table(), [](const FitOptions& o) { o.validate(); }, "fit options"),
            0);
  EXPECT_GT(expect_table_refuses_bad_values(
                polar_extension_options_table(), [](const PolarExtension& o) { o.validate(); }, "polar extension"),
            0);
  EXPECT_GT(expect_table_refuses_bad_values(
                c81_options_table(), [](const C81Options& o) { o.validate(); }, "c81 options"),
            0);
  // mach is required (no default): the untested entries get a valid one
  EXPECT_GT(expect_table_refuses_bad_values(
                openfast_options_table(),
                [](OpenFastOptions o) {
                  if (o.mach == OpenFastOptions{}.mach) o.mach = 0.5;
                  o.validate();
                },
                "openfast options"),
            0);
  EXPECT_GT(expect_table_refuses_bad_values(
                section_rom_options_table(), [](const SectionRom::Options& o) { o.validate(); }, "SectionRom options"),
            0);
  EXPECT_GT(expect_table_refuses_bad_values(
                validate_options_table(), [](const ValidateOptions& o) { o.validate(); }, "validate options"),
            0);
  // the three paths are required: given, so that only the table's numbers are under test
  EXPECT_GT(expect_table_refuses_bad_values(
                eval_options_table(),
                [](EvalOptions o) {
                  o.model_path = "m.h5", o.motion_path = "motion.csv", o.output_path = "loads.csv";
                  o.validate();
                },
                "eval options"),
            0);
}

}  // namespace
}  // namespace aerorom
