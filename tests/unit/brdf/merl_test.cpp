// SPDX-License-Identifier: MIT
// MERL tables (src/brdf/merl.h, src/io/merl_file.h) on files this test writes from an
// analytic coloured BRDF: MERL's database is not available here.
//
// The writer (tests/support/merl_writer.h) is independent of the library.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "brdf/lobe_quadrature.h"
#include "brdf/material.h"
#include "brdf/merl.h"
#include "brdf/models.h"
#include "core/constants.h"
#include "core/error.h"
#include "io/merl_file.h"
#include "support/hemisphere.h"
#include "support/maps.h"
#include "support/merl_writer.h"
#include "support/temp_dir.h"

namespace t_unit_brdf_merl_test {

using shbake::kPi;
using shbake::Vec3;
using namespace shbake::brdf;
namespace t = shbake::test;

namespace {

constexpr double kScale[3] = {1.0 / 1500.0, 1.15 / 1500.0, 1.66 / 1500.0};
using t::analytic_merl_brdf;
using t::from_half_diff;
using t::make_merl_values;
using t::merl_bytes;
using t::sample_theta_h;
using Dirs = t::HalfDiffDirs;

}  // namespace

TEST_CASE("half/difference angles invert their definition", "[brdf][merl]") {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 500; ++k) {
    const double th = 0.5 * kPi * u(rng), td = 0.5 * kPi * u(rng), pd = kPi * (2 * u(rng) - 1);
    const Dirs s = from_half_diff(th, td, pd);
    const HalfDiff a = half_diff_angles(s.wi, s.wo);
    CHECK(std::fabs(a.theta_h - th) <= 1e-7);  // acos near 0 loses half the digits
    CHECK(std::fabs(a.theta_d - td) <= 1e-7);
    if (td > 1e-3 && th > 1e-3) CHECK(std::fabs(std::remainder(a.phi_d - pd, 2 * kPi)) <= 1e-6);
    CHECK(std::fabs(a.phi_h) <= 1e-9);
  }
}

TEST_CASE("MERL files: read back, lookups at the samples, interpolation accuracy",
          "[brdf][merl][io]") {
  t::TempDir dir;
  const int nh = 90, nd = 90, np = 180;  // the database's size
  const std::vector<double> values = make_merl_values(nh, nd, np);
  const std::string path = dir.file("analytic.binary");
  t::write_bytes(path, merl_bytes(nh, nd, np, values));

  const MerlTable table = shbake::io::read_merl(path);
  REQUIRE(table.n_h == nh);
  REQUIRE(table.n_d == nd);
  REQUIRE(table.n_p == np);
  // Doubles round-trip exactly, channel c of sample k from the file's c-th block.
  for (int c = 0; c < 3; ++c) {
    for (int ih = 0; ih < nh; ih += 7) {
      for (int id = 0; id < nd; id += 5) {
        for (int ip = 0; ip < np; ++ip) {
          const std::size_t at = static_cast<std::size_t>(c) * table.channel_size() +
                                 static_cast<std::size_t>(ip + np * (id + nd * ih));
          REQUIRE(table.raw(c, ih, id, ip) == values[at]);
        }
      }
    }
  }

  std::mt19937_64 rng(5);
  std::uniform_int_distribution<int> ih_d(1, nh - 2), id_d(1, nd - 2), ip_d(1, np - 2);
  const std::size_t n = table.channel_size();
  for (int k = 0; k < 300; ++k) {
    const int ih = ih_d(rng), id = id_d(rng), ip = ip_d(rng);
    const std::size_t at = static_cast<std::size_t>(ip + np * (id + nd * ih));
    if (values[at] < 0.0) continue;
    // At the sample's own angles the multilinear lookup returns the sample (the weights of
    // the neighbours are rounding-sized, ~1e-13 of the index spacing after acos/sqrt).
    const Dirs s = from_half_diff(sample_theta_h(ih, nh), id * 0.5 * kPi / nd, ip * kPi / np);
    const auto lin = merl_eval(table, s.wi, s.wo, MerlLookup::linear);
    // Inside bin [i, i + 1) the reference lookup returns sample i.
    const Dirs mid = from_half_diff(sample_theta_h(ih + 0.5, nh), (id + 0.5) * 0.5 * kPi / nd,
                                    (ip + 0.5) * kPi / np);
    const auto ref = merl_eval(table, mid.wi, mid.wo, MerlLookup::reference);
    for (int c = 0; c < 3; ++c) {
      const double expect = values[c * n + at] * kScale[c];
      CHECK(std::fabs(lin[static_cast<std::size_t>(c)] - expect) <= 1e-9 * expect);
      if (mid.wi.z > 0.0 && mid.wo.z > 0.0) CHECK(ref[static_cast<std::size_t>(c)] == expect);
    }
  }

  // Between samples: the multilinear lookup against the analytic BRDF. Its error is the
  // interpolation error, (spacing^2 / 8) |f''| per axis: 1 degree in theta_d and phi_d and
  // for this lobe (Blinn-Phong 30, width ~0.18 rad in the half vector) the theta_h bins,
  // fine near the peak and coarse (2 degrees) far from it. Measured: 1.6e-4 absolute, 2.7e-4
  // of the peak value; the bound is 2e-3 of the peak.
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double worst = 0.0, peak = analytic_merl_brdf({0, 0, 1}, {0, 0, 1})[0];
  for (int k = 0; k < 3000; ++k) {
    const Dirs s = from_half_diff(0.5 * kPi * u(rng) * 0.7, 0.5 * kPi * u(rng) * 0.8, kPi * (2 * u(rng) - 1));
    if (!(s.wi.z > 0.05 && s.wo.z > 0.05)) continue;
    const auto got = merl_eval(table, s.wi, s.wo, MerlLookup::linear);
    const auto want = analytic_merl_brdf(s.wi, s.wo);
    for (int c = 0; c < 3; ++c) worst = std::fmax(worst, std::fabs(got[static_cast<std::size_t>(c)] - want[static_cast<std::size_t>(c)]));
  }
  INFO("worst " << worst << " peak " << peak);
  CHECK(worst <= 2e-3 * peak);

  // The measured material bakes like the analytic one, every B_lm (lmax 4) up to the
  // horizon. Reference: the library's projections of the analytic parts to 1e-9. The
  // difference is the table's interpolation error integrated over the lobe: measured at most
  // 3.3e-4 of B_00 (per channel) for views up to 1.55 rad, bounded by kInterpolationTol; at
  // an exactly grazing view theta_d reaches 90 degrees, past the last sample (89), whose
  // clamping costs 3.9e-3 of B_00 there, bounded by kHorizonTol. The quadrature adds at most
  // its tolerance 1e-4 (about 1e-3 of B_00 >= 0.11). With missing samples read as 0 the
  // grazing views were 3 % (1.55) and 50 % (pi/2) low.
  constexpr double kInterpolationTol = 2e-3, kHorizonTol = 1e-2;
  MeasuredParams p;
  p.table = std::make_shared<const MerlTable>(table);
  const Material measured(std::move(p));
  REQUIRE(measured.channels() == 3);
  QuadratureOptions q, exact;
  q.tolerance = 1e-4;  // the default of `shbake brdf` for measured tables
  exact.tolerance = 1e-9;
  const int lmax = 4;
  const Material diffuse(LambertParams{1.0}), glossy(BlinnPhongParams{30.0, 1.0});
  const LobeProjector projector(measured, lmax, q), pd(diffuse, lmax, exact), ps(glossy, lmax, exact);
  for (const double theta : {0.0, 0.7, 1.2, 1.45, 1.55, 0.5 * kPi}) {
    const Vec3 wo = theta == 0.5 * kPi ? Vec3{1.0, 0.0, 0.0} : Vec3{std::sin(theta), 0.0, std::cos(theta)};
    const LobeProjection got = projector.project(wo);
    CHECK(got.converged);
    const auto a_d = pd.project(wo).coeffs, a_s = ps.project(wo).coeffs;
    const double tint[3] = {0.5, 0.3, 0.1};
    const double tol = theta == 0.5 * kPi ? kHorizonTol : kInterpolationTol;
    for (std::size_t i = 0; i < a_d.size(); ++i) {
      for (std::size_t c = 0; c < 3; ++c) {
        const double want = tint[c] * a_d[i] + 0.3 * a_s[i];
        const double b00 = tint[c] * a_d[0] + 0.3 * a_s[0];
        INFO("theta_o " << theta << " i " << i << " channel " << c);
        CHECK(std::fabs(got.coeffs[i * 3 + c] - want) <= tol * b00);
      }
    }
  }
}

TEST_CASE("measured BRDF: reciprocal, non-negative and energy-bounded", "[brdf][merl]") {
  // The table of the analytic BRDF (a tinted Lambert + Blinn-Phong 30; albedo at most 0.8 in
  // R) at the database's size, 90 x 90 x 180.
  MeasuredParams p;
  p.table = std::make_shared<const MerlTable>(
      shbake::brdf::merl_table_from_planar(90, 90, 180, make_merl_values(90, 90, 180)));
  const Material m(std::move(p));
  // Swapping w_i and w_o keeps theta_h and theta_d and turns phi_d by pi, which the lookup
  // folds away; only the rounding of the angles differs (their interpolation weights move by
  // ~1e-13 of a sample spacing), far below 1e-9 relative.
  constexpr double kReciprocityRel = 1e-9;
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto random_dir = [&] {
    const double z = u(rng), phi = 2 * kPi * u(rng);
    const double s = std::sqrt(1 - z * z);
    return Vec3{s * std::cos(phi), s * std::sin(phi), z};
  };
  for (const MerlLookup lookup : {MerlLookup::linear, MerlLookup::reference}) {
    for (int k = 0; k < 2000; ++k) {
      const Vec3 a = random_dir(), b = random_dir();
      const auto fab = merl_eval(*std::get<MeasuredParams>(m.params()).table, a, b, lookup);
      const auto fba = merl_eval(*std::get<MeasuredParams>(m.params()).table, b, a, lookup);
      for (std::size_t c = 0; c < 3; ++c) {
        CHECK(fab[c] >= 0.0);
        if (lookup == MerlLookup::linear) CHECK(std::fabs(fab[c] - fba[c]) <= kReciprocityRel * fab[c]);
      }
    }
  }
  std::array<double, 3> below{};
  m.eval({0.0, 0.6, -0.8}, {0.0, 0.0, 1.0}, below);
  CHECK(below == std::array<double, 3>{0.0, 0.0, 0.0});
  // White furnace with the independent normal-frame product rule (256 x 1024 nodes: its
  // error on this kinked interpolant is at most 2.1e-6, measured against 4x finer in each
  // angle): no channel reflects more than it receives, at any view up to the horizon; the
  // red channel's albedo is the analytic 0.5 + 0.3 at normal incidence to within the table's
  // interpolation error (measured 1.5e-4 relative; bound kAlbedoRel).
  constexpr double kAlbedoRel = 2e-3;
  const t::HemisphereRule rule{32, 8, 1024};
  for (const double theta : {0.0, 0.5, 1.0, 1.4, 0.5 * kPi}) {
    const Vec3 wo = theta == 0.5 * kPi ? Vec3{1.0, 0.0, 0.0} : Vec3{std::sin(theta), 0.0, std::cos(theta)};
    for (std::size_t c = 0; c < 3; ++c) {
      std::array<double, 3> f{};
      const double albedo = t::hemisphere_integral(
          [&](Vec3 wi) {
            m.eval(wi, wo, f);
            return f[c] * wi.z;
          },
          rule);
      INFO("theta_o " << theta << " channel " << c << " albedo " << albedo);
      CHECK(albedo <= 1.0);
      if (theta == 0.0 && c == 0) CHECK(std::fabs(albedo - 0.8) <= kAlbedoRel * 0.8);
    }
  }
}

TEST_CASE("MERL reader rejects malformed files", "[brdf][merl][io]") {
  t::TempDir dir;
  const std::vector<double> values = make_merl_values(4, 4, 8);
  const std::string good = merl_bytes(4, 4, 8, values);
  auto expect_invalid = [&](const std::string& bytes, const std::string& words) {
    const std::string path = dir.file("bad.binary");
    t::write_bytes(path, bytes);
    try {
      (void)shbake::io::read_merl(path);
      FAIL("accepted a malformed file");
    } catch (const shbake::Error& e) {
      CHECK(e.kind() == shbake::ErrorKind::invalid_input);
      const std::string what = e.what();
      CHECK(what.find(path) != std::string::npos);
      CHECK(what.find(words) != std::string::npos);
    }
  };
  expect_invalid(good.substr(0, good.size() - 8), "truncated");
  expect_invalid(good + "x", "trailing data");
  expect_invalid(good.substr(0, 6), "too short");
  std::string zero_dims = good;
  std::memset(zero_dims.data(), 0, 4);
  expect_invalid(zero_dims, "dimensions");
  std::string nan_value = good;
  const double nan = std::nan("");
  std::memcpy(nan_value.data() + 12 + 8 * 5, &nan, 8);
  expect_invalid(nan_value, "not finite");
  try {
    (void)shbake::io::read_merl(dir.file("missing.binary"));
    FAIL("read a missing file");
  } catch (const shbake::Error& e) {
    CHECK(e.kind() == shbake::ErrorKind::io);
  }
  // A small table reads back as written.
  t::write_bytes(dir.file("small.binary"), good);
  const MerlTable small = shbake::io::read_merl(dir.file("small.binary"));
  CHECK(small.rgb == merl_table_from_planar(4, 4, 8, values).rgb);
  CHECK(small.raw(2, 3, 1, 5) == values[2 * 4 * 4 * 8 + 5 + 8 * (1 + 4 * 3)]);
}

}  // namespace t_unit_brdf_merl_test
