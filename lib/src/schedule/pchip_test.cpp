#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "aerorom/error.hpp"
#include "aerorom/schedule.hpp"

using namespace aerorom;

namespace {
// Hand-computed values below are exact rationals; evaluation rounds a handful of times.
constexpr double kExactTol = 1e-14;
// Dense-sampling property checks: allowed excursion relative to the data scale (rounding only).
constexpr double kRoundTol = 1e-12;

std::vector<double> random_axis(std::mt19937& rng, std::size_t n) {
  std::uniform_real_distribution<double> step(0.05, 2.0);
  std::vector<double> x(n);
  x[0] = -1.0;
  for (std::size_t i = 1; i < n; ++i) x[i] = x[i - 1] + step(rng);
  return x;
}
}  // namespace

// Example 1, equal spacing h = 1: x = 0,1,2,3, y = 0,1,3,4 -> delta = 1, 2, 1.
//  interior (R3.30, docs/references.md): 1/d1 = (1/1 + 1/2)/2 -> d1 = 4/3; d2 = 4/3.
//  ends (3-point): d0 = ((2h+h) delta0 - h delta1)/(2h) = (3 - 2)/2 = 1/2; d3 = (3*1 - 2)/2 = 1/2.
//  R3.26 at x = 0.5 (s = 1/2, h = 1): 0.5*y1 + 0.5*y0 + s^2(s-h) d1 + s(s-h)^2 d0
//    = 1/2 - (1/8)(4/3) + (1/8)(1/2) = 24/48 - 8/48 + 3/48 = 19/48.
// Example 2: y = 0,1,3,2 -> delta = 1, 2, -1. d1 = 4/3, d2 = 0 (sign change, R3.29),
//  d3 = (3*(-1) - 2)/2 = -5/2 (|d3| <= 3|delta2| so kept), d0 = 1/2.
//  x = 1.5: 0.5*3 + 0.5*1 - (1/8)*0 + (1/8)(4/3) = 13/6;  x = 2.5: 0.5*2 + 0.5*3 - (1/8)(-5/2) = 45/16.
// Example 3, unequal spacing: x = 0,1,3, y = 0,1,2 -> h = 1,2, delta = 1, 1/2.
//  interior: w1 = 2*h1 + h0 = 5, w2 = h1 + 2*h0 = 4, 9/d1 = 5/1 + 4/(1/2) = 13 -> d1 = 9/13.
//  left end: ((2*1 + 2)*1 - 1*(1/2))/3 = 7/6; right end: ((2*2 + 1)(1/2) - 2*1)/3 = 1/6.
TEST(SchedulePchip, MatchesHandComputedSlopesAndValues) {
  const std::vector<double> x{0, 1, 2, 3};
  const std::vector<double> y1{0, 1, 3, 4};
  auto d = pchip_slopes(x, y1);
  ASSERT_EQ(d.size(), 4u);
  EXPECT_NEAR(d[0], 0.5, kExactTol);
  EXPECT_NEAR(d[1], 4.0 / 3.0, kExactTol);
  EXPECT_NEAR(d[2], 4.0 / 3.0, kExactTol);
  EXPECT_NEAR(d[3], 0.5, kExactTol);
  EXPECT_NEAR(pchip_eval(x, y1, 0.5), 19.0 / 48.0, kExactTol);

  const std::vector<double> y2{0, 1, 3, 2};
  d = pchip_slopes(x, y2);
  EXPECT_NEAR(d[0], 0.5, kExactTol);
  EXPECT_NEAR(d[1], 4.0 / 3.0, kExactTol);
  EXPECT_EQ(d[2], 0.0);
  EXPECT_NEAR(d[3], -2.5, kExactTol);
  EXPECT_NEAR(pchip_eval(x, y2, 1.5), 13.0 / 6.0, kExactTol);
  EXPECT_NEAR(pchip_eval(x, y2, 2.5), 45.0 / 16.0, kExactTol);

  const std::vector<double> x3{0, 1, 3}, y3{0, 1, 2};
  d = pchip_slopes(x3, y3);
  EXPECT_NEAR(d[0], 7.0 / 6.0, kExactTol);
  EXPECT_NEAR(d[1], 9.0 / 13.0, kExactTol);
  EXPECT_NEAR(d[2], 1.0 / 6.0, kExactTol);
}

TEST(SchedulePchip, EndSlopeLimitedWhenDataTurns) {
  // x = 0,1,2, y = 0,1,-2: delta = 1, -3. Left end 3-point: (3*1 - (-3))/2 = 3 <= 3*delta0: kept
  // (limit applies only beyond 3|delta0|). y = 0, 1, -10: (3 + 11)/2 = 7 > 3 -> limited to 3.
  const std::vector<double> x{0, 1, 2};
  EXPECT_NEAR(pchip_slopes(x, std::vector<double>{0, 1, -2})[0], 3.0, kExactTol);
  EXPECT_NEAR(pchip_slopes(x, std::vector<double>{0, 1, -10})[0], 3.0, kExactTol);
  // Right end: y = 0, 4, 5 -> delta = 4, 1; right: ((2+1)*1 - 4)/2 = -1/2 has the wrong sign -> 0.
  EXPECT_EQ(pchip_slopes(x, std::vector<double>{0, 4, 5})[2], 0.0);
  // zero divided difference at an interior node -> zero slope (R3.29)
  EXPECT_EQ(pchip_slopes(x, std::vector<double>{1, 1, 2})[1], 0.0);
}

TEST(SchedulePchip, TwoPointsAreLinearOnePointConstant) {
  const std::vector<double> x{1, 3}, y{2, 6};
  for (double q : {1.0, 1.3, 2.0, 2.9, 3.0}) EXPECT_NEAR(pchip_eval(x, y, q), 2 + 2 * (q - 1), kExactTol);
  EXPECT_EQ(pchip_eval(std::vector<double>{0.5}, std::vector<double>{7.0}, 3.0), 7.0);
}

TEST(SchedulePchip, ExactAtNodesAndClampedOutside) {
  std::mt19937 rng(11);
  std::normal_distribution<double> nd;
  for (int trial = 0; trial < 20; ++trial) {
    auto x = random_axis(rng, 3 + trial % 7);
    std::vector<double> y(x.size());
    for (auto& v : y) v = nd(rng);
    for (std::size_t i = 0; i < x.size(); ++i) EXPECT_EQ(pchip_eval(x, y, x[i]), y[i]);
    EXPECT_EQ(pchip_eval(x, y, x.front() - 5), y.front());
    EXPECT_EQ(pchip_eval(x, y, x.back() + 5), y.back());
  }
  const std::vector<double> x{0, 1, 2};
  auto p = locate(x, -1);
  EXPECT_TRUE(p.clamped);
  p = locate(x, 2.5);
  EXPECT_TRUE(p.clamped);
  EXPECT_EQ(p.i, 1u);
  p = locate(x, 1.0);
  EXPECT_FALSE(p.clamped);
  EXPECT_EQ(p.i, 1u);
  EXPECT_EQ(p.s, 0.0);
  p = locate(x, std::nan(""));
  EXPECT_TRUE(p.clamped);
  EXPECT_FALSE(std::isnan(pchip_eval(x, std::vector<double>{1, 2, 0}, std::nan(""))));
}

TEST(SchedulePchip, MonotoneDataGiveMonotoneInterpolant) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> inc(0.0, 1.0);
  std::bernoulli_distribution flat(0.2);
  for (int trial = 0; trial < 200; ++trial) {
    const auto x = random_axis(rng, 2 + trial % 12);
    std::vector<double> y(x.size());
    const double sign = trial % 2 ? 1.0 : -1.0;
    y[0] = inc(rng);
    for (std::size_t i = 1; i < y.size(); ++i) y[i] = y[i - 1] + sign * (flat(rng) ? 0.0 : std::pow(inc(rng), 3) * 5);
    const double scale = std::abs(y.back() - y.front()) + 1.0;
    double prev = pchip_eval(x, y, x.front());
    constexpr int kSamples = 2000;
    for (int s = 1; s <= kSamples; ++s) {
      const double q = x.front() + (x.back() - x.front()) * s / kSamples;
      const double v = pchip_eval(x, y, q);
      ASSERT_GE(sign * (v - prev), -kRoundTol * scale) << "trial " << trial << " q " << q;
      prev = v;
    }
  }
}

TEST(SchedulePchip, NoOvershootOnAnyIntervalForArbitraryData) {
  std::mt19937 rng(3);
  std::normal_distribution<double> nd;
  for (int trial = 0; trial < 200; ++trial) {
    const auto x = random_axis(rng, 2 + trial % 12);
    std::vector<double> y(x.size());
    for (auto& v : y) v = nd(rng) * 3;
    for (std::size_t i = 0; i + 1 < x.size(); ++i) {
      const double lo = std::min(y[i], y[i + 1]), hi = std::max(y[i], y[i + 1]);
      for (int s = 0; s <= 100; ++s) {
        const double v = pchip_eval(x, y, x[i] + (x[i + 1] - x[i]) * s / 100.0);
        ASSERT_GE(v, lo - kRoundTol * (1 + std::abs(lo))) << "trial " << trial << " interval " << i;
        ASSERT_LE(v, hi + kRoundTol * (1 + std::abs(hi))) << "trial " << trial << " interval " << i;
      }
    }
  }
}

TEST(SchedulePchip, BadAxesAreErrors) {
  EXPECT_THROW(pchip_slopes(std::vector<double>{0, 0, 1}, std::vector<double>{1, 2, 3}), Error);
  EXPECT_THROW(pchip_slopes(std::vector<double>{0, 1}, std::vector<double>{1, 2, 3}), Error);
  EXPECT_THROW(pchip_slopes(std::vector<double>{}, std::vector<double>{}), Error);
  EXPECT_THROW(PchipGrid({{0, 1}, {0, 1}}, 1, {1, 2, 3}), Error);
}

TEST(SchedulePchipGrid, TwoDExactAtNodesAndOneDOnGridLines) {
  std::mt19937 rng(5);
  std::normal_distribution<double> nd;
  const auto xm = random_axis(rng, 5), xa = random_axis(rng, 7);
  constexpr std::size_t kWidth = 3;
  std::vector<double> v(xm.size() * xa.size() * kWidth);
  for (auto& e : v) e = nd(rng);
  PchipGrid g({xm, xa}, kWidth, v);
  auto at = [&](std::size_t i, std::size_t j, std::size_t e) { return v[(i * xa.size() + j) * kWidth + e]; };
  for (std::size_t i = 0; i < xm.size(); ++i)
    for (std::size_t j = 0; j < xa.size(); ++j) {
      const double q[2] = {xm[i], xa[j]};
      auto Q = g.locate(q);
      EXPECT_EQ(Q.clamped, 0u);
      for (std::size_t e = 0; e < kWidth; ++e) EXPECT_EQ(g.eval(Q, e), at(i, j, e));
    }
  // along a Mach grid line the tensor product is the 1-D PCHIP of that line, and vice versa
  for (std::size_t i = 0; i < xm.size(); ++i) {
    std::vector<double> line(xa.size());
    for (std::size_t j = 0; j < xa.size(); ++j) line[j] = at(i, j, 1);
    for (double a = xa.front(); a <= xa.back(); a += 0.037) {
      const double q[2] = {xm[i], a};
      EXPECT_NEAR(g.eval(g.locate(q), 1), pchip_eval(xa, line, a), kRoundTol * 10);
    }
  }
  for (std::size_t j = 0; j < xa.size(); ++j) {
    std::vector<double> line(xm.size());
    for (std::size_t i = 0; i < xm.size(); ++i) line[i] = at(i, j, 2);
    for (double m = xm.front(); m <= xm.back(); m += 0.029) {
      const double q[2] = {m, xa[j]};
      EXPECT_NEAR(g.eval(g.locate(q), 2), pchip_eval(xm, line, m), kRoundTol * 10);
    }
  }
}

TEST(SchedulePchipGrid, SeparableDataGiveProductAndSumOfOneDInterpolants) {
  std::mt19937 rng(9);
  const auto xm = random_axis(rng, 6), xa = random_axis(rng, 8);
  std::vector<double> gm(xm.size()), ha(xa.size());
  for (std::size_t i = 0; i < xm.size(); ++i) gm[i] = 1.5 + std::sin(xm[i]);
  for (std::size_t j = 0; j < xa.size(); ++j) ha[j] = std::exp(-0.3 * xa[j]) + 0.2 * xa[j] * xa[j];
  std::vector<double> v(xm.size() * xa.size() * 2);
  for (std::size_t i = 0; i < xm.size(); ++i)
    for (std::size_t j = 0; j < xa.size(); ++j) {
      v[(i * xa.size() + j) * 2 + 0] = gm[i] * ha[j];
      v[(i * xa.size() + j) * 2 + 1] = gm[i] + ha[j];
    }
  PchipGrid g({xm, xa}, 2, v);
  double out[2];
  for (double m = xm.front(); m <= xm.back(); m += 0.071)
    for (double a = xa.front(); a <= xa.back(); a += 0.113) {
      const double q[2] = {m, a};
      g.eval(g.locate(q), out);
      const double pg = pchip_eval(xm, gm, m), ph = pchip_eval(xa, ha, a);
      EXPECT_NEAR(out[0], pg * ph, kRoundTol * 100);
      EXPECT_NEAR(out[1], pg + ph, kRoundTol * 100);
    }
  // bilinear data f = (1 + 2m)(3 - a) on two-node axes is reproduced exactly (linear ends)
  PchipGrid lin({{0, 1}, {-1, 2}}, 1, {1 * 4, 1 * 1, 3 * 4, 3 * 1});
  for (double m = 0; m <= 1; m += 0.1)
    for (double a = -1; a <= 2; a += 0.25) {
      const double q[2] = {m, a};
      EXPECT_NEAR(lin.eval(lin.locate(q), 0), (1 + 2 * m) * (3 - a), kRoundTol * 10);
    }
}

TEST(SchedulePchipGrid, StaysInsideCellRangeAndClampsWithFlags) {
  std::mt19937 rng(21);
  std::normal_distribution<double> nd;
  const auto x0 = random_axis(rng, 4), x1 = random_axis(rng, 5), x2 = random_axis(rng, 3);
  std::vector<double> v(x0.size() * x1.size() * x2.size());
  for (auto& e : v) e = nd(rng);
  PchipGrid g({x0, x1, x2}, 1, v);
  auto at = [&](std::size_t i, std::size_t j, std::size_t k) { return v[(i * x1.size() + j) * x2.size() + k]; };
  std::uniform_real_distribution<double> u(0, 1);
  for (int n = 0; n < 3000; ++n) {
    const double q[3] = {x0.front() + u(rng) * (x0.back() - x0.front()), x1.front() + u(rng) * (x1.back() - x1.front()),
                         x2.front() + u(rng) * (x2.back() - x2.front())};
    auto Q = g.locate(q);
    double lo = 1e300, hi = -1e300;
    for (std::size_t a = 0; a < 2; ++a)
      for (std::size_t b = 0; b < 2; ++b)
        for (std::size_t c = 0; c < 2; ++c) {
          const double cv = at(Q.pos[0].i + a, Q.pos[1].i + b, Q.pos[2].i + c);
          lo = std::min(lo, cv);
          hi = std::max(hi, cv);
        }
    const double val = g.eval(Q, 0);
    ASSERT_GE(val, lo - kRoundTol * 10);
    ASSERT_LE(val, hi + kRoundTol * 10);
  }
  const double out_q[3] = {x0.back() + 1, x1.front() + 0.01, x2.front() - 1};
  auto Q = g.locate(out_q);
  EXPECT_EQ(Q.clamped, 0b101u);
  const double in_q[3] = {x0.back(), x1.front() + 0.01, x2.front()};
  EXPECT_EQ(g.eval(Q, 0), g.eval(g.locate(in_q), 0));
  // single-node axis (a table without a control surface: delta = {0})
  PchipGrid one({{0, 1, 2}, {0.0}}, 1, {1, 5, 2});
  const double q1[2] = {1.0, 0.0}, q2[2] = {1.0, 0.5};
  EXPECT_EQ(one.eval(one.locate(q1), 0), 5.0);
  EXPECT_EQ(one.locate(q1).clamped, 0u);
  EXPECT_EQ(one.locate(q2).clamped, 0b10u);
}

namespace {
/// Independent reference: nested 1-D pchip_eval over full lines (last axis first), element e.
double nested_pchip(const std::vector<std::vector<double>>& axes, const std::vector<double>& v, std::size_t width,
                    std::size_t e, const std::vector<double>& q, std::size_t d = 0, std::size_t base = 0) {
  const auto& x = axes[d];
  std::vector<double> line(x.size());
  for (std::size_t k = 0; k < x.size(); ++k)
    line[k] = d + 1 == axes.size() ? v[(base * x.size() + k) * width + e]
                                   : nested_pchip(axes, v, width, e, q, d + 1, base * x.size() + k);
  return pchip_eval(x, line, q[d]);
}
}  // namespace

// The vectorised window evaluation against the nested reference on every rule it has: end,
// interior and two-node (linear) axes as outer axes, a single-node axis, queries on nodes,
// between them and outside (clamped), and a width that spans more than one evaluation chunk.
TEST(SchedulePchipGrid, WindowEvaluationMatchesNestedReferenceForAllAxisKinds) {
  std::mt19937 rng(33);
  std::normal_distribution<double> nd;
  std::uniform_real_distribution<double> u(-0.2, 1.2);
  const std::vector<std::vector<std::size_t>> shapes{{2, 5, 3}, {6, 2, 4}, {4, 1, 5}, {7, 3}, {2, 2}, {5}};
  constexpr std::size_t kWide = 131;  // > one 128-value chunk
  for (const auto& shape : shapes) {
    std::vector<std::vector<double>> axes;
    std::size_t nodes = 1;
    for (std::size_t n : shape) {
      axes.push_back(random_axis(rng, n));
      nodes *= n;
    }
    std::vector<double> v(nodes * kWide);
    for (auto& e : v) e = nd(rng);
    // some flat and monotone stretches so that zero slopes and limited end slopes occur
    for (std::size_t i = 0; i < v.size(); i += 7) v[i] = 0.5;
    const PchipGrid g(axes, kWide, v);
    std::vector<double> out(kWide);
    for (int n = 0; n < 60; ++n) {
      std::vector<double> q(axes.size());
      for (std::size_t d = 0; d < axes.size(); ++d) {
        const auto& x = axes[d];
        // every third coordinate on a node, else anywhere in (and a little beyond) the range
        q[d] = n % 3 == 0 ? x[static_cast<std::size_t>(n) % x.size()] : x.front() + u(rng) * (x.back() - x.front());
      }
      g.eval(g.locate(q), out);
      for (std::size_t e = 0; e < kWide; e += 5)
        ASSERT_NEAR(out[e], nested_pchip(axes, v, kWide, e, q), kRoundTol) << "shape " << shape.size() << " e " << e;
    }
  }
}
