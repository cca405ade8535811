// SPDX-License-Identifier: MIT
// Projection at the largest lmax (sh::kMaxLmax, the documented maximum of project and
// irradiance), on the smallest lat-long map: 2 x 1 texels, standing for +X and -X with
// 2 pi each. For values a (at +X) and b (at -X), L_lm = 2 pi (a Y_lm(+X) + b Y_lm(-X)), and
// by the addition theorem (sum_m Y_lm(u) Y_lm(v) = (2l+1)/(4 pi) P_l(u.v), P_l(-1) = (-1)^l)
// sum_m L_lm^2 = (2 pi)^2 (2l+1)/(4 pi) (a^2 + b^2 + 2 a b (-1)^l), for every l. The test's
// expectation needs no SH code at all.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <vector>

#include "core/constants.h"
#include "envmap/latlong.h"
#include "envmap/project.h"
#include "sh/coeffs.h"

namespace t_unit_envmap_project_extremes_test {

namespace {

// Per band: the sum of (lmax+1)^2 basis values times 2 pi, each with relative rounding of
// ~1e-15 from the recurrence (docs/numerics.md#basis-recurrence: <= 5e-13 up to l = 1000, similar
// beyond); 1e-10 of the band's energy leaves room for l = 2800.
constexpr double kBandTolerance = 1e-10;

}  // namespace

TEST_CASE("a 2x1 map projects at lmax 2800 to finite coefficients with the exact band energies",
          "[envmap][project][extremes]") {
  const int lmax = shbake::sh::kMaxLmax;
  const shbake::envmap::LatLongLayout layout(2, 1);
  shbake::envmap::ProjectOptions options;
  options.lmax = lmax;
  options.exec.threads = 2;
  shbake::envmap::Projector projector(layout, options);
  // Texel 0 is at longitude +pi/2 (+X), texel 1 at -pi/2 (-X); channel values a, b.
  const double a[3] = {1.0, 3e38, 1e-38};
  const double b[3] = {2.0, 3e38, 0.0};
  const std::vector<float> row{static_cast<float>(a[0]), static_cast<float>(a[1]), static_cast<float>(a[2]),
                               static_cast<float>(b[0]), static_cast<float>(b[1]), static_cast<float>(b[2])};
  projector.add_rows({0, 1, row});
  REQUIRE(projector.complete());
  const shbake::sh::ShCoeffs L = projector.result();
  REQUIRE(L.lmax() == lmax);
  std::int64_t nonfinite = 0;
  for (int c = 0; c < 3; ++c) {
    const double fa = static_cast<float>(a[c]), fb = static_cast<float>(b[c]);
    for (int l = 0; l <= lmax; ++l) {
      double energy = 0.0;
      for (int m = -l; m <= l; ++m) {
        const double v = L(l * (l + 1) + m, c);
        nonfinite += std::isfinite(v) ? 0 : 1;
        energy += v * v;
      }
      // With 3e38 in both texels the energies reach 1e78: finite in double.
      const double sign = l % 2 == 0 ? 1.0 : -1.0;
      const double expected =
          4 * shbake::kPi * shbake::kPi * (2 * l + 1) / (4 * shbake::kPi) * (fa * fa + fb * fb + 2 * fa * fb * sign);
      const double scale = 4 * shbake::kPi * (2 * l + 1) * (fa * fa + fb * fb);
      if (!(std::fabs(energy - expected) <= kBandTolerance * scale)) {
        INFO("channel " << c << ", l " << l);
        CHECK(energy == expected);
      }
    }
  }
  CHECK(nonfinite == 0);
}

}  // namespace t_unit_envmap_project_extremes_test
