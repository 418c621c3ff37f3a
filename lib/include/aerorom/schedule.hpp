// Shape-preserving PCHIP (Fritsch-Carlson; R3.24-3.30, docs/references.md) in 1-D and tensor-product 2-D/3-D.
#pragma once
#include "aerorom/api.h"
#include <cstddef>
#include <span>
#include <vector>

namespace aerorom {

/// Node slopes d_k: 0 at local extrema / sign changes, weighted harmonic mean otherwise
/// (equal-spacing reduces to 1/d = (1/delta_{k-1} + 1/delta_k)/2), one-sided 3-point ends
/// (shape-preserving, as Fritsch-Carlson / MATLAB pchip).
/// x strictly increasing and finite, x.size() == y.size() >= 1 (else aerorom::Error).
/// 1 node: slope 0; 2 nodes: both slopes = the divided difference (linear interpolant).
AEROROM_API std::vector<double> pchip_slopes(std::span<const double> x, std::span<const double> y);

/// Where a query falls on an axis: interval i (x[i] <= q <= x[i+1]) and local coordinate;
/// clamped = true when q was outside [x.front(), x.back()] and was clamped.
/// A single-node axis gives i = 0, s = 0, h = 1 (clamped unless q == x[0]).
/// A NaN query is clamped to x.front() and flagged clamped (never propagates NaN).
struct AxisPos {
  std::size_t i = 0;
  double s = 0, h = 1;  // s = q - x[i], h = x[i+1] - x[i]
  bool clamped = false;
};
AEROROM_API AxisPos locate(std::span<const double> x, double q);

/// Evaluate the PCHIP interpolant through (x, y) at q (clamped to the axis range).
/// Convenience: computes the slopes on every call (allocates); use PchipGrid in hot paths.
AEROROM_API double pchip_eval(std::span<const double> x, std::span<const double> y, double q);

/// Hermite basis weights at a located position: value = w0*y[i] + w1*y[i+1] + w2*d[i] + w3*d[i+1].
/// (R3.26 with s = q - x_k, h = h_k.)
struct HermiteWeights {
  double w[4];
};
AEROROM_API HermiteWeights hermite_weights(const AxisPos& p);

/// Tensor-product PCHIP over a 1-, 2- or 3-d grid whose nodes each hold `width` values
/// (e.g. all Roger coefficients of one (M, alpha) point), evaluated as nested 1-D PCHIP:
/// along the last axis first, then the next outer axis through those values, and so on
/// (as MATLAB's griddedInterpolant 'pchip'). PCHIP being local, only a 4-node window per axis
/// is used, so a query costs fixed work and allocates nothing. Slopes along the innermost axis
/// are precomputed at construction; outer-axis slopes are formed from the window values.
/// Properties: exact at nodes, reduces to 1-D PCHIP on grid lines, stays inside the range of
/// the cell's corner values, separable data f = g(x) h(y) or g(x) + h(y) gives P_g P_h or P_g + P_h.
class AEROROM_API PchipGrid {
 public:
  static constexpr std::size_t kMaxDims = 3;

  /// A located query: positions and Hermite weights per axis, bitmask of clamped axes.
  struct Query {
    AxisPos pos[kMaxDims];
    HermiteWeights w[kMaxDims];
    unsigned clamped = 0;  // bit d set = axis d was clamped
  };

  PchipGrid() = default;
  /// axes: 1..3 strictly increasing axes; values: row-major [axis0]..[axisN-1][width].
  PchipGrid(std::vector<std::vector<double>> axes, std::size_t width, std::vector<double> values);

  std::size_t dims() const { return axes_.size(); }
  std::size_t width() const { return width_; }
  const std::vector<double>& axis(std::size_t d) const { return axes_[d]; }
  bool empty() const { return axes_.empty(); }

  /// Locate q[0..dims()-1] on the axes (clamping; see AxisPos). Allocation-free.
  Query locate(std::span<const double> q) const;
  /// One value (element e of the node vectors) at a located query.
  double eval(const Query& q, std::size_t e) const;
  /// All width() values at a located query into out (out.size() >= width()).
  void eval(const Query& q, std::span<double> out) const;
  /// Values first .. first+count-1 of the node vectors into out[0..count-1].
  void eval(const Query& q, std::size_t first, std::size_t count, double* out) const;

 private:
  /// Slope rule of one node of an axis, in terms of two node differences of the values g:
  /// a = g[k + a1] - g[k + a0] and b = g[k + b1] - g[k + b0] (offsets from the node k), with the
  /// axis geometry folded into c[] at construction (see pchip.cpp: PchipGrid::rule_for).
  struct NodeRule {
    enum Kind : unsigned char { linear, end, interior } kind = linear;
    signed char a0 = 0, a1 = 1, b0 = 0, b1 = 1;
    double c[3] = {1, 0, 0};
  };
  static NodeRule rule_for(const std::vector<double>& x, const std::vector<double>& inv_h, std::size_t k);
  void eval_chunk(const Query& q, std::size_t e0, std::size_t ne, double* out) const;
  std::vector<std::vector<double>> axes_;
  std::vector<std::vector<double>> inv_h_;    // 1 / (x[i+1] - x[i]) per axis
  std::vector<std::vector<NodeRule>> rules_;  // per axis, per node (axes with >= 2 nodes)
  std::size_t width_ = 0;
  std::vector<double> values_;  // [nodes][width]
  std::vector<double> slopes_;  // innermost-axis slopes, same layout
};

}  // namespace aerorom
