// The non-template part of the options tables (aerorom/options.hpp): value and range texts and
// the range check.
#include "aerorom/options.hpp"

#include <cmath>

#include <fmt/format.h>

#include "aerorom/error.hpp"

namespace aerorom {

std::string to_string(const OptionValue& v) {
  struct {
    std::string operator()(std::monostate) const { return "unset"; }
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(long long i) const { return fmt::format("{}", i); }
    std::string operator()(double d) const { return fmt::format("{:g}", d); }
    std::string operator()(const std::string& s) const { return s.empty() ? "\"\"" : s; }
  } text;
  return std::visit(text, v);
}

std::string to_string(const OptionRange& r) {
  const bool lo = std::isfinite(r.lower), hi = std::isfinite(r.upper);
  if (!lo && !hi) return "any";
  if (lo && !hi) return fmt::format("{} {:g}", r.lower_open ? ">" : ">=", r.lower);
  if (!lo) return fmt::format("{} {:g}", r.upper_open ? "<" : "<=", r.upper);
  return fmt::format("{}{:g}, {:g}{}", r.lower_open ? "(" : "[", r.lower, r.upper, r.upper_open ? ")" : "]");
}

void check_option_value(std::string_view where, std::string_view name, const OptionValue& v, const OptionRange& r,
                        const std::vector<std::string_view>& choices) {
  auto fail = [&](const std::string& expected) {
    throw InputError("", std::string(where), fmt::format("{} = {}; expected {}", name, to_string(v), expected));
  };
  if (const auto* s = std::get_if<std::string>(&v)) {
    if (choices.empty()) return;
    for (auto c : choices)
      if (c == *s) return;
    std::string list;
    for (auto c : choices) list += (list.empty() ? "" : ", ") + std::string(c);
    fail("one of " + list);
  }
  double x = 0;
  if (const auto* d = std::get_if<double>(&v)) {
    x = *d;
    if (!std::isfinite(x)) fail("a finite number, " + to_string(r));
  } else if (const auto* i = std::get_if<long long>(&v)) {
    x = static_cast<double>(*i);
  } else {
    return;  // unset optional or flag
  }
  if (!r.contains(x)) fail(to_string(r));
}

}  // namespace aerorom
