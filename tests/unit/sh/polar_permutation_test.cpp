// SPDX-License-Identifier: MIT
// The exact D(M) of signed permutations that keep the polar axis, against the general
// zxzxz rotation (sh/rotation.h, a second algorithm: X90 tables and Euler angles) and a
// point identity of the basis.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

#include "core/error.h"
#include "core/mat3.h"
#include "sh/basis.h"
#include "sh/polar_permutation.h"
#include "sh/rotation.h"

namespace t_unit_sh_polar_permutation_test {

using namespace shbake;
using sh::ShCoeffs;

namespace {

// The 16 matrices [[B, 0], [0, s]], B a signed 2x2 permutation, s = +-1.
std::vector<Mat3> polar_permutations() {
  std::vector<Mat3> out;
  for (int anti = 0; anti < 2; ++anti) {
    for (double a : {1.0, -1.0}) {
      for (double b : {1.0, -1.0}) {
        for (double s : {1.0, -1.0}) {
          Mat3 m;
          m.m = {{{anti ? 0.0 : a, anti ? a : 0.0, 0.0}, {anti ? b : 0.0, anti ? 0.0 : b, 0.0}, {0.0, 0.0, s}}};
          out.push_back(m);
        }
      }
    }
  }
  return out;
}

ShCoeffs random_coeffs(int lmax, int channels, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ShCoeffs c(lmax, channels);
  for (double& v : c.data()) v = u(rng);
  return c;
}

}  // namespace

TEST_CASE("keeps_polar_axis accepts exactly the 16 polar signed permutations", "[sh][polar]") {
  for (const Mat3& m : polar_permutations()) CHECK(sh::keeps_polar_axis(m));
  Mat3 swap_xz;  // a signed permutation that moves the polar axis
  swap_xz.m = {{{0, 0, 1}, {0, 1, 0}, {1, 0, 0}}};
  CHECK_FALSE(sh::keeps_polar_axis(swap_xz));
  Mat3 almost = Mat3::identity();  // not exactly +-1
  almost.m[0][0] = 1.0 - 1e-16;
  CHECK_FALSE(sh::keeps_polar_axis(almost));
  Mat3 singular = Mat3::identity();
  singular.m[1][1] = 0.0;
  singular.m[1][0] = 1.0;  // two entries in column 0
  CHECK_FALSE(sh::keeps_polar_axis(singular));
  CHECK_THROWS_AS(sh::apply_polar_permutation(ShCoeffs(2, 1), swap_xz), Error);
}

TEST_CASE("apply_polar_permutation equals the zxzxz rotation", "[sh][polar]") {
  // zxzxz rounds (max |D D^T - I| ~ 1e-15 at lmax 24, sh/rotation.h); the permutation
  // does not. 1e-13 of the unit-size coefficients covers the rounding of the rotation.
  constexpr double kRotationRounding = 1e-13;
  constexpr int kLmax = 24;
  const ShCoeffs c = random_coeffs(kLmax, 3, 7);
  for (const Mat3& m : polar_permutations()) {
    const ShCoeffs exact = sh::apply_polar_permutation(c, m);
    const ShCoeffs general = sh::rotate(c, m, {sh::RotationMethod::zxzxz, false});
    double worst = 0.0;
    for (std::size_t i = 0; i < c.data().size(); ++i) {
      worst = std::max(worst, std::fabs(exact.data()[i] - general.data()[i]));
    }
    INFO("matrix rows " << m(0, 0) << " " << m(0, 1) << " / " << m(1, 0) << " " << m(1, 1) << " / " << m(2, 2));
    CHECK(worst <= kRotationRounding);
  }
}

TEST_CASE("apply_polar_permutation is exact and obeys the point identity at high lmax",
          "[sh][polar]") {
  // Above the rotation routines' range: every output value is exactly an input value of
  // the same band or its negative, and g(w) = f(M^T w) holds at random points up to the
  // rounding of the two basis sums. With unit random coefficients the sums are about
  // sqrt(num_coeffs / (4 pi)) ~ 200 in size; the basis is row-relative accurate to ~5e-13
  // at this degree (sh/basis.h), so 1e-9 sqrt(num_coeffs) (3.5e-9 of the sum) is ample.
  constexpr int kLmax = 700;
  constexpr double kPointRounding = 1e-9;
  const ShCoeffs c = random_coeffs(kLmax, 1, 11);
  const sh::Basis basis(kLmax);
  std::vector<double> y(static_cast<std::size_t>(basis.size())), yt(y.size());
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  for (const Mat3& m : polar_permutations()) {
    const ShCoeffs g = sh::apply_polar_permutation(c, m);
    for (int l : {0, 1, 2, 3, 10, 333, kLmax}) {
      std::vector<double> a, b;
      for (int mm = -l; mm <= l; ++mm) {
        a.push_back(std::fabs(c(sh::sh_index(l, mm), 0)));
        b.push_back(std::fabs(g(sh::sh_index(l, mm), 0)));
      }
      std::sort(a.begin(), a.end());
      std::sort(b.begin(), b.end());
      CHECK(a == b);
    }
    Vec3 w{n(rng), n(rng), n(rng)};
    w = (1.0 / std::sqrt(dot(w, w))) * w;
    basis.eval(w, y);
    basis.eval(transpose(m) * w, yt);
    double gw = 0.0, fw = 0.0;
    for (std::size_t i = 0; i < y.size(); ++i) {
      gw += g.data()[i] * y[i];
      fw += c.data()[i] * yt[i];
    }
    CHECK(std::fabs(gw - fw) <= kPointRounding * std::sqrt(static_cast<double>(y.size())));
  }
}

}  // namespace t_unit_sh_polar_permutation_test
