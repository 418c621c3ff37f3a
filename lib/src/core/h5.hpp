// Thin RAII layer over the HDF5 C API used by the spectra and model-table writers/readers.
// Every dataset gets a `units` attribute; errors name the file and the object.
#pragma once
#include <hdf5.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "aerorom/safety.hpp"
#include "aerorom/types.hpp"

namespace aerorom::h5 {

/// Owning handle (file, group, dataset, attribute, space, type) closed with the right H5*close.
class Handle {
 public:
  Handle() = default;
  explicit Handle(hid_t id) : id_(id) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : id_(o.id_) { o.id_ = -1; }
  Handle& operator=(Handle&& o) noexcept;
  ~Handle();
  hid_t id() const { return id_; }
  explicit operator bool() const { return id_ >= 0; }

 private:
  hid_t id_ = -1;
};

/// An HDF5 file open for writing through SafeOutput (unique temporary beside the target, inputs
/// refused); commit() closes it and swaps it into place. Destroying an uncommitted AtomicFile
/// removes the temporary (nothing half-written is left).
class AtomicFile {
 public:
  explicit AtomicFile(const std::string& path);
  hid_t id() const { return file_.id(); }
  void commit();

 private:
  SafeOutput out_;  // declared first: destroyed after the file handle is closed
  Handle file_;
};

/// Open an existing file read-only; a missing, truncated or non-HDF5 file is an InputError.
Handle open_read(const std::string& path);

Handle create_group(hid_t loc, const std::string& name);
Handle open_group(hid_t loc, const std::string& name, const std::string& file);
bool exists(hid_t loc, const std::string& path);

void write_attr(hid_t obj, const std::string& name, const std::string& value);
void write_attr(hid_t obj, const std::string& name, double value);
void write_attr(hid_t obj, const std::string& name, long long value);
std::optional<std::string> read_attr_string(hid_t obj, const std::string& name);
std::optional<double> read_attr_double(hid_t obj, const std::string& name);

/// Datasets: row-major arrays with a `units` attribute (use "1" for dimensionless) and an
/// optional `description`. Complex arrays are stored with a trailing dimension of 2 (re, im).
void write(hid_t loc, const std::string& name, const NdArray<double>& a, const std::string& units,
           const std::string& description = "");
void write(hid_t loc, const std::string& name, const std::vector<double>& v, const std::string& units,
           const std::string& description = "");
void write(hid_t loc, const std::string& name, const NdArray<cplx>& a, const std::string& units,
           const std::string& description = "");
void write(hid_t loc, const std::string& name, const std::vector<std::string>& v, const std::string& description = "");

/// Readers check that the dataset exists (else InputError "missing dataset NAME ... ") and,
/// when expected_rank >= 0, its rank.
NdArray<double> read_doubles(hid_t loc, const std::string& name, const std::string& file, int expected_rank = -1);
std::vector<double> read_vector(hid_t loc, const std::string& name, const std::string& file);
NdArray<cplx> read_complex(hid_t loc, const std::string& name, const std::string& file, int expected_rank = -1);
std::vector<std::string> read_strings(hid_t loc, const std::string& name, const std::string& file);

/// Check root `format` attribute "<family>/<major>[.<minor>]": wrong family or unknown major
/// version is an InputError telling the user what to do.
void check_format(hid_t file, const std::string& path, const std::string& family, int supported_major);

/// Structural checks of the global heap collections that hold variable-length strings, made
/// before libhdf5 decodes them (it trusts their stored sizes): every collection in the file
/// (open_read calls it), and each string reference of a dataset against the object it names.
/// A malformed heap is an InputError naming the byte offset.
void check_global_heaps(hid_t file, const std::string& path);
void check_vlen_references(hid_t dataset, std::uint64_t n, const std::string& name, const std::string& path);

/// Silence HDF5's own error stack printing (we report errors ourselves).
void quiet_errors();

}  // namespace aerorom::h5
