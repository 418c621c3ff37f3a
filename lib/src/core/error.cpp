// ErrorList and ErrorCollector: every independent problem of a pass reported at once.
#include <fmt/format.h>

#include "aerorom/error.hpp"

namespace aerorom {
namespace {

constexpr std::size_t kLineCap = 400;      // bytes of one listed problem
constexpr std::size_t kListBudget = 3600;  // bytes of all listed problems (what() stays under 4 KiB)

// One problem as a list entry: capped, continuation lines indented under it.
std::string entry(const std::string& p) {
  std::string s = p.size() > kLineCap ? p.substr(0, kLineCap - 20) + fmt::format("...({} bytes)", p.size()) : p;
  std::string out = "  ";
  for (char c : s) {
    out.push_back(c);
    if (c == '\n') out += "    ";
  }
  return out + "\n";
}

std::string compose(const std::vector<std::string>& problems) {
  const std::size_t n = problems.size();
  std::string body;
  std::size_t listed = 0;
  for (; listed < n && listed < ErrorList::kListed; ++listed) {
    std::string e = entry(problems[listed]);
    if (listed > 0 && body.size() + e.size() > kListBudget) break;
    body += e;
  }
  std::string head = n == 1 ? "1 problem:\n"
                            : fmt::format("{} problems{}:\n", n,
                                          listed < n ? fmt::format(" (the first {} listed)", listed) : "");
  std::string tail = listed < n ? fmt::format("  ... and {} more ({} problems in all)", n - listed, n) : "";
  if (tail.empty() && !body.empty()) body.pop_back();  // no trailing line break
  return head + body + tail;
}

}  // namespace

ErrorList::ErrorList(std::vector<std::string> problems) : Error(compose(problems)), problems_(std::move(problems)) {}

void ErrorCollector::add_current() {
  const std::exception_ptr cur = std::current_exception();
  try {
    throw;
  } catch (const ErrorList& e) {
    const bool was_empty = problems_.empty();
    for (const auto& p : e.problems())
      if (seen_.insert(p).second) problems_.push_back(p);
    if (was_empty && e.problems().size() == 1) first_ = cur;
  } catch (const Error& e) {
    if (seen_.insert(e.what()).second) {
      if (problems_.empty()) first_ = cur;
      problems_.emplace_back(e.what());
    }
  }
}

void ErrorCollector::throw_if_any() const {
  if (problems_.empty()) return;
  if (problems_.size() == 1 && first_) std::rethrow_exception(first_);
  throw ErrorList(problems_);
}

}  // namespace aerorom
