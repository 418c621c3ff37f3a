// JSON of an options table's values (internal: the public options header stays free of JSON).
#pragma once
#include <nlohmann/json.hpp>

#include "aerorom/options.hpp"

namespace aerorom {

inline nlohmann::json to_json(const OptionValue& v) {
  struct {
    nlohmann::json operator()(std::monostate) const { return nullptr; }
    nlohmann::json operator()(bool b) const { return b; }
    nlohmann::json operator()(long long i) const { return i; }
    nlohmann::json operator()(double d) const { return d; }
    nlohmann::json operator()(const std::string& s) const { return s; }
  } j;
  return std::visit(j, v);
}

/// {"name": value, ...} of every option of `o` (an unset optional is null).
template <class O>
nlohmann::json options_json(const OptionTable<O>& table, const O& o) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [name, value] : option_values(table, o)) j[std::string(name)] = to_json(value);
  return j;
}

}  // namespace aerorom
