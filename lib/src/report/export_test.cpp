// C81 and OpenFAST exports: layout read back with fixed-column parsing, values vs the polars,
// UA mapping from known Roger coefficients, continuity of the extrapolated polar.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <sstream>

#include "aerorom/error.hpp"
#include "aerorom/export.hpp"

namespace aerorom {
namespace {

constexpr double kPi = std::numbers::pi;
// C81 fields print at least 3 decimals for |v| < 10 (6 characters incl. sign): half a unit of 1e-3.
constexpr double kC81Tol = 0.5e-3 + 1e-12;
// OpenFAST rows print 9 significant digits.
constexpr double kOfRelTol = 1e-8;

double cl_of(double M, double a) { return 2 * kPi * (a + 1.0) * kPi / 180 / std::sqrt(1 - M * M); }
double cd_of(double M, double a) { return 0.008 + 0.0001 * a * a + 0.01 * M; }
double cm_of(double M, double a) { return -0.01 - 0.002 * a * M; }

ModelData make_model(std::size_t nM) {
  ModelData m;
  m.case_name = "test";
  m.airfoil = "NACA 0012 with a very long name that is cut";
  m.chord_m = 0.27;
  m.speed_of_sound_mps = 340.3;
  for (std::size_t i = 0; i < nM; ++i) m.mach.push_back(0.3 + 0.4 * double(i) / double(std::max<std::size_t>(1, nM - 1)));
  m.alpha_deg = {-4, -2, 0, 2, 4, 6, 8, 10};
  m.loads = {Load::cl, Load::cm, Load::cd};
  m.motions = {Motion::W0, Motion::W1};
  m.n_poles = 3;
  const double gam[3] = {0.05, 0.3, 0.9};
  const double A[3] = {0.165, 0.335, 0.01};
  m.poles = NdArray<double>({nM, m.alpha_deg.size(), 3});
  m.coefficients = NdArray<double>({nM, m.alpha_deg.size(), 5, 3, 2});
  for (std::size_t i = 0; i < nM; ++i)
    for (std::size_t a = 0; a < m.alpha_deg.size(); ++a) {
      const double C0 = 2 * kPi / std::sqrt(1 - m.mach[i] * m.mach[i]);
      m.coefficients(i, a, 0, 0, 0) = C0;
      for (int n = 0; n < 3; ++n) {
        m.poles(i, a, n) = gam[n];
        m.coefficients(i, a, n + 2, 0, 0) = -A[n] * C0;
      }
    }
  StaticPolars& s = m.statics;
  s.mach = m.mach;
  s.alpha_deg = m.alpha_deg;
  s.delta = {0};
  s.loads = {Load::cl, Load::cm, Load::cd};
  s.values = NdArray<double>({nM, s.alpha_deg.size(), 1, 3});
  for (std::size_t i = 0; i < nM; ++i)
    for (std::size_t a = 0; a < s.alpha_deg.size(); ++a) {
      s.values(i, a, 0, 0) = cl_of(s.mach[i], s.alpha_deg[a]);
      s.values(i, a, 0, 1) = cm_of(s.mach[i], s.alpha_deg[a]);
      s.values(i, a, 0, 2) = cd_of(s.mach[i], s.alpha_deg[a]);
    }
  return m;
}

std::vector<std::string> lines_of(const std::string& t) {
  std::vector<std::string> v;
  std::istringstream is(t);
  for (std::string l; std::getline(is, l);) v.push_back(l);
  return v;
}

// Fixed-column reader (7-wide fields) of one table; advances `li`.
void read_table(const std::vector<std::string>& L, std::size_t& li, std::size_t nM, std::size_t nA,
                std::vector<double>& mach, std::vector<double>& alpha, std::vector<std::vector<double>>& v) {
  auto fields = [&](std::size_t count, bool first_is_alpha, double* first) {
    std::vector<double> out;
    std::size_t col = 1;
    const std::string* line = &L.at(li++);
    if (first_is_alpha) *first = std::stod(line->substr(0, 7));
    else EXPECT_EQ(line->substr(0, 7), "       ");
    while (out.size() < count) {
      if (col == 10) {
        line = &L.at(li++);
        EXPECT_EQ(line->substr(0, 7), "       ") << "continuation line starts with 7 blanks";
        col = 1;
      }
      const std::string f = line->substr(col * 7, 7);
      EXPECT_EQ(f.size(), 7u);
      EXPECT_EQ(f[0], ' ') << "fields are separated by a blank";
      out.push_back(std::stod(f));
      ++col;
    }
    EXPECT_LE(line->size(), 70u);
    return out;
  };
  mach = fields(nM, false, nullptr);
  alpha.clear();
  v.clear();
  for (std::size_t a = 0; a < nA; ++a) {
    double al = 0;
    v.push_back(fields(nM, true, &al));
    alpha.push_back(al);
  }
}

void check_c81(std::size_t nM) {
  const ModelData m = make_model(nM);
  const std::string text = format_c81(m, {});
  const auto L = lines_of(text);
  ASSERT_GE(L[0].size(), 42u);
  EXPECT_EQ(L[0].substr(0, 30), std::string("NACA 0012 with a very long name").substr(0, 30));
  for (int t = 0; t < 3; ++t) {
    EXPECT_EQ(std::stoi(L[0].substr(30 + 4 * t, 2)), int(nM));
    EXPECT_EQ(std::stoi(L[0].substr(32 + 4 * t, 2)), int(m.alpha_deg.size()));
  }
  std::size_t li = 1;
  double (*fn[3])(double, double) = {cl_of, cd_of, cm_of};
  for (int t = 0; t < 3; ++t) {
    std::vector<double> mach, alpha;
    std::vector<std::vector<double>> v;
    read_table(L, li, nM, m.alpha_deg.size(), mach, alpha, v);
    for (std::size_t i = 0; i < nM; ++i) EXPECT_NEAR(mach[i], m.mach[i], kC81Tol);
    for (std::size_t a = 0; a < alpha.size(); ++a) {
      EXPECT_NEAR(alpha[a], m.alpha_deg[a], kC81Tol);
      for (std::size_t i = 0; i < nM; ++i) EXPECT_NEAR(v[a][i], fn[t](m.mach[i], m.alpha_deg[a]), kC81Tol);
    }
  }
  EXPECT_EQ(li, L.size());
}

TEST(ReportExport, C81LayoutAndValuesFewMachs) { check_c81(4); }
TEST(ReportExport, C81ContinuationLinesManyMachs) { check_c81(12); }

TEST(ReportExport, C81RefusesMissingLoadAndUnknownDelta) {
  ModelData m = make_model(3);
  C81Options o;
  o.delta = 0.01;
  EXPECT_THROW(format_c81(m, o), InputError);
  m.statics.loads = {Load::cl, Load::cm, Load::chm};
  EXPECT_THROW(format_c81(m, {}), InputError);
}

TEST(ReportExport, OpenFastUaFromFitAndStatics) {
  const ModelData m = make_model(3);
  OpenFastOptions o;
  o.mach = 0.5;  // the middle grid Mach
  const UaParameters u = ua_parameters(m, o);
  // cl = 2 pi (a + 1 deg) / beta: zero lift at -1 deg exactly (linear between nodes).
  constexpr double kExact = 1e-12;  // linear data: interpolation is exact up to round-off
  EXPECT_NEAR(u.alpha0, -1.0, kExact);
  const double beta = std::sqrt(1 - 0.25);
  // cn = cl cos a + cd sin a: its secant slope over [-2, 0] deg differs from 2 pi / beta by
  // O(cl a^2 + cd) ~ 1e-3 relative.
  EXPECT_NEAR(u.C_nalpha, 2 * kPi / beta, 2e-2);
  // The 2-pole refit of the 3-pole response (A = 0.165 at 0.05, 0.335 at 0.3, 0.01 at 0.9) over
  // the default band 0.02..0.2: the third pole's 0.01 is absorbed (mostly by the C1 term), so the
  // first two come back to within a few times 1e-3 (measured: b2 0.3012, A2 0.3383).
  constexpr double kTwoPoleTol = 2e-2;  // relative
  EXPECT_NEAR(u.b1, 0.05, kTwoPoleTol * 0.05);
  EXPECT_NEAR(u.A1, 0.165, kTwoPoleTol * 0.165);
  EXPECT_NEAR(u.b2, 0.3, kTwoPoleTol * 0.3);
  EXPECT_NEAR(u.A2, 0.335, kTwoPoleTol * 0.335);
  EXPECT_TRUE(u.warnings.empty());
  EXPECT_NEAR(u.Cd0, cd_of(0.5, -1) , 1e-4);  // linear interpolation of a quadratic over 2 deg: 1e-4
  EXPECT_NEAR(u.Cm0, cm_of(0.5, -1), kExact);
  // cm = -0.01 - 0.002 a M, cl slope per deg 2 pi^2/180/beta: k0 = -dcm/dcl = 0.002 M / (that).
  EXPECT_NEAR(u.k0, 0.002 * 0.5 / (2 * kPi * kPi / 180 / beta), 1e-12);
  EXPECT_DOUBLE_EQ(u.alpha1, 10.0);
  EXPECT_DOUBLE_EQ(u.alpha2, -4.0);
}

// Set cl/W0 of every grid point to C0 (1 - sum A_n ik/(ik + gamma_n)).
void set_cl_w0(ModelData& m, const std::vector<double>& gam, const std::vector<double>& A) {
  const std::size_t nM = m.mach.size(), nA = m.alpha_deg.size(), n = gam.size();
  m.n_poles = static_cast<int>(n);
  m.poles = NdArray<double>({nM, nA, n});
  m.coefficients = NdArray<double>({nM, nA, n + 2, 3, 2});
  for (std::size_t i = 0; i < nM; ++i)
    for (std::size_t a = 0; a < nA; ++a) {
      const double C0 = 2 * kPi / std::sqrt(1 - m.mach[i] * m.mach[i]);
      m.coefficients(i, a, 0, 0, 0) = C0;
      for (std::size_t j = 0; j < n; ++j) {
        m.poles(i, a, j) = gam[j];
        m.coefficients(i, a, j + 2, 0, 0) = -A[j] * C0;
      }
    }
}

TEST(ReportExport, OpenFastUaIgnoresADegeneratePolePair) {
  // A fit that parks two poles at the lower bound with opposite residues (A = 0.42, -0.40, with
  // A_a gamma_a + A_b gamma_b = 0: over the band together a constant 0.02 of deficit) next to the
  // two that carry the lift deficit: picking the largest residues would write A1 = 0.42,
  // A2 = -0.40 (no BL shape); the 2-pole refit of the response gives a BL-shaped pair.
  ModelData m = make_model(3);
  set_cl_w0(m, {0.0025, 0.002625, 0.05, 0.3}, {0.42, -0.42 * 0.0025 / 0.002625, 0.165, 0.335});
  OpenFastOptions o;
  o.mach = 0.5;
  const UaParameters u = ua_parameters(m, o);
  EXPECT_TRUE(u.warnings.empty()) << (u.warnings.empty() ? "" : u.warnings.front());
  // The pair's 0.02 step right above k = 0 is not of BL form: the best two poles (+ C1) over the
  // band move to b1 0.030, b2 0.170 with A1 + A2 0.40 (measured). Beddoes' shape is what counts:
  // both deficits positive, both poles inside the fit's bounds, ordered.
  EXPECT_GT(u.A1, 0);
  EXPECT_GT(u.A2, 0);
  EXPECT_GT(u.A1 + u.A2, 0.3);
  EXPECT_LT(u.A1 + u.A2, 0.6);
  EXPECT_GT(u.b1, 0.0025);
  EXPECT_LT(u.b1, u.b2);
  EXPECT_LT(u.b2, 2.0);
}

TEST(ReportExport, OpenFastUaFallsBackToDefaultsWithAWarning) {
  // A lift response that overshoots (negative deficit at the slow pole) has no Beddoes-Leishman
  // form: AeroDyn's defaults are written and the export says so.
  ModelData m = make_model(3);
  set_cl_w0(m, {0.05, 0.3}, {-0.3, 0.5});
  OpenFastOptions o;
  o.mach = 0.5;
  const UaParameters u = ua_parameters(m, o);
  ASSERT_EQ(u.warnings.size(), 1u);
  EXPECT_NE(u.warnings[0].find("not of Beddoes-Leishman shape"), std::string::npos) << u.warnings[0];
  EXPECT_DOUBLE_EQ(u.A1, 0.3);
  EXPECT_DOUBLE_EQ(u.b1, 0.14);
  EXPECT_DOUBLE_EQ(u.A2, 0.7);
  EXPECT_DOUBLE_EQ(u.b2, 0.53);
  const auto path = testing::TempDir() + "ua_fallback.dat";
  const ExportSummary s = export_openfast(m, path, o);
  std::remove(path.c_str());
  EXPECT_EQ(s.status, Status::warning);
  EXPECT_EQ(s.json()["warnings"].size(), 1u);
}

TEST(ReportExport, OpenFastFullRangeIsContinuousAndBounded) {
  const ModelData m = make_model(3);
  OpenFastOptions o;
  o.mach = 0.42;  // between grid Machs: PCHIP in Mach
  const PolarTable t = full_range_polar(m, o);
  ASSERT_GT(t.alpha_deg.size(), 60u);
  EXPECT_DOUBLE_EQ(t.alpha_deg.front(), -180.0);
  EXPECT_DOUBLE_EQ(t.alpha_deg.back(), 180.0);
  for (std::size_t i = 1; i < t.alpha_deg.size(); ++i) {
    EXPECT_GT(t.alpha_deg[i], t.alpha_deg[i - 1]);
    // Continuity: neighbouring rows (<= 6 deg apart) never jump by more than 0.6 in any coefficient.
    EXPECT_LT(std::abs(t.cl[i] - t.cl[i - 1]), 0.6) << t.alpha_deg[i];
    EXPECT_LT(std::abs(t.cd[i] - t.cd[i - 1]), 0.6) << t.alpha_deg[i];
    EXPECT_LT(std::abs(t.cm[i] - t.cm[i - 1]), 0.3) << t.alpha_deg[i];
  }
  constexpr double kExact = 1e-12;
  for (std::size_t i = 0; i < t.alpha_deg.size(); ++i) {
    const double a = t.alpha_deg[i];
    EXPECT_GT(t.cd[i], 0.0);
    EXPECT_LE(t.cd[i], o.cd_max + kExact);
    if (std::abs(a) == 90) {
      EXPECT_NEAR(t.cl[i], 0.0, kExact);
      EXPECT_NEAR(t.cd[i], o.cd_max, kExact);
    }
    if (std::abs(a) == 180) {
      EXPECT_NEAR(t.cl[i], 0.0, kExact);
    }
  }
  // Inside the table: PCHIP at M = 0.42 of data that is smooth in M: close to the exact function
  // (1/beta is convex in M and PCHIP on 3 nodes 0.2 apart is within 0.3 % of it: kPchipRel).
  constexpr double kPchipRel = 5e-3;
  for (std::size_t i = 0; i < t.alpha_deg.size(); ++i)
    if (t.alpha_deg[i] >= -4 && t.alpha_deg[i] <= 10) {
      EXPECT_NEAR(t.cl[i], cl_of(0.42, t.alpha_deg[i]), kPchipRel * std::abs(t.cl[i]));
    }
}

TEST(ReportExport, OpenFastFileValuesAtGridMach) {
  const ModelData m = make_model(3);
  OpenFastOptions o;
  o.mach = 0.7;
  const auto L = lines_of(format_openfast(m, o));
  std::size_t i = 0, numalf = 0;
  bool ua = false;
  for (; i < L.size(); ++i) {
    if (L[i].empty() || L[i].find_first_not_of(' ') == std::string::npos || L[i][L[i].find_first_not_of(' ')] == '!') continue;
    std::istringstream is(L[i]);
    std::string v, k;
    is >> v >> k;
    if (k == "InclUAdata") ua = v == "True";
    if (k == "NumAlf") { numalf = std::stoul(v); break; }
  }
  EXPECT_TRUE(ua);
  ASSERT_GT(numalf, 0u);
  std::size_t rows = 0, grid = 0;
  for (++i; i < L.size(); ++i) {
    if (L[i].find('!') != std::string::npos) continue;
    std::istringstream is(L[i]);
    double a, cl, cd, cm;
    ASSERT_TRUE(bool(is >> a >> cl >> cd >> cm)) << L[i];
    ++rows;
    for (double g : m.alpha_deg)
      if (a == g) {
        ++grid;
        EXPECT_NEAR(cl, cl_of(0.7, a), kOfRelTol * std::max(1.0, std::abs(cl)));
        EXPECT_NEAR(cd, cd_of(0.7, a), kOfRelTol);
        EXPECT_NEAR(cm, cm_of(0.7, a), kOfRelTol);
      }
  }
  EXPECT_EQ(rows, numalf);
  EXPECT_EQ(grid, m.alpha_deg.size());
}

TEST(ReportExport, OpenFastOptionsValidated) {
  const ModelData m = make_model(2);
  OpenFastOptions o;  // mach missing
  EXPECT_THROW(format_openfast(m, o), InputError);
  o.mach = 0.5;
  o.step_deg = 7;
  EXPECT_THROW(format_openfast(m, o), InputError);
}

}  // namespace
}  // namespace aerorom
