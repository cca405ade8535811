// SPDX-License-Identifier: MIT
// The run-time shaders users copy (shaders/shbake_glossy.glsl and .hlsl) compile with
// glslang (the Khronos reference front end: GLSL 330 core, GLSL ES 320, and HLSL through
// its HLSL front end to SPIR-V, since dxc is not in Debian) at the degrees shbake writes,
// for scalar and colour BRDFs, with every function in use. What they compute is checked by
// tests/cli/glossy_render_test.cpp on a real driver.
#include <catch2/catch.hpp>

#include <string>

#include "support/maps.h"
#include "support/render.h"
#include "support/run.h"
#include "support/temp_dir.h"
#include "support/tools.h"

namespace t_cli_runtime_shaders_test {

namespace t = shbake::test;

namespace {

std::string defines(int lmax, int components) {
  return "#define SHBAKE_LMAX " + std::to_string(lmax) + "\n#define SHBAKE_COMPONENTS " + std::to_string(components) + "\n";
}

const char* kGlslMain = R"(
uniform sampler2DArray u_brdf;
uniform samplerBuffer u_light;
uniform usamplerBuffer u_row_start;
uniform usamplerBuffer u_column;
uniform samplerBuffer u_value;
uniform samplerBuffer u_frames;
uniform int u_texel;
in vec3 v_normal;
in vec3 v_view;
out vec4 color;
void main() {
  vec3 n = normalize(v_normal);
  vec3 view = normalize(v_view);
  color = vec4(shbake_glossy(u_light, u_brdf, n, view, u_row_start, u_column, u_value) +
                   shbake_glossy_matrices(u_light, u_brdf, shbake_to_local(n, view), u_frames, u_texel, 8),
               1.0);
}
)";

const char* kHlslMain = R"(
Texture2DArray<float4> u_brdf : register(t0);
SamplerState u_linear_clamp : register(s0);
Buffer<float3> u_light : register(t1);
Buffer<uint> u_row_start : register(t2);
Buffer<uint> u_column : register(t3);
Buffer<float> u_value : register(t4);
Buffer<float> u_frames : register(t5);
cbuffer Params : register(b0) { int u_texel; };
float4 main(float3 normal : NORMAL, float3 view_in : TEXCOORD0) : SV_Target {
  float3 n = normalize(normal);
  float3 view = normalize(view_in);
  return float4(shbake_glossy(u_light, u_brdf, u_linear_clamp, n, view, u_row_start, u_column, u_value) +
                    shbake_glossy_matrices(u_light, u_brdf, u_linear_clamp, shbake_to_local(n, view), u_frames,
                                           u_texel, 8),
                1.0);
}
)";

}  // namespace

TEST_CASE("the glossy shader library compiles as GLSL 330, GLSL ES 320 and HLSL at every degree it serves",
          "[runtime][shader]") {
  const auto found = t::find_tool("glslangValidator", "glslang-tools");
  if (!found) return;
  const std::string validator = *found;
  t::TempDir dir;
  const std::string glsl = t::glossy_glsl(), hlsl = t::glossy_hlsl();
  const std::string es_header =
      "#version 320 es\nprecision highp float;\nprecision highp int;\nprecision highp sampler2DArray;\n"
      "precision highp samplerBuffer;\nprecision highp usamplerBuffer;\n";
  for (const int lmax : {0, 2, 8, 16}) {
    for (const int components : {1, 3}) {
      INFO("lmax " << lmax << ", components " << components);
      for (const std::string& header : {std::string("#version 330 core\n"), es_header}) {
        const std::string frag = dir.file("g.frag");
        t::write_bytes(frag, header + defines(lmax, components) + glsl + kGlslMain);
        const t::RunResult r = t::run_program(validator, {"-S", "frag", frag});
        INFO(header << r.out << r.err);
        CHECK(r.exit_code == 0);
      }
      const std::string h = dir.file("g.hlsl");
      t::write_bytes(h, defines(lmax, components) + hlsl + kHlslMain);
      const t::RunResult r = t::run_program(validator, {"-D", "-V", "-e", "main", "-S", "frag", h, "-o", dir.file("g.spv")});
      INFO(r.out << r.err);
      CHECK(r.exit_code == 0);
    }
  }
  // Without SHBAKE_LMAX the library says what it needs.
  const std::string frag = dir.file("none.frag");
  t::write_bytes(frag, "#version 330 core\n" + glsl + "void main() {}\n");
  const t::RunResult r = t::run_program(validator, {"-S", "frag", frag});
  CHECK(r.exit_code != 0);
  CHECK((r.out + r.err).find("define SHBAKE_LMAX") != std::string::npos);
}

}  // namespace t_cli_runtime_shaders_test
