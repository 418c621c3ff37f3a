// Driving gnuplot (Debian gnuplot-nox: terminals svg and pngcairo): find it, run a script.
#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

#include <fmt/format.h>

#include "aerorom/error.hpp"
#include "aerorom/report.hpp"

extern char** environ;

namespace aerorom {
namespace {
bool executable(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(p.c_str(), X_OK) == 0;
}
std::string quote_gp(const std::string& s) {  // gnuplot single-quoted string: '' escapes '
  std::string o = "'";
  for (char c : s) o += c == '\'' ? std::string("''") : std::string(1, c);
  return o + "'";
}
}  // namespace

std::string find_gnuplot(const std::string& name) {
  if (name.find('/') != std::string::npos) {
    if (executable(name)) return name;
  } else if (const char* path = std::getenv("PATH")) {
    std::istringstream is(path);
    for (std::string dir; std::getline(is, dir, ':');) {
      const std::string p = (dir.empty() ? std::string(".") : dir) + "/" + name;
      if (executable(p)) return p;
    }
  }
  throw Error(fmt::format("gnuplot not found ({}): apt-get install gnuplot-nox", name));
}

void run_gnuplot(const std::string& gnuplot, const std::string& dir, const std::string& script,
                 const std::string& log_path) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  const std::string cd = "cd " + quote_gp(dir);
  std::vector<std::string> args{gnuplot, "-e", cd, script};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, gnuplot.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw Error(fmt::format("cannot start {}: error {}", gnuplot, rc));
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw Error(fmt::format("waiting for {} failed", gnuplot));
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::ifstream f(log_path);
    std::stringstream ss;
    ss << f.rdbuf();
    std::string log = ss.str();
    if (log.size() > 800) log = "..." + log.substr(log.size() - 800);
    throw Error(fmt::format("gnuplot failed on {} (exit {}); its output ({}):\n{}", script,
                            WIFEXITED(status) ? WEXITSTATUS(status) : -1, log_path, log));
  }
}

}  // namespace aerorom
