// Shape-preserving piecewise cubic Hermite interpolation (Fritsch-Carlson, as MATLAB pchip):
// R3.24-3.30 of the reference (docs/references.md), with the weighted harmonic mean for unequal spacing and
// one-sided three-point end slopes.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "aerorom/error.hpp"
#include "aerorom/schedule.hpp"

#if defined(__GNUC__) || defined(__clang__)
#define AEROROM_RESTRICT __restrict__
#define AEROROM_INLINE inline __attribute__((always_inline))
#define AEROROM_LAMBDA_INLINE __attribute__((always_inline))
#else
#define AEROROM_RESTRICT
#define AEROROM_INLINE inline
#define AEROROM_LAMBDA_INLINE
#endif
// The grid evaluation is compiled twice with GCC on x86-64 Linux, for the baseline ISA and for
// x86-64-v3 (AVX2 + FMA: 4 doubles per vector instead of 2), picked at load time by the CPU
// (ifunc). The kernels are always inlined so that each version gets them in its own ISA.
// FMA contraction changes the results only by rounding (the tests compare at 1e-12).
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__)
#define AEROROM_MULTIVERSION __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define AEROROM_MULTIVERSION
#endif

namespace aerorom {
namespace {

int sgn(double v) { return (v > 0) - (v < 0); }

/// Interior node between intervals of width h0 (before) and h1 (after) with divided
/// differences del0, del1: 0 unless both have the same strict sign, else the weighted harmonic
/// mean (w1 + w2) / d = w1 / del0 + w2 / del1, w1 = 2 h1 + h0, w2 = h1 + 2 h0.
inline double interior_slope(double h0, double h1, double del0, double del1) {
  if (sgn(del0) * sgn(del1) <= 0) return 0.0;
  const double w1 = 2 * h1 + h0, w2 = h1 + 2 * h0;
  return (w1 + w2) * del0 * del1 / (w1 * del1 + w2 * del0);
}

/// End node: one-sided three-point formula, shape-preserving (MATLAB pchipend). h0/del0 is the
/// interval at the end, h1/del1 its neighbour.
inline double end_slope(double h0, double h1, double del0, double del1) {
  double d = ((2 * h0 + h1) * del0 - h0 * del1) / (h0 + h1);
  if (sgn(d) != sgn(del0)) return 0.0;
  if (sgn(del0) != sgn(del1) && std::abs(d) > std::abs(3 * del0)) return 3 * del0;
  return d;
}

/// Slope at node k of an axis with n >= 2 nodes, from values g(j) (any indexable).
template <class G>
inline double node_slope(const std::vector<double>& x, const std::vector<double>& inv_h, std::size_t k, G&& g) {
  const std::size_t n = x.size();
  if (n == 2) return (g(1) - g(0)) * inv_h[0];
  if (k == 0) {
    return end_slope(x[1] - x[0], x[2] - x[1], (g(1) - g(0)) * inv_h[0], (g(2) - g(1)) * inv_h[1]);
  }
  if (k == n - 1) {
    return end_slope(x[n - 1] - x[n - 2], x[n - 2] - x[n - 3], (g(n - 1) - g(n - 2)) * inv_h[n - 2],
                     (g(n - 2) - g(n - 3)) * inv_h[n - 3]);
  }
  return interior_slope(x[k] - x[k - 1], x[k + 1] - x[k], (g(k) - g(k - 1)) * inv_h[k - 1],
                        (g(k + 1) - g(k)) * inv_h[k]);
}

void check_axis(std::span<const double> x, const char* what) {
  if (x.empty()) throw Error(fmt::format("PCHIP: {} axis is empty", what));
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i])) throw Error(fmt::format("PCHIP: {} axis node {} is not finite", what, i));
    if (i > 0 && !(x[i] > x[i - 1]))
      throw Error(
          fmt::format("PCHIP: {} axis is not strictly increasing at node {} ({} after {})", what, i, x[i], x[i - 1]));
  }
}

std::vector<double> inverse_widths(std::span<const double> x) {
  std::vector<double> r(x.size() > 1 ? x.size() - 1 : 0);
  for (std::size_t i = 0; i + 1 < x.size(); ++i) r[i] = 1.0 / (x[i + 1] - x[i]);
  return r;
}

}  // namespace

std::vector<double> pchip_slopes(std::span<const double> x, std::span<const double> y) {
  check_axis(x, "interpolation");
  if (y.size() != x.size()) throw Error(fmt::format("PCHIP: {} values for {} nodes", y.size(), x.size()));
  const std::size_t n = x.size();
  std::vector<double> d(n, 0.0);
  if (n == 1) return d;
  const std::vector<double> xv(x.begin(), x.end());
  const auto inv_h = inverse_widths(x);
  auto g = [&](std::size_t j) { return y[j]; };
  for (std::size_t k = 0; k < n; ++k) d[k] = node_slope(xv, inv_h, k, g);
  return d;
}

namespace {
// the bodies of locate() and hermite_weights(), inlined into PchipGrid::locate (per-query path)
AEROROM_INLINE AxisPos locate_impl(std::span<const double> x, double q) {
  AxisPos p;
  const std::size_t n = x.size();
  if (n == 0) throw Error("PCHIP: locate on an empty axis");
  if (n == 1) {
    p.clamped = !(q == x[0]);
    return p;
  }
  if (!(q >= x.front())) {  // also catches NaN
    p.i = 0;
    p.h = x[1] - x[0];
    p.s = 0;
    p.clamped = true;
    return p;
  }
  if (q >= x.back()) {
    p.i = n - 2;
    p.h = x[n - 1] - x[n - 2];
    p.s = p.h;
    p.clamped = q > x.back();
    return p;
  }
  // first node > q, minus one: x[i] <= q < x[i+1]
  auto it = std::upper_bound(x.begin(), x.end(), q);
  p.i = static_cast<std::size_t>(it - x.begin()) - 1;
  p.h = x[p.i + 1] - x[p.i];
  p.s = q - x[p.i];
  return p;
}

AEROROM_INLINE HermiteWeights weights_impl(const AxisPos& p) {
  // R3.26 in t = s / h: exact 1/0 weights at t = 0 and t = 1.
  const double t = p.s / p.h, u = 1.0 - t;
  return {{u * u * (1 + 2 * t), t * t * (3 - 2 * t), p.h * t * u * u, -p.h * t * t * u}};
}
}  // namespace

AxisPos locate(std::span<const double> x, double q) { return locate_impl(x, q); }

HermiteWeights hermite_weights(const AxisPos& p) { return weights_impl(p); }

double pchip_eval(std::span<const double> x, std::span<const double> y, double q) {
  const auto d = pchip_slopes(x, y);
  if (x.size() == 1) return y[0];
  const auto p = locate(x, q);
  const auto w = hermite_weights(p);
  return w.w[0] * y[p.i] + w.w[1] * y[p.i + 1] + w.w[2] * d[p.i] + w.w[3] * d[p.i + 1];
}

PchipGrid::PchipGrid(std::vector<std::vector<double>> axes, std::size_t width, std::vector<double> values)
    : axes_(std::move(axes)), width_(width), values_(std::move(values)) {
  if (axes_.empty() || axes_.size() > kMaxDims)
    throw Error(fmt::format("PCHIP grid: {} axes given, 1..{} supported", axes_.size(), kMaxDims));
  if (width_ == 0) throw Error("PCHIP grid: zero values per node");
  std::size_t nodes = 1;
  for (std::size_t d = 0; d < axes_.size(); ++d) {
    check_axis(axes_[d], fmt::format("grid axis {}", d).c_str());
    inv_h_.push_back(inverse_widths(axes_[d]));
    rules_.emplace_back();
    if (axes_[d].size() >= 2)
      for (std::size_t k = 0; k < axes_[d].size(); ++k) rules_[d].push_back(rule_for(axes_[d], inv_h_[d], k));
    nodes *= axes_[d].size();
  }
  if (values_.size() != nodes * width_)
    throw Error(fmt::format("PCHIP grid: {} values given, expected {} nodes x {} = {}", values_.size(), nodes, width_,
                            nodes * width_));
  for (double v : values_)
    if (!std::isfinite(v)) throw Error("PCHIP grid: node values must be finite");
  // innermost-axis slopes for every line of nodes along it
  const auto& xi = axes_.back();
  const std::size_t ni = xi.size(), lines = nodes / ni;
  slopes_.assign(values_.size(), 0.0);
  if (ni >= 2) {
    for (std::size_t l = 0; l < lines; ++l)
      for (std::size_t e = 0; e < width_; ++e) {
        auto g = [&](std::size_t j) { return values_[(l * ni + j) * width_ + e]; };
        for (std::size_t k = 0; k < ni; ++k) slopes_[(l * ni + k) * width_ + e] = node_slope(xi, inv_h_.back(), k, g);
      }
  }
}

PchipGrid::Query PchipGrid::locate(std::span<const double> q) const {
  if (q.size() < axes_.size())
    throw Error(fmt::format("PCHIP grid: {} coordinates for {} axes", q.size(), axes_.size()));
  Query r;
  for (std::size_t d = 0; d < axes_.size(); ++d) {
    r.pos[d] = locate_impl(axes_[d], q[d]);
    r.w[d] = weights_impl(r.pos[d]);
    if (r.pos[d].clamped) r.clamped |= 1u << d;
  }
  return r;
}

namespace {

constexpr std::size_t kChunk = 128;                           // elements evaluated together (stack work arrays)
constexpr std::size_t kWindow = 4;                            // nodes per outer-axis window
constexpr double kTiny = std::numeric_limits<double>::min();  // smallest normal double

/// R3.26 for ne elements: out = w0 y0 + w1 y1 + w2 d0 + w3 d1 (same association as pchip_eval).
AEROROM_INLINE void hermite(const double* w, const double* AEROROM_RESTRICT y0, const double* AEROROM_RESTRICT y1,
                            const double* AEROROM_RESTRICT d0, const double* AEROROM_RESTRICT d1, std::size_t ne,
                            double* AEROROM_RESTRICT out) {
  const double w0 = w[0], w1 = w[1], w2 = w[2], w3 = w[3];
  for (std::size_t e = 0; e < ne; ++e) out[e] = w0 * y0[e] + w1 * y1[e] + w2 * d0[e] + w3 * d1[e];
}
}  // namespace

/// Node k of axis x (n >= 2 nodes), mirroring node_slope with the geometry folded in:
///  linear (n = 2):   d = a c0,                          a = g1 - g0, c0 = 1/h0;
///  interior:         d = c0 a b / (c1 b + c2 a) if a b > 0 else 0, a = g_k - g_{k-1}, b = g_{k+1} - g_k,
///                    i.e. (w1 + w2) del0 del1 / (w1 del1 + w2 del0) with del = a/h0, b/h1:
///                    c0 = (w1 + w2)/(h0 h1), c1 = w1/h1 >= 2, c2 = w2/h0 >= 2 (the denominator never
///                    vanishes when a b != 0);
///  end:              d = c0 a - c1 b  (= ((2 h0 + h1) del0 - h0 del1)/(h0 + h1), a over the end interval,
///                    b over its neighbour), 0 unless sign(d) = sign(a), limited to 3 del0 = c2 a
///                    when sign(a) != sign(b).
PchipGrid::NodeRule PchipGrid::rule_for(const std::vector<double>& x, const std::vector<double>& inv_h, std::size_t k) {
  const std::size_t n = x.size();
  NodeRule r;
  if (n == 2) {
    r.kind = NodeRule::linear;
    r.a0 = static_cast<signed char>(-static_cast<int>(k)), r.a1 = static_cast<signed char>(1 - static_cast<int>(k));
    r.c[0] = inv_h[0];
    return r;
  }
  if (k == 0 || k == n - 1) {
    // end interval (i0, i0 + 1) and its neighbour (i1, i1 + 1); a, b over them in the axis direction
    // used by end_slope (the left end forwards, the right end backwards from the end node).
    const std::size_t i0 = k == 0 ? 0 : n - 2, i1 = k == 0 ? 1 : n - 3;
    const double h0 = x[i0 + 1] - x[i0], h1 = x[i1 + 1] - x[i1];
    r.kind = NodeRule::end;
    if (k == 0) {
      r.a0 = 0, r.a1 = 1, r.b0 = 1, r.b1 = 2;
    } else {
      r.a0 = -1, r.a1 = 0, r.b0 = -2, r.b1 = -1;
    }
    r.c[0] = (2 * h0 + h1) * inv_h[i0] / (h0 + h1);
    r.c[1] = h0 * inv_h[i1] / (h0 + h1);
    r.c[2] = 3 * inv_h[i0];
    return r;
  }
  const double h0 = x[k] - x[k - 1], h1 = x[k + 1] - x[k];
  const double w1 = 2 * h1 + h0, w2 = h1 + 2 * h0;
  r.kind = NodeRule::interior;
  r.a0 = -1, r.a1 = 0, r.b0 = 0, r.b1 = 1;
  r.c[0] = (w1 + w2) * inv_h[k - 1] * inv_h[k];
  r.c[1] = w1 * inv_h[k];
  r.c[2] = w2 * inv_h[k - 1];
  return r;
}

namespace {
/// Slopes at one node for ne elements; g[j] = values at node k + j - kw of the window (kw = k's
/// window index). Branch-free loops over the elements (they vectorise).
template <class Rule>
AEROROM_INLINE void node_slopes(const Rule& r, const double* const* g, std::size_t kw, std::size_t ne,
                                double* AEROROM_RESTRICT s) {
  const double* AEROROM_RESTRICT ga0 = g[static_cast<std::ptrdiff_t>(kw) + r.a0];
  const double* AEROROM_RESTRICT ga1 = g[static_cast<std::ptrdiff_t>(kw) + r.a1];
  const double c0 = r.c[0], c1 = r.c[1], c2 = r.c[2];
  switch (r.kind) {
    case Rule::linear:
      for (std::size_t e = 0; e < ne; ++e) s[e] = (ga1[e] - ga0[e]) * c0;
      return;
    case Rule::interior: {
      // interior rules always have b0 = a1 (the node itself): b = g_{k+1} - g_k
      const double* AEROROM_RESTRICT gb1 = g[static_cast<std::ptrdiff_t>(kw) + r.b1];
      for (std::size_t e = 0; e < ne; ++e) {
        const double a = ga1[e] - ga0[e], b = gb1[e] - ga1[e], ab = a * b;
        // 0 unless a, b have the same strict sign (a b > 0). Written without a branch around the
        // division so that the loop vectorises: with a b > 0, |c1 b + c2 a| = c1|b| + c2|a| >=
        // 2(|a| + |b|) >= 4 sqrt(a b) >> DBL_MIN, so the max() never changes a kept value and
        // makes the division well-defined otherwise (numerator 0: slope 0).
        const double num = c0 * (ab > 0 ? ab : 0.0);
        const double mag = c1 * std::abs(b) + c2 * std::abs(a);
        s[e] = std::copysign(num / (mag > kTiny ? mag : kTiny), a);
      }
      return;
    }
    case Rule::end: {
      const double* AEROROM_RESTRICT gb0 = g[static_cast<std::ptrdiff_t>(kw) + r.b0];
      const double* AEROROM_RESTRICT gb1 = g[static_cast<std::ptrdiff_t>(kw) + r.b1];
      for (std::size_t e = 0; e < ne; ++e) {
        const double a = ga1[e] - ga0[e], b = gb1[e] - gb0[e];
        const double d = c0 * a - c1 * b, lim = c2 * a;
        const bool keep = d * a > 0, limit = !(a * b > 0) & (std::abs(d) > std::abs(lim));
        const double v = limit ? lim : d;
        s[e] = keep ? v : 0.0;
      }
      return;
    }
  }
}
}  // namespace

// The nested evaluation (innermost axis first, then outwards) without recursion: every outer
// axis d contributes a window of nw[d] <= 4 nodes (1 when the query sits on a node), the
// innermost interpolation runs once per combination of window nodes, then each outer axis
// is reduced in turn, innermost-but-one first. The work buffer keeps the window index of the
// axis being reduced outermost, so one reduction handles all combinations of the axes outside
// it in a single contiguous (vectorised) pass: for 3 axes the innermost results are stored
// [j1][j0][e], the axis-1 reduction turns them into [j0][e], the axis-0 one into [e].
AEROROM_MULTIVERSION void PchipGrid::eval_chunk(const Query& q, std::size_t e0, std::size_t ne, double* out) const {
  const std::size_t D = axes_.size(), last = D - 1;
  std::size_t lo[kMaxDims] = {}, nw[kMaxDims] = {1, 1, 1};
  for (std::size_t d = 0; d < last; ++d) {
    const std::size_t n = axes_[d].size();
    const AxisPos& p = q.pos[d];
    if (n == 1 || p.s == 0) {
      lo[d] = p.i;
    } else if (p.s == p.h) {
      lo[d] = p.i + 1;
    } else {  // window [lo, hi] holds every value the slopes at i and i+1 need
      lo[d] = p.i > 0 ? p.i - 1 : 0;
      nw[d] = std::min(p.i + 2, n - 1) - lo[d] + 1;
    }
  }
  // innermost axis: precomputed slopes
  const std::size_t ni = axes_[last].size();
  const AxisPos& pi = q.pos[last];
  const double* wi = q.w[last].w;
  const bool on_node = ni == 1 || pi.s == 0;
  auto inner = [&](std::size_t line, double* dst) AEROROM_LAMBDA_INLINE {
    const std::size_t at = (line * ni + pi.i) * width_ + e0;
    const double* ya = values_.data() + at;
    if (on_node) {
      std::copy(ya, ya + ne, dst);
      return;
    }
    const double* da = slopes_.data() + at;
    hermite(wi, ya, ya + width_, da, da + width_, ne, dst);
  };
  if (D == 1) return inner(0, out);
  alignas(64) double buf[kWindow * kWindow * kChunk];  // innermost results
  alignas(64) double mid[kWindow * kChunk];            // after the axis-1 reduction (3 axes)
  alignas(64) double s0[kWindow * kChunk], s1[kWindow * kChunk];
  // reduce axis d: rows of `len` values, one per window node, from src into dst (or, for a
  // single-node window, the result is row 0 itself)
  auto reduce = [&](std::size_t d, const double* src, std::size_t len, double* dst)
                    AEROROM_LAMBDA_INLINE -> const double* {
    if (nw[d] == 1) return src;
    const std::size_t i = q.pos[d].i, k0 = i - lo[d];
    const double* g[kWindow] = {src, src + len, src + 2 * len, src + 3 * len};
    node_slopes(rules_[d][i], g, k0, len, s0);
    node_slopes(rules_[d][i + 1], g, k0 + 1, len, s1);
    hermite(q.w[d].w, g[k0], g[k0 + 1], s0, s1, len, dst);
    return dst;
  };
  const double* r;
  if (D == 2) {
    for (std::size_t j0 = 0; j0 < nw[0]; ++j0) inner(lo[0] + j0, buf + j0 * ne);
    r = reduce(0, buf, ne, out);
  } else {
    const std::size_t n1 = axes_[1].size();
    for (std::size_t j0 = 0; j0 < nw[0]; ++j0)
      for (std::size_t j1 = 0; j1 < nw[1]; ++j1) inner((lo[0] + j0) * n1 + lo[1] + j1, buf + (j1 * nw[0] + j0) * ne);
    r = reduce(0, reduce(1, buf, nw[0] * ne, mid), ne, out);
  }
  if (r != out) std::copy(r, r + ne, out);
}

void PchipGrid::eval(const Query& q, std::size_t first, std::size_t count, double* out) const {
  if (first + count > width_)
    throw Error(fmt::format("PCHIP grid: values {}..{} requested, {} per node", first, first + count, width_));
  for (std::size_t e = 0; e < count; e += kChunk) eval_chunk(q, first + e, std::min(kChunk, count - e), out + e);
}

double PchipGrid::eval(const Query& q, std::size_t e) const {
  double v = 0;
  eval(q, e, 1, &v);
  return v;
}

void PchipGrid::eval(const Query& q, std::span<double> out) const {
  if (out.size() < width_)
    throw Error(fmt::format("PCHIP grid: output holds {} values, {} needed", out.size(), width_));
  eval(q, 0, width_, out.data());
}

}  // namespace aerorom
