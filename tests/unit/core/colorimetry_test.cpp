// SPDX-License-Identifier: MIT
// RGB <-> XYZ matrices and Bradford adaptation against published matrices and an
// independent long-double computation (Cramer's rule, written here from RP 177).
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "core/colorimetry.h"

namespace t_unit_core_colorimetry_test {

using shbake::Chromaticity;
using shbake::Mat3;
using shbake::Primaries;
namespace pr = shbake::primaries;

namespace {

// The published matrices have 10 decimals: rounding error <= 5e-11; our double
// computation is exact to ~1e-16. 1e-10 accepts the rounding and nothing else.
constexpr double kPublishedTolerance = 1e-10;
// Double against long double for products of a few well-conditioned 3x3 matrices
// (condition numbers below 10): a few 1e-16 per step; 1e-13 is a comfortable bound.
constexpr double kIndependentTolerance = 1e-13;

using LD = long double;
struct M3 {
  LD a[3][3];
};

M3 mul(const M3& x, const M3& y) {
  M3 r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) r.a[i][j] += x.a[i][k] * y.a[k][j];
  return r;
}

LD det(const M3& m) {
  return m.a[0][0] * (m.a[1][1] * m.a[2][2] - m.a[1][2] * m.a[2][1]) -
         m.a[0][1] * (m.a[1][0] * m.a[2][2] - m.a[1][2] * m.a[2][0]) +
         m.a[0][2] * (m.a[1][0] * m.a[2][1] - m.a[1][1] * m.a[2][0]);
}

// Solves m s = b by Cramer's rule.
void cramer(const M3& m, const LD b[3], LD s[3]) {
  const LD d = det(m);
  for (int c = 0; c < 3; ++c) {
    M3 mc = m;
    for (int r = 0; r < 3; ++r) mc.a[r][c] = b[r];
    s[c] = det(mc) / d;
  }
}

M3 inv(const M3& m) {
  M3 r{};
  for (int c = 0; c < 3; ++c) {
    const LD e[3] = {c == 0 ? 1.0L : 0.0L, c == 1 ? 1.0L : 0.0L, c == 2 ? 1.0L : 0.0L};
    LD col[3];
    cramer(m, e, col);
    for (int i = 0; i < 3; ++i) r.a[i][c] = col[i];
  }
  return r;
}

// RP 177 section 3.3: P = [X_i; Y_i; Z_i] with X = x/y, Y = 1, Z = (1 - x - y)/y per
// primary; solve P S = W; NPM = P diag(S).
M3 npm(const Primaries& p) {
  const Chromaticity c[3] = {p.red, p.green, p.blue};
  M3 P{};
  for (int i = 0; i < 3; ++i) {
    const LD x = c[i].x, y = c[i].y;
    P.a[0][i] = x / y;
    P.a[1][i] = 1;
    P.a[2][i] = (1 - x - y) / y;
  }
  const LD wx = p.white.x, wy = p.white.y;
  const LD W[3] = {wx / wy, 1, (1 - wx - wy) / wy};
  LD S[3];
  cramer(P, W, S);
  for (int r = 0; r < 3; ++r)
    for (int i = 0; i < 3; ++i) P.a[r][i] *= S[i];
  return P;
}

M3 bradford(Chromaticity from, Chromaticity to) {
  const M3 B{{{0.8951L, 0.2664L, -0.1614L}, {-0.7502L, 1.7135L, 0.0367L}, {0.0389L, -0.0685L, 1.0296L}}};
  auto cone = [&](Chromaticity w, LD out[3]) {
    const LD X = LD(w.x) / w.y, Y = 1, Z = (1 - LD(w.x) - w.y) / w.y;
    for (int i = 0; i < 3; ++i) out[i] = B.a[i][0] * X + B.a[i][1] * Y + B.a[i][2] * Z;
  };
  LD s[3], d[3];
  cone(from, s);
  cone(to, d);
  M3 D{};
  for (int i = 0; i < 3; ++i) D.a[i][i] = d[i] / s[i];
  return mul(inv(B), mul(D, B));
}

M3 convert(const Primaries& src, const Primaries& dst) {
  return mul(inv(npm(dst)), mul(bradford(src.white, dst.white), npm(src)));
}

double max_diff(const Mat3& m, const M3& ref) {
  double worst = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) worst = std::fmax(worst, std::fabs(m(i, j) - static_cast<double>(ref.a[i][j])));
  return worst;
}

double max_diff(const Mat3& a, const Mat3& b) {
  double worst = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) worst = std::fmax(worst, std::fabs(a(i, j) - b(i, j)));
  return worst;
}

}  // namespace

TEST_CASE("AP0 and AP1 RGB-to-XYZ matrices match the published ones", "[core][color]") {
  // SMPTE ST 2065-1:2012 and Academy TB-2014-004 (Informative Notes on SMPTE ST 2065-1),
  // section 4.1; AP1 from Academy S-2014-004 (ACEScg), section 4.3.
  const Mat3 ap0 = Mat3::from_rows({0.9525523959, 0.0000000000, 0.0000936786},
                                   {0.3439664498, 0.7281660966, -0.0721325464},
                                   {0.0000000000, 0.0000000000, 1.0088251844});
  const Mat3 ap1 = Mat3::from_rows({0.6624541811, 0.1340042065, 0.1561876870},
                                   {0.2722287168, 0.6740817658, 0.0536895174},
                                   {-0.0055746495, 0.0040607335, 1.0103391003});
  CHECK(max_diff(shbake::rgb_to_xyz(pr::kAp0), ap0) < kPublishedTolerance);
  CHECK(max_diff(shbake::rgb_to_xyz(pr::kAp1), ap1) < kPublishedTolerance);
}

TEST_CASE("RGB-to-XYZ and conversions match an independent long-double computation",
          "[core][color]") {
  for (const Primaries& p : {pr::kRec709, pr::kRec2020, pr::kP3D65, pr::kAp0, pr::kAp1}) {
    CHECK(max_diff(shbake::rgb_to_xyz(p), npm(p)) < kIndependentTolerance);
    // White maps to the white with Y = 1.
    const shbake::Vec3 w = shbake::rgb_to_xyz(p) * shbake::Vec3{1, 1, 1};
    CHECK(w.y == Approx(1.0).margin(1e-15));
    CHECK(w.x / (w.x + w.y + w.z) == Approx(p.white.x).margin(1e-15));
  }
  const std::pair<Primaries, Primaries> pairs[] = {
      {pr::kAp1, pr::kRec709}, {pr::kRec2020, pr::kRec709}, {pr::kP3D65, pr::kRec709},
      {pr::kAp0, pr::kAp1},    {pr::kRec709, pr::kAp1},     {pr::kAp0, pr::kRec2020}};
  for (const auto& [src, dst] : pairs) {
    CHECK(max_diff(shbake::rgb_conversion(src, dst), convert(src, dst)) < kIndependentTolerance);
  }
}

TEST_CASE("Rec.2020 to Rec.709 matches ITU-R BT.2087-0", "[core][color]") {
  // ITU-R BT.2087-0 (2015), section 2, the linear-light matrix from BT.2020 to BT.709
  // RGB, printed with 4 decimals: rounding <= 5e-5.
  const Mat3 published = Mat3::from_rows({1.6605, -0.5876, -0.0728}, {-0.1246, 1.1329, -0.0083},
                                         {-0.0182, -0.1006, 1.1187});
  CHECK(max_diff(shbake::rgb_conversion(pr::kRec2020, pr::kRec709), published) <= 5e-5 + 1e-12);
}

TEST_CASE("Bradford adaptation maps white to white and composes exactly", "[core][color]") {
  const Chromaticity d50{0.3457, 0.3585};
  CHECK(shbake::bradford_adaptation(pr::kD65, pr::kD65) == Mat3::identity());
  const Mat3 a = shbake::bradford_adaptation(pr::kAcesWhite, pr::kD65);
  const shbake::Vec3 w = a * shbake::xyz_of(pr::kAcesWhite);
  const shbake::Vec3 d65 = shbake::xyz_of(pr::kD65);
  CHECK(max_diff(Mat3::from_rows(w, w, w), Mat3::from_rows(d65, d65, d65)) < 1e-15);
  // von Kries in one cone space: W1 -> W2 -> W3 equals W1 -> W3.
  const Mat3 two_steps = shbake::bradford_adaptation(d50, pr::kD65) *
                         shbake::bradford_adaptation(pr::kAcesWhite, d50);
  CHECK(max_diff(two_steps, a) < 1e-15);
  CHECK(max_diff(a, bradford(pr::kAcesWhite, pr::kD65)) < kIndependentTolerance);
}

TEST_CASE("primaries that cannot define an RGB space are named", "[core][color]") {
  CHECK(shbake::primaries_problem(pr::kRec709).empty());
  CHECK(shbake::primaries_problem(pr::kAp0).empty());  // blue has y < 0: allowed
  Primaries p = pr::kRec709;
  p.green = {0.395, 0.195};  // on the line from red to blue
  CHECK_THAT(shbake::primaries_problem(p), Catch::Contains("collinear"));
  p = pr::kRec709;
  p.white = {0.7, 0.29};  // outside the triangle
  CHECK_THAT(shbake::primaries_problem(p), Catch::Contains("outside"));
  p = pr::kRec709;
  p.blue.y = 0;
  CHECK_THAT(shbake::primaries_problem(p), Catch::Contains("blue") && Catch::Contains("y = 0"));
  p = pr::kRec709;
  p.red.x = std::numeric_limits<double>::quiet_NaN();
  CHECK_THAT(shbake::primaries_problem(p), Catch::Contains("red"));
  CHECK(shbake::same_primaries(pr::kRec709, pr::kRec709, 0));
  CHECK_FALSE(shbake::same_primaries(pr::kRec709, pr::kP3D65, 1e-3));
}

}  // namespace t_unit_core_colorimetry_test
