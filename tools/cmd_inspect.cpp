// `aerorom inspect FILE.h5`: readable summary of a spectra or model file.
#include <cstdio>

#include "aerorom/error.hpp"
#include "aerorom/inspect.hpp"
#include "cli.hpp"

namespace {
struct Options {
  std::string file;
};
const bool registered = aerorom::cli::register_command(
    "inspect", "Summarise a spectra (ingest) or model (fit) file: grid, weak points, errors",
    [](aerorom::cli::Command& sub, const aerorom::cli::Common& c) {
      auto o = std::make_shared<Options>();
      sub.add_option("file", o->file, "aerorom .h5 file")->required();
      return [o, &c]() {
        auto fmt = aerorom::file_format(o->file);
        aerorom::InspectReport r;
        if (fmt.rfind("aerorom-spectra/", 0) == 0) r = aerorom::inspect_spectra(o->file);
        else if (fmt.rfind("aerorom-model/", 0) == 0) r = aerorom::inspect_model(o->file);
        else
          throw aerorom::InputError(o->file, "root attribute 'format'",
                                    "\"" + fmt + "\" is not a file aerorom can inspect");
        if (c.json) aerorom::cli::print_json(nlohmann::json::parse(r.json));
        else std::fputs(r.text.c_str(), stdout);
        return 0;
      };
    });
}  // namespace
