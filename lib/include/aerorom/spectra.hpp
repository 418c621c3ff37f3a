// Frequency-domain tables Q(ik) over the (Mach, alpha, k) grid + static polars + run diagnostics.
// Produced by ingest (lib/src/ingest, lib/src/spectral), consumed by fit (lib/src/rfa).
// File layout `aerorom-spectra/1`: schemas/spectra.md.
#pragma once
#include "aerorom/api.h"
#include <optional>
#include <string>
#include <vector>

#include "aerorom/types.hpp"

namespace aerorom {

/// Static polars f_s(M, alpha[, delta]) on their own axes. values(iM, iA, iD, iLoad).
/// delta is in the control-surface unit of the case (plain flap: deg, microflap: fraction of c);
/// a case without a control surface has delta = {0}.
struct StaticPolars {
  std::vector<double> mach;
  std::vector<double> alpha_deg;
  std::vector<double> delta;
  std::vector<Load> loads;
  NdArray<double> values;  // [mach][alpha][delta][load]
};

/// What ingest learned about one run (design §6).
struct RunDiagnostics {
  std::string file;
  std::string motion;  // manifest motion kind
  double mach = 0, alpha_deg = 0, k = 0;
  int cycles_total = 0;       // whole cycles in the record
  int cycles_used = 0;        // trailing cycles kept
  double cycle_residual = 0;  // max relative cycle-to-cycle change over the kept cycles (fraction of load amplitude)
  bool periodic = true;       // residual <= tolerance
  bool transient_fitted = false;  // a decaying start transient was fitted and removed
  double nonlinearity = 0;        // max over loads of |harmonics 2..5| / |fundamental|
  std::string note;               // e.g. "never periodic (allowed by allow_transient)"
};

/// Q(ik): U f = Q h, per (M, alpha, k, load, motion). k[0] == 0 holds Q(0) (steady / polar slopes;
/// W1, D1 columns by extrapolation). Uncertainty: 1-sigma estimate of |Q - Q_true|, same shape.
struct Spectra {
  std::string case_name;
  std::string airfoil;
  ControlSurfaceType control_surface = ControlSurfaceType::none;
  double control_x_c = 0;
  double chord_m = 0, speed_of_sound_mps = 0;
  std::optional<double> reynolds;      // chord Reynolds number of the data, when the case gives it
  std::string source_manifest;         // path as given
  std::string source_manifest_sha256;  // hash of the manifest bytes
  std::string ingest_options;          // JSON text of the ingest options used ("{}" when unknown)
  std::string created;                 // ISO 8601 UTC; write_spectra fills it when empty
  std::vector<double> mach;
  std::vector<double> alpha_deg;
  std::vector<double> k;  // ascending, k[0] == 0
  std::vector<Load> loads;
  std::vector<Motion> motions;
  NdArray<cplx> Q;              // [mach][alpha][k][load][motion]
  NdArray<double> uncertainty;  // [mach][alpha][k][load][motion], absolute
  NdArray<double> condition;    // [mach][alpha][k] condition number of the motion set
  StaticPolars statics;
  std::vector<RunDiagnostics> runs;
};

/// Write / read an `aerorom-spectra/1` HDF5 file (atomic: temp file + rename).
AEROROM_API void write_spectra(const std::string& path, const Spectra& s);
AEROROM_API Spectra read_spectra(const std::string& path);

}  // namespace aerorom
