// inspect: human-readable and JSON summaries of spectra and model files.
#pragma once
#include <string>

namespace aerorom {

struct InspectReport {
  std::string format;  // e.g. "aerorom-spectra/1"
  std::string text;    // readable summary
  std::string json;    // same content, machine-readable: compact JSON text
};

/// Root `format` attribute of an aerorom HDF5 file (InputError if not an aerorom file).
std::string file_format(const std::string& path);
InspectReport inspect_spectra(const std::string& path);  // lib/src/spectral
InspectReport inspect_model(const std::string& path);    // lib/src/table

}  // namespace aerorom
