// SPDX-License-Identifier: MIT
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "sh/basis.h"
#include "sh/z_rotation.h"

namespace t_unit_sh_z_rotation_test {

using shbake::Vec3;
using namespace shbake::sh;

TEST_CASE("rotate_about_z turns the function about +z", "[sh][rotation]") {
  // Independent expectation: g(w) = f(R_z(-alpha) w) evaluated pointwise with the basis.
  // Rounding: lmax^2 terms of size ~1, about 1e-14.
  constexpr double kTol = 1e-13;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int lmax = 9;
  ShCoeffs f(lmax, 2);
  for (auto& v : f.data()) v = u(rng);
  const Basis basis(lmax);
  std::vector<double> y(static_cast<std::size_t>(basis.size()));
  for (const double alpha : {0.0, 0.3, -1.7, 3.14159, 10.0}) {
    const ShCoeffs g = rotate_about_z(f, alpha);
    for (int k = 0; k < 20; ++k) {
      const Vec3 w = normalize(Vec3{u(rng), u(rng), u(rng)});
      const double c = std::cos(alpha), s = std::sin(alpha);
      const Vec3 back{c * w.x + s * w.y, -s * w.x + c * w.y, w.z};  // R_z(-alpha) w
      for (int ch = 0; ch < 2; ++ch) {
        basis.eval(w, y);
        double gw = 0.0;
        for (int i = 0; i < g.size(); ++i) gw += g(i, ch) * y[static_cast<std::size_t>(i)];
        basis.eval(back, y);
        double fb = 0.0;
        for (int i = 0; i < f.size(); ++i) fb += f(i, ch) * y[static_cast<std::size_t>(i)];
        CHECK(std::fabs(gw - fb) <= kTol);
      }
    }
  }
  // Zonal coefficients are unchanged, per-degree energy is kept.
  const ShCoeffs g = rotate_about_z(f, 0.8);
  for (int l = 0; l <= lmax; ++l) {
    CHECK(g(sh_index(l, 0), 0) == f(sh_index(l, 0), 0));
    double ef = 0.0, eg = 0.0;
    for (int m = -l; m <= l; ++m) {
      ef += f(sh_index(l, m), 1) * f(sh_index(l, m), 1);
      eg += g(sh_index(l, m), 1) * g(sh_index(l, m), 1);
    }
    CHECK(std::fabs(ef - eg) <= 1e-14 * (1.0 + ef));
  }
}

}  // namespace t_unit_sh_z_rotation_test
