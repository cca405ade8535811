// SPDX-License-Identifier: MIT
// MERL tables (src/brdf/merl.h, src/io/merl_file.h) on files this test writes from an
// analytic coloured BRDF: MERL's database is not available here.
//
// The writer (tests/support/merl_writer.h) is independent of the library.
#include <catch2/catch.hpp>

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
#include "support/maps.h"
#include "support/merl_writer.h"
#include "support/temp_dir.h"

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
  REQUIRE(table.values == values);  // doubles round-trip exactly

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

  // The measured material bakes like the analytic one: B_00 (the directional albedo over
  // 2 sqrt(pi)) within the table's interpolation error integrated over the lobe (measured
  // <= 3.2e-4 relative; the bound is 2e-3) plus the quadrature tolerance (1e-5 absolute).
  MeasuredParams p;
  p.table = std::make_shared<const MerlTable>(table);
  const Material measured(std::move(p));
  REQUIRE(measured.channels() == 3);
  QuadratureOptions q;
  q.tolerance = 1e-5;
  const LobeProjector projector(measured, 0, q);
  for (const double theta : {0.0, 0.7, 1.2}) {
    const Vec3 wo{std::sin(theta), 0.0, std::cos(theta)};
    const LobeProjection got = projector.project(wo);
    const Material diffuse(LambertParams{1.0}), glossy(BlinnPhongParams{30.0, 1.0});
    const auto a_d = LobeProjector(diffuse, 0, q).project(wo).coeffs[0];
    const auto a_s = LobeProjector(glossy, 0, q).project(wo).coeffs[0];
    const double want[3] = {0.5 * a_d + 0.3 * a_s, 0.3 * a_d + 0.3 * a_s, 0.1 * a_d + 0.3 * a_s};
    for (int c = 0; c < 3; ++c) {
      INFO("theta_o " << theta << " channel " << c);
      CHECK(std::fabs(got.coeffs[static_cast<std::size_t>(c)] - want[c]) <= 2e-3 * want[c]);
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
  CHECK(shbake::io::read_merl(dir.file("small.binary")).values == values);
}
