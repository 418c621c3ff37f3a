// Internal: the report machinery shared by the report pages (validate, rotor control): HTML
// escaping, gnuplot labels through the core sanitiser, the gnuplot script of a report's plots and
// the staged report directory swapped in at the end.
#pragma once
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "aerorom/error.hpp"
#include "aerorom/safety.hpp"

namespace aerorom::report {
namespace fs = std::filesystem;

// Longest user string put into a plot title (characters).
inline constexpr std::size_t kMaxLabel = 100;

inline std::string html_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&#39;"; break;
      default: o += c;
    }
  }
  return o;
}

// A user string made inert for a gnuplot script: the one sanitiser for user strings (control
// characters, newlines included, quotes, backslashes and invalid UTF-8 escaped; at most kMaxLabel
// bytes), then as a single-quoted literal ('' stands for '; a backslash is literal there).
inline std::string gnuplot_label(const std::string& s) {
  std::string o = "'";
  for (char c : sanitized(s, kMaxLabel)) o += c == '\'' ? std::string("''") : std::string(1, c);
  return o + "'";
}

// The plots of a report, one gnuplot body each, rendered to one format (PNG, or SVG); split into
// `parts` scripts data/plots_<i>.gp that gnuplot processes draw at once, and plots.gp that loads
// them all (to redraw the report's plots by hand).
struct PlotScript {
  bool svg = false;
  std::vector<std::string> chunks;
  const char* ext() const { return svg ? ".svg" : ".png"; }
  // Writes the scripts into `out` and returns the part scripts' paths relative to it.
  std::vector<std::string> write(const fs::path& out, std::size_t parts) const {
    parts = std::max<std::size_t>(1, std::min(parts, chunks.size()));
    std::vector<std::string> text(parts), names;
    for (std::size_t i = 0; i < chunks.size(); ++i) text[i % parts] += chunks[i];
    std::string all;
    for (std::size_t p = 0; p < parts; ++p) {
      names.push_back(fmt::format("data/plots_{}.gp", p + 1));
      write_text_safely((out / names.back()).string(), text[p]);
      all += fmt::format("load '{}'\n", names.back());
    }
    write_text_safely((out / "plots.gp").string(), all);
    return names;
  }
  void add(const std::string& name, int w, int h, const std::string& body) {
    if (svg)
      chunks.push_back(fmt::format(
          "reset\nset terminal svg size {},{} dynamic noenhanced font 'Helvetica,12' background rgb 'white'\n"
          "set output 'plots/{}.svg'\n{}\nunset multiplot\nset output\n",
          w, h, name, body));
    else
      chunks.push_back(
          fmt::format("reset\nset terminal pngcairo size {},{} noenhanced font 'Helvetica,10' background rgb 'white'\n"
                      "set output 'plots/{}.png'\n{}\nunset multiplot\nset output\n",
                      w, h, name, body));
  }
};

// The report directory: written aside (a fresh sibling directory) and swapped in by commit(), so
// a failing validate leaves the previous report untouched; the aside directory is removed on
// every error path. Only the report's own entries are replaced in an existing directory (other
// files there stay); entries of the previous report that the new one lacks are removed.
class StagedReport {
 public:
  explicit StagedReport(const fs::path& final_dir) : final_(final_dir) {
    if (!final_.has_filename()) final_ = final_.parent_path();  // "report/" -> "report"
    std::error_code ec;
    if (fs::exists(final_, ec) && !fs::is_directory(final_, ec))
      throw Error(fmt::format("the report directory {} exists and is not a directory", final_.string()));
    fs::path parent = final_.parent_path();
    if (parent.empty()) parent = ".";
    fs::create_directories(parent, ec);
    std::string leaf = final_.filename().string();
    leaf.insert(0, 1, '.');
    leaf += ".partial-XXXXXX";
    std::string tmpl = (parent / leaf).string();
    if (!::mkdtemp(tmpl.data()))
      throw Error(fmt::format("cannot create a directory beside {}: {}", final_.string(), std::strerror(errno)));
    tmp_ = tmpl;
    const ::mode_t mask = ::umask(0);  // mkdtemp's 0700 -> the usual directory mode
    ::umask(mask);
    ::chmod(tmp_.c_str(), 0777 & ~mask);
  }
  StagedReport(const StagedReport&) = delete;
  StagedReport& operator=(const StagedReport&) = delete;
  ~StagedReport() {
    std::error_code ec;
    if (!tmp_.empty()) fs::remove_all(tmp_, ec);
  }
  const fs::path& dir() const { return tmp_; }
  void commit() {
    std::error_code ec;
    if (!fs::exists(final_, ec)) {
      fs::rename(tmp_, final_);
      tmp_.clear();
      return;
    }
    // index.html last: it is present only with the rest of its report
    // (gnuplot.log: written by earlier versions)
    for (const char* e : {"data", "plots", "plots.gp", "gnuplot.log", "metrics.json", "runs.html", "index.html"}) {
      const fs::path src = tmp_ / e, dst = final_ / e;
      if (!fs::exists(src, ec)) {
        fs::remove_all(dst, ec);  // stale: the new report has no such entry
        continue;
      }
      if (fs::is_directory(dst, ec) && fs::is_directory(src, ec) &&
          ::renameat2(AT_FDCWD, src.c_str(), AT_FDCWD, dst.c_str(), RENAME_EXCHANGE) == 0)
        continue;  // the old entry is now in tmp_, removed below
      if (fs::exists(dst, ec) && fs::is_directory(dst, ec)) fs::remove_all(dst);
      fs::rename(src, dst);
    }
    fs::remove_all(tmp_, ec);
    tmp_.clear();
  }

 private:
  fs::path final_, tmp_;
};

/// A linked, lazily loaded figure of plot `p` (relative, without extension) with caption `cap`.
inline void html_figure(std::string& h, const std::string& p, const std::string& ext, const std::string& cap, int w) {
  h += fmt::format(
      "<figure><a href=\"{0}{1}\"><img src=\"{0}{1}\" loading=\"lazy\" width=\"{3}\" alt=\"{2}\"></a>"
      "<figcaption>{2}</figcaption></figure>\n",
      html_escape(p), ext, html_escape(cap), w);
}

/// The page head (title escaped, the report's inline CSS) and foot (version, time) of a report page.
std::string html_head(const std::string& title);
std::string html_foot();

}  // namespace aerorom::report
