// Pole refinement of the Roger fit (design §4): Ceres over the shared pole set of the grid, or a
// warm-started set per grid point refined in parallel.
#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <memory>
#include <vector>

#include "aerorom/error.hpp"
#include "core/parallel.hpp"
#include "rfa/fit_setup.hpp"

namespace aerorom::fitting {
namespace {

constexpr double kPenaltyGain = 10.0;  // pole-distinctness penalty, x sqrt(2 initial cost)
// Starting parameters are kept within sigmoid(+-kStartParam) = 2 % .. 98 % of the log pole range.
constexpr double kStartParam = 3.9;
// Consecutive refined poles closer than this x min_pole_ratio are reported as pressed together.
constexpr double kPressedRatio = FitOptions::kPressedRatio;
// Refinement iterations of a pole set reduced by a merge (it starts next to the full set's optimum).
constexpr int kMergeIterations = 50;
// Cost allowance of a merge relative to the data's weighted energy (0.5 |W Y|^2): round-off of
// exact fits, where the costs before and after are both ~0.
constexpr double kMergeRoundoff = 1e-24;
// A restart is stopped where every pole is within this distance in log gamma (0.1 %) of an earlier
// restart's optimum.
constexpr double kJoinLog = 1e-3;
// A refinement at the iteration limit is reported as stalled (flat cost) when its last kTailIterations
// lowered the cost by less than kStalledDrop (relative), else as still falling.
constexpr int kTailIterations = 20;
constexpr double kStalledDrop = 1e-3;

/// Reports Ceres iterations of the grid refinement as progress (done = iteration, total = limit).
struct ProgressCallback final : ceres::IterationCallback {
  const ProgressFn* fn;
  int total;
  std::string label;
  ProgressCallback(const ProgressFn* f, int t, std::string l) : fn(f), total(t), label(std::move(l)) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    (*fn)(static_cast<std::size_t>(s.iteration), static_cast<std::size_t>(total), label);
    return ceres::SOLVER_CONTINUE;
  }
};

/// Follows a refinement: the sorted log poles after each iteration (for the report of a refinement
/// stopped at the iteration limit), and stops a restart that has reached the optimum of an earlier
/// one, every pole within kJoinLog (in log gamma) of that optimum's: the rest of its path would only
/// repeat the earlier refinement's tail (on the sample grids the three starts end in one optimum).
struct TrackCallback final : ceres::IterationCallback {
  const Setup* S = nullptr;
  const std::vector<double>* p = nullptr;
  const std::vector<std::vector<double>>* optima = nullptr;  // log poles, sorted; may be null
  std::vector<std::vector<double>> path;                     // log poles per iteration
  int joined = -1;
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    std::vector<double> lg(p->size());
    for (std::size_t j = 0; j < lg.size(); ++j) lg[j] = S->log_gamma((*p)[j]);
    std::sort(lg.begin(), lg.end());
    path.push_back(lg);
    for (std::size_t i = 0; optima && i < optima->size(); ++i) {
      double d = 0;
      for (std::size_t j = 0; j < lg.size(); ++j) d = std::max(d, std::abs(lg[j] - (*optima)[i][j]));
      if (d < kJoinLog) {
        joined = static_cast<int>(i);
        return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
      }
    }
    return ceres::SOLVER_CONTINUE;
  }
};

// Why a refinement stopped at the iteration limit: how much its last kTailIterations lowered the
// cost and which pole moved most meanwhile.
std::string stall_report(const ceres::Solver::Summary& sum, const std::vector<std::vector<double>>& path) {
  const std::size_t m = sum.iterations.size();
  if (m < 2 || path.size() < 2) return "";
  const std::size_t tail = std::min<std::size_t>(kTailIterations, std::min(m, path.size()) - 1);
  const double c1 = sum.iterations[m - 1].cost, c0 = sum.iterations[m - 1 - tail].cost;
  const double drop = c1 > 0 ? (c0 - c1) / c1 : 0.0;
  const auto& a = path[path.size() - 1 - tail];
  const auto& b = path.back();
  std::size_t jm = 0;
  for (std::size_t j = 1; j < b.size(); ++j)
    if (std::abs(b[j] - a[j]) > std::abs(b[jm] - a[jm])) jm = j;
  const std::string moved = fmt::format("pole {:.4g} moved most ({:.2g} %)", std::exp(b[jm]),
                                        100 * std::expm1(std::abs(b[jm] - a[jm])));
  if (drop < kStalledDrop)
    return fmt::format(
        "over its last {} iterations the cost fell by {:.2g} % only and {}: the cost is flat along that "
        "direction (the data hardly determine it), so more iterations change the fit little",
        tail, 100 * drop, moved);
  return fmt::format("over its last {} iterations the cost still fell by {:.2g} % and {}: raise max_iterations", tail,
                     100 * drop, moved);
}

struct PoleSetResult {
  std::vector<double> poles;
  double initial_cost = 0, final_cost = 0;
  int iterations = 0;
  std::string termination;
  bool kept_start = false;
  int joined = -1;    // index of the earlier restart whose optimum this one reached (stopped there)
  std::string stall;  // at the iteration limit: why (stall_report)
};

/// The residuals of several points as one Ceres block, each point evaluated on a worker into its
/// own rows. Ceres then sums one block on one thread: its threaded evaluation sums per-thread
/// partial costs and gradients, whose grouping (and so the last bits of the result) would
/// depend on the thread count. A worker takes at least kPointsPerWorker points per evaluation
/// (fewer are not worth a thread's start); the result is the same for any number of workers.
class PointsCost final : public ceres::CostFunction {
 public:
  static constexpr int kPointsPerWorker = 6;
  PointsCost(const Setup& S, const std::vector<const Point*>& pts, int n, int threads)
      : threads_(std::clamp(static_cast<int>(pts.size()) / kPointsPerWorker, 1, std::max(1, threads))) {
    int rows = 0;
    for (auto* P : pts) {
      parts_.emplace_back(make_point_cost(S, *P, n));
      offset_.push_back(rows);
      rows += parts_.back()->num_residuals();
    }
    set_num_residuals(rows);
    mutable_parameter_block_sizes()->push_back(n);
  }
  bool Evaluate(double const* const* par, double* res, double** jac) const override {
    const int n = parameter_block_sizes()[0];
    std::vector<char> ok(parts_.size(), 0);
    detail::parallel_for(
        parts_.size(), threads_,
        [&](std::size_t i) {
          double* j[] = {jac && jac[0] ? jac[0] + static_cast<std::ptrdiff_t>(offset_[i]) * n : nullptr};
          ok[i] = parts_[i]->Evaluate(par, res + offset_[i], jac ? j : nullptr);
        },
        [](std::size_t, std::size_t) {});
    return std::all_of(ok.begin(), ok.end(), [](char v) { return v != 0; });
  }

 private:
  std::vector<std::unique_ptr<ceres::CostFunction>> parts_;
  std::vector<int> offset_;
  int threads_;
};

/// Refine one pole set over the given points (grid sharing: all points; point sharing: one).
PoleSetResult refine(const Setup& S, const std::vector<const Point*>& pts, std::vector<double> g0, const FitOptions& o,
                     int threads, bool report = false, const std::vector<std::vector<double>>* optima = nullptr) {
  PoleSetResult r;
  std::sort(g0.begin(), g0.end());
  for (auto* P : pts) r.initial_cost += data_cost(S, *P, g0);
  r.poles = g0;
  r.final_cost = r.initial_cost;
  if (!o.refine) {
    r.termination = "fixed poles";
    return r;
  }
  const int n = static_cast<int>(g0.size());
  std::vector<double> p(g0.size());
  // a start at a bound (where the parameterisation is flat) is moved inside it
  for (std::size_t j = 0; j < g0.size(); ++j) p[j] = std::clamp(S.to_param(g0[j]), -kStartParam, kStartParam);
  ceres::Problem problem;
  problem.AddResidualBlock(new PointsCost(S, pts, n, threads), nullptr, p.data());
  for (int j = 0; j < n; ++j) {
    problem.SetParameterLowerBound(p.data(), j, -kMaxParam);
    problem.SetParameterUpperBound(p.data(), j, kMaxParam);
  }
  if (n > 1) {
    const double w = kPenaltyGain * std::sqrt(2 * r.initial_cost) + 1e-12;
    problem.AddResidualBlock(make_distinct_cost(S, n, std::log(o.min_pole_ratio), w), nullptr, p.data());
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = o.max_iterations;
  so.function_tolerance = o.function_tolerance;
  so.parameter_tolerance = o.parameter_tolerance;
  so.gradient_tolerance = o.gradient_tolerance;
  so.num_threads = 1;  // the points' evaluation is parallel inside PointsCost
  so.logging_type = ceres::SILENT;
  std::unique_ptr<ProgressCallback> cb;
  if (report && o.progress) {
    cb = std::make_unique<ProgressCallback>(&o.progress, o.max_iterations, fmt::format("refining {} poles", n));
    so.callbacks.push_back(cb.get());
  }
  TrackCallback track;
  track.S = &S, track.p = &p, track.optima = optima;
  so.update_state_every_iteration = true;
  so.callbacks.push_back(&track);
  ceres::Solver::Summary sum;
  ceres::Solve(so, &problem, &sum);
  r.joined = track.joined;
  r.iterations = static_cast<int>(sum.iterations.size()) - 1;
  r.termination = ceres::TerminationTypeToString(sum.termination_type);
  if (sum.termination_type == ceres::NO_CONVERGENCE) r.stall = stall_report(sum, track.path);
  std::vector<double> g(g0.size());
  for (std::size_t j = 0; j < g.size(); ++j) g[j] = std::exp(S.log_gamma(p[j]));
  std::sort(g.begin(), g.end());
  double c = 0;
  bool finite = true;
  for (auto* P : pts) c += data_cost(S, *P, g);
  for (double v : g) finite = finite && std::isfinite(v);
  int accepted = 0;  // successful steps after iteration 0
  for (std::size_t i = 1; i < sum.iterations.size(); ++i) accepted += sum.iterations[i].step_is_successful;
  if (accepted > 0 && finite && std::isfinite(c) && c < r.initial_cost) {
    r.poles = g;
    r.final_cost = c;
  } else {
    r.kept_start = c > r.initial_cost || !finite || !std::isfinite(c);  // never end above the start
  }
  return r;
}

// The cost with every coefficient zero, 0.5 |Wr Y|^2 over the points: the scale of round-off.
double data_energy(const std::vector<const Point*>& pts) {
  double e = 0;
  for (auto* P : pts) e += 0.5 * P->Y.cwiseProduct(P->Wr).squaredNorm();
  return e;
}

std::string merge_note(const FitSummary::PoleMerge& m, double tol, const FitOptions& o) {
  const std::string pair = fmt::format(
      "near-duplicate poles {:.4g} and {:.4g} (ratio {:.3f}, below merge_pole_ratio = {:g})", m.pole_a, m.pole_b,
      m.ratio, tol);
  if (m.merged)
    return fmt::format(
        "{} merged into {:.4g}: {} -> {} poles, cost {:.6g} -> {:.6g} (within merge_cost_factor = {:g}); "
        "the pole count used is {}",
        pair, m.kept_pole, m.poles_before, m.poles_before - 1, m.cost_before, m.cost_after, o.merge_cost_factor,
        m.poles_before - 1);
  return fmt::format(
      "{} both kept: with one of them dropped (coefficients re-projected, poles refined) the cost rises "
      "{:.6g} -> {:.6g}, above merge_cost_factor = {:g} x; the data use both",
      pair, m.cost_before, m.cost_after, o.merge_cost_factor);
}

// Near-duplicate poles of a refined set: the closest consecutive pair below the merge ratio loses
// the pole whose removal raises the projected cost least; the reduced set, refined briefly,
// replaces the set when its cost is within merge_cost_factor (and not above the start's cost).
// Repeated while pairs merge; each attempt is recorded.
void merge_near_duplicates(const Setup& S, const std::vector<const Point*>& pts, PoleSetResult& r, const FitOptions& o,
                           std::vector<FitSummary::PoleMerge>& merges, std::vector<std::string>& notes) {
  const double tol = o.merge_pole_ratio_used();
  const std::size_t nmin = static_cast<std::size_t>(std::max(1, 2 * static_cast<int>(S.cons.size()) - 1));
  const double allowance = kMergeRoundoff * data_energy(pts);
  while (r.poles.size() > nmin) {
    const std::vector<double> g = r.poles;
    std::size_t j = 0;
    double ratio = tol;
    for (std::size_t i = 1; i < g.size(); ++i)
      if (g[i] / g[i - 1] < ratio) ratio = g[i] / g[i - 1], j = i;
    if (j == 0) return;
    std::vector<double> reduced;
    double projected = std::numeric_limits<double>::infinity(), kept = 0;
    for (std::size_t drop : {j - 1, j}) {
      std::vector<double> c = g;
      c.erase(c.begin() + static_cast<std::ptrdiff_t>(drop));
      double cost = 0;
      for (auto* P : pts) cost += data_cost(S, *P, c);
      if (std::isfinite(cost) && cost < projected)
        projected = cost, reduced = std::move(c), kept = g[drop == j ? j - 1 : j];
    }
    if (reduced.empty()) return;
    FitOptions brief = o;
    brief.max_iterations = std::min(o.max_iterations, kMergeIterations);
    const PoleSetResult rr = refine(S, pts, reduced, brief, std::max(1, o.threads));
    FitSummary::PoleMerge m{g[j - 1], g[j], ratio, kept, r.final_cost, rr.final_cost, static_cast<int>(g.size()),
                            false};
    m.merged = rr.final_cost <= o.merge_cost_factor * r.final_cost + allowance &&
               rr.final_cost <= r.initial_cost + allowance;
    merges.push_back(m);
    notes.push_back(merge_note(m, tol, o));
    if (!m.merged) return;
    r.poles = rr.poles;
    r.final_cost = rr.final_cost;
    r.iterations += rr.iterations;
  }
}

}  // namespace

// Initial pole sets: the given list, or the Bode poles and, with restarts, the poles log-spaced
// over the data band and over [kmin / 2, 2 kmax]; each clamped to the bounds and spread to the
// minimum ratio.
std::vector<std::vector<double>> start_sets(const Setup& S, int n, const std::vector<double>& given,
                                            const FitOptions& o) {
  const double kmin = S.k.front(), kmax = S.k.back();
  std::vector<std::vector<double>> sets;
  if (!given.empty()) {
    sets.push_back(given);
  } else {
    sets.push_back(bode_poles(n, kmin, kmax));
    if (o.restarts && o.refine && n > 1)
      for (const auto& [lo, hi] : {std::pair{kmin, kmax}, std::pair{kmin / 2, 2 * kmax}}) {
        std::vector<double> g(static_cast<std::size_t>(n));
        for (int j = 0; j < n; ++j)
          g[static_cast<std::size_t>(j)] = lo * std::pow(hi / lo, static_cast<double>(j) / (n - 1));
        sets.push_back(std::move(g));
      }
  }
  for (auto& g0 : sets) {
    for (double& v : g0) v = std::clamp(v, S.gmin, S.gmax);
    std::sort(g0.begin(), g0.end());
    for (std::size_t j = 1; j < g0.size(); ++j)
      if (g0[j] < g0[j - 1] * o.min_pole_ratio) {
        if (!given.empty())
          throw Error(
              fmt::format("fit options: initial poles {} are closer than the minimum ratio {:g} (min_pole_ratio)",
                          klist(g0), o.min_pole_ratio));
        g0[j] = g0[j - 1] * o.min_pole_ratio;  // after clamping to a bound
      }
  }
  return sets;
}

// What each start set of start_sets is, for the summary.
std::string start_label(std::size_t i, bool given) {
  if (given) return "pole_list";
  return i == 0 ? "Bode" : i == 1 ? "log-spaced over the data band" : "log-spaced over [kmin / 2, 2 kmax]";
}

// The restart kept: the lowest final cost, unless other restarts end within restart_cost_factor x
// that cost (plus round-off): then, among those, the smallest max relative error over the entries
// that steer the poles (ties: the lower cost). Fills `choice` with the reason.
std::size_t choose_restart(const std::vector<FitSummary::Restart>& rs, double allowance, const FitOptions& o,
                           std::string& choice) {
  std::size_t lowest = 0;  // a restart stopped at an earlier one's optimum is that one
  for (std::size_t i = 1; i < rs.size(); ++i)
    if (rs[i].joined < 0 && rs[i].final_cost < rs[lowest].final_cost) lowest = i;
  std::size_t chosen = lowest;
  const double limit = o.restart_cost_factor * rs[lowest].final_cost + allowance;
  for (std::size_t i = 0; i < rs.size(); ++i)
    if (rs[i].joined < 0 && rs[i].final_cost <= limit &&
        (rs[i].max_rel_error < rs[chosen].max_rel_error ||
         (rs[i].max_rel_error == rs[chosen].max_rel_error && rs[i].final_cost < rs[chosen].final_cost)))
      chosen = i;
  if (rs.size() == 1) choice = "one start";
  else if (chosen == lowest)
    choice = fmt::format(
        "start '{}': the lowest cost ({:.6g}); no other start within restart_cost_factor = {:g} x of it has a "
        "smaller max relative error",
        rs[chosen].start, rs[chosen].final_cost, o.restart_cost_factor);
  else
    choice = fmt::format(
        "start '{}': max relative error {:.3g} against {:.3g} of the lowest-cost start '{}', at cost {:.6g} "
        "within restart_cost_factor = {:g} x its {:.6g}",
        rs[chosen].start, rs[chosen].max_rel_error, rs[lowest].max_rel_error, rs[lowest].start, rs[chosen].final_cost,
        o.restart_cost_factor, rs[lowest].final_cost);
  return chosen;
}

// The shared refinement over the whole grid from every start set; the restart kept by
// choose_restart. Every restart is recorded in `restarts`.
PoleSetResult refine_grid(const Setup& S, const std::vector<std::vector<double>>& sets, bool given, const FitOptions& o,
                          std::vector<FitSummary::Restart>& restarts, std::string& choice) {
  std::vector<const Point*> pts;
  for (const auto& P : S.points) pts.push_back(&P);
  std::vector<PoleSetResult> res;
  restarts.clear();
  int iterations = 0;
  std::vector<std::vector<double>> optima;  // log poles of the converged restarts
  std::vector<std::size_t> optimum_of;      // their restart indices
  for (std::size_t i = 0; i < sets.size(); ++i) {
    res.push_back(refine(S, pts, sets[i], o, std::max(1, o.threads), true, &optima));
    const PoleSetResult& r = res.back();
    double mx = 0;
    for (auto* P : pts) mx = std::max(mx, point_steering_max_error(S, *P, r.poles));
    restarts.push_back({start_label(i, given), sets[i], r.poles, r.final_cost, mx, r.iterations, r.termination, false});
    if (r.joined >= 0) {
      const std::size_t j = optimum_of[static_cast<std::size_t>(r.joined)];
      restarts.back().joined = static_cast<int>(j);
      restarts.back().termination = fmt::format("stopped at the optimum of '{}'", restarts[j].start);
    } else if (r.termination == "CONVERGENCE") {
      std::vector<double> lg;
      for (double g : r.poles) lg.push_back(std::log(g));
      optima.push_back(std::move(lg));
      optimum_of.push_back(i);
    }
    iterations += r.iterations;
  }
  const std::size_t chosen = choose_restart(restarts, kMergeRoundoff * data_energy(pts), o, choice);
  restarts[chosen].chosen = true;
  PoleSetResult best = res[chosen];
  best.initial_cost = res.front().initial_cost;  // reported from the first (Bode) start
  best.iterations = iterations;
  return best;
}

// Consecutive poles held apart by the distinctness penalty only.
void report_pressed(const std::vector<double>& g, const FitOptions& o, std::vector<std::string>& notes) {
  for (std::size_t j = 1; j < g.size(); ++j)
    if (g[j] < g[j - 1] * o.min_pole_ratio * kPressedRatio) {
      notes.push_back(
          fmt::format("refined poles {:.4g} and {:.4g} are pressed together (ratio {:.3f}, minimum "
                      "min_pole_ratio = {:g}): the data determine fewer distinct poles; fewer poles fit "
                      "about as well",
                      g[j - 1], g[j], g[j] / g[j - 1], o.min_pole_ratio));
      return;
    }
}

// Why a refined pole sits at a bound: the cost with that pole moved kBeyondFactor past the bound
// (the others kept; the linear coefficients refitted) against the cost where it is. A drop (beyond
// round-off, kAskedDrop) means the data ask for a lag outside the bounds, held there by the bound;
// no drop means the pole is not determined by the data there. The drop's size is reported: on a
// grid whose cost is mostly model error a lag of a few entries moves the total little.
void report_at_bounds(const Setup& S, const std::vector<const Point*>& pts, const std::vector<double>& g,
                      std::vector<std::string>& notes) {
  constexpr double kBeyondFactor = 2.0, kAskedDrop = 1e-7;
  double c0 = 0;
  for (auto* P : pts) c0 += data_cost(S, *P, g);
  for (std::size_t j = 0; j < g.size(); ++j) {
    const bool lo = g[j] <= S.gmin * kAtBoundRatio, hi = g[j] >= S.gmax / kAtBoundRatio;
    if (!lo && !hi) continue;
    const double beyond = lo ? S.gmin / kBeyondFactor : S.gmax * kBeyondFactor;
    std::vector<double> moved = g;
    moved[j] = beyond;
    std::sort(moved.begin(), moved.end());
    double c1 = 0;
    for (auto* P : pts) c1 += data_cost(S, *P, moved);
    const double drop = c0 > 0 && std::isfinite(c1) ? (c0 - c1) / c0 : 0.0;
    const char* bound = lo ? "gamma_min" : "gamma_max";
    if (drop > kAskedDrop)
      notes.push_back(fmt::format(
          "pole {:.4g} is pressed against {} = {:g}: the data ask for a {} lag (with it at {:.4g} the cost falls "
          "{:.2g} %); "
          "{}",
          g[j], bound, lo ? S.gmin : S.gmax, lo ? "slower" : "faster", beyond, 100 * drop,
          lo ? fmt::format(
                   "a lower gamma_min frees it, at the price of a lag settling over ~1/gamma = {:.0f} semichords "
                   "(slow poles with opposite residues act as a step between Q(0) and the lowest data k)",
                   1 / beyond)
             : "a higher gamma_max frees it; above the data band such a pole acts as a second C1-like term"));
    else
      notes.push_back(
          fmt::format("pole {:.4g} sits at {} = {:g} without the data pulling it there (moved to {:.4g} the "
                      "cost changes by {:.2g} %): the data do not determine it; fewer poles fit about as well",
                      g[j], bound, lo ? S.gmin : S.gmax, beyond, 100 * std::abs(drop)));
  }
}

Trial run_order(const Setup& S, int n, const std::vector<double>& start, const FitOptions& o) {
  Trial t;
  t.n = n;
  const auto sets = start_sets(S, n, start, o);
  const std::vector<double>& g0 = sets.front();
  const std::size_t np = S.points.size();
  for (const auto& P : S.points) t.initial_max_error = std::max(t.initial_max_error, point_max_error(S, P, g0));
  PoleSetResult gr = refine_grid(S, sets, !start.empty(), o, t.restarts, t.restart_choice);
  if (o.progress)
    o.progress(static_cast<std::size_t>(o.max_iterations), static_cast<std::size_t>(o.max_iterations),
               fmt::format("refining {} poles", n));
  if (o.sharing == PoleSharing::grid) {
    std::vector<const Point*> pts;
    for (const auto& P : S.points) pts.push_back(&P);
    merge_near_duplicates(S, pts, gr, o, t.merges, t.notes);
    t.n = static_cast<int>(gr.poles.size());
    t.initial_poles = {g0};
    t.final_poles = {gr.poles};
    t.point_poles.assign(np, gr.poles);
    t.initial_cost = gr.initial_cost;
    t.final_cost = gr.final_cost;
    t.iterations = gr.iterations;
    t.termination = gr.termination;
    t.stall = gr.stall;
    if (gr.kept_start) t.warnings.push_back("the refinement ended above the initial cost; the initial poles were kept");
    if (t.merges.empty() || t.merges.back().merged)
      report_pressed(gr.poles, o, t.notes);  // else the merge note says why
    report_at_bounds(S, pts, gr.poles, t.notes);
    return t;
  }
  // Per-point sets start from the grid-refined set (a warm start: the grid optimum is close to
  // every point's), then each grid point (its groups of entries together) is refined on its own,
  // in parallel.
  std::vector<std::vector<const Point*>> groups(S.n_grid);
  for (const auto& P : S.points) groups[P.grid].push_back(&P);
  const std::size_t ng = groups.size();
  std::vector<PoleSetResult> res(ng);
  detail::parallel_for(
      ng, o.threads, [&](std::size_t i) { res[i] = refine(S, groups[i], gr.poles, o, 1); },
      [&](std::size_t, std::size_t d) {
        if (o.progress) o.progress(d, ng, fmt::format("refining {} poles per point", n));
      });
  std::vector<std::string> terms;
  int kept = 0;
  for (auto& r : res) {
    t.initial_poles.push_back(g0);
    t.final_poles.push_back(r.poles);
    t.final_cost += r.final_cost;
    t.iterations += r.iterations;
    kept += r.kept_start;
    if (std::find(terms.begin(), terms.end(), r.termination) == terms.end()) terms.push_back(r.termination);
  }
  for (const auto& P : S.points) t.point_poles.push_back(res[P.grid].poles);
  t.initial_cost = gr.initial_cost;
  t.iterations += gr.iterations;
  for (std::size_t i = 0; i < terms.size(); ++i) t.termination += (i ? "," : "") + terms[i];
  if (kept)
    t.warnings.push_back(fmt::format(
        "at {} grid point(s) the refinement ended above the initial cost; the initial poles were kept", kept));
  return t;
}

}  // namespace aerorom::fitting
