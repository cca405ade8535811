// SPDX-License-Identifier: MIT
// The band-by-band zxzxz rotation (sh/rotation_banded.h) against the table-driven one
// (sh::rotate, X90 in long double) where that exists, and by the defining properties
// (the point identity, orthogonality, the inverse) up to sh::kMaxLmax where it does not.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "core/axes.h"
#include "core/isa.h"
#include "core/rotation.h"
#include "sh/basis.h"
#include "sh/rotation.h"
#include "sh/rotation_banded.h"

namespace t_unit_sh_rotation_banded_test {

using namespace shbake;
using sh::ShCoeffs;

namespace {

ShCoeffs random_coeffs(int lmax, int channels, std::uint64_t seed) {
  ShCoeffs c(lmax, channels);
  std::uint64_t s = seed;
  for (double& v : c.data()) {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    v = static_cast<double>(s >> 11) * 0x1p-53 - 0.5;
  }
  return c;
}

// max over bands and channels of |a_l - b_l| / |b_l| (band norms; a zero band must stay
// zero): the natural measure of a rotation's error, which spreads over a band.
double band_error(const ShCoeffs& a, const ShCoeffs& b) {
  double worst = 0.0;
  for (int l = 0; l <= a.lmax(); ++l) {
    for (int ch = 0; ch < a.channels(); ++ch) {
      double d2 = 0.0, n2 = 0.0;
      for (int m = -l; m <= l; ++m) {
        const double x = a(sh::sh_index(l, m), ch), y = b(sh::sh_index(l, m), ch);
        d2 += (x - y) * (x - y);
        n2 += y * y;
      }
      worst = std::max(worst, n2 > 0.0 ? std::sqrt(d2 / n2) : (d2 > 0.0 ? HUGE_VAL : 0.0));
    }
  }
  return worst;
}

const Mat3 kGridToDefault = transpose(axes_matrix(Axes::parse("z,x,y")));

}  // namespace

TEST_CASE("banded rotation equals the table-driven zxzxz", "[rotation][banded]") {
  // Both are rounding-level (the tables' point error is 2e-15, docs/numerics.md); they
  // differ by the rounding of two double paths, measured <= 3e-15 of the band norm at
  // lmax 128 (the table path rotates quarter turns by the double nearest pi/2, the banded
  // one exactly). 1e-13 leaves room for other compilers.
  constexpr double kAgreement = 1e-13;
  const ShCoeffs c = random_coeffs(128, 3, 7);
  for (const auto& [name, m] : std::vector<std::pair<std::string, Mat3>>{
           {"general", matrix_from_zyz({0.3, 1.1, -0.4})},
           {"beta 90 degrees", parse_rotation("zyz-deg:40,90,-20").matrix},
           {"grid to default frame", kGridToDefault},
           {"axes y,z,x", axes_matrix(Axes::parse("y,z,x"))},
           {"mirror", Mat3::from_rows({-1, 0, 0}, {0, 1, 0}, {0, 0, 1}) * matrix_from_zyz({0.3, 2.1, 1.4})},
           {"polar axis kept", axes_matrix(Axes::parse("-y,x,-z"))},
           {"identity", Mat3::identity()}}) {
    const ShCoeffs table = sh::rotate(c, m, {sh::RotationMethod::zxzxz, false});
    const ShCoeffs banded = sh::rotate_banded(c, m, {Exec{2}});
    INFO(name);
    CHECK(band_error(banded, table) <= kAgreement);
  }
}

TEST_CASE("banded rotation satisfies the point identity at lmax 1000", "[rotation][banded]") {
  // g = D(M) f means g(w) = f(M^T w) (sh/rotation.h). Both sides are sums of 10^6 terms
  // f_i Y_i; their rounding is about eps sqrt(N) sum |f_i Y_i| / sqrt(N) plus the basis's
  // 5e-13 at l = 1000: held to 1e-12 of sum |f_i Y_i| (measured 2e-15 to 1e-14).
  constexpr double kPoint = 1e-12;
  const int lmax = 1000;
  const ShCoeffs f = random_coeffs(lmax, 1, 11);
  const Mat3 m = matrix_from_zyz({2.0, 0.7, -1.3});
  const ShCoeffs g = sh::rotate_banded(f, m, {Exec{2}});
  const sh::Basis basis(lmax);
  std::vector<double> yw(static_cast<std::size_t>(basis.size())), yr(yw.size());
  for (const Vec3 w : {Vec3{0.48, 0.6, 0.64}, Vec3{0.0, 0.0, 1.0}, Vec3{-0.8, 0.0, -0.6}}) {
    basis.eval(w, yw);
    basis.eval(transpose(m) * w, yr);
    double lhs = 0.0, rhs = 0.0, scale = 0.0;
    for (std::size_t i = 0; i < yw.size(); ++i) {
      lhs += g.data()[i] * yw[i];
      rhs += f.data()[i] * yr[i];
      scale += std::fabs(f.data()[i] * yr[i]);
    }
    CHECK(std::fabs(lhs - rhs) <= kPoint * scale);
  }
}

TEST_CASE("banded rotation is orthogonal and inverted by the transpose up to lmax 2800", "[rotation][banded]") {
  // Band norms kept and D(M^T) D(M) f = f: measured 1e-14 and 3e-14 of the band norm at
  // lmax 2800 (the rows of Delta^l run in double with per-column exponents; without them
  // the corner values, 2^-l, underflow from l = 1022 on and the error is of order 1). The
  // general rotation is given by its exact ZYZ angles both ways: angles extracted from a
  // rounded matrix are off by ~1e-16 rad, which moves band l by ~l 1e-16 (3e-13 here), an
  // error of the input, not of the rotation. Bands are independent, so the low ones and
  // the top 50 carry values and the rest are zero (zero bands are skipped; a full vector at
  // this degree takes seconds).
  constexpr double kBand = 1e-13;
  const int lmax = sh::kMaxLmax;
  ShCoeffs f = random_coeffs(lmax, 1, 3);
  for (int i = sh::num_coeffs(8); i < sh::num_coeffs(lmax - 50); ++i) f(i, 0) = 0.0;
  const EulerZyz e{0.3, 1.1, -0.4}, inverse{0.4, -1.1, -0.3};
  for (const bool general : {false, true}) {
    const Mat3 m = general ? matrix_from_zyz(e) : kGridToDefault;
    const ShCoeffs g = general ? sh::rotate_banded(f, m, {Exec{2}}, e) : sh::rotate_banded(f, m, {Exec{2}});
    double norm_error = 0.0;
    for (int l = 0; l <= lmax; ++l) {
      double nf = 0.0, ng = 0.0;
      for (int k = -l; k <= l; ++k) {
        nf += f(sh::sh_index(l, k), 0) * f(sh::sh_index(l, k), 0);
        ng += g(sh::sh_index(l, k), 0) * g(sh::sh_index(l, k), 0);
      }
      if (nf > 0.0) norm_error = std::max(norm_error, std::fabs(std::sqrt(ng / nf) - 1.0));
      if (nf == 0.0) CHECK(ng == 0.0);
    }
    const ShCoeffs back = general ? sh::rotate_banded(g, transpose(m), {Exec{2}}, inverse)
                                  : sh::rotate_banded(g, transpose(m), {Exec{2}});
    const double back_error = band_error(back, f);
    INFO((general ? "general" : "quarter turn") << ": band norm error " << norm_error << ", inverse " << back_error);
    CHECK(norm_error <= kBand);
    CHECK(back_error <= kBand);
  }
}

TEST_CASE("banded rotation gives the same bytes for any thread count and build", "[rotation][banded]") {
  const ShCoeffs c = random_coeffs(120, 3, 5);
  for (const Mat3& m : {kGridToDefault, matrix_from_zyz({0.3, 1.1, -0.4})}) {
    const ShCoeffs reference = sh::rotate_banded(c, m, {Exec{1}});
    for (int threads : {2, 3}) {
      for (IsaChoice isa : {IsaChoice::best, IsaChoice::avx2, IsaChoice::baseline}) {
        const ShCoeffs r = sh::rotate_banded(c, m, {Exec{threads}, isa});
        CHECK(std::memcmp(r.data().data(), reference.data().data(), r.data().size_bytes()) == 0);
      }
    }
  }
}

TEST_CASE("banded rotation of values near the double limit", "[rotation][banded]") {
  // Bands are scaled by powers of two, exactly: 2^1000 c rotates to 2^1000 D c, bit for bit.
  const ShCoeffs c = random_coeffs(40, 3, 9);
  ShCoeffs big = c;
  for (double& v : big.data()) v = std::ldexp(v, 1000);
  const Mat3 m = matrix_from_zyz({0.3, 1.1, -0.4});
  const ShCoeffs small = sh::rotate_banded(c, m);
  const ShCoeffs large = sh::rotate_banded(big, m);
  for (std::size_t i = 0; i < small.data().size(); ++i) {
    CHECK(large.data()[i] == std::ldexp(small.data()[i], 1000));
  }
}

}  // namespace t_unit_sh_rotation_banded_test
