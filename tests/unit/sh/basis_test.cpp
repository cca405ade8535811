// SPDX-License-Identifier: MIT
// Tests of the SH basis (src/sh/basis.h), each against an independent expectation:
// quadrature orthonormality, the addition theorem, closed forms, Legendre's own
// recurrence, the sectoral closed form, and a long-double run of the recurrence.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

#include "core/constants.h"
#include "sh/basis.h"

namespace t_unit_sh_basis_test {

using shbake::Vec3;
using shbake::sh::Basis;
using shbake::sh::num_coeffs;
using shbake::sh::sh_index;

namespace {

// Gauss-Legendre nodes and weights on [-1, 1] by Newton iteration on P_n, in long double.
struct Quadrature {
  std::vector<double> x;
  std::vector<double> w;
};
Quadrature gauss_legendre(int n) {
  const long double pi = 3.141592653589793238462643383279502884L;
  Quadrature q;
  for (int i = 0; i < n; ++i) {
    long double z = std::cos(pi * (i + 0.75L) / (n + 0.5L));
    long double dp = 0;
    for (int it = 0; it < 100; ++it) {
      long double p0 = 1, p1 = z;
      for (int k = 2; k <= n; ++k) {
        const long double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (z * p1 - p0) / (z * z - 1);
      const long double dz = p1 / dp;
      z -= dz;
      if (std::fabs(dz) < 1e-19L) break;
    }
    q.x.push_back(static_cast<double>(z));
    q.w.push_back(static_cast<double>(2 / ((1 - z * z) * dp * dp)));
  }
  return q;
}

Vec3 from_angles(double theta, double phi) {
  return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

std::vector<Vec3> random_dirs(int count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<Vec3> dirs;
  while (static_cast<int>(dirs.size()) < count) {
    const Vec3 v{n(rng), n(rng), n(rng)};
    const double len = shbake::length(v);
    if (len > 1e-3) dirs.push_back((1.0 / len) * v);
  }
  return dirs;
}

// Directions at both poles and with sin(theta) = 1e-8 on either side.
std::vector<Vec3> extreme_dirs() {
  const double s = 1e-8, c = std::sqrt(1.0 - s * s);
  return {{0, 0, 1}, {0, 0, -1}, {s, 0, c}, {0, -s, -c}, {s * 0.6, s * 0.8, c}};
}

}  // namespace

TEST_CASE("sh basis is orthonormal under Gauss-Legendre x uniform-phi quadrature",
          "[sh][basis]") {
  // The rule with n_theta >= lmax + 1 nodes and n_phi >= 2 lmax + 1 angles integrates
  // every product Y_i Y_j (degree <= 2 lmax) exactly, so the Gram matrix is I up to
  // rounding: a few hundred terms of size <= 1 give ~1e-14; 1e-13 is the bar.
  constexpr double kTolerance = 1e-13;
  for (int lmax : {0, 1, 2, 3, 4, 5, 8, 12, 16}) {
    const Basis basis(lmax);
    const int n = basis.size();
    const Quadrature gl = gauss_legendre(lmax + 2);
    const int nphi = 2 * lmax + 3;
    std::vector<double> gram(static_cast<std::size_t>(n * n), 0.0);
    std::vector<double> y(static_cast<std::size_t>(n));
    for (std::size_t k = 0; k < gl.x.size(); ++k) {
      const double z = gl.x[k];
      const double s = std::sqrt((1 - z) * (1 + z));
      for (int j = 0; j < nphi; ++j) {
        const double phi = shbake::kTwoPi * j / nphi;
        basis.eval({s * std::cos(phi), s * std::sin(phi), z}, y);
        const double w = gl.w[k] * shbake::kTwoPi / nphi;
        for (int a = 0; a < n; ++a) {
          for (int b = 0; b < n; ++b) {
            gram[static_cast<std::size_t>(a * n + b)] +=
                w * y[static_cast<std::size_t>(a)] * y[static_cast<std::size_t>(b)];
          }
        }
      }
    }
    double worst = 0.0;
    for (int a = 0; a < n; ++a) {
      for (int b = 0; b < n; ++b) {
        const double expected = a == b ? 1.0 : 0.0;
        worst = std::max(worst, std::fabs(gram[static_cast<std::size_t>(a * n + b)] - expected));
      }
    }
    INFO("lmax " << lmax << " worst |G - I| " << worst);
    CHECK(worst <= kTolerance);
  }
}

TEST_CASE("sh basis satisfies the addition theorem for every l <= 2000", "[sh][basis]") {
  // sum_m Y_lm(w)^2 = (2l + 1) / (4 pi) for every direction. The recurrence's row-relative
  // error is ~5e-12 at l = 2000 (docs/numerics.md#basis-recurrence); 1e-11 is the bar.
  constexpr double kTolerance = 1e-11;
  constexpr int kLmax = 2000;
  const Basis basis(kLmax);
  std::vector<double> y(static_cast<std::size_t>(basis.size()));
  std::vector<Vec3> dirs = random_dirs(12, 20261213);
  for (const Vec3& d : extreme_dirs()) dirs.push_back(d);
  for (const Vec3& d : dirs) {
    basis.eval(d, y);
    double worst = 0.0;
    int worst_l = 0;
    for (int l = 0; l <= kLmax; ++l) {
      long double sum = 0;
      for (int m = -l; m <= l; ++m) {
        const long double v = y[static_cast<std::size_t>(sh_index(l, m))];
        sum += v * v;
      }
      const double expected = (2.0 * l + 1.0) / shbake::kFourPi;
      const double rel = std::fabs(static_cast<double>(sum) - expected) / expected;
      if (rel > worst) {
        worst = rel;
        worst_l = l;
      }
    }
    INFO("direction (" << d.x << ", " << d.y << ", " << d.z << ") worst l " << worst_l
                       << " relative error " << worst);
    CHECK(worst <= kTolerance);
  }
}

TEST_CASE("sh basis matches the closed forms of l <= 3", "[sh][basis]") {
  // Closed forms in spherical angles (no Condon-Shortley phase), written from the
  // definition Y_lm = sqrt(2) K_lm P_l^m(cos theta) {cos, sin}(|m| phi), independently of
  // the polynomial constants in basis_fixed.cpp. The nine l <= 2 constants are those of
  // Ramamoorthi & Hanrahan 2001 (0.282095, 0.488603, 1.092548, 0.315392, 0.546274) in
  // exact form. Both sides are accurate to a few ulp: 1e-14 absolute.
  constexpr double kTolerance = 1e-14;
  const double pi = shbake::kPi;
  const Basis recurrence_only(8);  // lmax > 4: eval() takes the recurrence
  std::vector<double> y(static_cast<std::size_t>(num_coeffs(8)));
  std::vector<Vec3> dirs = random_dirs(40, 7);
  for (const Vec3& d : extreme_dirs()) dirs.push_back(d);
  for (const Vec3& d : dirs) {
    recurrence_only.eval(d, y);
    const double t = std::atan2(std::hypot(d.x, d.y), d.z);  // accurate at the poles too
    const double p = std::atan2(d.y, d.x);
    const double st = std::sin(t), ct = std::cos(t);
    const double expected[16] = {
        0.5 * std::sqrt(1 / pi),
        std::sqrt(3 / (4 * pi)) * st * std::sin(p),
        std::sqrt(3 / (4 * pi)) * ct,
        std::sqrt(3 / (4 * pi)) * st * std::cos(p),
        0.25 * std::sqrt(15 / pi) * st * st * std::sin(2 * p),
        0.5 * std::sqrt(15 / pi) * st * ct * std::sin(p),
        0.25 * std::sqrt(5 / pi) * (3 * ct * ct - 1),
        0.5 * std::sqrt(15 / pi) * st * ct * std::cos(p),
        0.25 * std::sqrt(15 / pi) * st * st * std::cos(2 * p),
        0.25 * std::sqrt(35 / (2 * pi)) * st * st * st * std::sin(3 * p),
        0.25 * std::sqrt(105 / pi) * st * st * ct * std::sin(2 * p),
        0.25 * std::sqrt(21 / (2 * pi)) * st * (5 * ct * ct - 1) * std::sin(p),
        0.25 * std::sqrt(7 / pi) * (5 * ct * ct * ct - 3 * ct),
        0.25 * std::sqrt(21 / (2 * pi)) * st * (5 * ct * ct - 1) * std::cos(p),
        0.25 * std::sqrt(105 / pi) * st * st * ct * std::cos(2 * p),
        0.25 * std::sqrt(35 / (2 * pi)) * st * st * st * std::cos(3 * p),
    };
    for (int i = 0; i < 16; ++i) {
      INFO("index " << i << " at (" << d.x << ", " << d.y << ", " << d.z << ")");
      CHECK(std::fabs(y[static_cast<std::size_t>(i)] - expected[i]) <= kTolerance);
    }
  }
  // The published 6-digit Ramamoorthi-Hanrahan constants, to their printed precision.
  const Basis b2(2);
  std::vector<double> y2(9);
  b2.eval({0.0, 0.0, 1.0}, y2);
  CHECK(std::fabs(y2[0] - 0.282095) < 5e-7);
  CHECK(std::fabs(y2[2] - 0.488603) < 5e-7);
  CHECK(std::fabs(y2[6] - 2 * 0.315392) < 1e-6);
  const double r = std::sqrt(0.5);
  b2.eval({r, r, 0.0}, y2);
  CHECK(std::fabs(y2[4] - 1.092548 * 0.5) < 5e-7);
  CHECK(std::fabs(y2[8] - 0.0) < 1e-15);
  b2.eval({1.0, 0.0, 0.0}, y2);
  CHECK(std::fabs(y2[8] - 0.546274) < 5e-7);
  CHECK(std::fabs(y2[6] + 0.315392) < 5e-7);
}

TEST_CASE("sh fixed polynomial path equals the general recurrence for lmax <= 4",
          "[sh][basis]") {
  // Two independent codings of the same functions; values are <= 1.5 in size and each is
  // a few ulp from exact: 1e-14 absolute.
  constexpr double kTolerance = 1e-14;
  const Basis basis(shbake::sh::kMaxFixedLmax);
  std::vector<double> fixed(25), general(25);
  std::vector<Vec3> dirs = random_dirs(200, 99);
  for (const Vec3& d : extreme_dirs()) dirs.push_back(d);
  for (const Vec3& d : dirs) {
    for (int lmax = 0; lmax <= shbake::sh::kMaxFixedLmax; ++lmax) {
      shbake::sh::eval_fixed(lmax, d, fixed);
      basis.eval_recurrence(d, general);
      for (int i = 0; i < num_coeffs(lmax); ++i) {
        INFO("lmax " << lmax << " index " << i);
        CHECK(std::fabs(fixed[static_cast<std::size_t>(i)] - general[static_cast<std::size_t>(i)]) <=
              kTolerance);
      }
    }
  }
}

TEST_CASE("sh zonal harmonics equal Legendre polynomials from Bonnet's recurrence",
          "[sh][basis]") {
  // Y_l0 = sqrt((2l+1)/(4 pi)) P_l(z), with P_l from (l+1) P_l+1 = (2l+1) z P_l - l P_l-1
  // in long double: an independent algorithm (unnormalised, |P_l| <= 1, stable). The
  // bound scales with the size of Y_l0; 1e-11 matches the row-relative accuracy of
  // the normalised recurrence at l = 2000.
  constexpr double kTolerance = 1e-11;
  constexpr int kLmax = 2000;
  const Basis basis(kLmax);
  std::vector<double> y(static_cast<std::size_t>(basis.size()));
  std::vector<Vec3> dirs = random_dirs(6, 3);
  for (const Vec3& d : extreme_dirs()) dirs.push_back(d);
  for (const Vec3& d : dirs) {
    basis.eval(d, y);
    // cos(theta) from sin(theta) in long double: near the poles the double z = 1 has lost
    // the 1 - cos(theta) ~ theta^2 / 2 that P_l at l ~ 2000 depends on.
    const long double s = std::hypot(static_cast<long double>(d.x), static_cast<long double>(d.y));
    const long double z = std::copysign(std::sqrt((1 - s) * (1 + s)), static_cast<long double>(d.z));
    long double p0 = 1, p1 = z;
    double worst = 0;
    for (int l = 0; l <= kLmax; ++l) {
      const long double pl = l == 0 ? p0 : p1;
      if (l >= 1) {
        const long double p2 = ((2 * l + 1) * z * p1 - l * p0) / (l + 1);
        p0 = p1;
        p1 = p2;
      }
      const double scale = std::sqrt((2.0 * l + 1.0) / shbake::kFourPi);
      const double expected = scale * static_cast<double>(pl);
      worst = std::max(worst, std::fabs(y[static_cast<std::size_t>(sh_index(l, 0))] - expected) / scale);
    }
    INFO("z = " << d.z << " worst error relative to sqrt((2l+1)/4pi): " << worst);
    CHECK(worst <= kTolerance);
  }
}

TEST_CASE("sh sectoral harmonics equal their closed form, down to underflow", "[sh][basis]") {
  // P̄_mm = (1/sqrt(4 pi)) sqrt(prod_{k<=m} (2k+1)/(2k)) sin^m(theta), evaluated in logs.
  // Where the value is representable the relative error must be <= 1e-11 (the log form's
  // own error is ~|log| * eps <= 1e-13); where it is below 1e-290 it must not be garbage.
  constexpr double kTolerance = 1e-11;
  constexpr int kLmax = 2000;
  const Basis basis(kLmax);
  std::vector<double> y(static_cast<std::size_t>(basis.size()));
  for (double theta : {0.2, 0.7, 1.2, 1.5707963267948966, 2.9}) {
    const double phi = 0.3;
    basis.eval(from_angles(theta, phi), y);
    long double log_p = -0.5L * std::log(4.0L * 3.141592653589793238462643383279502884L);
    const long double log_s = std::log(static_cast<long double>(std::sin(theta)));
    for (int m = 0; m <= kLmax; ++m) {
      if (m > 0) log_p += 0.5L * std::log((2.0L * m + 1) / (2.0L * m)) + log_s;
      const long double p = std::exp(log_p);
      const long double expected = m == 0 ? p : std::sqrt(2.0L) * p * std::cos(m * 0.3L);
      const double got = y[static_cast<std::size_t>(sh_index(m, m))];
      INFO("theta " << theta << " m " << m);
      if (p > 1e-290L) {
        CHECK(std::fabs(static_cast<long double>(got) - expected) <=
              kTolerance * std::fabs(p) * std::sqrt(2.0L));
      } else {
        CHECK(std::fabs(got) <= 2e-290);
      }
    }
  }
}

TEST_CASE("sh basis at lmax 2000 agrees with a long-double recurrence row by row",
          "[sh][basis]") {
  // Reference: the same three-term recurrence in long double (64-bit mantissa, exponent
  // range 1e+-4931, so no scaling is needed at these angles). It checks the double
  // code's rounding and its exponent-carrying scheme. Row-relative error
  // max_m |Y_lm - ref| / max_m |ref| <= 1e-11 (docs/numerics.md#basis-recurrence measured <= 3.2e-12).
  constexpr double kTolerance = 1e-11;
  constexpr int kLmax = 2000;
  const Basis basis(kLmax);
  std::vector<double> y(static_cast<std::size_t>(basis.size()));
  for (double theta : {0.05, 0.2, 1.0, 2.5}) {
    const double phi = 1.1;
    basis.eval(from_angles(theta, phi), y);
    using LD = long double;
    const LD z = std::cos(static_cast<LD>(theta)), s = std::sin(static_cast<LD>(theta));
    std::vector<LD> ref(static_cast<std::size_t>(basis.size()));
    LD pmm = 1 / std::sqrt(4 * 3.141592653589793238462643383279502884L);
    for (int m = 0; m <= kLmax; ++m) {
      if (m > 0) pmm *= std::sqrt((2 * m + LD(1)) / (2 * m)) * s;
      const LD fc = m == 0 ? 1 : std::sqrt(LD(2)) * std::cos(m * static_cast<LD>(phi));
      const LD fs = std::sqrt(LD(2)) * std::sin(m * static_cast<LD>(phi));
      LD p2 = 0, p1 = pmm;
      for (int l = m; l <= kLmax; ++l) {
        LD p;
        if (l == m) {
          p = pmm;
        } else if (l == m + 1) {
          p = std::sqrt(2 * m + LD(3)) * z * pmm;
        } else {
          const LD a = std::sqrt((4 * LD(l) * l - 1) / ((LD(l) - m) * (LD(l) + m)));
          const LD b = std::sqrt(((LD(l) - 1 - m) * (LD(l) - 1 + m)) / (4 * (LD(l) - 1) * (l - 1) - 1));
          p = a * (z * p1 - b * p2);
        }
        if (l > m) {
          p2 = p1;
          p1 = p;
        }
        ref[static_cast<std::size_t>(sh_index(l, m))] = p * fc;
        if (m > 0) ref[static_cast<std::size_t>(sh_index(l, -m))] = p * fs;
      }
    }
    double worst = 0;
    for (int l = 0; l <= kLmax; ++l) {
      LD row_max = 0, err = 0;
      for (int m = -l; m <= l; ++m) {
        const auto i = static_cast<std::size_t>(sh_index(l, m));
        row_max = std::max(row_max, std::fabs(ref[i]));
        err = std::max(err, std::fabs(static_cast<LD>(y[i]) - ref[i]));
      }
      worst = std::max(worst, static_cast<double>(err / row_max));
    }
    INFO("theta " << theta << " worst row-relative error " << worst);
    CHECK(worst <= kTolerance);
  }
}

TEST_CASE("sh basis has no NaN or Inf anywhere at lmax 2000 and at kMaxLmax", "[sh][basis]") {
  for (int lmax : {2000, shbake::sh::kMaxLmax}) {
    const Basis basis(lmax);
    std::vector<double> y(static_cast<std::size_t>(basis.size()));
    std::vector<Vec3> dirs = random_dirs(4, 11);
    for (const Vec3& d : extreme_dirs()) dirs.push_back(d);
    dirs.push_back({1, 0, 0});
    dirs.push_back(from_angles(1e-300, 0.5));
    dirs.push_back(from_angles(3.141592653589793, 0.5));
    for (const Vec3& d : dirs) {
      basis.eval(d, y);
      std::size_t bad = 0;
      for (double v : y) bad += std::isfinite(v) ? 0 : 1;
      INFO("lmax " << lmax << " direction (" << d.x << ", " << d.y << ", " << d.z << ")");
      CHECK(bad == 0);
    }
  }
}

TEST_CASE("sh basis rejects lmax outside [0, kMaxLmax]", "[sh][basis]") {
  CHECK_THROWS_WITH(Basis(-1), Catch::Contains("lmax -1 is out of range"));
  CHECK_THROWS_WITH(Basis(shbake::sh::kMaxLmax + 1), Catch::Contains("out of range"));
}

}  // namespace t_unit_sh_basis_test
