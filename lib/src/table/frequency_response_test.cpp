// The scheduled Q~(ik) at (M, alpha) has one implementation, ModelTable::frequency_response (what
// `validate` calls); frequency_response(ModelData / ModelTable, ...) (what `freq` and the exports
// call) collects it. These tests hold both to an independent evaluation (nested 1-D PCHIP of each
// coefficient and pole, Roger's form by roger_eval) at and between grid points, inside and
// outside the grid, with grid-shared and per-point poles.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "aerorom/model_table.hpp"
#include "aerorom/roger.hpp"
#include "aerorom/schedule.hpp"
#include "table/test_model.hpp"

namespace aerorom {
namespace {

// Two PCHIP evaluations of the same data differ by rounding only.
constexpr double kAgreeTol = 1e-12;

/// Nested 1-D PCHIP (alpha, then Mach) of series v(i, j), the query clamped to the grid first.
template <class V>
double nested_pchip(const ModelData& m, double M, double a, V&& v) {
  const double Mc = std::clamp(M, m.mach.front(), m.mach.back());
  const double ac = std::clamp(a, m.alpha_deg.front(), m.alpha_deg.back());
  std::vector<double> u(m.mach.size());
  for (std::size_t i = 0; i < m.mach.size(); ++i) {
    std::vector<double> row(m.alpha_deg.size());
    for (std::size_t j = 0; j < row.size(); ++j) row[j] = v(i, j);
    u[i] = pchip_eval(m.alpha_deg, row, ac);
  }
  return pchip_eval(m.mach, u, Mc);
}

/// Reference Q~(ik) [load][motion] at (M, alpha), not using PchipGrid or ModelTable.
std::vector<cplx> reference_Q(const ModelData& m, double M, double a, double k) {
  const std::size_t np = static_cast<std::size_t>(m.n_poles), nl = m.loads.size(), nh = m.motions.size();
  std::vector<double> g(np);
  for (std::size_t n = 0; n < np; ++n)
    g[n] = nested_pchip(m, M, a, [&](std::size_t i, std::size_t j) { return m.poles(i, j, n); });
  std::vector<cplx> Q(nl * nh);
  std::vector<double> c(np + 2);
  for (std::size_t l = 0; l < nl; ++l)
    for (std::size_t h = 0; h < nh; ++h) {
      for (std::size_t t = 0; t < np + 2; ++t)
        c[t] = nested_pchip(m, M, a, [&](std::size_t i, std::size_t j) { return m.coefficients(i, j, t, l, h); });
      Q[l * nh + h] = roger_eval(k, g, c);
    }
  return Q;
}

/// The test model with poles that vary over the grid (one pole set per point).
ModelData point_sharing_model() {
  ModelData m = table_testing::make_test_model(false);
  m.sharing = PoleSharing::point;
  for (std::size_t i = 0; i < m.mach.size(); ++i)
    for (std::size_t j = 0; j < m.alpha_deg.size(); ++j)
      for (std::size_t n = 0; n < 3; ++n)
        m.poles(i, j, n) = (0.015 + 0.1 * n * n) * (1 + 0.3 * m.mach[i] * m.mach[i]) *
                           (1 + 0.01 * m.alpha_deg[j] * (n + 1));
  return m;
}

struct Point {
  double M, a;
  bool clamp_M, clamp_a;
};
// Grid nodes, between nodes, on a grid edge, and outside on one or both axes.
const Point kPoints[] = {{0.45, 2.0, false, false}, {0.3, -2.0, false, false},  {0.7, 10.0, false, false},
                         {0.52, 3.3, false, false}, {0.66, -1.1, false, false}, {0.31, 9.9, false, false},
                         {0.2, 3.3, true, false},   {0.9, 3.3, true, false},    {0.52, -8.0, false, true},
                         {0.52, 14.0, false, true}, {0.1, 20.0, true, true},    {0.8, -5.0, true, true}};

void expect_agreement(const ModelData& m) {
  const ModelTable t(m);
  const std::vector<double> ks{0.0, 0.02, 0.1, 0.2, 0.5};
  std::vector<cplx> Qt(t.n_loads() * t.n_motions());
  for (const auto& p : kPoints) {
    SCOPED_TRACE(::testing::Message() << "M = " << p.M << ", alpha = " << p.a);
    const FrequencyResponse from_data = frequency_response(m, p.M, p.a, ks);
    const FrequencyResponse from_table = frequency_response(t, p.M, p.a, ks);
    EXPECT_EQ(from_data.clamped, p.clamp_M || p.clamp_a);
    EXPECT_EQ(from_data.grid.mach, p.clamp_M);
    EXPECT_EQ(from_data.grid.alpha, p.clamp_a);
    EXPECT_EQ(from_table.clamped, from_data.clamped);
    for (std::size_t n = 0; n < t.n_poles(); ++n) {
      const double want = nested_pchip(m, p.M, p.a, [&](std::size_t i, std::size_t j) { return m.poles(i, j, n); });
      EXPECT_NEAR(from_data.poles[n], want, kAgreeTol * want);
    }
    for (std::size_t q = 0; q < ks.size(); ++q) {
      const GridFlags f = t.frequency_response(p.M, p.a, ks[q], Qt.data());
      EXPECT_EQ(f.any(), from_data.clamped);
      const std::vector<cplx> ref = reference_Q(m, p.M, p.a, ks[q]);
      for (std::size_t l = 0; l < t.n_loads(); ++l)
        for (std::size_t h = 0; h < t.n_motions(); ++h) {
          const std::size_t e = l * t.n_motions() + h;
          // the collected and the single-k answers are the same computation
          EXPECT_EQ(from_data.Q(q, l, h), Qt[e]);
          EXPECT_EQ(from_table.Q(q, l, h), Qt[e]);
          EXPECT_NEAR(std::abs(Qt[e] - ref[e]), 0.0, kAgreeTol * (1 + std::abs(ref[e])))
              << "k " << ks[q] << " entry " << e;
        }
    }
  }
}

TEST(TableFrequencyResponse, AgreesWithNestedPchipGridSharedPoles) {
  expect_agreement(table_testing::make_test_model(false));
}

TEST(TableFrequencyResponse, AgreesWithNestedPchipPerPointPoles) { expect_agreement(point_sharing_model()); }

TEST(TableFrequencyResponse, ClampedQueryEqualsTheEdgeQuery) {
  const ModelData m = point_sharing_model();
  const std::vector<double> ks{0.05, 0.3};
  const auto out = frequency_response(m, 0.95, -7.0, ks);
  const auto edge = frequency_response(m, 0.7, -2.0, ks);
  EXPECT_TRUE(out.clamped);
  EXPECT_FALSE(edge.clamped);
  EXPECT_EQ(out.poles, edge.poles);
  EXPECT_EQ(out.Q.data, edge.Q.data);
}

TEST(TableFrequencyResponse, NanAndInfAreErrorsNotEdgeAnswers) {
  const ModelData m = table_testing::make_test_model(false);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<double> ks{0.1};
  EXPECT_THROW(frequency_response(m, nan, 2.0, ks), OutOfGridError);
  EXPECT_THROW(frequency_response(m, 0.5, nan, ks), OutOfGridError);
  const std::vector<double> bad_k{0.1, std::numeric_limits<double>::infinity()};
  EXPECT_THROW(frequency_response(m, 0.5, 2.0, bad_k), OutOfGridError);
}

TEST(TableFrequencyResponse, ErrorPolicyRefusesOutOfGrid) {
  const ModelTable t(table_testing::make_test_model(false), OutOfGrid::error);
  const std::vector<double> ks{0.1};
  EXPECT_THROW(frequency_response(t, 0.9, 2.0, ks), OutOfGridError);
  EXPECT_NO_THROW(frequency_response(t, 0.7, 10.0, ks));
}

}  // namespace
}  // namespace aerorom
