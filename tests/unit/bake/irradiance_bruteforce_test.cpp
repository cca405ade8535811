// SPDX-License-Identifier: MIT
// The irradiance pipeline (bake::irradiance_from_map) against brute force: irradiance at many
// normals by direct cosine-weighted summation over the texels of real and synthetic maps
// (tests/support/sphere.h, long double, its own texel directions and solid angles), against
// analytic irradiance of synthetic maps, and the matrices n^T M n against the coefficients.
//
// Two brute-force kernels are used. With the truncated kernel
//   K_L(t) = sum_{l<=L} (2l+1)/(4 pi) A_l P_l(t)
// the texel sum equals the SH irradiance exactly (addition theorem), so the pipeline must
// match it to rounding on any map. With the full kernel max(t, 0) the texel sum is the
// irradiance itself, and the difference to the SH is the truncation error of degree L.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "bake/irradiance.h"
#include "core/constants.h"
#include "sh/evaluate.h"
#include "sh/irradiance.h"
#include "support/hdri.h"
#include "support/maps.h"
#include "support/run.h"
#include "support/sphere.h"
#include "support/temp_dir.h"

namespace t_unit_bake_irradiance_bruteforce_test {

namespace t = shbake::test;
using shbake::Vec3;

namespace {

constexpr long double kPiL = 3.141592653589793238462643383279502884L;

// A_l from its closed form in long double (independent of sh::lambert_coefficients).
long double lambert(int l) {
  if (l == 0) return kPiL;
  if (l == 1) return 2 * kPiL / 3;
  if (l % 2 == 1) return 0;
  long double g = 1;
  for (int k = 1; k <= l / 2; ++k) g *= static_cast<long double>(l / 2 + k) / (4.0L * k);
  return ((l / 2 - 1) % 2 == 0 ? 1 : -1) * 2 * kPiL * g / ((l + 2.0L) * (l - 1.0L));
}

long double truncated_kernel(int lmax, long double tt) {
  long double k = 0;
  for (int l = 0; l <= lmax; ++l) k += (2 * l + 1) / (4 * kPiL) * lambert(l) * t::legendre(l, tt);
  return k;
}

double clamped_cosine(double tt) { return tt > 0 ? tt : 0; }

shbake::bake::IrradianceBake bake(const std::string& path, int lmax) {
  shbake::bake::MapInput in;
  in.path = path;
  shbake::bake::IrradianceOptions opt;
  opt.lmax = lmax;
  return shbake::bake::irradiance_from_map(in, opt);
}

struct Errors {
  double max_rel = 0;
  double mean_rel = 0;
  int count = 0;
  void add(double got, double ref) {
    const double rel = std::fabs(got - ref) / std::fabs(ref);
    max_rel = std::max(max_rel, rel);
    mean_rel = (mean_rel * count + rel) / (count + 1);
    ++count;
  }
};

}  // namespace

TEST_CASE("SH irradiance of a real map equals the truncated-kernel texel sum", "[bake][irradiance]") {
  // Exact identity in real arithmetic; the pipeline accumulates 5e5 texels in double (1e-12
  // of L00, see the project tests) and the reference in long double: 1e-11 of the result.
  constexpr double kTolerance = 1e-11;
  const std::string sample = t::source_dir() + "/data/sample/studio.exr";
  int w = 0, h = 0;
  const std::vector<float> rgb = t::read_image_rgb(sample, w, h);
  const t::LatLongTexels texels(rgb, w, h);
  const auto normals = t::fibonacci_dirs(16);
  for (int lmax : {2, 4}) {
    // Tabulate K_L on a fine grid once; linear interpolation would not be exact, so the
    // kernel is evaluated directly (a degree-L polynomial by its Legendre sum).
    std::vector<long double> weights;
    for (int l = 0; l <= lmax; ++l) weights.push_back((2 * l + 1) / (4 * kPiL) * lambert(l));
    auto kernel = [&](double x) {
      long double k = 0, p0 = 1, p1 = x;
      k += weights[0];
      if (lmax >= 1) k += weights[1] * p1;
      for (int l = 2; l <= lmax; ++l) {
        const long double p2 = ((2 * l - 1) * x * p1 - (l - 1) * p0) / l;
        p0 = p1;
        p1 = p2;
        k += weights[static_cast<std::size_t>(l)] * p1;
      }
      return k;
    };
    const auto result = bake(sample, lmax);
    Errors e;
    for (const Vec3 n : normals) {
      const auto ref = texels.integrate(n, kernel);
      const auto sh = shbake::sh::evaluate(result.document.coeffs, n);
      for (std::size_t c = 0; c < 3; ++c) e.add(sh[c], static_cast<double>(ref[c]));
    }
    INFO("lmax " << lmax << ": max relative difference " << e.max_rel);
    CHECK(e.max_rel <= kTolerance);
  }
}

TEST_CASE("SH and n^T M n irradiance of real maps against full brute force", "[bake][irradiance][hdri]") {
  // Truncation error: |E - E_L|(n) = |sum_t L_t (K - K_L)(n . d_t) dOmega_t|
  //   <= max_t |K(t) - K_L(t)| * sum_t |L_t| dOmega_t,
  // a bound that holds for any map. For L = 2 the kernel difference peaks at t = 0 with
  // K_2(0) = 3/32 (docs/numerics.md#band-limit-error); for L = 8 it is measured on a fine t grid.
  // Relative errors are reported (INFO) for docs/performance.md#irradiance; raising lmax must reduce them.
  const auto sunrise = t::real_map("polyhaven-1k-hdr/sunrise.hdr");  // bundled
  REQUIRE(sunrise);
  const std::vector<std::string> maps = {t::source_dir() + "/data/sample/studio.exr", sunrise->string()};
  const auto normals = t::fibonacci_dirs(24);
  double kernel_gap8 = 0;
  for (int i = 0; i <= 20000; ++i) {
    const long double x = -1 + i / 10000.0L;
    kernel_gap8 = std::max(kernel_gap8, static_cast<double>(std::fabs((x > 0 ? x : 0) - truncated_kernel(8, x))));
  }
  for (const auto& path : maps) {
    int w = 0, h = 0;
    const std::vector<float> rgb = t::read_image_rgb(path, w, h);
    const t::LatLongTexels texels(rgb, w, h);
    const auto flux = texels.integrate({0, 0, 1}, [](double) { return 1.0; });
    const auto lmax2 = bake(path, 2);
    const auto lmax8 = bake(path, 8);
    Errors e2, e8;
    for (const Vec3 n : normals) {
      const auto ref = texels.integrate(n, clamped_cosine);
      const auto sh2 = shbake::sh::evaluate(lmax2.document.coeffs, n);
      const auto sh8 = shbake::sh::evaluate(lmax8.document.coeffs, n);
      for (std::size_t c = 0; c < 3; ++c) {
        const double r = static_cast<double>(ref[c]);
        e2.add(sh2[c], r);
        e8.add(sh8[c], r);
        // flux is sum L dOmega; |L| differs only by the few negative texels some maps carry.
        const double phi = static_cast<double>(flux[c]);
        CHECK(std::fabs(sh2[c] - r) <= (3.0 / 32.0) * phi * 1.001);
        CHECK(std::fabs(sh8[c] - r) <= kernel_gap8 * phi * 1.001);
        // The matrices are the same function as the lmax 2 coefficients.
        const double q = shbake::sh::quadratic_form(lmax2.document.matrices[c], n.x, n.y, n.z);
        CHECK(std::fabs(q - sh2[c]) <= 1e-12 * phi);
      }
    }
    INFO(path << ": lmax 2 max/mean relative " << e2.max_rel << "/" << e2.mean_rel << ", lmax 8 "
              << e8.max_rel << "/" << e8.mean_rel);
    CHECK(e8.mean_rel < e2.mean_rel);
  }
}

TEST_CASE("synthetic maps: brute force, SH and analytic irradiance agree", "[bake][irradiance]") {
  // Texel-centre quadrature of a smooth function has a relative error O(h^2), h = pi / H,
  // with a constant of order one for these unit-scale maps (tests/unit/envmap/project_test.cpp
  // derives 2 (lmax + 1) h^2 / 24 for band-limited products): h^2 is the tolerance.
  t::TempDir dir;
  const int w = 512, hgt = 256;
  const double h = shbake::kPi / hgt;
  const double kQuadTolerance = h * h;
  const auto normals = t::fibonacci_dirs(30);

  SECTION("constant map: E = pi c everywhere (L_2m are quadrature errors of order h^2)") {
    const std::vector<float> rgb = t::render_latlong(w, hgt, [](Vec3) { return t::Rgb{2.0, 0.5, 1.0}; });
    const std::string path = dir.file("constant.exr");
    t::write_image(path, w, hgt, rgb);
    const auto doc = bake(path, 2).document;
    const t::LatLongTexels texels(rgb, w, hgt);
    for (const Vec3 n : normals) {
      const auto e = shbake::sh::evaluate(doc.coeffs, n);
      const auto ref = texels.integrate(n, clamped_cosine);
      const double c[3] = {2.0, 0.5, 1.0};
      for (int k = 0; k < 3; ++k) {
        CHECK(e[static_cast<std::size_t>(k)] == Approx(shbake::kPi * c[k]).epsilon(kQuadTolerance));
        CHECK(static_cast<double>(ref[static_cast<std::size_t>(k)]) == Approx(shbake::kPi * c[k]).epsilon(kQuadTolerance));
      }
    }
  }

  SECTION("band-limited radiance: E has only l <= 2 and is exact in closed form") {
    // L(w) = 1 + 0.4 y - 0.3 z + 0.2 x y + 0.25 (3 z^2 - 1) / 2 (positive, degree 2). Its
    // irradiance is A_l times each band: E(n) = pi * 1 + (2 pi / 3)(0.4 n_y - 0.3 n_z)
    // + (pi / 4)(0.2 n_x n_y + 0.125 (3 n_z^2 - 1)).
    auto radiance = [](Vec3 d) {
      const double v = 1 + 0.4 * d.y - 0.3 * d.z + 0.2 * d.x * d.y + 0.125 * (3 * d.z * d.z - 1);
      return t::Rgb{v, v, v};
    };
    auto exact = [](Vec3 n) {
      return shbake::kPi + 2 * shbake::kPi / 3 * (0.4 * n.y - 0.3 * n.z) +
             shbake::kPi / 4 * (0.2 * n.x * n.y + 0.125 * (3 * n.z * n.z - 1));
    };
    const std::vector<float> rgb = t::render_latlong(w, hgt, radiance);
    const std::string path = dir.file("bandlimited.exr");
    t::write_image(path, w, hgt, rgb);
    const auto doc = bake(path, 2).document;
    const t::LatLongTexels texels(rgb, w, hgt);
    for (const Vec3 n : normals) {
      const double e = shbake::sh::evaluate(doc.coeffs, n)[0];
      const double ref = static_cast<double>(texels.integrate(n, clamped_cosine)[0]);
      const double q = shbake::sh::quadratic_form(doc.matrices[0], n.x, n.y, n.z);
      CHECK(e == Approx(exact(n)).epsilon(kQuadTolerance));
      CHECK(ref == Approx(exact(n)).epsilon(kQuadTolerance));
      CHECK(q == Approx(e).epsilon(1e-12));
    }
  }

  SECTION("upper hemisphere sky: E(n) = pi (1 + n_y) / 2 at every lmax") {
    // The step is odd about the horizon, so its irradiance is exactly of degree 1 and every
    // even band above 0 vanishes; rows are aligned with the horizon (even H).
    const std::vector<float> rgb = t::render_latlong(w, hgt, [](Vec3 d) {
      const double v = d.y > 0 ? 1.0 : 0.0;
      return t::Rgb{v, v, v};
    });
    const std::string path = dir.file("sky.exr");
    t::write_image(path, w, hgt, rgb);
    const t::LatLongTexels texels(rgb, w, hgt);
    for (int lmax : {2, 6}) {
      const auto doc = bake(path, lmax).document;
      for (const Vec3 n : normals) {
        const double exact = shbake::kPi * (1 + n.y) / 2;
        const double e = shbake::sh::evaluate(doc.coeffs, n)[0];
        const double ref = static_cast<double>(texels.integrate(n, clamped_cosine)[0]);
        CHECK(std::fabs(e - exact) <= kQuadTolerance * shbake::kPi);
        CHECK(std::fabs(ref - exact) <= kQuadTolerance * shbake::kPi);
      }
    }
  }
}

}  // namespace t_unit_bake_irradiance_bruteforce_test
