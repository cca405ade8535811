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
// Deliberate mutations of the shader (a rotation sign, a tangent-frame axis, the
// paraboloid mapping) must break the first comparison.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "brdf/glossy_reference.h"
#include "brdf/glossy_shading.h"
#include "brdf/lobe_quadrature.h"
#include "envmap/direction_grid.h"
#include "sh/basis.h"
#include "support/glossy_scene.h"
#include "support/render.h"
#include "support/temp_dir.h"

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
  // against the GPU's value. Allowed: the GPU-vs-CPU bound above, plus
  //  * truncation: sum_{l <= lmax} L_lm B_lm(w_o) differs from the texel sum by the texel sum
  //    of L h with h = g - g_lmax (g = f max(0, cos) in the local frame, g_lmax its SH up to
  //    lmax), at most sqrt(sum L^2 dw) sqrt(sum h^2 dw) (Cauchy-Schwarz, exact);
  //  * the texture between texel centres: bilinear error <= t::kCurvatureSafety (|B_xx| + |B_yy|)
  //    / 8 from the second differences around the lookup, and half rounding of B;
  //  * the quadrature tolerance on each B_lm (the sidecar's).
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
      const shbake::brdf::Material material = shbake::bake::make_material(m.spec);
      shbake::brdf::QuadratureOptions q;
      q.tolerance = b.quadrature_tolerance;
      const shbake::brdf::LobeProjector projector(material, b.lmax, q);
      const shbake::sh::Basis basis(b.lmax);
      shbake::brdf::GlossyShader shader(b.lighting, {&b.texels, t::kTextureResolution});
      const int nc = shbake::sh::num_coeffs(b.lmax), bc = b.components, res = t::kTextureResolution;
      double light_norm[3] = {0, 0, 0};
      for (std::size_t k = 0; k < map.dirs.size(); ++k) {
        for (int c = 0; c < 3; ++c) light_norm[c] += map.rgb[3 * k + static_cast<std::size_t>(c)] * map.rgb[3 * k + static_cast<std::size_t>(c)] * map.omega[k];
      }
      const std::vector<double> rgb(map.rgb.begin(), map.rgb.end());
      const shbake::brdf::RadianceSamples texels{map.dirs, map.omega, rgb};
      int checked = 0;
      double worst = 0.0;
      std::vector<double> y(static_cast<std::size_t>(nc)), fv(static_cast<std::size_t>(bc));
      for (int py = 0; py < t::kBruteSphere; ++py) {
        for (int px = 0; px < t::kBruteSphere; ++px) {
          Vec3 n;
          if (!t::shader_normal(px, py, t::kBruteSphere, n)) continue;
          const t::PixelBound gpu_bound = t::cpu_reference(shader, b, n, weight_error);
          const std::vector<double> f = shader.local_lighting(n);
          const shbake::Mat3 w = shbake::envmap::tangent_frame(n);
          const Vec3 wo = w * Vec3{0.0, 0.0, 1.0};
          const shbake::brdf::LobeProjection exact = projector.project(wo);
          const std::array<double, 3> brute = shbake::brdf::brute_force_glossy(material, texels, n, Vec3{0.0, 0.0, 1.0});
          double h2[3] = {0, 0, 0};
          for (std::size_t k = 0; k < map.dirs.size(); ++k) {
            const Vec3 wi = w * map.dirs[k];
            basis.eval(wi, y);
            if (wi.z > 0.0) material.eval(wi, wo, fv);
            for (int comp = 0; comp < bc; ++comp) {
              const double g = wi.z > 0.0 ? fv[static_cast<std::size_t>(comp)] * wi.z : 0.0;
              double glmax = 0.0;
              for (int i = 0; i < nc; ++i) glmax += exact.coeffs[static_cast<std::size_t>(i * bc + comp)] * y[static_cast<std::size_t>(i)];
              h2[comp] += (g - glmax) * (g - glmax) * map.omega[k];
            }
          }
          const auto [tx, ty] = shbake::brdf::paraboloid_texel_coords(wo, res);
          const auto texel = [&](int i, int j, int k, int comp) {
            i = std::clamp(i, 0, res - 1);
            j = std::clamp(j, 0, res - 1);
            return b.texels.coeffs[static_cast<std::size_t>(((j * res + i) * nc + k) * bc + comp)];
          };
          const int x0 = static_cast<int>(std::floor(tx)), y0 = static_cast<int>(std::floor(ty));
          for (int c = 0; c < 3; ++c) {
            const int comp = bc == 1 ? 0 : c;
            double interp = 0.0, quad = 0.0;
            for (int k = 0; k < nc; ++k) {
              double bxx = 0.0, byy = 0.0, bmax = 0.0;
              for (int j = y0; j <= y0 + 1; ++j) {
                for (int i = x0; i <= x0 + 1; ++i) {
                  bxx = std::fmax(bxx, std::fabs(texel(i - 1, j, k, comp) - 2 * texel(i, j, k, comp) + texel(i + 1, j, k, comp)));
                  byy = std::fmax(byy, std::fabs(texel(i, j - 1, k, comp) - 2 * texel(i, j, k, comp) + texel(i, j + 1, k, comp)));
                  bmax = std::fmax(bmax, std::fabs(texel(i, j, k, comp)));
                }
              }
              const double fk = std::fabs(f[static_cast<std::size_t>(k * 3 + c)]);
              interp += fk * (t::kCurvatureSafety * (bxx + byy) / 8.0 + t::kHalfRounding * bmax);
              quad += fk * q.tolerance;
            }
            const double truncation = std::sqrt(light_norm[c]) * std::sqrt(h2[comp]);
            const double allowed = gpu_bound.bound[static_cast<std::size_t>(c)] + truncation + interp + quad;
            const double d = std::fabs(img->at(px, py, c) - brute[static_cast<std::size_t>(c)]);
            INFO("pixel " << px << "," << py << " channel " << c << ": GPU " << img->at(px, py, c) << " brute " << brute[static_cast<std::size_t>(c)]
                          << " truncation bound " << truncation << " interpolation " << interp);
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
