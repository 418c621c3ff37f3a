#include "core/util.hpp"

#include <fmt/format.h>

#include <chrono>
#include <ctime>

#include "aerorom/error.hpp"

namespace aerorom::detail {

std::string now_utc_iso8601() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string delta_units(ControlSurfaceType control_surface) {
  return control_surface == ControlSurfaceType::plain_flap  ? "deg"
         : control_surface == ControlSurfaceType::microflap ? "c"
                                                            : "1";
}

ControlSurfaceType read_control_surface(hid_t root, const std::string& path) {
  const auto text = h5::read_attr_string(root, "control_surface");
  if (!text) return ControlSurfaceType::none;
  const auto cs = parse_control_surface(*text);
  if (!cs)
    throw InputError(path, "root attribute 'control_surface'",
                     fmt::format("\"{}\" is not one of none, plain_flap, microflap", *text));
  return *cs;
}

}  // namespace aerorom::detail
