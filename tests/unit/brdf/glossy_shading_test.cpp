// SPDX-License-Identifier: MIT
// brdf/glossy_shading.h, the CPU reference of the run-time shaders, on its own (the render
// tests compare it with the GPU and with brute force): its bilinear lookup, its local
// lighting against an independent projection in the local frame, and Lambert shading
// against the closed form albedo E(n) / pi.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

#include "brdf/glossy_shading.h"
#include "brdf/sh_texture.h"
#include "core/constants.h"
#include "envmap/direction_grid.h"
#include "envmap/paraboloid.h"
#include "sh/basis.h"
#include "sh/evaluate.h"
#include "support/maps.h"
#include "support/sphere.h"
#include "support/zonal.h"

namespace t_unit_brdf_glossy_shading_test {

namespace t = shbake::test;
using shbake::Vec3;
using namespace shbake::brdf;

namespace {

// A texture whose coefficient k at texel (i, j) is k + 10 i + 100 j: bilinear in (i, j).
LobeTable ramp_texture(int res, int lmax) {
  LobeTable t;
  t.lmax = lmax;
  t.channels = 1;
  t.count = res * res;
  const int n = shbake::sh::num_coeffs(lmax);
  for (int j = 0; j < res; ++j) {
    for (int i = 0; i < res; ++i) {
      for (int k = 0; k < n; ++k) t.coeffs.push_back(k + 10.0 * i + 100.0 * j);
    }
  }
  return t;
}

}  // namespace

TEST_CASE("sample_paraboloid: texel centres give their texel, points between them the bilinear blend",
          "[brdf][glossy]") {
  const int res = 8, lmax = 1;
  const LobeTable tex = ramp_texture(res, lmax);
  std::vector<double> out(4);
  for (const auto& [s, t, i, j] : std::vector<std::array<double, 4>>{{-0.625, 0.375, 1, 2},  // a centre
                                                                       {-0.5, 0.375, 1.5, 2},
                                                                       {0.1, -0.2, 3.9, 4.3}}) {
    const Vec3 wo = shbake::envmap::paraboloid_to_dir({s, t});
    sample_paraboloid({&tex, res}, wo, out);
    for (int k = 0; k < 4; ++k) CHECK(out[static_cast<std::size_t>(k)] == Approx(k + 10.0 * i + 100.0 * j).epsilon(1e-12));
  }
  // Clamped at the edge: the rim direction (1, 0, 0) lies beyond the last texel centre.
  sample_paraboloid({&tex, res}, {1.0, 0.0, 0.0}, out);
  CHECK(out[0] == Approx(10.0 * (res - 1) + 100.0 * 3.5));
}

TEST_CASE("GlossyShader: the local lighting is the projection of the map seen in the tangent frame",
          "[brdf][glossy]") {
  // An independent path: a synthetic lat-long map projected with its texel directions
  // turned into the local frame of n (no SH rotation), against D(W) L from zxzxz.
  const int w = 256, h = 128, lmax = 6;
  const auto map = t::render_latlong(w, h, [](Vec3 d) {
    return t::Rgb{1.0 + d.x + 0.5 * d.y * d.z, std::exp(2.0 * d.y), 0.2 + d.z * d.z};
  });
  const shbake::sh::Basis basis(lmax);
  std::vector<double> y(static_cast<std::size_t>(basis.size()));
  const auto project = [&](const shbake::Mat3& to_local) {
    shbake::sh::ShCoeffs c(lmax, 3);
    for (int j = 0; j < h; ++j) {
      const double omega = 2.0 * shbake::kPi / w * (std::cos(shbake::kPi * j / h) - std::cos(shbake::kPi * (j + 1) / h));
      for (int i = 0; i < w; ++i) {
        basis.eval(to_local * t::latlong_texel_dir(i, j, w, h), y);
        for (int k = 0; k < basis.size(); ++k) {
          for (int ch = 0; ch < 3; ++ch) {
            c(k, ch) += map[(static_cast<std::size_t>(j) * w + i) * 3 + static_cast<std::size_t>(ch)] * y[static_cast<std::size_t>(k)] * omega;
          }
        }
      }
    }
    return c;
  };
  const shbake::sh::ShCoeffs world = project(shbake::Mat3::identity());
  const LobeTable tex = ramp_texture(2, lmax);
  GlossyShader shader(world, {&tex, 2});
  for (const Vec3 n : t::random_dirs(6, 5)) {
    const shbake::sh::ShCoeffs local = project(shbake::envmap::tangent_frame(n));
    const std::vector<double>& got = shader.local_lighting(n);
    double worst = 0.0;
    for (int k = 0; k < local.size(); ++k) {
      for (int ch = 0; ch < 3; ++ch) worst = std::fmax(worst, std::fabs(got[static_cast<std::size_t>(k * 3 + ch)] - local(k, ch)));
    }
    // Both are sums of the same 32768 texels in double: rounding, relative 1e-13 of |L| <= 40.
    CHECK(worst <= 1e-11);
  }
}

TEST_CASE("GlossyShader: a Lambert texture shades albedo E(n) / pi at every normal and view", "[brdf][glossy]") {
  // B_l0 = (a / pi) sqrt((2l+1) / (4 pi)) A_l at every w_o, the rest 0; by the addition
  // theorem (D(W) L)_l0 = sqrt(4 pi / (2l+1)) sum_m L_lm Y_lm(n), so
  // L_o = (a / pi) sum_lm A_l L_lm Y_lm(n) = a E(n) / pi.
  const int lmax = 4, res = 4;
  const double albedo = 0.7;
  LobeTable tex;
  tex.lmax = lmax;
  tex.channels = 1;
  tex.count = res * res;
  for (int e = 0; e < tex.count; ++e) {
    for (int l = 0; l <= lmax; ++l) {
      for (int m = -l; m <= l; ++m) {
        tex.coeffs.push_back(m == 0 ? albedo / shbake::kPi * std::sqrt((2 * l + 1) / (4 * shbake::kPi)) * t::clamped_cosine_a(l) : 0.0);
      }
    }
  }
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  shbake::sh::ShCoeffs light(lmax, 3), irradiance(lmax, 3);
  for (int k = 0; k < light.size(); ++k) {
    for (int c = 0; c < 3; ++c) {
      light(k, c) = g(rng);
      irradiance(k, c) = t::clamped_cosine_a(shbake::sh::degree_of_index(k)) * light(k, c);
    }
  }
  GlossyShader shader(light, {&tex, res});
  for (const Vec3 n : t::random_dirs(20, 9)) {
    const Vec3 v = shbake::normalize(Vec3{n.x + 0.3, n.y - 0.2, n.z + 1.5});
    const std::vector<double> got = shader.shade(n, v);
    const auto e = shbake::sh::evaluate(irradiance, n);
    for (int c = 0; c < 3; ++c) CHECK(got[static_cast<std::size_t>(c)] == Approx(albedo * e[static_cast<std::size_t>(c)] / shbake::kPi).margin(1e-12));
  }
}

}  // namespace t_unit_brdf_glossy_shading_test
