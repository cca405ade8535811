// SPDX-License-Identifier: MIT
// Tests of the many-direction evaluation (src/sh/evaluate.h): the same bits as the
// one-direction path (the whole basis written by Basis::eval, then summed in index order)
// at every lmax class, kind of direction, channel count and instruction-set build, and
// agreement with an independent long-double sum.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "core/constants.h"
#include "core/isa.h"
#include "sh/basis.h"
#include "sh/coeffs.h"
#include "sh/evaluate.h"

namespace t_unit_sh_evaluate_many_test {

using shbake::IsaChoice;
using shbake::Vec3;
using shbake::sh::Basis;
using shbake::sh::EvaluateOptions;
using shbake::sh::ShCoeffs;

namespace {

// Poles, sin(theta) = 1e-8 and 1e-3 on both sides (the split and polar kinds of
// sh/basis.h), |z| at and just above 1/2, the equator, and random directions: every kind in
// blocks that are full and blocks that are padded.
std::vector<Vec3> test_dirs(int random_count) {
  std::vector<Vec3> dirs{{0, 0, 1}, {0, 0, -1}, {1, 0, 0}, {0, -1, 0}, {0.6, 0.8, 0}};
  for (const double s : {1e-8, 1e-3}) {
    const double c = std::sqrt(1.0 - s * s);
    dirs.push_back({s, 0, c});
    dirs.push_back({0, -s, -c});
    dirs.push_back({s * 0.6, s * 0.8, c});
  }
  const double h = std::sqrt(0.75);
  dirs.push_back({h, 0, 0.5});
  dirs.push_back({0, std::sqrt(1.0 - 0.5000001 * 0.5000001), -0.5000001});
  std::mt19937_64 rng(20261225);
  std::normal_distribution<double> n(0.0, 1.0);
  while (static_cast<int>(dirs.size()) < 13 + random_count) {
    const Vec3 v{n(rng), n(rng), n(rng)};
    const double len = shbake::length(v);
    if (len > 1e-3) dirs.push_back((1.0 / len) * v);
  }
  return dirs;
}

// Random coefficients falling as 1 / (l + 1), so that every degree matters to the sum.
ShCoeffs random_coeffs(int lmax, int channels, std::uint64_t seed) {
  ShCoeffs c(lmax, channels);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int i = 0; i < c.size(); ++i) {
    const int l = shbake::sh::degree_of_index(i);
    for (int ch = 0; ch < channels; ++ch) c(i, ch) = n(rng) / (l + 1);
  }
  return c;
}

// The one-direction path, direction by direction.
std::vector<double> one_by_one(const ShCoeffs& c, const Basis& basis, const std::vector<Vec3>& dirs) {
  const auto channels = static_cast<std::size_t>(c.channels());
  std::vector<double> scratch(static_cast<std::size_t>(basis.size()));
  std::vector<double> out(dirs.size() * channels);
  for (std::size_t k = 0; k < dirs.size(); ++k) {
    shbake::sh::evaluate(c, basis, dirs[k], scratch, std::span(out).subspan(k * channels, channels));
  }
  return out;
}

bool same_bytes(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

}  // namespace

TEST_CASE("sh evaluate at many directions gives the bits of the one-direction path", "[sh][evaluate]") {
  // Both paths perform the same double operations per basis value and add c_i Y_i in the
  // same order (sh/evaluate.h), so the results are equal byte for byte, not to a tolerance.
  for (const int lmax : {0, 1, 4, 5, 17, 300, 2800}) {
    const std::vector<Vec3> dirs = test_dirs(lmax == 2800 ? 3 : 40);
    const Basis basis(lmax);
    for (const int channels : lmax == 2800 ? std::vector<int>{3} : std::vector<int>{1, 2, 3}) {
      const ShCoeffs c = random_coeffs(lmax, channels, static_cast<std::uint64_t>(lmax * 10 + channels));
      const std::vector<double> want = one_by_one(c, basis, dirs);
      for (const IsaChoice isa : {IsaChoice::best, IsaChoice::avx2, IsaChoice::baseline}) {
        std::vector<double> got(want.size(), -1.0);
        shbake::sh::evaluate(c, basis, dirs, got, EvaluateOptions{isa});
        std::size_t first = 0;
        while (first < want.size() && got[first] == want[first]) ++first;
        INFO("lmax " << lmax << " channels " << channels << " isa " << static_cast<int>(isa)
                     << " first difference at " << first);
        CHECK(same_bytes(got, want));
      }
    }
  }
}

TEST_CASE("sh evaluate at many directions below the basis's lmax and one at a time", "[sh][evaluate]") {
  // Coefficients of lower lmax than the basis (the recurrence at basis lmax 300 serves
  // lmax 4 and 17), and each direction alone, padded in its block by copies of itself:
  // a direction's value does not depend on what is evaluated with it.
  const Basis basis(300);
  const std::vector<Vec3> dirs = test_dirs(20);
  for (const int lmax : {4, 17}) {
    const ShCoeffs c = random_coeffs(lmax, 3, 77);
    const std::vector<double> want = one_by_one(c, basis, dirs);
    std::vector<double> got(want.size());
    shbake::sh::evaluate(c, basis, dirs, got);
    CHECK(same_bytes(got, want));
    for (std::size_t k = 0; k < dirs.size(); ++k) {
      std::vector<double> alone(3);
      shbake::sh::evaluate(c, basis, std::span(&dirs[k], 1), alone);
      CHECK(std::memcmp(alone.data(), &want[3 * k], 3 * sizeof(double)) == 0);
    }
  }
}

TEST_CASE("sh evaluate at many directions agrees with a long-double sum", "[sh][evaluate]") {
  // The reference: P̄_lm by the same three-term recurrence in long double (64-bit mantissa,
  // no underflow at these degrees), at the point z = sign(z) (1 - u) with u from sin theta
  // as the double path takes it, and the sum in long double. The double result carries the
  // basis's row-relative error (<= 1.3e-13 at l = 300, docs/numerics.md#basis-recurrence)
  // times each term, plus ~l eps of summation: 1e-12 sum |c_i Y_i| bounds both with room.
  constexpr double kTolerance = 1e-12;
  for (const int lmax : {17, 300}) {
    const Basis basis(lmax);
    const std::vector<Vec3> dirs = test_dirs(20);
    const ShCoeffs c = random_coeffs(lmax, 1, 5);
    std::vector<double> got(dirs.size());
    shbake::sh::evaluate(c, basis, dirs, got);
    for (std::size_t k = 0; k < dirs.size(); ++k) {
      const Vec3 d = dirs[k];
      const long double s = std::hypot(static_cast<long double>(d.x), static_cast<long double>(d.y));
      const long double u = s * s / (1.0L + std::fabs(static_cast<long double>(d.z)));
      const long double z = (d.z < 0 ? -1.0L : 1.0L) * (1.0L - u);
      const long double cp = s > 0 ? d.x / s : 1.0L, sp = s > 0 ? d.y / s : 0.0L;
      long double sum = 0.0L, bound = 0.0L, pmm = 1.0L / std::sqrt(4.0L * 3.141592653589793238462643383279502884L);
      for (int m = 0; m <= lmax; ++m) {
        if (m > 0) pmm *= std::sqrt((2.0L * m + 1.0L) / (2.0L * m)) * s;
        const long double cm = std::cos(m * std::atan2(sp, cp)), sm = std::sin(m * std::atan2(sp, cp));
        long double prev = 0.0L, p = pmm;
        for (int l = m; l <= lmax; ++l) {
          if (l == m + 1) {
            prev = p;
            p = std::sqrt(2.0L * m + 3.0L) * z * p;
          } else if (l > m + 1) {
            const long double ll = l, mm = m;
            const long double a = std::sqrt((4 * ll * ll - 1) / (ll * ll - mm * mm));
            const long double b = std::sqrt(((ll - 1) * (ll - 1) - mm * mm) / (4 * (ll - 1) * (ll - 1) - 1));
            const long double next = a * (z * p - b * prev);
            prev = p;
            p = next;
          }
          const int centre = l * (l + 1);
          const long double yc = m == 0 ? p : std::sqrt(2.0L) * p * cm;
          sum += c(centre + m, 0) * yc;
          bound += std::fabs(c(centre + m, 0) * yc);
          if (m > 0) {
            const long double ys = std::sqrt(2.0L) * p * sm;
            sum += c(centre - m, 0) * ys;
            bound += std::fabs(c(centre - m, 0) * ys);
          }
        }
      }
      INFO("lmax " << lmax << " direction " << k << " got " << got[k] << " want " << static_cast<double>(sum));
      CHECK(std::fabs(got[k] - static_cast<double>(sum)) <= kTolerance * static_cast<double>(bound));
    }
  }
}

}  // namespace t_unit_sh_evaluate_many_test
