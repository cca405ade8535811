// SPDX-License-Identifier: MIT
// 3x3 rotations (src/core/rotation.h): closed forms, the gimbal-safe ZYZ extraction, the
// nearest orthogonal matrix and the --rotation syntax.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "core/constants.h"
#include "core/error.h"
#include "core/rotation.h"

namespace t_unit_core_rotation_test {

using namespace shbake;

namespace {

// Products of a few double rotation matrices are orthogonal and reproducible to a few
// units of rounding (eps = 2.2e-16) per entry.
constexpr double kRounding = 1e-15;

double max_diff(const Mat3& a, const Mat3& b) {
  double e = 0.0;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) e = std::fmax(e, std::fabs(a(i, j) - b(i, j)));
  }
  return e;
}

bool is_invalid_argument(const Error& e) { return e.kind() == ErrorKind::invalid_argument; }

Mat3 random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  return matrix_from_quaternion(g(rng), g(rng), g(rng), g(rng));
}

/// The textbook ZYZ extraction, to show what the hybrid formula avoids.
EulerZyz naive_zyz(const Mat3& r) {
  return {std::atan2(r(1, 2), r(0, 2)), std::atan2(std::hypot(r(0, 2), r(1, 2)), r(2, 2)),
          std::atan2(r(2, 1), -r(2, 0))};
}

}  // namespace

TEST_CASE("elementary rotations are active and right-handed", "[core][rotation]") {
  const double q = kPi / 2;
  CHECK(max_diff(rotation_z(q), Mat3::from_rows({0, -1, 0}, {1, 0, 0}, {0, 0, 1})) <= kRounding);
  CHECK(max_diff(rotation_x(q), Mat3::from_rows({1, 0, 0}, {0, 0, -1}, {0, 1, 0})) <= kRounding);
  CHECK(max_diff(rotation_y(q), Mat3::from_rows({0, 0, 1}, {0, 1, 0}, {-1, 0, 0})) <= kRounding);
  // The zyz product equals its factors multiplied out.
  const EulerZyz e{0.3, 1.2, -2.5};
  CHECK(max_diff(matrix_from_zyz(e), rotation_z(0.3) * rotation_y(1.2) * rotation_z(-2.5)) == 0.0);
}

TEST_CASE("ZYZ extraction reproduces the matrix for random and gimbal rotations",
          "[core][rotation]") {
  std::mt19937_64 rng(7);
  for (int t = 0; t < 200; ++t) {
    const Mat3 r = random_rotation(rng);
    const EulerZyz e = zyz_from_matrix(r);
    CHECK(e.beta >= 0.0);
    CHECK(e.beta <= kPi);
    CHECK(std::fabs(e.alpha) <= kPi);
    CHECK(std::fabs(e.gamma) <= kPi);
    CHECK(max_diff(matrix_from_zyz(e), r) <= 2 * kRounding);
  }
  // docs/numerics.md#euler-extraction: at beta = 1e-12 the textbook formula loses 4e-5; the hybrid
  // one keeps rounding level. R carries realistic rounding: it is formed as Q (Q^T T).
  for (double beta : {0.0, 1e-12, 1e-9, kPi - 1e-9, kPi, 1e-5, kPi / 2}) {
    for (double alpha : {-2.0, 0.4, 3.0}) {
      const Mat3 t = matrix_from_zyz({alpha, beta, 0.7});
      const Mat3 q = random_rotation(rng);
      const Mat3 r = q * (transpose(q) * t);
      const EulerZyz e = zyz_from_matrix(r);
      INFO("beta " << beta << " alpha " << alpha);
      CHECK(max_diff(matrix_from_zyz(e), r) <= 2 * kRounding);
      if (beta == 1e-12) CHECK(max_diff(matrix_from_zyz(naive_zyz(r)), r) > 1e3 * kRounding);
    }
  }
  // Exact gimbal matrices: the identity and a half turn about y.
  CHECK(max_diff(matrix_from_zyz(zyz_from_matrix(Mat3::identity())), Mat3::identity()) <= kRounding);
  const Mat3 half_y = Mat3::from_rows({-1, 0, 0}, {0, 1, 0}, {0, 0, -1});
  const EulerZyz e = zyz_from_matrix(half_y);
  CHECK(e.beta == kPi);
  CHECK(max_diff(matrix_from_zyz(e), half_y) <= kRounding);
}

TEST_CASE("quaternions and axis-angle agree with each other and with closed forms",
          "[core][rotation]") {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g;
  for (int t = 0; t < 50; ++t) {
    const Vec3 axis{g(rng), g(rng), g(rng)};
    const double angle = 3.0 * g(rng);
    const Vec3 k = normalize(axis);
    const double s = std::sin(angle / 2);
    const Mat3 from_q = matrix_from_quaternion(std::cos(angle / 2), s * k.x, s * k.y, s * k.z);
    CHECK(max_diff(from_q, matrix_from_axis_angle(axis, angle)) <= 4 * kRounding);
    // A quaternion's scale does not matter; q and -q are the same rotation.
    CHECK(max_diff(from_q, matrix_from_quaternion(-5 * std::cos(angle / 2), -5 * s * k.x,
                                                  -5 * s * k.y, -5 * s * k.z)) <= 4 * kRounding);
    // The axis is fixed, and the rotation is orthogonal with determinant 1.
    const Vec3 ka = from_q * k;
    CHECK(std::fabs(ka.x - k.x) + std::fabs(ka.y - k.y) + std::fabs(ka.z - k.z) <= 4 * kRounding);
    CHECK(orthogonality_error(from_q) <= 2 * kRounding);
    CHECK(std::fabs(determinant(from_q) - 1.0) <= 2 * kRounding);
  }
  CHECK(max_diff(matrix_from_axis_angle({0, 0, 2}, 0.9), rotation_z(0.9)) <= kRounding);
  CHECK(max_diff(matrix_from_axis_angle({-1, 0, 0}, 0.9), rotation_x(-0.9)) <= kRounding);
}

TEST_CASE("angles in degrees are reduced exactly", "[core][rotation]") {
  for (int k = -8; k <= 8; ++k) {
    double s = 0, c = 0;
    sincos_degrees(90.0 * k, s, c);
    const int q = ((k % 4) + 4) % 4;
    CHECK(s == (q == 1 ? 1.0 : (q == 3 ? -1.0 : 0.0)));
    CHECK(c == (q == 0 ? 1.0 : (q == 2 ? -1.0 : 0.0)));
    if (s == 0.0) CHECK_FALSE(std::signbit(s));  // no negative zeros
    if (c == 0.0) CHECK_FALSE(std::signbit(c));
  }
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-720, 720);
  for (int t = 0; t < 200; ++t) {
    const double d = u(rng);
    double s = 0, c = 0;
    sincos_degrees(d, s, c);
    // Against long double: the reduction is exact, so only the final sin/cos and the
    // degree-to-radian product round.
    const long double r = static_cast<long double>(d) * 3.14159265358979323846264338327950288L / 180.0L;
    CHECK(std::fabs(s - static_cast<double>(std::sin(r))) <= 4e-16);
    CHECK(std::fabs(c - static_cast<double>(std::cos(r))) <= 4e-16);
  }
  const Mat3 rx = matrix_from_axis_angle_degrees({1, 0, 0}, 90);
  CHECK(rx == Mat3::from_rows({1, 0, 0}, {0, 0, -1}, {0, 1, 0}));
  const auto axes = axes_from_matrix(rx);
  REQUIRE(axes);
  CHECK(axes->to_string() == "x,-z,y");
}

TEST_CASE("the nearest orthogonal matrix is the polar factor", "[core][rotation]") {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1e-6, 1e-6);
  for (int t = 0; t < 20; ++t) {
    Mat3 r = random_rotation(rng);
    if (t % 2) r = r * Mat3::from_rows({1, 0, 0}, {0, 1, 0}, {0, 0, -1});  // mirrors too
    Mat3 m = r;
    for (auto& row : m.m) {
      for (double& v : row) v += u(rng);
    }
    const Mat3 q = nearest_orthogonal(m);
    CHECK(orthogonality_error(q) <= 2 * kRounding);
    CHECK(std::fabs(std::fabs(determinant(q)) - 1.0) <= 2 * kRounding);
    CHECK(max_diff(q, r) <= 4e-6);
    // Independent characterisation: M = Q S with S = Q^T M symmetric (positive definite).
    const Mat3 s = transpose(q) * m;
    CHECK(max_diff(s, transpose(s)) <= 4 * kRounding);
    CHECK(s(0, 0) > 0.5);
    CHECK(s(1, 1) > 0.5);
    CHECK(s(2, 2) > 0.5);
  }
  const Mat3 perm = Mat3::from_rows({0, 0, -1}, {1, 0, 0}, {0, -1, 0});
  CHECK(nearest_orthogonal(perm) == perm);
}

TEST_CASE("axes_from_matrix recognises exactly the signed permutations", "[core][rotation]") {
  for (const char* spec : {"x,y,z", "x,z,-y", "-x,-y,z", "z,x,y", "-y,x,-z"}) {
    const Axes a = Axes::parse(spec);
    const auto back = axes_from_matrix(axes_matrix(a));
    REQUIRE(back);
    CHECK(back->to_string() == a.to_string());
  }
  CHECK_FALSE(axes_from_matrix(rotation_z(0.1)));
  CHECK_FALSE(axes_from_matrix(Mat3::from_rows({1, 0, 0}, {1, 0, 0}, {0, 0, 1})));
  CHECK_FALSE(axes_from_matrix(Mat3::from_rows({2, 0, 0}, {0, 1, 0}, {0, 0, 1})));
}

TEST_CASE("parse_rotation reads every form", "[core][rotation]") {
  const RotationSpec q = parse_rotation("quat:0.70710678118654752,0,0,0.70710678118654752");
  CHECK(max_diff(q.matrix, rotation_z(kPi / 2)) <= kRounding);
  CHECK(q.text == "quat:0.70710678118654752,0,0,0.70710678118654752");
  CHECK_FALSE(q.zyz);
  CHECK(parse_rotation("quat:1,0,0,0").matrix == Mat3::identity());

  CHECK(parse_rotation("axis-angle-deg:0,0,1,90").matrix == Mat3::from_rows({0, -1, 0}, {1, 0, 0}, {0, 0, 1}));
  CHECK(max_diff(parse_rotation("axis-angle-rad:0,1,0,0.25").matrix, rotation_y(0.25)) <= kRounding);

  const RotationSpec z = parse_rotation("zyz-deg:90,180,-90");
  // Rz(90) Ry(180) Rz(-90) is the half turn about Rz(90) y = -x.
  CHECK(z.matrix == Mat3::from_rows({1, 0, 0}, {0, -1, 0}, {0, 0, -1}));
  REQUIRE(z.zyz);
  CHECK(std::fabs(z.zyz->beta - kPi) <= kRounding);
  const RotationSpec zr = parse_rotation("zyz-rad:0.1,+0.2,-0.3");
  REQUIRE(zr.zyz);
  CHECK(zr.zyz->alpha == 0.1);
  CHECK(zr.zyz->beta == 0.2);
  CHECK(zr.zyz->gamma == -0.3);
  CHECK(zr.matrix == matrix_from_zyz({0.1, 0.2, -0.3}));

  // Six significant digits: accepted and snapped to orthogonal.
  const RotationSpec m = parse_rotation("matrix:0.707107,-0.707107,0,0.707107,0.707107,0,0,0,1");
  CHECK(orthogonality_error(m.matrix) <= 2 * kRounding);
  CHECK(max_diff(m.matrix, rotation_z(kPi / 4)) <= 1e-15 + 1e-6);
  const RotationSpec mirror = parse_rotation("matrix:1,0,0,0,1,0,0,0,-1");
  CHECK(determinant(mirror.matrix) == -1.0);

  CHECK(parse_rotation("axes:x,z,-y").matrix == Mat3::from_rows({1, 0, 0}, {0, 0, 1}, {0, -1, 0}));
  CHECK(determinant(parse_rotation("axes:-x,y,z").matrix) == -1.0);
}

TEST_CASE("quaternions and axes of any finite size give the rotation they mean", "[core][rotation]") {
  // A quaternion's scale does not matter, down to subnormals and up to the double limit:
  // (1, 1, 0, 0) is the quarter turn about +x, (1, 0, 0, 0) the identity. Squaring 1e308
  // overflows and squaring 1e-320 underflows, which made the first the identity and the
  // second NaN. Expectations: closed forms, to rounding (kRounding).
  const Mat3 quarter_x = Mat3::from_rows({1, 0, 0}, {0, 0, -1}, {0, 1, 0});
  for (const char* text : {"quat:1e308,1e308,0,0", "quat:-1.7e308,-1.7e308,0,0", "quat:1e-320,1e-320,0,0",
                           "quat:4.9e-324,4.9e-324,0,0", "axis-angle-deg:1e308,0,0,90",
                           "axis-angle-deg:1e-320,0,0,90", "axis-angle-rad:1.7e308,0,0,1.5707963267948966"}) {
    INFO(text);
    CHECK(max_diff(parse_rotation(text).matrix, quarter_x) <= kRounding);
  }
  for (const char* text : {"quat:1e-320,0,0,0", "quat:1.7e308,0,0,0", "quat:4.9e-324,0,0,0"}) {
    INFO(text);
    CHECK(parse_rotation(text).matrix == Mat3::identity());
  }
  // A general quaternion scaled by 2^1000 gives exactly the unscaled matrix (the scaling
  // is by a power of two).
  const Mat3 q = matrix_from_quaternion(0.9, 0.1, -0.3, 0.2);
  CHECK(matrix_from_quaternion(std::ldexp(0.9, 1000), std::ldexp(0.1, 1000), std::ldexp(-0.3, 1000),
                               std::ldexp(0.2, 1000)) == q);
}

TEST_CASE("parse_rotation refuses malformed text with the reason", "[core][rotation]") {
  using Catch::Matchers::Contains;
  const std::vector<std::pair<std::string, std::string>> cases{
      {"quat1,0,0,0", "no form given"},
      {"euler:1,2,3", "unknown form 'euler'"},
      {"quat:1,0,0", "4 numbers are needed"},
      {"quat:1,0,0,0,0", "4 numbers are needed"},
      {"quat:0,0,0,0", "the quaternion is zero"},
      {"quat:1,0,x,0", "'x' is not a number"},
      {"quat:1,0,,0", "'' is not a number"},
      {"quat:1,0,0,0 ", "is not a number"},
      {"quat:nan,0,0,1", "finite"},
      {"zyz-deg:1,2,inf", "finite"},
      {"zyz-rad:1,2", "3 numbers are needed"},
      {"axis-angle-deg:0,0,0,90", "the axis must be non-zero"},
      {"matrix:1,0,0,0,1,0,0,0,1.01", "not orthonormal"},
      {"matrix:2,0,0,0,2,0,0,0,2", "not orthonormal"},
      {"matrix:1,0,0,0,1,0,0,0", "9 numbers are needed"},
      {"axes:x,x,z", "an axis is used twice"},
      {"axes:", "wrong number of entries"},
      {"", "no form given"},
  };
  for (const auto& [text, why] : cases) {
    INFO(text);
    try {
      parse_rotation(text);
      FAIL("accepted");
    } catch (const Error& e) {
      CHECK(is_invalid_argument(e));
      CHECK_THAT(e.what(), Contains(why));
      CHECK_THAT(e.what(), Contains("rotation '" + text + "'"));
      CHECK_THAT(e.what(), Contains("zyz-deg:ALPHA,BETA,GAMMA"));
    }
  }
}

}  // namespace t_unit_core_rotation_test
