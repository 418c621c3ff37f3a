// Shared pieces of the libFuzzer targets: the input as a file (the readers take paths), and the
// oracle for library errors (a refused input must be an aerorom::Error with a short, inert message).
#pragma once
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>
#include <vector>

namespace aerorom::fuzz {

/// Stops the run with a finding (libFuzzer saves the input as a crash artefact).
[[noreturn]] inline void finding(std::string_view what, std::string_view detail = "") {
  std::fprintf(stderr, "FUZZ FINDING: %.*s\n%.*s\n", static_cast<int>(what.size()), what.data(),
               static_cast<int>(detail.size() > 4000 ? 4000 : detail.size()), detail.data());
  std::abort();
}

/// One file per process, rewritten for every input and opened by path like any user file. It
/// lives in /dev/shm (memory) when there is one, else in TMPDIR or /tmp, and is removed at exit
/// (a crash leaves it: aerorom-fuzz-input-*). HDF5 resolves the real path of a file, so an
/// anonymous memfd (/proc/self/fd/N) cannot stand in for it.
class InputFile {
 public:
  InputFile() {
    const char* tmp = std::getenv("TMPDIR");
    const std::string dir = ::access("/dev/shm", W_OK) == 0 ? "/dev/shm" : tmp && *tmp ? tmp : "/tmp";
    std::string name = dir + "/aerorom-fuzz-input-XXXXXX";
    fd_ = ::mkstemp(name.data());
    if (fd_ < 0) finding("cannot create the input file", name);
    path_ = name;
  }
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;
  ~InputFile() {
    ::close(fd_);
    ::unlink(path_.c_str());
  }
  const std::string& set(const std::uint8_t* data, std::size_t size) {
    if (::ftruncate(fd_, 0) != 0) finding("ftruncate failed");
    std::size_t done = 0;
    while (done < size) {
      const ssize_t w = ::pwrite(fd_, data + done, size - done, static_cast<off_t>(done));
      if (w <= 0) finding("pwrite failed");
      done += static_cast<std::size_t>(w);
    }
    return path_;
  }
  const std::string& path() const { return path_; }

 private:
  int fd_ = -1;
  std::string path_;
};

/// With AEROROM_FUZZ_VERBOSE set, the message is printed (to see why inputs are refused).
inline void check_message(const std::exception& e) {
  const std::string_view m = e.what();
  static const bool verbose = std::getenv("AEROROM_FUZZ_VERBOSE") != nullptr;
  if (verbose) std::fprintf(stderr, "refused: %.*s\n", static_cast<int>(m.size()), m.data());
  if (m.empty()) finding("empty error message");
  if (m.size() > 4096) finding("error message longer than 4 KiB", m);
  for (unsigned char ch : m)
    if ((ch < 0x20 && ch != '\n') || ch == 0x7f) finding("raw control character in an error message", m);
}

inline void check_finite(const std::vector<double>& v, std::string_view what) {
  for (double x : v)
    if (!std::isfinite(x)) finding("non-finite value accepted", what);
}

}  // namespace aerorom::fuzz
