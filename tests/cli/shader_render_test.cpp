// SPDX-License-Identifier: MIT
// The irradiance snippets of `shbake irradiance --shader glsl` drawn on a real driver
// (tests/render/gl_render; Mesa's llvmpipe here) on the sphere of support/glossy_scene.h,
// in both forms, against the native file's irradiance at the same physical directions.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <regex>
#include <string>
#include <vector>

#include "core/axes.h"
#include "core/constants.h"
#include "sh/coeffs.h"
#include "sh/evaluate.h"
#include "support/glossy_scene.h"
#include "support/maps.h"
#include "support/render.h"
#include "support/run.h"
#include "support/temp_dir.h"

namespace t_cli_shader_render_test {

namespace t = shbake::test;
using nlohmann::json;
using shbake::Vec3;

namespace {

std::vector<double> numbers_in(const std::string& text) {
  std::vector<double> out;
  const std::regex num(R"([-+]?[0-9]*\.?[0-9]+(?:[eE][-+]?[0-9]+)?)");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), num); it != std::sregex_iterator(); ++it) {
    out.push_back(std::stod(it->str()));
  }
  return out;
}

}  // namespace

TEST_CASE("the irradiance snippets of --shader glsl render on a real driver as the exported irradiance",
          "[render][shader]") {
  // The snippet as written, with a main() that evaluates it at the sphere's normals (in the
  // target's frame), in both forms. Reference: the native file's E_lm (or E/pi) at the same
  // physical direction, in double. Allowed: float evaluation of the snippet's 9-digit
  // literals, 16 u of the sum of the magnitudes of its terms (the literals' own rounding,
  // the products and sums, the normal's rounding), as in shader_cli_test; the SH form's
  // constants carry 1e-6 relative as there.
  t::TempDir dir;
  const t::Map map = t::small_map(dir);
  for (const std::string target : {"native", "three"}) {
    INFO(target);
    const std::string snippet_path = dir.file(target + ".glsl"), native_path = dir.file(target + ".native.json");
    const t::RunResult r = t::run_shbake({"irradiance", map.path, "-o", dir.file(target + ".json"), "--target", target,
                                          "--shader", "glsl", "--shader-output", snippet_path, "--native-output", native_path});
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    const std::string snippet = t::read_bytes(snippet_path);
    const json native = json::parse(t::read_bytes(native_path));
    shbake::sh::ShCoeffs e(native["lmax"].get<int>(), 3);
    for (int i = 0; i < e.size(); ++i) {
      for (int c = 0; c < 3; ++c) e(i, c) = native["coefficients"][static_cast<std::size_t>(i)][static_cast<std::size_t>(c)];
    }
    std::string axes = "x,y,z";
    std::smatch am;
    const std::string target_text = t::read_bytes(dir.file(target + ".json"));
    if (std::regex_search(target_text, am, std::regex(R"re("axes": "([^"]+)")re"))) axes = am[1];
    const auto a = shbake::Axes::parse(axes).matrix();
    const double scale = snippet.find("evaluates E(n)/pi") != std::string::npos ? 1 / shbake::kPi : 1.0;
    std::vector<double> m[3];
    const char* names[3] = {"SHBAKE_M_R", "SHBAKE_M_G", "SHBAKE_M_B"};
    for (int c = 0; c < 3; ++c) {
      std::smatch mm;
      REQUIRE(std::regex_search(snippet, mm, std::regex(std::string(names[c]) + R"( = mat4\(([^)]*)\);)")));
      m[c] = numbers_in(mm[1]);
      REQUIRE(m[c].size() == 16);
    }
    for (const char* function : {"shbake_irradiance_matrix", "shbake_irradiance"}) {
      INFO(function);
      const std::string frag = dir.file("irr.frag");
      t::write_bytes(frag, "#version 330 core\n" + snippet + t::sphere_main(std::string(function) + "(n)"));
      json job{{"width", t::kSphere}, {"height", t::kSphere}, {"fragment", frag}, {"uniforms", {{"u_size", {double(t::kSphere)}}}}};
      const auto img = t::gl_render(job, dir.path());
      if (!img) return;
      int checked = 0;
      for (int y = 0; y < t::kSphere; ++y) {
        for (int x = 0; x < t::kSphere; ++x) {
          Vec3 ne;
          if (!t::shader_normal(x, y, t::kSphere, ne)) continue;
          const double en[3] = {ne.x, ne.y, ne.z};
          double nb[3] = {0, 0, 0};  // base = A^T engine
          for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) nb[j] += a[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] * en[i];
          }
          const auto ref = shbake::sh::evaluate(e, {nb[0], nb[1], nb[2]});
          const double p[4] = {ne.x, ne.y, ne.z, 1.0};
          for (int c = 0; c < 3; ++c) {
            double magnitude = 0.0;
            for (int i = 0; i < 4; ++i) {
              for (int j = 0; j < 4; ++j) magnitude += std::fabs(p[i] * m[c][static_cast<std::size_t>(4 * i + j)] * p[j]);
            }
            const double want = scale * ref[static_cast<std::size_t>(c)];
            const double tol = 16 * t::kU * magnitude + (std::string(function) == "shbake_irradiance" ? 1e-6 * std::fabs(want) : 0.0);
            INFO("pixel " << x << "," << y << " channel " << c << ": GPU " << img->at(x, y, c) << " reference " << want);
            CHECK(std::fabs(img->at(x, y, c) - want) <= tol);
          }
          ++checked;
        }
      }
      CHECK(checked > 3000);
    }
  }
}

}  // namespace t_cli_shader_render_test
