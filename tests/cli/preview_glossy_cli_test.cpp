// SPDX-License-Identifier: MIT
// `shbake preview --material`: the glossy spheres of a texture `shbake brdf` baked, lit by
// the render tests' map (support/glossy_scene.h), against independent expectations: the CPU
// reference of the shaders' formula on texels read back with OpenImageIO, the Lambertian
// closed form E / pi times the albedo, and the brute-force sphere; thread-count
// independence and error exits that leave nothing behind.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "brdf/glossy_shading.h"
#include "cli/exit_codes.h"
#include "core/constants.h"
#include "support/glossy_bound.h"
#include "support/glossy_scene.h"
#include "support/maps.h"
#include "support/preview_image.h"
#include "support/run.h"
#include "support/schema.h"
#include "support/temp_dir.h"

namespace t_cli_preview_glossy_cli_test {

namespace t = shbake::test;
namespace fs = std::filesystem;
using nlohmann::json;
using shbake::Vec3;
using shbake::cli::ExitCode;

namespace {

constexpr int kSize = 24;  // each disk's size: 2 x 452 pixels on the disks

// The sky `t::bake` projected at the texture's lmax, in double as preview reads it.
shbake::sh::ShCoeffs sky_coeffs(const t::TempDir& dir, int lmax) {
  const json coeffs = json::parse(t::read_bytes(dir.file("sky-" + std::to_string(lmax) + ".json")))["coefficients"];
  shbake::sh::ShCoeffs out(lmax, 3);
  for (int i = 0; i < shbake::sh::num_coeffs(lmax); ++i) {
    for (int c = 0; c < 3; ++c) {
      out(i, c) = coeffs[static_cast<std::size_t>(i)][static_cast<std::size_t>(c)].get<double>();
    }
  }
  return out;
}

// The normal of pixel (i, j) of the 2s x s spheres view and the direction to its camera,
// written out from bake/preview.h; false outside the disks.
bool pixel_normal(int i, int j, int s, Vec3& n, Vec3& v) {
  const bool back = i >= s;
  const int ii = back ? i - s : i;
  const double u = (2.0 * ii + 1.0 - s) / s, w = (s - 2.0 * j - 1.0) / s;
  if (u * u + w * w > 1.0) return false;
  const double z = std::sqrt(1.0 - u * u - w * w);
  n = back ? Vec3{-u, w, -z} : Vec3{u, w, z};
  v = {0.0, 0.0, back ? -1.0 : 1.0};
  return true;
}

double srgb(double v) { return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1 / 2.4) - 0.055; }

t::RunResult preview(const std::vector<std::string>& extra) {
  std::vector<std::string> args{"preview", "--width", "16", "--sphere-size", std::to_string(kSize)};
  args.insert(args.end(), extra.begin(), extra.end());
  return t::run_shbake(args);
}

}  // namespace

TEST_CASE("preview --material: the glossy sphere is the CPU shading of the stored texels", "[cli][preview][glossy]") {
  // Expected: brdf::GlossyShader on the texels read back from the EXR parts by OpenImageIO
  // (t::bake), with the sky's double coefficients, at normals and views written out from
  // the documented view. The EXR holds it in float (relative 2^-24, plus float rounding of
  // the sum's terms: kFloat relative to the sum of |terms|, bounded here by the value
  // times 8 for these positive-dominated lobes). The PNG holds round(255 display(G)):
  // within half a step (0.5 / 255) of the exact display value, plus 1e-6 for a value
  // that float rounding moved across a rounding boundary.
  constexpr double kFloat = 8 * 0x1p-24;
  t::TempDir dir;
  const t::Map map = t::small_map(dir);
  for (const t::MaterialCase& m : t::standard_materials(dir)) {
    if (m.name != "ggx-glossy" && m.name != "measured") continue;
    SECTION(m.name) {
      const t::Baked b = t::bake(dir, map, m);
      const std::string out = dir.file("out-" + m.name);
      const t::RunResult r = preview({map.path, "-o", out, "--material", dir.file(m.name + ".json")});
      INFO(r.err);
      REQUIRE(r.exit_code == 0);
      const json index = json::parse(t::read_bytes(out + "/preview.json"));
      SHBAKE_CHECK_SCHEMA(index.dump(), "preview.schema.json");
      CHECK(index["sh"]["lmax"] == b.lmax);  // the projection takes the texture's lmax
      CHECK(index["glossy"]["lmax"] == b.lmax);
      CHECK(index["glossy"]["pixel_type"] == "half");
      const double stops = index["exposure"]["stops"].get<double>();
      const t::PreviewImageFile exr = t::read_preview_image(out + "/spheres_glossy.exr");
      const t::PreviewImageFile png = t::read_preview_image(out + "/spheres_glossy.png");
      REQUIRE(exr.width == 2 * kSize);
      REQUIRE(png.channels == 4);
      shbake::brdf::GlossyShader shader(sky_coeffs(dir, b.lmax), {&b.texels, t::kTextureResolution});
      int pixels = 0;
      for (int j = 0; j < kSize; ++j) {
        for (int i = 0; i < 2 * kSize; ++i) {
          Vec3 n, v;
          if (!pixel_normal(i, j, kSize, n, v)) {
            CHECK(png.at(i, j, 3) == 0.0f);
            continue;
          }
          ++pixels;
          const std::vector<double> g = shader.shade(n, v);
          for (int c = 0; c < 3; ++c) {
            const double gc = g[static_cast<std::size_t>(c)];
            INFO("pixel " << i << "," << j << " channel " << c);
            CHECK(exr.at(i, j, c) == Approx(gc).epsilon(kFloat).margin(1e-12));
            const double x = std::max(0.0, gc * std::exp2(stops));
            CHECK(png.at(i, j, c) == Approx(srgb(x / (1 + x))).margin(0.5 / 255 + 1e-6));
          }
          CHECK(png.at(i, j, 3) == 1.0f);
        }
      }
      CHECK(pixels > 800);
    }
  }
}

TEST_CASE("preview --material: the glossy sphere lies within the truncation bound of preview's own brute force",
          "[cli][preview][glossy][brute-force]") {
  // --glossy-reference-level 6 bins the 128 x 64 map into 128 x 64 cells, one texel each
  // (brdf/glossy_reference.h), so spheres_glossy_reference is the texel sum of L f max(0, cos)
  // dw. Between it and spheres_glossy (the SH formula on the stored texels) lie the
  // truncation of the lobe at the texture's lmax, the texture's interpolation and half
  // rounding, and the quadrature tolerance: t::BruteForceBound, the render tests' allowance;
  // plus both images' float storage (kFloat relative, as above) and 1e-12 relative for the
  // cells' direction and radiance rounding (a cell's moment and flux are one texel's, times
  // its solid angle and divided back).
  constexpr double kFloat = 8 * 0x1p-24;
  constexpr int kSmall = 16;  // sphere size: 2 x 200 pixels, each checked against a bound over every texel
  t::TempDir dir;
  const t::Map map = t::small_map(dir);
  for (const t::MaterialCase& m : t::standard_materials(dir)) {
    SECTION(m.name) {
      const t::Baked b = t::bake(dir, map, m);
      const std::string out = dir.file("ref-" + m.name);
      const t::RunResult r = t::run_shbake({"preview", "--width", "16", "--sphere-size", std::to_string(kSmall), map.path,
                                            "-o", out, "--material", dir.file(m.name + ".json"),
                                            "--glossy-reference-level", "6"});
      INFO(r.err);
      REQUIRE(r.exit_code == 0);
      const t::PreviewImageFile sh = t::read_preview_image(out + "/spheres_glossy.exr");
      const t::PreviewImageFile ref = t::read_preview_image(out + "/spheres_glossy_reference.exr");
      const t::BruteForceBound allowance(map, b, m);
      shbake::brdf::GlossyShader shader(sky_coeffs(dir, b.lmax), {&b.texels, t::kTextureResolution});
      int pixels = 0;
      double worst = 0.0, largest = 0.0;
      for (int j = 0; j < kSmall; ++j) {
        for (int i = 0; i < 2 * kSmall; ++i) {
          Vec3 n, v;
          if (!pixel_normal(i, j, kSmall, n, v)) continue;
          ++pixels;
          const t::BruteAllowance a = allowance.at(n, v, shader.local_lighting(n));
          for (int c = 0; c < 3; ++c) {
            const double g = sh.at(i, j, c), e = ref.at(i, j, c);
            // (1e-300: a pixel where both images and the bound are 0 keeps a finite ratio.)
            const double allowed = a.total(c) + (kFloat + 1e-12) * (std::fabs(g) + std::fabs(e)) + 1e-300;
            INFO("pixel " << i << "," << j << " channel " << c << ": SH " << g << " brute " << e << " truncation "
                          << a.truncation[static_cast<std::size_t>(c)] << " interpolation "
                          << a.interpolation[static_cast<std::size_t>(c)]);
            CHECK(std::fabs(g - e) <= allowed);
            worst = std::max(worst, std::fabs(g - e) / allowed);
            largest = std::max(largest, std::fabs(e));
          }
        }
      }
      INFO(m.name << " lmax " << b.lmax << ": worst |SH - brute| / allowed " << worst);
      CHECK(pixels > 300);
      CHECK(largest > 0.0);
      CHECK(worst <= 1.0);
    }
  }
}

TEST_CASE("preview --material with a Lambertian texture: the glossy sphere is albedo times E / pi",
          "[cli][preview][glossy]") {
  // For f = rho / pi the glossy shading is rho E(n) / pi, what preview's irradiance sphere
  // shows times rho, at every lmax: B_lm(w_o) is rho / pi times the clamped cosine's
  // zonal coefficients, the same at every texel. The differences allowed: the texels are
  // half (relative 2^-11 on each B_l0) and the quadrature's tolerance tau (absolute, the
  // sidecar's) on each; |B_l0| <= rho / pi |max(0, cos)| = rho / pi sqrt(2 pi / 3), and the
  // rotated band l has norm |L_l| (rotations keep it), so
  //   |G - rho E / pi| <= sum_l |L_l| (2^-11 rho / pi sqrt(2 pi / 3) + tau),
  // plus both images' float rounding (4 x 2^-24 relative).
  t::TempDir dir;
  const t::Map map = t::small_map(dir);
  const t::MaterialCase m = t::standard_materials(dir).front();
  REQUIRE(m.name == "lambert");
  const double rho = 0.8;
  const t::Baked b = t::bake(dir, map, m);
  const std::string out = dir.file("out");
  const t::RunResult r = preview({map.path, "-o", out, "--material", dir.file("lambert.json")});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const shbake::sh::ShCoeffs sky = sky_coeffs(dir, b.lmax);
  std::array<double, 3> allowed{};
  for (int c = 0; c < 3; ++c) {
    for (int l = 0; l <= b.lmax; ++l) {
      double band = 0.0;
      for (int i = l * l; i < (l + 1) * (l + 1); ++i) band += sky(i, c) * sky(i, c);
      allowed[static_cast<std::size_t>(c)] +=
          std::sqrt(band) * (0x1p-11 * rho / shbake::kPi * std::sqrt(2 * shbake::kPi / 3) + b.quadrature_tolerance);
    }
  }
  const t::PreviewImageFile glossy = t::read_preview_image(out + "/spheres_glossy.exr");
  const t::PreviewImageFile irr = t::read_preview_image(out + "/spheres_irradiance.exr");
  int pixels = 0;
  double worst = 0.0;
  for (int j = 0; j < kSize; ++j) {
    for (int i = 0; i < 2 * kSize; ++i) {
      Vec3 n, v;
      if (!pixel_normal(i, j, kSize, n, v)) continue;
      ++pixels;
      for (int c = 0; c < 3; ++c) {
        const double expected = rho * irr.at(i, j, c);
        const double bound = allowed[static_cast<std::size_t>(c)] + 4 * 0x1p-24 * std::fabs(expected);
        const double d = std::fabs(glossy.at(i, j, c) - expected);
        worst = std::max(worst, d / bound);
        CHECK(d <= bound);
      }
    }
  }
  INFO("worst |G - rho E / pi| / bound " << worst);
  CHECK(pixels > 800);
}

TEST_CASE("preview --material output is identical for --threads 1 and 2", "[cli][preview][glossy]") {
  t::TempDir dir;
  const t::Map map = t::small_map(dir);
  const t::MaterialCase m = t::standard_materials(dir)[1];
  t::bake(dir, map, m);
  for (const char* threads : {"1", "2"}) {
    REQUIRE(preview({map.path, "-o", dir.file(std::string("t") + threads), "--material", dir.file(m.name + ".json"),
                     "--threads", threads})
                .exit_code == 0);
  }
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir.file("t1"))) {
    INFO(e.path().filename());
    CHECK(t::read_bytes(e.path().string()) == t::read_bytes(dir.file("t2") + "/" + e.path().filename().string()));
    ++files;
  }
  CHECK(files == 1 + 2 * 11);
}

TEST_CASE("preview --material errors name the file, exit with their codes and leave no outputs",
          "[cli][preview][glossy]") {
  t::TempDir dir;
  const t::Map map = t::small_map(dir);
  const t::MaterialCase m = t::standard_materials(dir)[2];  // ggx-glossy, lmax 12
  const t::Baked b = t::bake(dir, map, m);
  const std::string sidecar = dir.file(m.name + ".json");
  // A coefficient file of lmax 4: below the texture's 12.
  const std::string low = dir.file("low.json"), irr = dir.file("irr.json");
  REQUIRE(t::run_shbake({"project", map.path, "-o", low, "--lmax", "4"}).exit_code == 0);
  REQUIRE(t::run_shbake({"irradiance", map.path, "-o", irr}).exit_code == 0);
  // A sidecar whose layers are gone, and one with a layer file that holds too few parts.
  const std::string moved = dir.file("moved");
  fs::create_directory(moved);
  fs::copy_file(sidecar, moved + "/" + m.name + ".json");
  const std::string truncated = dir.file("short");
  fs::create_directory(truncated);
  fs::copy_file(sidecar, truncated + "/" + m.name + ".json");
  t::write_bytes(truncated + "/" + m.name + ".exr", t::read_bytes(dir.file(m.name + ".exr")).substr(0, 2000));
  struct Case {
    std::vector<std::string> args;
    ExitCode expected;
    std::string message;
  };
  const std::string fresh = dir.file("fresh");
  const std::vector<Case> cases = {
      {{map.path, "-o", fresh, "--material", low}, ExitCode::invalid_input, "not a BRDF texture sidecar"},
      {{map.path, low, "-o", fresh, "--material", sidecar}, ExitCode::invalid_input, "more than the lighting's lmax 4"},
      {{map.path, "-o", fresh, "--material", sidecar, "--lmax", "6"}, ExitCode::invalid_input, "lmax 12"},
      {{map.path, irr, "-o", fresh, "--material", sidecar}, ExitCode::invalid_input, "needs radiance coefficients"},
      {{map.path, "-o", fresh, "--material", moved + "/" + m.name + ".json"}, ExitCode::io, m.name + ".exr"},
      {{map.path, "-o", fresh, "--material", truncated + "/" + m.name + ".json"}, ExitCode::invalid_input,
       m.name + ".exr"},
      {{map.path, "-o", fresh, "--material", dir.file("none.json")}, ExitCode::io, "none.json"},
      {{map.path, "-o", fresh, "--material", sidecar, "--max-memory", "1", "--reference-level", "0"}, ExitCode::limit, "BRDF texture"},
  };
  for (const Case& c : cases) {
    const t::RunResult r = preview(c.args);
    std::string line;
    for (const auto& a : c.args) line += a + " ";
    INFO(line << ": " << r.err);
    CHECK(r.exit_code == static_cast<int>(c.expected));
    CHECK(r.err.find(c.message) != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK_FALSE(fs::exists(fresh));
  }
  (void)b;
}

}  // namespace t_cli_preview_glossy_cli_test
