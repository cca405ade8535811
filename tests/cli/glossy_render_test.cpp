// SPDX-License-Identifier: MIT
// The glossy run-time path on a real graphics driver: the files `shbake brdf` (KTX2 array,
// RGBA16F), `shbake project` and `shbake rotation-table --kind x90` write, loaded by
// tests/render/gl_render (EGL, OpenGL 3.3 core; Mesa's llvmpipe here) and shaded by
// shaders/shbake_glossy.glsl (and .hlsl through SPIR-V) on a sphere seen from +Z
// (support/glossy_scene.h), compared pixel by pixel
//  * with shbake's CPU reference of the same formula (brdf/glossy_shading.h) on the same
//    texels, within a bound derived per pixel from float arithmetic and filtering, and
//  * with a brute-force integral of lighting x BRDF x cosine over the map's texels, within
//    the lmax truncation bound plus the texture's interpolation error.
// The per-texel frame tables' path (dense band matrices, shbake_glossy_matrices) is drawn
// texel by texel against the same CPU reference. Deliberate mutations of the shader (a
// rotation sign, a tangent-frame axis, the paraboloid mapping, a transposed band matrix)
// must break those comparisons.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "brdf/glossy_reference.h"
#include "brdf/glossy_shading.h"
#include "support/glossy_bound.h"
#include "support/glossy_scene.h"
#include "support/render.h"
#include "support/temp_dir.h"

namespace t_cli_glossy_render_test {

namespace t = shbake::test;
using shbake::Vec3;

namespace {

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  text.replace(at, from.size(), to);
  return text;
}

}  // namespace

TEST_CASE("glossy shading on a real driver matches the CPU reference at every pixel",
          "[render][glossy]") {
  t::TempDir dir;
  const t::Map map = t::small_map(dir);
  const auto weight = t::allowed_weight_error(dir);
  if (!weight) return;
  const double weight_error = *weight;
  INFO("bilinear weight error allowed " << weight_error);
  const std::vector<t::MaterialCase> materials = t::standard_materials(dir);
  const std::string library = t::glossy_glsl();
  for (const t::MaterialCase& m : materials) {
    SECTION(m.name) {
      const t::Baked b = t::bake(dir, map, m);
      INFO(m.name << ": lmax " << b.lmax);
      const auto img = t::render_glossy(dir, b, library, t::kSphere);
      if (!img) return;
      INFO("renderer " << img->info.dump());
      const t::Comparison cmp = t::compare_with_cpu(*img, b, weight_error);
      INFO("worst |GPU - CPU| / bound " << cmp.worst_ratio);
      CHECK(cmp.pixels > 3000);
      CHECK(cmp.outside == 0);
    }
  }
}

TEST_CASE("the per-texel frame table's dense band matrices draw what the CPU reference computes at each texel",
          "[render][glossy][frames]") {
  // shbake_glossy_matrices with a `rotation-table --kind frames --storage matrices` table
  // (paraboloid grid, 16 x 16): every pixel is one texel, shaded with the table's D(W) and
  // W. Expected: the CPU reference at the texel's direction written out from
  // formats/rotation-tables.md, with the sphere test's bound (its rotation term covers one
  // float dense product per band, (2l + 2) sqrt(2l + 1) u |f_l| |B_l|, below its zxzxz
  // allowance). Dense matrices are written up to lmax 8: the materials at or below it.
  // A transposed band matrix (the inverse rotation) must fail.
  constexpr int kGrid = 16;
  t::TempDir dir;
  const t::Map map = t::small_map(dir);
  const auto weight = t::allowed_weight_error(dir);
  if (!weight) return;
  const double weight_error = *weight;
  const std::string library = t::glossy_glsl();
  for (const t::MaterialCase& m : t::standard_materials(dir)) {
    if (m.name != "lambert" && m.name != "measured") continue;  // the GGX cases bake lmax 16 and 12
    const t::Baked b = t::bake(dir, map, m);
    REQUIRE(b.lmax <= 8);
    INFO(m.name << ": lmax " << b.lmax);
    shbake::brdf::GlossyShader shader(b.lighting, {&b.texels, t::kTextureResolution});
    const auto compare = [&](const t::Render& img) {
      t::Comparison cmp;
      for (int j = 0; j < kGrid; ++j) {
        for (int i = 0; i < kGrid; ++i) {
          const Vec3 n = t::paraboloid_grid_direction(i, j, kGrid);
          const t::PixelBound ref = t::cpu_reference(shader, b, n, weight_error);
          ++cmp.pixels;
          for (int c = 0; c < 3; ++c) {
            const double d = std::fabs(img.at(i, j, c) - ref.value[static_cast<std::size_t>(c)]);
            const double bound = ref.bound[static_cast<std::size_t>(c)];
            cmp.worst_ratio = std::fmax(cmp.worst_ratio, d / bound);
            if (d > bound) ++cmp.outside;
          }
        }
      }
      return cmp;
    };
    const auto img = t::render_glossy_frames(dir, b, library, kGrid);
    if (!img) return;
    const t::Comparison cmp = compare(*img);
    INFO("worst |GPU - CPU| / bound " << cmp.worst_ratio);
    CHECK(cmp.pixels == kGrid * kGrid);
    CHECK(cmp.outside == 0);
    const auto transposed = t::render_glossy_frames(
        dir, b,
        replaced(library, "texelFetch(matrices, band + r * w + c)", "texelFetch(matrices, band + c * w + r)"), kGrid);
    REQUIRE(transposed);
    const t::Comparison bad = compare(*transposed);
    INFO("transposed: " << bad.outside << " of " << 3 * bad.pixels << " outside, worst " << bad.worst_ratio);
    CHECK(bad.outside > 3 * bad.pixels / 10);
  }
}

TEST_CASE("the glossy render test fails on a broken rotation sign, frame axis or paraboloid mapping",
          "[render][glossy][mutation]") {
  // Each mutation is one plausible slip in the shader library; the comparison with the CPU
  // reference must flag it at many pixels (here at least a tenth of the pixel channels),
  // which shows its bound is tight enough to catch it.
  t::TempDir dir;
  const t::Map map = t::small_map(dir);
  const auto weight = t::allowed_weight_error(dir);
  if (!weight) return;
  const double weight_error = *weight;
  t::MaterialCase m{"ggx", {"--model", "ggx", "--roughness", "0.5", "--lmax", "8"}, {}};
  const t::Baked b = t::bake(dir, map, m);
  const std::string library = t::glossy_glsl();
  struct Mutation {
    std::string what, from, to;
  };
  const std::vector<Mutation> mutations{
      {"Dz turns the other way (sign of the sine)",
       "f[l + m] = cm.x * a - cm.y * b;\n    f[l - m] = cm.y * a + cm.x * b;",
       "f[l + m] = cm.x * a + cm.y * b;\n    f[l - m] = -cm.y * a + cm.x * b;"},
      {"tangent and bitangent swapped in W v", "return vec3(dot(t, v), dot(b, v), dot(n, v));",
       "return vec3(dot(b, v), dot(t, v), dot(n, v));"},
      {"paraboloid rows flipped (v = (1 + t) / 2)", "return vec2(0.5 * (st.x + 1.0), 0.5 * (1.0 - st.y));",
       "return vec2(0.5 * (st.x + 1.0), 0.5 * (1.0 + st.y));"},
  };
  for (const Mutation& mu : mutations) {
    INFO(mu.what);
    const auto img = t::render_glossy(dir, b, replaced(library, mu.from, mu.to), t::kSphere);
    if (!img) return;
    const t::Comparison cmp = t::compare_with_cpu(*img, b, weight_error);
    INFO(cmp.outside << " of " << 3 * cmp.pixels << " pixel channels outside the bound; worst ratio " << cmp.worst_ratio);
    CHECK(cmp.outside > 3 * cmp.pixels / 10);
  }
}

TEST_CASE("glossy shading on a real driver agrees with brute-force integration over the map",
          "[render][glossy][brute-force]") {
  // Per pixel: brute = sum over the map's texels of L(w) f(W w, W v) max(0, n . w) dw
  // (brdf::brute_force_glossy, what preview --material draws as its reference),
  // against the GPU's value. Allowed: the GPU-vs-CPU bound above plus
  // t::BruteForceBound's truncation, interpolation and quadrature terms (support/glossy_bound.h).
  t::TempDir dir;
  const t::Map map = t::small_map(dir);
  const auto weight = t::allowed_weight_error(dir);
  if (!weight) return;
  const double weight_error = *weight;
  INFO("bilinear weight error allowed " << weight_error);
  const std::vector<t::MaterialCase> materials = t::standard_materials(dir);
  const std::string library = t::glossy_glsl();
  for (const t::MaterialCase& m : materials) {
    SECTION(m.name) {
      const t::Baked b = t::bake(dir, map, m);
      INFO(m.name << ": lmax " << b.lmax);
      const auto img = t::render_glossy(dir, b, library, t::kBruteSphere);
      if (!img) return;
      const t::BruteForceBound allowance(map, b, m);
      shbake::brdf::GlossyShader shader(b.lighting, {&b.texels, t::kTextureResolution});
      const std::vector<double> rgb(map.rgb.begin(), map.rgb.end());
      const shbake::brdf::RadianceSamples texels{map.dirs, map.omega, rgb};
      const Vec3 v{0.0, 0.0, 1.0};
      int checked = 0;
      double worst = 0.0;
      for (int py = 0; py < t::kBruteSphere; ++py) {
        for (int px = 0; px < t::kBruteSphere; ++px) {
          Vec3 n;
          if (!t::shader_normal(px, py, t::kBruteSphere, n)) continue;
          const t::PixelBound gpu_bound = t::cpu_reference(shader, b, n, weight_error);
          const t::BruteAllowance a = allowance.at(n, v, shader.local_lighting(n));
          const std::array<double, 3> brute = shbake::brdf::brute_force_glossy(allowance.material(), texels, n, v);
          for (int c = 0; c < 3; ++c) {
            const auto cc = static_cast<std::size_t>(c);
            const double allowed = gpu_bound.bound[cc] + a.total(c);
            const double d = std::fabs(img->at(px, py, c) - brute[cc]);
            INFO("pixel " << px << "," << py << " channel " << c << ": GPU " << img->at(px, py, c) << " brute "
                          << brute[cc] << " truncation bound " << a.truncation[cc] << " interpolation "
                          << a.interpolation[cc]);
            CHECK(d <= allowed);
            worst = std::fmax(worst, d / allowed);
          }
          ++checked;
        }
      }
      CHECK(checked > 150);
      INFO("worst |GPU - brute| / allowed " << worst);
      CHECK(worst <= 1.0);
    }
  }
}

TEST_CASE("the HLSL library, compiled to SPIR-V by glslang, draws the same sphere on the driver",
          "[render][glossy][hlsl]") {
  // shaders/shbake_glossy.hlsl through glslang's HLSL front end and the driver's SPIR-V path
  // (GL_ARB_gl_spirv): an independent compilation of the same functions, held to the same
  // bound against the CPU reference, for a scalar and a colour BRDF.
  t::TempDir dir;
  const t::Map map = t::small_map(dir);
  const auto weight = t::allowed_weight_error(dir);
  if (!weight) return;
  for (const t::MaterialCase& m : t::standard_materials(dir)) {
    if (m.name != "ggx-glossy" && m.name != "measured") continue;
    SECTION(m.name) {
      const t::Baked b = t::bake(dir, map, m);
      const auto img = t::render_glossy_hlsl(dir, b, t::kSphere);
      if (!img) return;
      const t::Comparison cmp = t::compare_with_cpu(*img, b, *weight);
      INFO(m.name << ": lmax " << b.lmax << ", worst |GPU - CPU| / bound " << cmp.worst_ratio);
      CHECK(cmp.pixels > 3000);
      CHECK(cmp.outside == 0);
    }
  }
}

}  // namespace t_cli_glossy_render_test
