// SPDX-License-Identifier: MIT
// GLSL/HLSL snippets of the irradiance representations (src/io/representation_shader.h):
// both languages compile with glslangValidator (HLSL through its HLSL front end), the two
// texts differ only in type names and qualifiers, and the HLSL text, compiled as C++ with a
// float3 shim and run, reproduces sh::evaluate at 300 normals for every representation.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/constants.h"
#include "core/error.h"
#include "io/representation_shader.h"
#include "sh/basis.h"
#include "sh/representation.h"
#include "sh/sphere_samples.h"
#include "support/maps.h"
#include "support/run.h"
#include "support/sphere.h"
#include "support/temp_dir.h"
#include "support/tools.h"

namespace t_unit_io_representation_shader_test {

namespace t = shbake::test;
using shbake::Vec3;
using shbake::sh::ShCoeffs;

namespace {

// HLSL's vector subset in C++, in float as a GPU evaluates it.
constexpr const char* kShim = R"(#include <cmath>
#include <cstdio>
struct float3 {
  float x, y, z;
  constexpr float3(float a, float b, float c) : x(a), y(b), z(c) {}
};
inline float3 operator+(float3 a, float3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline float3 operator*(float3 a, float3 b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }
inline float3 operator*(float3 a, float s) { return {a.x * s, a.y * s, a.z * s}; }
inline float3 operator*(float s, float3 a) { return a * s; }
inline float3 operator/(float3 a, float s) { return {a.x / s, a.y / s, a.z / s}; }
inline float3& operator+=(float3& a, float3 b) { a = a + b; return a; }
inline float dot(float3 a, float3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline float length(float3 a) { return std::sqrt(dot(a, a)); }
inline float max(float a, float b) { return a > b ? a : b; }
inline float min(float a, float b) { return a < b ? a : b; }
inline float clamp(float v, float lo, float hi) { return min(max(v, lo), hi); }
inline float pow(float a, float b) { return std::pow(a, b); }
inline float abs(float a) { return std::fabs(a); }
)";

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) s.replace(at, from.size(), to);
  return s;
}

// Sky, coloured, plus a strong light: every representation has something to show.
ShCoeffs radiance() {
  const Vec3 d = shbake::normalize(Vec3{0.4, -0.3, 0.7});
  std::vector<double> y(9);
  shbake::sh::Basis(2).eval(d, y);
  ShCoeffs l(2, 3);
  const double colour[3] = {1.0, 0.8, 0.5};
  for (int c = 0; c < 3; ++c) {
    for (int i = 0; i < 9; ++i) l(i, c) = 6.0 * colour[c] * y[static_cast<std::size_t>(i)];
    l(0, c) += 2 * std::sqrt(shbake::kPi) * (0.5 + 0.1 * c);
    l(2, c) += 0.3;
  }
  return l;
}

}  // namespace

TEST_CASE("representation snippets compile and reproduce sh::evaluate", "[io][shader][representation]") {
  t::TempDir dir;
  const ShCoeffs l = radiance();
  const auto samples = shbake::sh::sphere_samples(16);
  shbake::sh::RepresentationInput in;
  in.radiance = &l;
  in.samples = &samples;
  std::vector<double> irr(samples.size() * 3);
  {
    in.irradiance = {};
    const auto l2 = shbake::sh::build_representation(shbake::sh::parse_representation("l2"), in);
    for (std::size_t k = 0; k < samples.size(); ++k) shbake::sh::evaluate(l2, samples.dirs[k], std::span(irr).subspan(3 * k, 3));
  }
  in.irradiance = irr;
  in.lights = {{shbake::normalize(Vec3{-1, 0.5, 0.2}), {3.0, 2.0, 1.0}}};
  const std::vector<std::string> names = {"l0", "l1", "l2", "l2+nonneg", "l1-hazel", "zh3", "zh3-hallucinated",
                                          "ambient-cube", "l1-hazel+sun", "zh3+sun"};
  const std::string validator = t::find_tool("glslangValidator", "glslang-tools").value_or("");
  std::vector<shbake::sh::IrradianceRepresentation> reps;
  std::string program = kShim;
  for (std::size_t k = 0; k < names.size(); ++k) {
    INFO(names[k]);
    reps.push_back(shbake::sh::build_representation(shbake::sh::parse_representation(names[k]), in));
    const double scale = k % 2 == 0 ? 1.0 : 1.0 / shbake::kPi;
    const std::string hlsl = shbake::io::format_representation_shader(reps.back(), shbake::io::ShaderLanguage::hlsl,
                                                                      "test", scale);
    const std::string glsl = shbake::io::format_representation_shader(reps.back(), shbake::io::ShaderLanguage::glsl,
                                                                      "test", scale);
    // The same reconstruction in both languages.
    std::string mapped = replace_all(replace_all(hlsl, "static const ", "const "), "float3", "vec3");
    mapped = replace_all(mapped, "// HLSL, Shader Model 4 or later.", "// GLSL ES 3.00 / GLSL 3.30 or later.");
    CHECK(mapped == glsl);
    if (!validator.empty()) {
      const std::string frag = dir.file("r" + std::to_string(k) + ".frag");
      t::write_bytes(frag, "#version 300 es\nprecision highp float;\n" + glsl +
                               "in vec3 v_normal;\nout vec4 color;\nvoid main() {\n"
                               "  color = vec4(shbake_irradiance(normalize(v_normal)), 1.0);\n}\n");
      const t::RunResult g = t::run_program(validator, {"-S", "frag", frag});
      INFO(g.out << g.err);
      CHECK(g.exit_code == 0);
      const std::string hfile = dir.file("r" + std::to_string(k) + ".hlsl.frag");
      t::write_bytes(hfile, hlsl + "float4 main(float3 n : NORMAL) : SV_Target {\n"
                                   "  return float4(shbake_irradiance(normalize(n)), 1.0);\n}\n");
      const t::RunResult h = t::run_program(validator, {"-D", "-V", "-e", "main", "-S", "frag", hfile, "-o",
                                                        dir.file("out.spv")});
      INFO(h.out << h.err);
      CHECK(h.exit_code == 0);
    }
    program += "namespace r" + std::to_string(k) + " {\n" + hlsl + "}\n";
  }
  // Refused: lN above l2 (no polynomial snippet) and other than three channels.
  shbake::sh::IrradianceRepresentation l3 = reps[0];
  l3.spec.lmax = 3;
  CHECK_THROWS_AS(shbake::io::format_representation_shader(l3, shbake::io::ShaderLanguage::glsl, "", 1.0), shbake::Error);
  shbake::sh::IrradianceRepresentation grey = reps[0];
  grey.channels = 1;
  CHECK_THROWS_AS(shbake::io::format_representation_shader(grey, shbake::io::ShaderLanguage::hlsl, "", 1.0), shbake::Error);

  // Run the HLSL text as C++: one line of 3 values per normal and representation.
  program += "int main(int, char** argv) {\n  std::FILE* f = std::fopen(argv[1], \"r\");\n  float x, y, z;\n"
             "  while (std::fscanf(f, \"%f %f %f\", &x, &y, &z) == 3) {\n    const float3 n(x, y, z);\n";
  for (std::size_t k = 0; k < names.size(); ++k) {
    program += "    { const float3 e = r" + std::to_string(k) + "::shbake_irradiance(n); std::printf(\"%.9g %.9g %.9g\\n\", e.x, e.y, e.z); }\n";
  }
  program += "  }\n  return 0;\n}\n";
  t::write_bytes(dir.file("snippets.cpp"), program);
  const t::RunResult cc = t::run_program(SHBAKE_TEST_CXX, {"-std=c++17", "-O1", "-o", dir.file("snippets"), dir.file("snippets.cpp")});
  INFO(cc.out << cc.err);
  REQUIRE(cc.exit_code == 0);
  const std::vector<Vec3> normals = t::random_dirs(300, 42);
  std::ostringstream list;
  list.precision(9);
  for (const Vec3 n : normals) list << static_cast<float>(n.x) << " " << static_cast<float>(n.y) << " " << static_cast<float>(n.z) << "\n";
  t::write_bytes(dir.file("normals.txt"), list.str());
  const t::RunResult run = t::run_program(dir.file("snippets"), {dir.file("normals.txt")});
  REQUIRE(run.exit_code == 0);
  std::istringstream values(run.out);
  for (const Vec3 n64 : normals) {
    // The normal as the program read it (float), then renormalised in double for the reference.
    const Vec3 n = shbake::normalize(Vec3{static_cast<float>(n64.x), static_cast<float>(n64.y), static_cast<float>(n64.z)});
    for (std::size_t k = 0; k < names.size(); ++k) {
      INFO(names[k]);
      const double scale = k % 2 == 0 ? 1.0 : 1.0 / shbake::kPi;
      std::array<double, 3> ref{};
      shbake::sh::evaluate(reps[k], n, ref);
      double largest = 0;
      for (double v : ref) largest = std::max(largest, std::fabs(scale * v));
      for (int c = 0; c < 3; ++c) {
        double got = 0;
        REQUIRE(values >> got);
        // Float: 2^-24 per rounding, at most ~40 roundings on the longest path, each of a
        // term no larger than 4 times the largest |E| (Hazel's (p + 1) q^p <= 4): 1e-5 of
        // the largest value (plus 1e-6 absolute for values near 0).
        CHECK(std::fabs(got - scale * ref[static_cast<std::size_t>(c)]) <= 1e-5 * largest + 1e-6);
      }
    }
  }
}

}  // namespace t_unit_io_representation_shader_test
