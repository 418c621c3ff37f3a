#include "aerorom/types.hpp"

#include <fmt/format.h>

#include "aerorom/error.hpp"
#include "aerorom/safety.hpp"

namespace aerorom {

std::string_view name(Load l) { return kLoadNames.at(static_cast<std::size_t>(l)); }
std::string_view name(Motion m) { return kMotionNames.at(static_cast<std::size_t>(m)); }
std::string_view name(ControlSurfaceType c) { return kControlSurfaceNames.at(static_cast<std::size_t>(c)); }
std::string_view name(Status s) {
  switch (s) {
    case Status::ok: return "ok";
    case Status::warning: return "warning";
    case Status::error: return "error";
  }
  return "?";
}

std::optional<Load> parse_load(std::string_view s) {
  for (std::size_t i = 0; i < kLoadNames.size(); ++i)
    if (kLoadNames[i] == s) return static_cast<Load>(i);
  return std::nullopt;
}
std::optional<Motion> parse_motion(std::string_view s) {
  for (std::size_t i = 0; i < kMotionNames.size(); ++i)
    if (kMotionNames[i] == s) return static_cast<Motion>(i);
  return std::nullopt;
}
std::optional<ControlSurfaceType> parse_control_surface(std::string_view s) {
  for (std::size_t i = 0; i < kControlSurfaceNames.size(); ++i)
    if (kControlSurfaceNames[i] == s) return static_cast<ControlSurfaceType>(i);
  return std::nullopt;
}

static std::string compose(const std::string& file, const std::string& where, const std::string& problem) {
  std::string m = display_path(file);
  if (!where.empty()) m += (m.empty() ? "" : ": ") + where;
  if (!m.empty()) m += ": ";
  // safety net: whatever a caller put in, no control character but the line break reaches a
  // terminal, and no message exceeds 2000 bytes
  std::string out;
  for (char ch : m + problem) {
    const auto c = static_cast<unsigned char>(ch);
    if ((c < 0x20 && c != '\n') || c == 0x7F) out += fmt::format("\\x{:02x}", c);
    else out.push_back(ch);
  }
  if (out.size() > 2000) out = out.substr(0, 1980) + fmt::format("...({} bytes)", out.size());
  return out;
}

InputError::InputError(std::string file, std::string where, std::string problem)
    : Error(compose(file, where, problem)),
      file_(std::move(file)),
      where_(std::move(where)),
      problem_(std::move(problem)) {}

}  // namespace aerorom
