// Names and version of the `aerorom-model/1` layout, shared by the writer, reader and inspect.
// The layout itself is documented in schemas/model.md.
#pragma once

namespace aerorom::model_layout {
inline constexpr const char* kFamily = "aerorom-model";
inline constexpr int kMajor = 1;
inline constexpr const char* kFormat = "aerorom-model/1.1";
inline constexpr const char* kSpectraGroup = "spectra";
}  // namespace aerorom::model_layout
