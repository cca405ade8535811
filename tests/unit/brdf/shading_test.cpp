// SPDX-License-Identifier: MIT
// End-to-end shading with BRDF coefficient tables (Kautz-Sloan-Snyder): the dot product of
// the lighting's SH coefficients in the local frame with B(w_o) against brute-force
// integration of L(w_i) f(w_i, w_o) max(0, cos theta_i) over the map's texels.
//
// The local-frame lighting coefficients come from an independent path: the map's texels are
// projected with their directions rotated into the local frame (no SH rotation involved).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "brdf/degree.h"
#include "brdf/sh_texture.h"
#include "core/constants.h"
#include "core/mat3.h"
#include "envmap/latlong.h"
#include "sh/basis.h"
#include "support/hdri.h"
#include "support/maps.h"

namespace t_unit_brdf_shading_test {

using shbake::kPi;
using shbake::Mat3;
using shbake::Vec3;
using namespace shbake::brdf;
namespace t = shbake::test;

namespace {

// A random rotation from a random unit quaternion.
Mat3 random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  double q[4];
  double len = 0.0;
  for (double& v : q) {
    v = n(rng);
    len += v * v;
  }
  len = std::sqrt(len);
  const double w = q[0] / len, x = q[1] / len, y = q[2] / len, z = q[3] / len;
  return Mat3::from_rows({1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                         {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                         {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)});
}

// Texels of a lat-long map: local-frame directions, solid angles and one radiance channel.
struct Texels {
  std::vector<Vec3> dirs;
  std::vector<double> omega;
  std::vector<double> radiance;
};

Texels latlong_texels(int w, int h, const std::vector<double>& radiance, const Mat3& world_to_local) {
  const shbake::envmap::LatLongLayout layout(w, h);
  Texels out;
  std::vector<Vec3> row(static_cast<std::size_t>(w));
  std::vector<double> om(static_cast<std::size_t>(w));
  for (int y = 0; y < h; ++y) {
    layout.row_geometry(y, row, om);
    for (int x = 0; x < w; ++x) {
      out.dirs.push_back(world_to_local * row[static_cast<std::size_t>(x)]);
      out.omega.push_back(om[static_cast<std::size_t>(x)]);
    }
  }
  out.radiance = radiance;
  return out;
}

std::vector<double> project(const Texels& tx, int lmax) {
  const shbake::sh::Basis basis(lmax);
  std::vector<long double> acc(static_cast<std::size_t>(basis.size()), 0.0L);
  std::vector<double> y(acc.size());
  for (std::size_t k = 0; k < tx.dirs.size(); ++k) {
    basis.eval(tx.dirs[k], y);
    const double v = tx.radiance[k] * tx.omega[k];
    for (std::size_t i = 0; i < y.size(); ++i) acc[i] += v * y[i];
  }
  return std::vector<double>(acc.begin(), acc.end());
}

double brute_force(const Texels& tx, const Material& m, Vec3 wo) {
  long double sum = 0.0L;
  double f = 0.0;
  for (std::size_t k = 0; k < tx.dirs.size(); ++k) {
    const Vec3 wi = tx.dirs[k];
    if (!(wi.z > 0.0)) continue;
    m.eval(wi, wo, std::span<double>(&f, 1));
    sum += tx.radiance[k] * f * wi.z * tx.omega[k];
  }
  return static_cast<double>(sum);
}

double dot_lmax(const std::vector<double>& light, const LobeTable& b, int entry, int lmax) {
  REQUIRE(lmax <= b.lmax);
  REQUIRE(light.size() >= static_cast<std::size_t>(shbake::sh::num_coeffs(lmax)));
  double s = 0.0;
  for (int i = 0; i < shbake::sh::num_coeffs(lmax); ++i) s += light[static_cast<std::size_t>(i)] * b.coeff(entry, i, 0);
  return s;
}

}  // namespace

TEST_CASE("band-limited lighting: the dot product is the shading integral", "[brdf][shading]") {
  // L = sum_{l <= 4} c_lm Y_lm in the local frame has no part beyond lmax 4, so
  // integral L g = sum c_lm B_lm exactly for lmax >= 4. Two error sources: each B_lm is within
  // the quadrature tolerance, so the dot product within sum |c_lm| times it; the brute force
  // sums texel centres of a 1024 x 512 map, second order in the texel size pi/512 for this
  // integrand (its only non-smooth set is the horizon kink of max(0, cos)): measured
  // <= 3.5e-6 relative, bounded by kTexelSumTol.
  constexpr double kTexelSumTol = 1e-5;
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int lb = 4, w = 1024, h = 512;
  std::vector<double> c(static_cast<std::size_t>(shbake::sh::num_coeffs(lb)));
  for (double& v : c) v = u(rng);
  c[0] = 3.0;
  double sum_abs_c = 0.0;
  for (const double v : c) sum_abs_c += std::fabs(v);
  const Mat3 to_local = random_rotation(rng);
  const shbake::sh::Basis basis(lb);
  std::vector<double> y(c.size());
  Texels tx = latlong_texels(w, h, std::vector<double>(static_cast<std::size_t>(w) * h), to_local);
  for (std::size_t k = 0; k < tx.dirs.size(); ++k) {
    basis.eval(tx.dirs[k], y);
    double v = 0.0;
    for (std::size_t i = 0; i < c.size(); ++i) v += c[i] * y[i];
    tx.radiance[k] = v;
  }
  BakeOptions opt;
  opt.lmax = 6;
  for (const Material& m : {Material(GgxParams{0.3, 1.0}), Material(PhongParams{15.0, 1.0}),
                            Material(OrenNayarParams{0.6, 1.0}), Material(LambertParams{1.0})}) {
    std::vector<Vec3> views;
    for (int k = 0; k < 6; ++k) {
      const double z = 0.1 + 0.85 * (0.5 + 0.5 * u(rng)), phi = kPi * u(rng);
      const double s = std::sqrt(1 - z * z);
      views.push_back({s * std::cos(phi), s * std::sin(phi), z});
    }
    const LobeTable b = bake_directions(m, views, opt);
    for (int k = 0; k < b.count; ++k) {
      double sh = 0.0;
      for (std::size_t i = 0; i < c.size(); ++i) sh += c[i] * b.coeff(k, static_cast<int>(i), 0);
      const double brute = brute_force(tx, m, views[static_cast<std::size_t>(k)]);
      INFO(m.name() << " view " << k << ": sh " << sh << " brute " << brute);
      CHECK(std::fabs(sh - brute) <= sum_abs_c * opt.quadrature.tolerance + kTexelSumTol * std::fabs(brute));
    }
  }
}

TEST_CASE("real map in a random local frame: error shrinks with lmax and meets --max-error",
          "[brdf][shading][hdri]") {
  const auto uffizi = t::real_map("probulator/uffizi.hdr");  // ../shared/hdri only
  if (!uffizi) return;
  int w = 0, h = 0;
  const std::vector<float> rgb = t::read_image_rgb(uffizi->string(), w, h);
  std::vector<double> lum(static_cast<std::size_t>(w) * h);
  for (std::size_t k = 0; k < lum.size(); ++k) {
    lum[k] = 0.2126 * rgb[3 * k] + 0.7152 * rgb[3 * k + 1] + 0.0722 * rgb[3 * k + 2];
  }
  std::mt19937_64 rng(99);
  const Texels tx = latlong_texels(w, h, lum, random_rotation(rng));
  constexpr int kLightLmax = 24;  // the highest degree any material below may choose
  const std::vector<double> light = project(tx, kLightLmax);
  double light_norm2 = 0.0;
  for (std::size_t k = 0; k < lum.size(); ++k) light_norm2 += lum[k] * lum[k] * tx.omega[k];

  const int res = 8;  // an 8 x 8 map: 11 distinct polar angles for the degree choice
  const std::vector<Vec3> texel_dirs = paraboloid_directions(res);
  std::uniform_int_distribution<int> pick(0, res * res - 1);
  std::vector<Vec3> views;
  for (int k = 0; k < 10; ++k) views.push_back(texel_dirs[static_cast<std::size_t>(pick(rng))]);

  const double max_error = 0.01;
  for (const Material& m : {Material(LambertParams{0.8}), Material(OrenNayarParams{0.5, 0.8}),
                            Material(PhongParams{10.0, 1.0}), Material(GgxParams{0.6, 1.0})}) {
    DegreeOptions d;
    d.max_error = max_error;
    const DegreeChoice choice = choose_lmax(m, paraboloid_radial_directions(res), d);
    REQUIRE(choice.lmax <= kLightLmax);
    BakeOptions opt;
    opt.lmax = std::max(16, choice.lmax);
    const LobeTable b = bake_directions(m, views, opt);
    double previous = 1e300;
    for (const int lmax : {2, 4, 8, 16}) {
      double rms = 0.0;
      for (int k = 0; k < b.count; ++k) {
        const double brute = brute_force(tx, m, views[static_cast<std::size_t>(k)]);
        const double err = dot_lmax(light, b, k, lmax) - brute;
        rms += err * err / (brute * brute);
      }
      rms = std::sqrt(rms / b.count);
      // Measured RMS relative errors at lmax 2, 4, 8, 16: Lambert 0.12, 0.095, 4.5e-3,
      // 2.7e-4; Oren-Nayar 0.26, 0.090, 0.020, 2.2e-3; Phong 10 2.1, 2.0, 0.28, 6.5e-3;
      // GGX 0.6 0.64, 0.13, 0.026, 4.9e-3 (the map has bright windows, so low degrees
      // miss by more than the lobe's energy fraction suggests).
      INFO(m.name() << " lmax " << lmax << " rms relative error " << rms);
      CHECK(rms < previous);
      previous = rms;
    }
    // The promise at the chosen degree: |error| <= sqrt(E) |L| |g| (Cauchy-Schwarz; |L| over
    // the map's texels, |g| from the bake). Measured, the errors are 2 % to 5 % of the bound
    // (lighting is not aligned with the lobe's tail), so the map's sampling of the lobe's
    // tail (texels of 1.4 degrees, lobes of 10 degrees and more) does not matter.
    for (int k = 0; k < b.count; ++k) {
      const double brute = brute_force(tx, m, views[static_cast<std::size_t>(k)]);
      const double err = std::fabs(dot_lmax(light, b, k, choice.lmax) - brute);
      const double bound = std::sqrt(max_error * light_norm2 * b.norm2[static_cast<std::size_t>(k)]);
      CHECK(err <= bound);
    }
  }
}

}  // namespace t_unit_brdf_shading_test
