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

constexpr double kPenaltyGain = 10.0;       // pole-distinctness penalty, x sqrt(2 initial cost)
// Starting parameters are kept within sigmoid(+-kStartParam) = 2 % .. 98 % of the log pole range.
constexpr double kStartParam = 3.9;
// Consecutive refined poles closer than this x min_pole_ratio are reported as pressed together.
constexpr double kPressedRatio = 1.1;
// Refinement iterations of a pole set reduced by a merge (it starts next to the full set's optimum).
constexpr int kMergeIterations = 50;
// Cost allowance of a merge relative to the data's weighted energy (0.5 |W Y|^2): round-off of
// exact fits, where the costs before and after are both ~0.
constexpr double kMergeRoundoff = 1e-24;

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

struct PoleSetResult {
  std::vector<double> poles;
  double initial_cost = 0, final_cost = 0;
  int iterations = 0;
  std::string termination;
  bool kept_start = false;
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
    detail::parallel_for(parts_.size(), threads_, [&](std::size_t i) {
      double* j[] = {jac && jac[0] ? jac[0] + static_cast<std::ptrdiff_t>(offset_[i]) * n : nullptr};
      ok[i] = parts_[i]->Evaluate(par, res + offset_[i], jac ? j : nullptr);
    }, [](std::size_t, std::size_t) {});
    return std::all_of(ok.begin(), ok.end(), [](char v) { return v != 0; });
  }

 private:
  std::vector<std::unique_ptr<ceres::CostFunction>> parts_;
  std::vector<int> offset_;
  int threads_;
};

/// Refine one pole set over the given points (grid sharing: all points; point sharing: one).
PoleSetResult refine(const Setup& S, const std::vector<const Point*>& pts, std::vector<double> g0,
                     const FitOptions& o, int threads, bool report = false) {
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
  ceres::Solver::Summary sum;
  ceres::Solve(so, &problem, &sum);
  r.iterations = static_cast<int>(sum.iterations.size()) - 1;
  r.termination = ceres::TerminationTypeToString(sum.termination_type);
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
  const std::string pair = fmt::format("near-duplicate poles {:.4g} and {:.4g} (ratio {:.3f}, below merge_pole_ratio = {:g})",
                                       m.pole_a, m.pole_b, m.ratio, tol);
  if (m.merged)
    return fmt::format("{} merged into {:.4g}: {} -> {} poles, cost {:.6g} -> {:.6g} (within merge_cost_factor = {:g}); "
                       "the pole count used is {}",
                       pair, m.kept_pole, m.poles_before, m.poles_before - 1, m.cost_before, m.cost_after,
                       o.merge_cost_factor, m.poles_before - 1);
  return fmt::format("{} both kept: with one of them dropped (coefficients re-projected, poles refined) the cost rises "
                     "{:.6g} -> {:.6g}, above merge_cost_factor = {:g} x; the data use both",
                     pair, m.cost_before, m.cost_after, o.merge_cost_factor);
}

// Near-duplicate poles of a refined set: the closest consecutive pair below the merge ratio loses
// the pole whose removal raises the projected cost least; the reduced set, refined briefly,
// replaces the set when its cost is within merge_cost_factor (and not above the start's cost).
// Repeated while pairs merge; each attempt is recorded.
void merge_near_duplicates(const Setup& S, const std::vector<const Point*>& pts, PoleSetResult& r, const FitOptions& o,
                           std::vector<FitSummary::PoleMerge>& merges, std::vector<std::string>& notes) {
  const double tol = o.merge_pole_ratio > 0 ? o.merge_pole_ratio : kPressedRatio * o.min_pole_ratio;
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
      if (std::isfinite(cost) && cost < projected) projected = cost, reduced = std::move(c), kept = g[drop == j ? j - 1 : j];
    }
    if (reduced.empty()) return;
    FitOptions brief = o;
    brief.max_iterations = std::min(o.max_iterations, kMergeIterations);
    const PoleSetResult rr = refine(S, pts, reduced, brief, std::max(1, o.threads));
    FitSummary::PoleMerge m{g[j - 1], g[j], ratio, kept, r.final_cost, rr.final_cost, static_cast<int>(g.size()), false};
    m.merged = rr.final_cost <= o.merge_cost_factor * r.final_cost + allowance && rr.final_cost <= r.initial_cost + allowance;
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
std::vector<std::vector<double>> start_sets(const Setup& S, int n, const std::vector<double>& given, const FitOptions& o) {
  const double kmin = S.k.front(), kmax = S.k.back();
  std::vector<std::vector<double>> sets;
  if (!given.empty()) {
    sets.push_back(given);
  } else {
    sets.push_back(bode_poles(n, kmin, kmax));
    if (o.restarts && o.refine && n > 1)
      for (const auto& [lo, hi] : {std::pair{kmin, kmax}, std::pair{kmin / 2, 2 * kmax}}) {
        std::vector<double> g(static_cast<std::size_t>(n));
        for (int j = 0; j < n; ++j) g[static_cast<std::size_t>(j)] = lo * std::pow(hi / lo, static_cast<double>(j) / (n - 1));
        sets.push_back(std::move(g));
      }
  }
  for (auto& g0 : sets) {
    for (double& v : g0) v = std::clamp(v, S.gmin, S.gmax);
    std::sort(g0.begin(), g0.end());
    for (std::size_t j = 1; j < g0.size(); ++j)
      if (g0[j] < g0[j - 1] * o.min_pole_ratio) {
        if (!given.empty())
          throw Error(fmt::format("fit options: initial poles {} are closer than the minimum ratio {:g} (min_pole_ratio)",
                                  klist(g0), o.min_pole_ratio));
        g0[j] = g0[j - 1] * o.min_pole_ratio;  // after clamping to a bound
      }
  }
  return sets;
}

// The shared refinement over the whole grid from every start set; the lowest final cost wins.
PoleSetResult refine_grid(const Setup& S, const std::vector<std::vector<double>>& sets, const FitOptions& o) {
  std::vector<const Point*> pts;
  for (const auto& P : S.points) pts.push_back(&P);
  PoleSetResult best;
  for (std::size_t i = 0; i < sets.size(); ++i) {
    PoleSetResult r = refine(S, pts, sets[i], o, std::max(1, o.threads), true);
    if (i == 0) {
      best = r;
    } else if (r.final_cost < best.final_cost) {
      r.initial_cost = best.initial_cost;  // reported from the first (Bode) start
      r.iterations += best.iterations;
      best = r;
    } else {
      best.iterations += r.iterations;
    }
  }
  return best;
}

// Consecutive poles held apart by the distinctness penalty only.
void report_pressed(const std::vector<double>& g, const FitOptions& o, std::vector<std::string>& notes) {
  for (std::size_t j = 1; j < g.size(); ++j)
    if (g[j] < g[j - 1] * o.min_pole_ratio * kPressedRatio) {
      notes.push_back(fmt::format("refined poles {:.4g} and {:.4g} are pressed together (ratio {:.3f}, minimum "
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
          "pole {:.4g} is pressed against {} = {:g}: the data ask for a {} lag (with it at {:.4g} the cost falls {:.2g} %); "
          "{}",
          g[j], bound, lo ? S.gmin : S.gmax, lo ? "slower" : "faster", beyond, 100 * drop,
          lo ? fmt::format("a lower gamma_min frees it, at the price of a lag settling over ~1/gamma = {:.0f} semichords "
                           "(slow poles with opposite residues act as a step between Q(0) and the lowest data k)",
                           1 / beyond)
             : "a higher gamma_max frees it; above the data band such a pole acts as a second C1-like term"));
    else
      notes.push_back(fmt::format("pole {:.4g} sits at {} = {:g} without the data pulling it there (moved to {:.4g} the "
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
  PoleSetResult gr = refine_grid(S, sets, o);
  if (o.progress) o.progress(static_cast<std::size_t>(o.max_iterations), static_cast<std::size_t>(o.max_iterations), fmt::format("refining {} poles", n));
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
    if (gr.kept_start) t.warnings.push_back("the refinement ended above the initial cost; the initial poles were kept");
    if (t.merges.empty() || t.merges.back().merged) report_pressed(gr.poles, o, t.notes);  // else the merge note says why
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
  detail::parallel_for(ng, o.threads, [&](std::size_t i) { res[i] = refine(S, groups[i], gr.poles, o, 1); },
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
    t.warnings.push_back(fmt::format("at {} grid point(s) the refinement ended above the initial cost; the initial poles were kept", kept));
  return t;
}

}  // namespace aerorom::fitting
