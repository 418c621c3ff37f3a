// Shared pieces of the thin CLI: every subcommand lives in its own cmd_<name>.cpp, binds an
// options struct of the library, calls the library, and prints the Summary.
#pragma once
#include <CLI/CLI.hpp>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

namespace aerorom::cli {

/// Flags every subcommand has.
struct Common {
  bool json = false;   // --json: machine-readable summary on stdout
  bool quiet = false;  // --quiet: no progress on stderr
};

/// setup(sub, common) adds options to `sub` and returns the function that runs the command
/// (returns the process exit code). Exceptions of type aerorom::Error become a one-line
/// message on stderr (and {"status":"error",...} on stdout with --json) and exit code 1.
using Setup = std::function<std::function<int()>(CLI::App& sub, const Common& common)>;

/// Called from a static initialiser in each cmd_<name>.cpp:
///   static const bool reg = aerorom::cli::register_command("ingest", "...", setup);
bool register_command(const std::string& name, const std::string& help, Setup setup);

/// Print a JSON document on stdout (pretty, one trailing newline).
void print_json(const nlohmann::json& j);

/// Show progress only when stderr is a terminal or AEROROM_PROGRESS=1, and not --quiet.
bool show_progress(const Common& c);

}  // namespace aerorom::cli
