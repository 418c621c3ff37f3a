// `aerorom version`: software and file-format versions (handy for bug reports and scripts).
#include "cli.hpp"

#include <cstdio>

namespace {
const bool registered = aerorom::cli::register_command(
    "version", "Print the software and file-format versions",
    [](aerorom::cli::Command&, const aerorom::cli::Common& c) {
      return [&c]() {
        nlohmann::json j{{"status", "ok"},
                         {"software", "aerorom " AEROROM_VERSION},
                         {"formats", {"aerorom-case/1", "aerorom-spectra/1", "aerorom-model/1"}}};
        if (c.json) aerorom::cli::print_json(j);
        else std::printf("aerorom %s (aerorom-case/1, aerorom-spectra/1, aerorom-model/1)\n", AEROROM_VERSION);
        return 0;
      };
    });
}  // namespace
