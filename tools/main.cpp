// aerorom: one binary, subcommands registered by tools/cmd_*.cpp.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <vector>

#include "aerorom/error.hpp"
#include "aerorom/safety.hpp"
#include "cli.hpp"

namespace aerorom::cli {
namespace {
struct Entry {
  std::string name, help;
  Setup setup;
};
std::vector<Entry>& registry() {
  static std::vector<Entry> r;
  return r;
}
}  // namespace

bool register_command(const std::string& name, const std::string& help, Setup setup) {
  registry().push_back({name, help, std::move(setup)});
  return true;
}

void print_json(const nlohmann::json& j) { std::cout << j.dump(2) << "\n"; }

bool show_progress(const Common& c) {
  if (c.quiet) return false;
  const char* e = std::getenv("AEROROM_PROGRESS");
  if (e) return std::string(e) == "1";
  return isatty(fileno(stderr));
}

}  // namespace aerorom::cli

int main(int argc, char** argv) {
  using namespace aerorom::cli;
  CLI::App app{"aerorom: unsteady aerodynamic ROMs from CFD time histories (version " AEROROM_VERSION ")"};
  app.set_version_flag("--version", std::string(AEROROM_VERSION));
  app.require_subcommand(1);
  struct Bound {
    CLI::App* sub;
    std::unique_ptr<Common> common;
    std::function<int()> run;
  };
  std::vector<Bound> bound;
  auto& reg = registry();
  std::sort(reg.begin(), reg.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  for (auto& e : reg) {
    auto* sub = app.add_subcommand(e.name, e.help);
    auto common = std::make_unique<Common>();
    sub->add_flag("--json", common->json, "Print a machine-readable summary on stdout");
    sub->add_flag("-q,--quiet", common->quiet, "No progress output on stderr");
    auto run = e.setup(*sub, *common);
    bound.push_back({sub, std::move(common), std::move(run)});
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  for (auto& b : bound) {
    if (!b.sub->parsed()) continue;
    try {
      const aerorom::InputScope inputs;  // no output of this command may replace one of its inputs
      return b.run();
    } catch (const aerorom::Error& e) {
      std::fprintf(stderr, "aerorom %s: error: %s\n", b.sub->get_name().c_str(), e.what());
      if (b.common->json) print_json({{"status", "error"}, {"message", e.what()}});
      return 1;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "aerorom %s: internal error: %s\n", b.sub->get_name().c_str(), e.what());
      if (b.common->json) print_json({{"status", "error"}, {"message", e.what()}});
      return 3;
    }
  }
  return 2;
}
