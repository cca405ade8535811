// SPDX-License-Identifier: MIT
// Choosing lmax from the material (src/brdf/degree.h) against closed-form out-of-band
// energies.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "brdf/degree.h"
#include "brdf/sh_texture.h"
#include "core/constants.h"
#include "core/error.h"
#include "support/zonal.h"

namespace t_unit_brdf_degree_test {

using shbake::kPi;
using shbake::Vec3;
using namespace shbake::brdf;
namespace t = shbake::test;

namespace {

// The smallest L with 1 - sum_{l <= L} c_l^2 / total <= bound, for zonal coefficients c_l.
int smallest_degree(const std::vector<double>& c, double total, double bound) {
  double in_band = 0.0;
  for (std::size_t l = 0; l < c.size(); ++l) {
    in_band += c[l] * c[l];
    if (1.0 - in_band / total <= bound) return static_cast<int>(l);
  }
  return -1;
}

}  // namespace

TEST_CASE("Lambert needs lmax 2 for 1 % and 4 for 0.2 %", "[brdf][degree]") {
  // g = max(0, cos)/pi for every w_o; its zonal coefficients sqrt((2l+1)/(4 pi)) A_l / pi
  // and |g|^2 = (2 pi / 3) / pi^2 give the closed-form answer for every bound.
  const Material m(LambertParams{1.0});
  std::vector<double> c;
  for (int l = 0; l <= 32; ++l) c.push_back(std::sqrt((2.0 * l + 1) / (4 * kPi)) * t::clamped_cosine_a(l) / kPi);
  const double total = 2.0 / (3.0 * kPi);
  const std::vector<Vec3> samples = paraboloid_radial_directions(8);
  for (const double bound : {0.2, 0.01, 0.002, 5e-4}) {
    DegreeOptions opt;
    opt.max_error = bound;
    const DegreeChoice choice = choose_lmax(m, samples, opt);
    INFO("bound " << bound);
    CHECK(choice.lmax == smallest_degree(c, total, bound));
    CHECK(choice.out_of_band <= bound);
  }
  DegreeOptions one_percent;
  CHECK(choose_lmax(m, samples, one_percent).lmax == 2);
  one_percent.max_error = 0.002;
  CHECK(choose_lmax(m, samples, one_percent).lmax == 4);
}

TEST_CASE("Phong at normal incidence: the degree of the closed-form zonal energies",
          "[brdf][degree]") {
  // A 1 x 1 paraboloid is the single texel w_o = z; there g = (n + 2)/(2 pi) u^(n + 1) and
  // c_l = sqrt((2l + 1) / (4 pi)) (n + 2) M(n + 1, l), |g|^2 = (n + 2)^2 / (2 pi (2n + 3)),
  // with M the Legendre moment over [0, 1].
  for (const int n : {10, 100}) {
    const Material m(PhongParams{static_cast<double>(n), 1.0});
    std::vector<double> c;
    for (int l = 0; l <= 64; ++l) {
      c.push_back(static_cast<double>(std::sqrt((2.0L * l + 1) / (4 * kPi)) * (n + 2) * t::legendre_moment(n + 1, l)));
    }
    const double total = (n + 2.0) * (n + 2.0) / (2.0 * kPi * (2.0 * n + 3.0));
    DegreeOptions opt;
    opt.max_lmax = 64;
    const DegreeChoice choice = choose_lmax(m, paraboloid_radial_directions(1), opt);
    INFO("n " << n);
    CHECK(choice.lmax == smallest_degree(c, total, opt.max_error));
    // docs/numerics.md#brdf-degree: about 2.1 sqrt(s) for 99 % of a Phong lobe.
    CHECK(std::abs(choice.lmax - 2.1 * std::sqrt(n)) <= 3.0);
  }
}

TEST_CASE("glossier materials get a higher degree, and limits are reported", "[brdf][degree]") {
  // Views up to 75 degrees from the normal: towards the horizon the clipped glossy lobes need
  // far higher degrees (GGX alpha 0.25 keeps 25 % out of band at lmax 32 at a grazing view).
  std::vector<Vec3> samples;
  for (const Vec3 d : paraboloid_radial_directions(6)) {
    if (d.z >= std::cos(75.0 * kPi / 180.0)) samples.push_back(d);
  }
  REQUIRE(samples.size() >= 3);
  DegreeOptions opt;
  opt.max_error = 0.05;
  const int rough = choose_lmax(Material(GgxParams{0.6, 0.04}), samples, opt).lmax;
  const int glossy = choose_lmax(Material(GgxParams{0.25, 0.04}), samples, opt).lmax;
  CHECK(glossy > rough);
  // Worst texel: no sample exceeds the bound at the chosen degree, one exceeds it a degree below.
  const DegreeChoice c = choose_lmax(Material(GgxParams{0.25, 0.04}), samples, opt);
  CHECK(c.worst_by_lmax[static_cast<std::size_t>(c.lmax)] <= opt.max_error);
  CHECK(c.worst_by_lmax[static_cast<std::size_t>(c.lmax - 1)] > opt.max_error);

  opt.max_lmax = 3;
  try {
    (void)choose_lmax(Material(GgxParams{0.1, 0.04}), samples, opt);
    FAIL("no error for an unreachable bound");
  } catch (const shbake::Error& e) {
    CHECK(e.kind() == shbake::ErrorKind::limit);
    CHECK(std::string(e.what()).find("lmax > 3") != std::string::npos);
  }
  opt.max_error = 0.0;
  CHECK_THROWS_AS(choose_lmax(Material(LambertParams{1.0}), samples, opt), shbake::Error);
}

TEST_CASE("the chunked degree search gives the degree of every sample's energies",
          "[brdf][degree]") {
  // Independent: every sample projected at max_lmax by the direct per-direction quadrature
  // (bake_directions_direct), then the smallest L whose worst e(L) meets the bound. The
  // search projects the most grazing chunk first and stops a probe early, so it must find
  // the same degree (energies agree to ~1e-6, far from the bound's margin at these L).
  const Material m(GgxParams{0.36, 0.04});
  std::vector<Vec3> samples;
  for (const Vec3 d : paraboloid_radial_directions(20)) {
    if (d.z >= std::cos(70.0 * kPi / 180.0)) samples.push_back(d);
  }
  REQUIRE(samples.size() > static_cast<std::size_t>(kDegreeChunk));
  DegreeOptions opt;
  opt.max_error = 0.02;
  opt.max_lmax = 24;
  BakeOptions all;
  all.lmax = opt.max_lmax;
  const LobeTable direct = bake_directions_direct(m, samples, all);
  int expect = -1;
  for (int l = 0; l <= opt.max_lmax && expect < 0; ++l) {
    double worst = 0.0;
    for (int k = 0; k < direct.count; ++k) worst = std::fmax(worst, direct.out_of_band(k, l));
    if (worst <= opt.max_error) expect = l;
  }
  REQUIRE(expect > 8);
  const DegreeChoice c = choose_lmax(m, samples, opt);
  CHECK(c.lmax == expect);
  CHECK(c.met);
  // Identical for any thread count.
  opt.exec = shbake::Exec{1};
  const DegreeChoice one = choose_lmax(m, samples, opt);
  opt.exec = shbake::Exec{3};
  const DegreeChoice three = choose_lmax(m, samples, opt);
  CHECK(one.worst_by_lmax == three.worst_by_lmax);
  CHECK(one.lmax == c.lmax);
}

TEST_CASE("an unreachable bound fails or takes max_lmax, with the energy at the most grazing texel",
          "[brdf][degree]") {
  // GGX keeps energy out of band at any degree at the horizon (its lobe does not vanish
  // there); the rim sample is the worst, e(16) ~ 0.46 for alpha 0.25.
  const Material m(GgxParams{0.25, 0.04});
  const std::vector<Vec3> samples = paraboloid_radial_directions(16);
  DegreeOptions opt;
  opt.max_lmax = 16;
  BakeOptions bake;
  bake.lmax = 16;
  const Vec3 rim{1.0, 0.0, 0.0};
  const double rim_energy = bake_directions_direct(m, std::vector<Vec3>{rim}, bake).out_of_band(0, 16);
  REQUIRE(rim_energy > 0.1);
  try {
    (void)choose_lmax(m, samples, opt);
    FAIL("no error for an unreachable bound");
  } catch (const shbake::Error& e) {
    CHECK(e.kind() == shbake::ErrorKind::limit);
    CHECK(std::string(e.what()).find("theta_o 90 deg") != std::string::npos);
  }
  opt.unreachable = Unreachable::use_max_lmax;
  const DegreeChoice c = choose_lmax(m, samples, opt);
  CHECK_FALSE(c.met);
  CHECK(c.lmax == 16);
  CHECK(c.worst_wo == rim);
  // The quadratures of the two algorithms agree to 2e-6 per coefficient.
  CHECK(std::fabs(c.out_of_band - rim_energy) <= 1e-4);
}

}  // namespace t_unit_brdf_degree_test
