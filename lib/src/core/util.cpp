#include "core/util.hpp"

#include <chrono>
#include <ctime>

namespace aerorom::detail {

std::string now_utc_iso8601() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string delta_units(const std::string& control_surface) {
  return control_surface == "plain_flap" ? "deg" : control_surface == "microflap" ? "c" : "1";
}

}  // namespace aerorom::detail
