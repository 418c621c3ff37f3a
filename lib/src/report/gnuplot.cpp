// Driving gnuplot (Debian gnuplot-nox: terminals svg and pngcairo): find it, run a script.
//
// gnuplot has no switch that turns off its shell escapes (`system`, `!`, backquotes, `load "<"`).
// The scripts hold no user text but sanitised labels; in addition, on Linux, gnuplot runs under a
// seccomp filter that refuses to create processes (fork, vfork, clone without CLONE_THREAD;
// clone3 reports ENOSYS so that threads fall back to clone), so a shell escape cannot start a
// shell. Where the filter cannot be installed gnuplot runs without it.
#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#if defined(__linux__)
#include <linux/audit.h>
#include <linux/filter.h>
#include <linux/seccomp.h>
#include <sched.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#endif

#include <cerrno>
#include <cstddef>

#include <cstdlib>
#include <cstring>
#include <exception>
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

// In the child before exec: no new processes from here on (see the file comment). Returns false
// when the kernel or the architecture offers no filter.
bool forbid_processes() {
#if defined(__linux__) && (defined(__x86_64__) || defined(__aarch64__))
#if defined(__x86_64__)
  constexpr unsigned kArch = AUDIT_ARCH_X86_64;
#else
  constexpr unsigned kArch = AUDIT_ARCH_AARCH64;
#endif
  constexpr unsigned kNr = offsetof(struct seccomp_data, nr), kArchOff = offsetof(struct seccomp_data, arch);
  constexpr unsigned kArg0 = offsetof(struct seccomp_data, args);  // low word of args[0] (little endian)
  constexpr unsigned kAllow = SECCOMP_RET_ALLOW, kEperm = SECCOMP_RET_ERRNO | EPERM,
                     kEnosys = SECCOMP_RET_ERRNO | ENOSYS;
  struct sock_filter f[] = {
    BPF_STMT(BPF_LD | BPF_W | BPF_ABS, kArchOff),
    BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, kArch, 1, 0),
    BPF_STMT(BPF_RET | BPF_K, kAllow),  // another ABI: not filtered
    BPF_STMT(BPF_LD | BPF_W | BPF_ABS, kNr),
#if defined(__NR_fork)
    BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, __NR_fork, 0, 1),
    BPF_STMT(BPF_RET | BPF_K, kEperm),
#endif
#if defined(__NR_vfork)
    BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, __NR_vfork, 0, 1),
    BPF_STMT(BPF_RET | BPF_K, kEperm),
#endif
#if defined(__NR_clone3)
    BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, __NR_clone3, 0, 1),
    BPF_STMT(BPF_RET | BPF_K, kEnosys),
#endif
    BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, __NR_clone, 1, 0),
    BPF_STMT(BPF_RET | BPF_K, kAllow),
    BPF_STMT(BPF_LD | BPF_W | BPF_ABS, kArg0),
    BPF_JUMP(BPF_JMP | BPF_JSET | BPF_K, CLONE_THREAD, 0, 1),
    BPF_STMT(BPF_RET | BPF_K, kAllow),  // a thread
    BPF_STMT(BPF_RET | BPF_K, kEperm),  // a process
  };
  struct sock_fprog prog = {static_cast<unsigned short>(sizeof f / sizeof f[0]), f};
  if (::prctl(PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0) != 0) return false;
  return ::prctl(PR_SET_SECCOMP, SECCOMP_MODE_FILTER, &prog) == 0;
#else
  return false;
#endif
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

namespace {
// Starts gnuplot on `script` in `dir` (output to log_path) and returns its pid.
pid_t start_gnuplot(const std::string& gnuplot, const std::string& dir, const std::string& script,
                    const std::string& log_path) {
  const std::string cd = "cd " + quote_gp(dir);
  std::vector<std::string> args{gnuplot, "-e", cd, script};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  // Everything the child needs is prepared here: after fork it only makes system calls.
  const int in_fd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  const int log_fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (in_fd < 0 || log_fd < 0) {
    if (in_fd >= 0) ::close(in_fd);
    if (log_fd >= 0) ::close(log_fd);
    throw Error(fmt::format("cannot open {} for gnuplot's output", log_path));
  }
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(in_fd, 0);
    ::dup2(log_fd, 1);
    ::dup2(log_fd, 2);
    forbid_processes();
    ::execve(gnuplot.c_str(), argv.data(), environ);
    ::_exit(127);
  }
  ::close(in_fd);
  ::close(log_fd);
  if (pid < 0) throw Error(fmt::format("cannot start {}: {}", gnuplot, std::strerror(errno)));
  return pid;
}

// Waits for a gnuplot started by start_gnuplot; Error quoting the end of its log on failure.
void wait_gnuplot(pid_t pid, const std::string& gnuplot, const std::string& script, const std::string& log_path) {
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

}  // namespace

void run_gnuplot(const std::string& gnuplot, const std::string& dir, const std::string& script,
                 const std::string& log_path) {
  wait_gnuplot(start_gnuplot(gnuplot, dir, script, log_path), gnuplot, script, log_path);
}

void run_gnuplot_all(const std::string& gnuplot, const std::string& dir, const std::vector<std::string>& scripts,
                     const std::vector<std::string>& log_paths) {
  if (scripts.size() != log_paths.size()) throw Error("run_gnuplot_all: one log per script");
  std::vector<pid_t> pids;
  std::exception_ptr first;
  for (std::size_t i = 0; i < scripts.size(); ++i) {
    try {
      pids.push_back(start_gnuplot(gnuplot, dir, scripts[i], log_paths[i]));
    } catch (...) {
      first = std::current_exception();
      break;
    }
  }
  for (std::size_t i = 0; i < pids.size(); ++i) {  // every started gnuplot is waited for
    try {
      wait_gnuplot(pids[i], gnuplot, scripts[i], log_paths[i]);
    } catch (...) {
      if (!first) first = std::current_exception();
    }
  }
  if (first) std::rethrow_exception(first);
}

}  // namespace aerorom
