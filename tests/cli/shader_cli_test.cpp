// SPDX-License-Identifier: MIT
// `shbake irradiance --shader glsl|hlsl`: the snippets compile (glslangValidator; HLSL is
// compiled to SPIR-V through its HLSL front end, since dxc is not in Debian), and the numbers
// they bake in reproduce the exported irradiance, lights included, in both the matrix and
// the coefficient form.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <regex>

#include "cli/exit_codes.h"
#include "core/axes.h"
#include "core/constants.h"
#include "sh/coeffs.h"
#include "sh/evaluate.h"
#include "support/maps.h"
#include "support/run.h"
#include "support/sphere.h"
#include "support/temp_dir.h"

namespace t_cli_shader_cli_test {

namespace t = shbake::test;
using shbake::Vec3;

namespace {

// Empty when glslangValidator is missing: then the compile checks are skipped with a
// warning, and fail under CI=true.
std::string glslang() {
  const std::string exe = SHBAKE_TEST_GLSLANG;
  if (exe.empty()) {
    const char* ci = std::getenv("CI");
    if (ci != nullptr && std::string(ci) == "true") FAIL("glslangValidator (glslang-tools) is required under CI=true");
    WARN("SKIPPED: glslangValidator not found (install glslang-tools)");
  }
  return exe;
}

std::vector<double> floats(const std::string& text) {
  std::vector<double> out;
  const std::regex num(R"([-+]?[0-9]*\.?[0-9]+(?:[eE][-+]?[0-9]+)?)");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), num); it != std::sregex_iterator(); ++it) {
    out.push_back(std::stod(it->str()));
  }
  return out;
}

struct Snippet {
  std::vector<double> m[3];   // 16 each
  std::vector<double> sh;     // 27
  std::vector<std::pair<Vec3, Vec3>> lights;  // irradiance, direction
  bool over_pi = false;
};

Snippet parse(const std::string& text) {
  Snippet s;
  s.over_pi = text.find("evaluates E(n)/pi") != std::string::npos;
  const char* names[3] = {"SHBAKE_M_R", "SHBAKE_M_G", "SHBAKE_M_B"};
  for (int c = 0; c < 3; ++c) {
    const std::regex re(std::string(names[c]) + R"( = (?:mat4|float4x4)\(([^)]*)\);)");
    std::smatch m;
    REQUIRE(std::regex_search(text, m, re));
    s.m[c] = floats(m[1]);
    REQUIRE(s.m[c].size() == 16);
  }
  const std::regex sh(R"(SHBAKE_SH\[9\] = (?:vec3\[9\]\(|\{)([^;]*)\s*(?:\)|\});)");
  std::smatch m;
  REQUIRE(std::regex_search(text, m, sh));
  const std::string body = std::regex_replace(std::string(m[1]), std::regex("(vec3|float3)"), "");
  s.sh = floats(body);
  REQUIRE(s.sh.size() == 27);
  const std::regex light(R"(e \+= (?:vec3|float3)\(([^)]*)\) \* max\(dot\(n, (?:vec3|float3)\(([^)]*)\)\), 0\.0\);)");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), light); it != std::sregex_iterator(); ++it) {
    const auto e = floats((*it)[1]), d = floats((*it)[2]);
    s.lights.push_back({{e[0], e[1], e[2]}, {d[0], d[1], d[2]}});
  }
  return s;
}

std::string sun_map(const t::TempDir& dir) {
  const std::string map = dir.file("sun.exr");
  const Vec3 sun = shbake::normalize(Vec3{0.3, 0.5, 0.8});
  t::write_image(map, 512, 256, t::render_latlong(512, 256, [&](Vec3 d) {
    const double v = shbake::dot(d, sun) > 0.99995 ? 2e5 : (d.y > 0 ? 1.0 + 0.3 * d.x : 0.25);
    return t::Rgb{v, 0.9 * v, 0.7 * v};
  }));
  return map;
}

}  // namespace

TEST_CASE("shader snippets (--shader) compile and reproduce the exported irradiance", "[cli][shader]") {
  t::TempDir dir;
  const std::string map = sun_map(dir);
  const std::string validator = glslang();
  for (const char* target : {"native", "three", "unity", "unreal", "filament"}) {
    for (const char* lang : {"glsl", "hlsl"}) {
      INFO(target << " " << lang);
      const std::string out = dir.file(std::string(target) + ".out");
      const std::string snippet_path = dir.file(std::string(target) + "." + lang);
      const std::string native_path = dir.file(std::string(target) + ".native.json");
      const t::RunResult r = t::run_shbake({"irradiance", map, "-o", out, "--target", target, "--extract-sun",
                                            "--sun-threshold", "100", "--shader", lang, "--shader-output",
                                            snippet_path, "--native-output", native_path});
      INFO(r.err);
      REQUIRE(r.exit_code == 0);
      const std::string text = t::read_bytes(snippet_path);
      const Snippet s = parse(text);
      REQUIRE(s.lights.size() == 1);

      if (!validator.empty()) {
        if (std::string(lang) == "glsl") {
          for (const char* version : {"#version 300 es\nprecision highp float;\n", "#version 330\n"}) {
            const std::string frag = dir.file(std::string(target) + ".frag");
            t::write_bytes(frag, std::string(version) + text +
                                     "in vec3 v_normal;\nout vec4 color;\nvoid main() {\n  vec3 n = normalize(v_normal);\n"
                                     "  color = vec4(shbake_irradiance(n) + shbake_irradiance_matrix(n), 1.0);\n}\n");
            const t::RunResult g = t::run_program(validator, {"-S", "frag", frag});
            INFO(g.out << g.err);
            CHECK(g.exit_code == 0);
          }
        } else {
          const std::string hlsl = dir.file(std::string(target) + ".hlsl.frag");
          t::write_bytes(hlsl, text + "float4 main(float3 n : NORMAL) : SV_Target {\n"
                                      "  return float4(shbake_irradiance(normalize(n)) + shbake_irradiance_matrix(n), 1.0);\n}\n");
          const t::RunResult g = t::run_program(validator, {"-D", "-V", "-e", "main", "-S", "frag", hlsl, "-o",
                                                            dir.file("out.spv")});
          INFO(g.out << g.err);
          CHECK(g.exit_code == 0);
        }
      }

      // The snippet's function against the native file at the same physical direction.
      const auto native = nlohmann::json::parse(t::read_bytes(native_path));
      shbake::sh::ShCoeffs e(native["lmax"].get<int>(), 3);
      for (int i = 0; i < e.size(); ++i) {
        for (int c = 0; c < 3; ++c) e(i, c) = native["coefficients"][static_cast<std::size_t>(i)][static_cast<std::size_t>(c)].get<double>();
      }
      std::string axes = "x,y,z";
      if (std::string(target) != "native" && std::string(target) != "filament") {
        const std::string target_text = t::read_bytes(out);
        const std::smatch m = [&] {
          std::smatch mm;
          std::regex_search(target_text, mm, std::regex(R"re("axes": "([^"]+)")re"));
          return mm;
        }();
        REQUIRE(m.size() == 2);
        axes = m[1];
      }
      const shbake::Axes frame = shbake::Axes::parse(axes);
      const auto a = frame.matrix();
      const double scale = s.over_pi ? 1 / shbake::kPi : 1.0;
      for (const Vec3 ne : t::random_dirs(200, 77)) {
        // base = A^T engine (A a signed permutation).
        Vec3 nb{};
        double b[3] = {0, 0, 0};
        const double en[3] = {ne.x, ne.y, ne.z};
        for (int i = 0; i < 3; ++i) {
          for (int j = 0; j < 3; ++j) b[j] += a[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] * en[i];
        }
        nb = {b[0], b[1], b[2]};
        const auto sh = shbake::sh::evaluate(e, nb);
        const double p[4] = {ne.x, ne.y, ne.z, 1.0};
        const double mono[9] = {1, ne.y, ne.z, ne.x, ne.x * ne.y, ne.y * ne.z, 3 * ne.z * ne.z - 1, ne.x * ne.z,
                                ne.x * ne.x - ne.y * ne.y};
        for (int c = 0; c < 3; ++c) {
          double ref = scale * sh[static_cast<std::size_t>(c)];
          for (const auto& l : native["lights"]) {
            const Vec3 d{l["direction"][0].get<double>(), l["direction"][1].get<double>(), l["direction"][2].get<double>()};
            ref += scale * l["irradiance"][static_cast<std::size_t>(c)].get<double>() * std::max(0.0, shbake::dot(nb, d));
          }
          double light = 0, magnitude = 0;
          for (const auto& [irr, ldir] : s.lights) {
            const double term = irr[c] * std::max(0.0, shbake::dot(ne, ldir));
            light += term;
            // The rounded direction moves the term by up to |irr| |delta d|, whatever n . d is.
            magnitude += std::fabs(term) + 2 * std::fabs(irr[c]);
          }
          double quad = 0, poly = 0;
          for (int i = 0; i < 4; ++i) {
            for (int j = 0; j < 4; ++j) {
              const double term = p[i] * s.m[c][static_cast<std::size_t>(4 * i + j)] * p[j];
              quad += term;
              magnitude += std::fabs(term);
            }
          }
          for (int i = 0; i < 9; ++i) poly += s.sh[static_cast<std::size_t>(3 * i + c)] * mono[i];
          // 9-digit float literals: each is within 2^-24 of the double; a few ulp of float
          // over the terms bound the difference.
          const double tol = 4 * std::ldexp(magnitude, -24) + 1e-12;
          CHECK(std::fabs(quad + light - ref) <= tol);
          CHECK(std::fabs(poly + light - ref) <= tol + 1e-6 * std::fabs(ref));
        }
      }
    }
  }
}

TEST_CASE("shader snippets (--shader) refuse what a snippet cannot hold", "[cli][shader]") {
  t::TempDir dir;
  const std::string sample = t::source_dir() + "/data/sample/studio.exr";
  CHECK(t::run_shbake({"irradiance", sample, "-o", dir.file("a.json"), "--lmax", "4", "--shader", "glsl"}).exit_code ==
        static_cast<int>(shbake::cli::ExitCode::usage));
  CHECK(t::run_shbake({"irradiance", sample, "-o", "-", "--shader", "glsl"}).exit_code ==
        static_cast<int>(shbake::cli::ExitCode::usage));
  CHECK(t::run_shbake({"irradiance", sample, "-o", dir.file("b.json"), "--shader", "wgsl"}).exit_code ==
        static_cast<int>(shbake::cli::ExitCode::usage));
  CHECK(dir.entries().empty());
  // The default snippet path is the output with .glsl.
  REQUIRE(t::run_shbake({"irradiance", sample, "-o", dir.file("c.json"), "--shader", "glsl"}).exit_code == 0);
  CHECK(t::read_bytes(dir.file("c.glsl")).find("shbake_irradiance_matrix") != std::string::npos);
}

}  // namespace t_cli_shader_cli_test
