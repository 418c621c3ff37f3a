// Writes the binary starting corpora of the HDF5 readers with the library's own writers:
//   write_corpus DIR  ->  DIR/model_synthetic.h5 (microflap model with static polars) and
//                         DIR/spectra.h5 (spectra with static polars)
// from the fixtures of the rom and table unit tests. The files in fuzz/corpus/model_table were
// written by it; rerun it when the table layout changes.
#include <cstdio>
#include <string>

#include "aerorom/model.hpp"
#include "aerorom/spectra.hpp"
#include "rom/rom_test_models.hpp"
#include "table/test_model.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: write_corpus DIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  const aerorom::ModelData synthetic = aerorom::romtest::synthetic_model();
  aerorom::write_model(dir + "/model_synthetic.h5", synthetic);
  const aerorom::ModelData m = aerorom::table_testing::make_test_model(true);
  aerorom::Spectra sp = *m.spectra;
  sp.statics = m.statics;  // a spectra file holds the static polars of its case
  aerorom::write_spectra(dir + "/spectra.h5", sp);
  return 0;
}
