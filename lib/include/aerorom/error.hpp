// Errors: every failure on bad input names the file and the line or field, and what was expected.
#pragma once
#include "aerorom/api.h"
#include <cstddef>
#include <exception>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace aerorom {

/// Base error of the library. what() is a complete, user-facing sentence.
class AEROROM_API Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Bad input data: file (and line / field when known) + what was wrong + what was expected.
class AEROROM_API InputError : public Error {
 public:
  InputError(std::string file, std::string where, std::string problem);
  const std::string& file() const { return file_; }
  const std::string& where() const { return where_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string file_, where_, problem_;
};

/// Numerical failure the user must act on (rank-deficient motions, fit that cannot be done, ...).
class AEROROM_API NumericError : public Error {
 public:
  using Error::Error;
};

/// Several independent problems found in one pass (every run of a manifest, every item of a
/// parallel loop), as a compiler reports them: problems() holds each message in the order found;
/// what() lists the first kListed of them (each capped, the whole under 4 KiB) and the total.
class AEROROM_API ErrorList : public Error {
 public:
  static constexpr std::size_t kListed = 20;
  explicit ErrorList(std::vector<std::string> problems);
  const std::vector<std::string>& problems() const { return problems_; }

 private:
  std::vector<std::string> problems_;
};

/// Gathers the aerorom::Error of independent steps instead of stopping at the first. Exceptions
/// that are not aerorom::Error (internal errors) are never gathered: they pass through.
class AEROROM_API ErrorCollector {
 public:
  /// Records the aerorom::Error being handled (call inside a catch block; rethrows anything else).
  /// An ErrorList adds each of its problems; a message already recorded is not added twice.
  void add_current();
  /// Runs f(); records the aerorom::Error it throws. Returns true when f() succeeded.
  template <class F>
  bool attempt(F&& f) {
    try {
      f();
      return true;
    } catch (const Error&) {
      add_current();
      return false;
    }
  }
  bool empty() const { return problems_.empty(); }
  std::size_t size() const { return problems_.size(); }
  const std::vector<std::string>& problems() const { return problems_; }
  /// Nothing recorded: returns. One problem: rethrows it unchanged (its type kept, e.g.
  /// InputError). Several: throws an ErrorList of them all.
  void throw_if_any() const;

 private:
  std::vector<std::string> problems_;
  std::set<std::string> seen_;
  std::exception_ptr first_;
};

}  // namespace aerorom
