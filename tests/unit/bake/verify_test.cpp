// SPDX-License-Identifier: MIT
// bake::verify_map on synthetic maps whose SH content is known exactly.
//
// The maps are rendered at lat-long texel centres from coefficients up to l = 3 with the
// real SH written out below from formats/conventions.md (not the library's basis). Then:
//  * exact coefficients: the radiance RMS error is the float storage rounding of the map
//    (the texels hold f(d_t) rounded to float), and the irradiance error is exactly the
//    quadrature error of the brute-force texel sum at this resolution, which the test
//    measures on its own with the long-double texel loop of tests/support/sphere.h;
//  * coefficients that `project` computes from the map: the radiance RMS error is the
//    projection's quadrature error, O(h^2) with h = pi / H;
//  * truncated coefficients (l <= 1 of an l <= 3 function): the radiance RMS error is the
//    missing energy, sqrt(sum_{l>=2} c_lm^2 / (4 pi)), and the irradiance error at n is
//    |A_2 sum_m c_2m Y_2m(n)| (A_3 = 0), both in closed form.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <csignal>
#include <cmath>
#include <vector>

#include "bake/irradiance.h"
#include "bake/verify.h"
#include "core/cancel.h"
#include "core/constants.h"
#include "core/error.h"
#include "io/coeff_json.h"
#include "io/irradiance_json.h"
#include "support/maps.h"
#include "support/sphere.h"
#include "support/temp_dir.h"

namespace t_unit_bake_verify_test {

namespace t = shbake::test;
using shbake::Vec3;

namespace {

constexpr double kPi = shbake::kPi;

// Real SH without the Condon-Shortley phase, l <= 3, index l(l+1)+m, for a unit vector.
std::array<double, 16> ylm(Vec3 d) {
  const double x = d.x, y = d.y, z = d.z;
  return {0.5 / std::sqrt(kPi),
          std::sqrt(3 / (4 * kPi)) * y,
          std::sqrt(3 / (4 * kPi)) * z,
          std::sqrt(3 / (4 * kPi)) * x,
          0.5 * std::sqrt(15 / kPi) * x * y,
          0.5 * std::sqrt(15 / kPi) * y * z,
          0.25 * std::sqrt(5 / kPi) * (3 * z * z - 1),
          0.5 * std::sqrt(15 / kPi) * x * z,
          0.25 * std::sqrt(15 / kPi) * (x * x - y * y),
          0.25 * std::sqrt(35 / (2 * kPi)) * y * (3 * x * x - y * y),
          0.5 * std::sqrt(105 / kPi) * x * y * z,
          0.25 * std::sqrt(21 / (2 * kPi)) * y * (5 * z * z - 1),
          0.25 * std::sqrt(7 / kPi) * z * (5 * z * z - 3),
          0.25 * std::sqrt(21 / (2 * kPi)) * x * (5 * z * z - 1),
          0.25 * std::sqrt(105 / kPi) * z * (x * x - y * y),
          0.25 * std::sqrt(35 / (2 * kPi)) * x * (x * x - 3 * y * y)};
}

// A_l of the clamped cosine, l <= 3 (Ramamoorthi & Hanrahan 2001, eq. 8-9).
constexpr std::array<double, 4> kLambert{kPi, 2 * kPi / 3, kPi / 4, 0};

int band(int i) { return i < 1 ? 0 : i < 4 ? 1 : i < 9 ? 2 : 3; }

// Coefficients of a positive function with every l <= 3 coefficient non-zero; per channel
// scaled so that the three channels differ.
std::array<std::array<double, 3>, 16> known_coefficients() {
  std::array<std::array<double, 3>, 16> c{};
  const double base[16] = {3.0, 0.4, -0.3, 0.25, 0.2, -0.15, 0.1, 0.12, -0.08,
                           0.05, -0.06, 0.04, 0.07, -0.05, 0.03, 0.06};
  const double scale[3] = {1.0, 0.7, 0.4};
  for (std::size_t i = 0; i < 16; ++i) {
    for (std::size_t ch = 0; ch < 3; ++ch) c[i][ch] = base[i] * scale[ch] * (1 + 0.1 * static_cast<double>(ch) * (i % 3));
  }
  return c;
}

std::array<double, 3> eval(const std::array<std::array<double, 3>, 16>& c, int lmax, Vec3 d, bool irradiance) {
  const auto y = ylm(d);
  std::array<double, 3> v{};
  for (int i = 0; i < (lmax + 1) * (lmax + 1); ++i) {
    const double a = irradiance ? kLambert[static_cast<std::size_t>(band(i))] : 1.0;
    for (std::size_t ch = 0; ch < 3; ++ch) v[ch] += a * c[static_cast<std::size_t>(i)][ch] * y[static_cast<std::size_t>(i)];
  }
  return v;
}

// A coefficient file holding `c` truncated to lmax, in the default colour record.
std::string write_coeffs(const t::TempDir& dir, const std::string& name,
                         const std::array<std::array<double, 3>, 16>& c, int lmax) {
  shbake::io::CoeffDocument doc;
  doc.coeffs = shbake::sh::ShCoeffs(lmax, 3);
  for (int i = 0; i < doc.coeffs.size(); ++i) {
    for (int ch = 0; ch < 3; ++ch) doc.coeffs(i, ch) = c[static_cast<std::size_t>(i)][static_cast<std::size_t>(ch)];
  }
  const std::string path = dir.file(name);
  t::write_bytes(path, shbake::io::format_coeff_json(doc));
  return path;
}

struct Map {
  std::string path;
  std::vector<float> rgb;
  int w = 0, h = 0;
};

Map render(const t::TempDir& dir, int w, int h, const std::array<std::array<double, 3>, 16>& c, int lmax) {
  Map m{dir.file("map.exr"), {}, w, h};
  m.rgb = t::render_latlong(w, h, [&](Vec3 d) {
    const auto v = eval(c, lmax, d, false);
    return t::Rgb{v[0], v[1], v[2]};
  });
  t::write_image(m.path, w, h, m.rgb);
  return m;
}

shbake::bake::VerifyResult verify(const std::string& map, const std::string& file, int normals) {
  shbake::bake::MapInput in;
  in.path = map;
  shbake::bake::VerifyOptions opt;
  opt.normals = normals;
  opt.exec.threads = 2;
  return shbake::bake::verify_map(in, file, opt);
}

double max3(const std::array<double, 3>& v) { return std::max({v[0], v[1], v[2]}); }

// The expected irradiance statistics over the same Fibonacci normals as verify, with the
// brute force replaced by `reference(n)` and the SH by `sh(n)`.
template <class Ref, class Sh>
std::array<double, 3> expected_max_relative(int normals, Ref&& reference, Sh&& sh) {
  const auto dirs = t::fibonacci_dirs(normals);
  std::vector<std::array<double, 3>> ref;
  std::array<double, 3> peak{};
  for (const Vec3 n : dirs) {
    ref.push_back(reference(n));
    for (std::size_t c = 0; c < 3; ++c) peak[c] = std::max(peak[c], ref.back()[c]);
  }
  std::array<double, 3> worst{};
  for (std::size_t k = 0; k < dirs.size(); ++k) {
    const auto e = sh(dirs[k]);
    for (std::size_t c = 0; c < 3; ++c) {
      const double denom = std::max(ref[k][c], shbake::bake::kRelativeFloor * peak[c]);
      worst[c] = std::max(worst[c], std::fabs(e[c] - ref[k][c]) / denom);
    }
  }
  return worst;
}

}  // namespace

TEST_CASE("verify: exact coefficients of a band-limited map give near-zero error", "[bake][verify]") {
  // 256 x 128 texels: h = pi / 128. Exact l <= 3 coefficients.
  t::TempDir dir;
  const auto c = known_coefficients();
  const Map map = render(dir, 256, 128, c, 3);
  const std::string file = write_coeffs(dir, "exact.json", c, 3);
  constexpr int kNormals = 512;
  const auto r = verify(map.path, file, kNormals);
  const auto& doc = r.document;

  // Radiance: the texels are f rounded to float, 2^-24 relative each at most.
  constexpr double kFloatStorage = 6e-8;
  REQUIRE(doc.radiance);
  INFO("radiance RMS relative " << max3(doc.radiance->rms_relative));
  CHECK(max3(doc.radiance->rms_relative) <= kFloatStorage);

  // Irradiance: SH is exact, so the error is the texel quadrature error of the clamped
  // cosine integral, measured here independently (long-double texel loop against the
  // closed form). verify must find the same value, to within its reference's bound.
  const t::LatLongTexels texels(map.rgb, map.w, map.h);
  const auto texel_sum = [&](Vec3 n) {
    const auto s = texels.integrate(n, [](double x) { return x > 0 ? x : 0; });
    return std::array<double, 3>{static_cast<double>(s[0]), static_cast<double>(s[1]), static_cast<double>(s[2])};
  };
  const auto exact = [&](Vec3 n) { return eval(c, 3, n, true); };
  const auto quadrature = expected_max_relative(kNormals, texel_sum, exact);
  const double bound = doc.irradiance.reference_bound;
  INFO("measured quadrature error " << max3(quadrature) << ", verify " << max3(doc.irradiance.max_relative)
                                    << ", reference bound " << bound);
  for (std::size_t ch = 0; ch < 3; ++ch) {
    CHECK(std::fabs(doc.irradiance.max_relative[ch] - quadrature[ch]) <= bound + 1e-12);
  }
  // And that quadrature error is of the expected order, h^2 = 6e-4 at H = 128.
  const double h = kPi / map.h;
  CHECK(max3(doc.irradiance.max_relative) <= h * h);
  // The file is not the map's own projection (that carries the projection's quadrature
  // error), but close to it.
  CHECK(max3(doc.projection_difference) <= h * h);
  CHECK(max3(doc.projection_difference) > 0);
  REQUIRE(doc.radiance_minimum);
  REQUIRE(doc.irradiance_minimum);
  // The map is positive; its minimum over the sphere is below every texel's value.
  const float lowest = *std::min_element(map.rgb.begin(), map.rgb.end());
  CHECK(doc.radiance_minimum->value[2] > 0);
  CHECK(doc.radiance_minimum->value[2] <= lowest + 1e-6);
}

TEST_CASE("verify: the map's own projection has only quadrature error", "[bake][verify]") {
  // A file `project` would write from this map: the re-projection inside verify gives the
  // same bits (same code, same lanes), so the projection difference is exactly 0; the
  // radiance RMS error is the projection's quadrature error, O(h^2 lmax)
  // (tests/unit/envmap/project_test.cpp), within h^2 here.
  t::TempDir dir;
  const auto c = known_coefficients();
  const Map map = render(dir, 256, 128, c, 2);
  shbake::bake::MapInput in;
  in.path = map.path;
  shbake::envmap::ProjectOptions opt;
  opt.lmax = 2;
  const std::string file = dir.file("projected.json");
  t::write_bytes(file, shbake::io::format_coeff_json(shbake::bake::project_map(in, opt).document));
  const auto doc = verify(map.path, file, 256).document;
  const double h = kPi / map.h;
  INFO("radiance RMS relative " << max3(doc.radiance->rms_relative) << ", irradiance max relative "
                                << max3(doc.irradiance.max_relative));
  CHECK(max3(doc.projection_difference) == 0.0);
  CHECK(max3(doc.radiance->rms_relative) <= h * h);
  CHECK(max3(doc.irradiance.max_relative) <= h * h);
  CHECK(doc.file.source_matches == true);
}

TEST_CASE("verify: truncated coefficients show the missing energy", "[bake][verify]") {
  // l <= 1 coefficients of an l <= 3 function. Closed forms: radiance RMS error
  // sqrt(sum_{l=2,3} c^2 / 4 pi), map RMS sqrt(sum c^2 / 4 pi); irradiance error at n
  // |A_2 sum_m c_2m Y_2m(n)|. Both hold up to the quadrature error of the map (h^2, with the
  // RMS a ratio of two such sums) and, for irradiance, the reference bound.
  t::TempDir dir;
  const auto c = known_coefficients();
  const Map map = render(dir, 256, 128, c, 3);
  const std::string file = write_coeffs(dir, "l1.json", c, 1);
  constexpr int kNormals = 512;
  const auto doc = verify(map.path, file, kNormals).document;
  const double h = kPi / map.h;
  const double kQuadrature = h * h;
  for (std::size_t ch = 0; ch < 3; ++ch) {
    double missing = 0, total = 0;
    for (std::size_t i = 0; i < 16; ++i) {
      total += c[i][ch] * c[i][ch];
      if (i >= 4) missing += c[i][ch] * c[i][ch];
    }
    const double rms = std::sqrt(missing / (4 * kPi));
    CHECK(doc.radiance->rms_error[ch] == Approx(rms).epsilon(kQuadrature));
    CHECK(doc.radiance->map_rms[ch] == Approx(std::sqrt(total / (4 * kPi))).epsilon(kQuadrature));
    CHECK(doc.radiance->rms_relative[ch] == Approx(std::sqrt(missing / total)).epsilon(2 * kQuadrature));
  }
  const auto truth = [&](Vec3 n) { return eval(c, 3, n, true); };
  const auto truncated = [&](Vec3 n) { return eval(c, 1, n, true); };
  const auto expected = expected_max_relative(kNormals, truth, truncated);
  INFO("expected max relative " << max3(expected) << ", verify " << max3(doc.irradiance.max_relative));
  for (std::size_t ch = 0; ch < 3; ++ch) {
    CHECK(doc.irradiance.max_relative[ch] ==
          Approx(expected[ch]).margin(kQuadrature + doc.irradiance.reference_bound));
    CHECK(doc.irradiance.max_relative[ch] > 100 * kQuadrature);  // clearly non-zero
  }
}

TEST_CASE("verify applies the file's frame to the map", "[bake][verify]") {
  // Projected with --axes and a rotation, the file matches the map as well as an
  // identity-frame file does; the same coefficients claiming the identity frame do not.
  t::TempDir dir;
  const auto c = known_coefficients();
  const Map map = render(dir, 128, 64, c, 2);
  shbake::bake::MapInput in;
  in.path = map.path;
  shbake::envmap::ProjectOptions opt;
  opt.lmax = 2;
  opt.axes = shbake::Axes::parse("x,z,-y");
  const std::vector<shbake::RotationSpec> rot{shbake::parse_rotation("zyz-deg:10,20,30")};
  shbake::io::CoeffDocument rotated = shbake::bake::project_map(in, opt, rot).document;
  const std::string good = dir.file("rotated.json");
  t::write_bytes(good, shbake::io::format_coeff_json(rotated));
  const auto ok = verify(map.path, good, 256).document;
  const double h = kPi / map.h;
  CHECK(max3(ok.projection_difference) == 0.0);
  CHECK(max3(ok.radiance->rms_relative) <= h * h);
  REQUIRE(ok.file.frame_rotation);
  rotated.frame_rotation.reset();
  rotated.rotations.clear();
  rotated.axes = "x,y,z";
  const std::string wrong = dir.file("wrong.json");
  t::write_bytes(wrong, shbake::io::format_coeff_json(rotated));
  const auto bad = verify(map.path, wrong, 256).document;
  CHECK(max3(bad.radiance->rms_relative) > 0.01);
}

TEST_CASE("verify reads irradiance files, with their lights", "[bake][verify]") {
  // A sky with a sun 1e4 times brighter: its lmax 2 SH irradiance errs by several per cent
  // (docs/numerics.md#compact-sources), while with the sun extracted as a light the rest is smooth
  // and the error falls by an order of magnitude; dropping the lights from that file makes
  // it far worse (facing the sun its share of E is missing: the error relative to the peak
  // is that share). irradiance_over_pi gives the same errors as irradiance.
  t::TempDir dir;
  const int w = 256, hgt = 128;
  std::vector<float> rgb = t::render_latlong(w, hgt, [](Vec3 d) {
    const double v = d.y > 0 ? 1.0 + 0.5 * d.y : 0.3;
    return t::Rgb{v, v, v};
  });
  for (int y = 30; y < 32; ++y) {
    for (int x = 60; x < 62; ++x) {
      for (int ch = 0; ch < 3; ++ch) rgb[(static_cast<std::size_t>(y) * w + x) * 3 + ch] = 1e4f;
    }
  }
  const std::string map = dir.file("sun.exr");
  t::write_image(map, w, hgt, rgb);
  shbake::bake::MapInput in;
  in.path = map;
  auto bake = [&](bool sun, bool over_pi) {
    shbake::bake::IrradianceOptions opt;
    opt.lmax = 2;
    opt.divide_by_pi = over_pi;
    if (sun) opt.sun = shbake::envmap::SunOptions{};
    return shbake::bake::irradiance_from_map(in, opt).document;
  };
  auto check = [&](const shbake::io::IrradianceDocument& doc, const std::string& name) {
    const std::string path = dir.file(name);
    t::write_bytes(path, shbake::io::format_irradiance_json(doc));
    return verify(map, path, 1024).document;
  };
  const auto plain = check(bake(false, false), "plain.json");
  const auto plain_pi = check(bake(false, true), "plain_pi.json");
  auto with_sun = bake(true, false);
  REQUIRE(with_sun.lights.size() == 1);
  const auto lit = check(with_sun, "lit.json");
  with_sun.lights.clear();
  with_sun.sun_extraction.reset();
  const auto unlit = check(with_sun, "unlit.json");
  INFO("max relative: plain " << max3(plain.irradiance.max_relative) << ", with light "
                              << max3(lit.irradiance.max_relative) << ", light dropped "
                              << max3(unlit.irradiance.max_relative) << "; max over peak: with light "
                              << max3(lit.irradiance.max_over_peak) << ", light dropped "
                              << max3(unlit.irradiance.max_over_peak));
  CHECK_FALSE(plain.radiance);
  CHECK(plain.file.kind == "irradiance");
  CHECK(lit.file.lights == 1);
  CHECK(max3(plain.irradiance.max_relative) > 0.02);
  CHECK(max3(lit.irradiance.max_relative) < 0.1 * max3(plain.irradiance.max_relative));
  CHECK(max3(unlit.irradiance.max_relative) > 10 * max3(lit.irradiance.max_relative));
  CHECK(max3(unlit.irradiance.max_over_peak) > 0.5);
  CHECK(max3(lit.irradiance.max_over_peak) < 0.01);
  for (std::size_t ch = 0; ch < 3; ++ch) {
    CHECK(plain_pi.irradiance.max_relative[ch] == Approx(plain.irradiance.max_relative[ch]).epsilon(1e-12));
  }
  CHECK(max3(plain.projection_difference) < 1e-15);
  CHECK(max3(plain_pi.projection_difference) < 1e-15);
}

TEST_CASE("verify refuses a file whose colour space the map does not read as", "[bake][verify]") {
  t::TempDir dir;
  const auto c = known_coefficients();
  const Map map = render(dir, 64, 32, c, 2);
  shbake::io::CoeffDocument doc;
  doc.coeffs = shbake::sh::ShCoeffs(2, 3);
  doc.color_space.working = "ACEScg";
  const std::string aces = dir.file("aces.json");
  t::write_bytes(aces, shbake::io::format_coeff_json(doc));
  try {
    verify(map.path, aces, 16);
    FAIL("expected an error");
  } catch (const shbake::Error& e) {
    CHECK(e.kind() == shbake::ErrorKind::invalid_input);
    CHECK(std::string(e.what()).find("--working-colorspace ACEScg") != std::string::npos);
  }
  shbake::bake::MapInput in;
  in.path = map.path;
  in.color.working_space = "ACEScg";
  CHECK_NOTHROW(shbake::bake::verify_map(in, aces, shbake::bake::VerifyOptions{16, 4, {}, {}}));

  doc.color_space.working = "lin_rec709";
  doc.color_space.input = "srgb_texture";
  const std::string srgb = dir.file("srgb.json");
  t::write_bytes(srgb, shbake::io::format_coeff_json(doc));
  try {
    verify(map.path, srgb, 16);
    FAIL("expected an error");
  } catch (const shbake::Error& e) {
    CHECK(e.kind() == shbake::ErrorKind::invalid_input);
    CHECK(std::string(e.what()).find("--input-colorspace srgb_texture") != std::string::npos);
  }
}

TEST_CASE("reading the SH file stops when asked, and reads it otherwise", "[bake][verify][cancel]") {
  // read_sh_file parses and hashes the file (seconds at lmax 2800): both check the token.
  t::TempDir dir;
  const std::string path = write_coeffs(dir, "c.json", known_coefficients(), 3);
  std::atomic<int> flag{SIGTERM};
  const shbake::CancelToken stop(flag);
  CHECK_THROWS_AS(shbake::bake::read_sh_file(path, {}, stop), shbake::Cancelled);
  flag = 0;
  CHECK(shbake::bake::read_sh_file(path, {}, stop).coeffs.lmax() == 3);
}

}  // namespace t_unit_bake_verify_test
