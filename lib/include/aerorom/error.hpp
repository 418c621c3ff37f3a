// Errors: every failure on bad input names the file and the line or field, and what was expected.
#pragma once
#include "aerorom/api.h"
#include <stdexcept>
#include <string>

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

}  // namespace aerorom
