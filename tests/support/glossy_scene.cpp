// SPDX-License-Identifier: MIT
#include "support/glossy_scene.h"

#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <map>

#include "core/constants.h"
#include "envmap/direction_grid.h"
#include "io/ktx2.h"
#include "support/brdf_texture_files.h"
#include "support/maps.h"
#include "support/merl_writer.h"
#include "support/run.h"
#include "support/tools.h"

namespace shbake::test {
namespace {

using nlohmann::json;

void write_floats(const std::string& path, const std::vector<float>& v) {
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(v.data()),
                                              static_cast<std::streamsize>(v.size() * sizeof(float)));
}

// The driver's error in bilinear weights: a 2 x 1 RGBA32F texture holding 0 and 1, sampled
// with GL_LINEAR between the two texel centres at 1000 positions (not dyadic fractions, so
// the coordinate arithmetic rounds as in shading); the sample is the weight.
// nullopt when there is no driver (after the skip or failure gl_render reports).
std::optional<double> filter_weight_error(const TempDir& dir) {
  constexpr int kRamp = 1000;
  const std::vector<float> texels{0, 0, 0, 0, 1, 1, 1, 1};
  io::Ktx2Array tex;
  tex.width = 2;
  tex.height = 1;
  tex.layers = 1;
  tex.texels = texels;
  tex.writer = "shbake tests";
  write_bytes(dir.file("ramp.ktx2"), io::encode_ktx2_array("ramp.ktx2", tex));
  write_bytes(dir.file("ramp.frag"), R"(#version 330 core
uniform sampler2DArray u_tex;
uniform float u_size;
out vec4 color;
void main() {
  // Texel coordinate x = u * 2 - 0.5 = (pixel centre) / u_size, between the two centres.
  float u = (0.5 + gl_FragCoord.x / u_size) * 0.5;
  color = textureLod(u_tex, vec3(u, 0.5, 0.0), 0.0);
}
)");
  json job{{"width", kRamp}, {"height", 1}, {"fragment", dir.file("ramp.frag")},
           {"textures", json::array({{{"uniform", "u_tex"}, {"unit", 0}, {"ktx2", dir.file("ramp.ktx2")}}})},
           {"uniforms", {{"u_size", {double(kRamp)}}}}};
  const auto img = gl_render(job, dir.path());
  if (!img) return std::nullopt;
  double worst = 0.0;
  for (int x = 0; x < kRamp; ++x) worst = std::fmax(worst, std::fabs(img->at(x, 0, 0) - (x + 0.5) / kRamp));
  return worst;
}

// The fragment shader: the library users copy, and a main() that shades the sphere.
std::string glossy_fragment(const Baked& b, const std::string& library) {
  return "#version 330 core\n#define SHBAKE_LMAX " + std::to_string(b.lmax) + "\n#define SHBAKE_COMPONENTS " +
         std::to_string(b.components) + "\n" + library + R"(
uniform sampler2DArray u_brdf;
uniform samplerBuffer u_light;
uniform usamplerBuffer u_row_start;
uniform usamplerBuffer u_column;
uniform samplerBuffer u_value;
)" + sphere_main("shbake_glossy(u_light, u_brdf, n, vec3(0.0, 0.0, 1.0), u_row_start, u_column, u_value)");
}

// The job of a glossy render: texture unit 0 the BRDF array, 1 the lighting, 2 to 4 the x90
// table's row starts, columns and values (the GLSL uniforms' units and the HLSL registers).
json glossy_job(const Baked& b, int size) {
  json job;
  job["width"] = size;
  job["height"] = size;
  job["textures"] = json::array({{{"uniform", "u_brdf"}, {"unit", 0}, {"ktx2", b.ktx2}}});
  job["buffers"] = json::array({{{"uniform", "u_light"}, {"unit", 1}, {"format", "rgb32f"}, {"file", b.lighting_file}}});
  job["rotation_table"] = {{"file", b.x90},
                           {"kind", "x90"},
                           {"lmax", b.lmax},
                           {"units",
                            {{"x90_row_start", {"u_row_start", 2}}, {"x90_column", {"u_column", 3}}, {"x90_value", {"u_value", 4}}}}};
  job["uniforms"] = {{"u_size", {static_cast<double>(size)}}};
  return job;
}

}  // namespace

std::string sphere_main(const std::string& expression) {
  return R"(uniform float u_size;
out vec4 color;
void main() {
  // Pixel (x, y) from the top-left; its centre is gl_FragCoord with y flipped.
  float u = 2.0 * gl_FragCoord.x / u_size - 1.0;
  float v = 2.0 * gl_FragCoord.y / u_size - 1.0;
  float r2 = u * u + v * v;
  if (r2 > 1.0) {
    color = vec4(0.0);
    return;
  }
  vec3 n = vec3(u, v, sqrt(1.0 - r2));
  color = vec4()" + expression + R"(, 1.0);
}
)";
}

Map small_map(const TempDir& dir) {
  int w = 0, h = 0;
  const std::vector<float> full = read_image_rgb(source_dir() + "/data/sample/studio.exr", w, h);
  REQUIRE(w == kMapWidth * kBlock);
  REQUIRE(h == kMapHeight * kBlock);
  Map m;
  m.path = dir.file("studio-128.exr");
  m.rgb.assign(static_cast<std::size_t>(kMapWidth) * kMapHeight * 3, 0.0f);
  for (int y = 0; y < kMapHeight; ++y) {
    for (int x = 0; x < kMapWidth; ++x) {
      for (int c = 0; c < 3; ++c) {
        double s = 0.0;
        for (int j = 0; j < kBlock; ++j) {
          for (int i = 0; i < kBlock; ++i) {
            s += full[((static_cast<std::size_t>(y) * kBlock + j) * static_cast<std::size_t>(w) + x * kBlock + i) * 3 + c];
          }
        }
        m.rgb[(static_cast<std::size_t>(y) * kMapWidth + x) * 3 + c] = static_cast<float>(s / (kBlock * kBlock));
      }
      m.dirs.push_back(latlong_texel_dir(x, y, kMapWidth, kMapHeight));
      // Row y spans latitudes pi/2 - pi y/H .. pi/2 - pi (y+1)/H.
      m.omega.push_back(2.0 * kPi / kMapWidth *
                        (std::cos(kPi * y / kMapHeight) - std::cos(kPi * (y + 1) / kMapHeight)));
    }
  }
  write_image(m.path, kMapWidth, kMapHeight, m.rgb);
  return m;
}

std::vector<MaterialCase> standard_materials(const TempDir& dir) {
  const std::string merl = dir.file("analytic.binary");
  write_bytes(merl, merl_bytes(30, 30, 60, make_merl_values(30, 30, 60)));
  std::vector<MaterialCase> m{
      {"lambert", {"--model", "lambert", "--albedo", "0.8"}, {}},
      {"ggx-rough", {"--model", "ggx", "--roughness", "0.8", "--max-error-angle", "80"}, {}},
      {"ggx-glossy", {"--model", "ggx", "--roughness", "0.5", "--lmax", "12"}, {}},
      {"measured", {"--model", "measured", "--merl", merl, "--lmax", "6"}, {}},
  };
  m[0].spec.model = brdf::ModelKind::lambert;
  m[0].spec.albedo = 0.8;
  m[1].spec.model = brdf::ModelKind::ggx;
  m[1].spec.roughness = 0.8;
  m[2].spec.model = brdf::ModelKind::ggx;
  m[2].spec.roughness = 0.5;
  m[3].spec.model = brdf::ModelKind::measured;
  m[3].spec.merl_path = merl;
  return m;
}

std::optional<double> allowed_weight_error(const TempDir& dir) {
  const auto measured = filter_weight_error(dir);
  if (!measured) return std::nullopt;
  return kWeightSafety * std::fmax(*measured, kU);
}

Baked bake(const TempDir& dir, const Map& map, const MaterialCase& m) {
  Baked b;
  b.ktx2 = dir.file(m.name + ".ktx2");
  std::vector<std::string> args{"brdf", "--resolution", std::to_string(kTextureResolution), "--pixel-type", "half",
                                "-o", dir.file(m.name + ".exr"), "--ktx2-output", b.ktx2};
  args.insert(args.end(), m.args.begin(), m.args.end());
  RunResult r = run_shbake(args);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const json side = json::parse(read_bytes(dir.file(m.name + ".json")));
  b.lmax = side["lmax"];
  b.components = static_cast<int>(side["material"]["channels"].size());
  b.quadrature_tolerance = side["quadrature"]["tolerance"];
  // The texels the GPU samples: the EXR parts hold the same halves as the KTX2 array
  // (brdf_cli_test checks them against ktx-parse bit for bit).
  const ExrParts parts = read_exr_parts(dir.file(m.name + ".exr"));
  std::map<std::string, ChannelIndex> where;
  for (const auto& [name, c] : sidecar_channels(side)) where[name] = c;
  const int n = sh::num_coeffs(b.lmax);
  b.texels.lmax = b.lmax;
  b.texels.channels = b.components;
  b.texels.count = kTextureResolution * kTextureResolution;
  b.texels.coeffs.assign(static_cast<std::size_t>(b.texels.count * n * b.components), 0.0);
  for (std::size_t p = 0; p < parts.channels.size(); ++p) {
    for (std::size_t k = 0; k < parts.channels[p].size(); ++k) {
      const auto it = where.find(parts.channels[p][k]);
      if (it == where.end()) continue;  // padding
      for (int e = 0; e < b.texels.count; ++e) {
        b.texels.coeffs[static_cast<std::size_t>((e * n + it->second.index) * b.components + it->second.component)] =
            parts.pixels[p][static_cast<std::size_t>(e) * parts.channels[p].size() + k];
      }
    }
  }
  const std::string sky = dir.file("sky-" + std::to_string(b.lmax) + ".json");
  r = run_shbake({"project", map.path, "-o", sky, "--lmax", std::to_string(b.lmax)});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const json coeffs = json::parse(read_bytes(sky))["coefficients"];
  b.lighting = sh::ShCoeffs(b.lmax, 3);
  std::vector<float> upload;
  for (int i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c) {
      const float v = coeffs[static_cast<std::size_t>(i)][static_cast<std::size_t>(c)].get<float>();
      b.lighting(i, c) = v;
      upload.push_back(v);
    }
  }
  b.lighting_file = dir.file("light-" + std::to_string(b.lmax) + ".f32");
  write_floats(b.lighting_file, upload);
  const std::string table = dir.file("x90-" + std::to_string(b.lmax) + ".json");
  r = run_shbake({"rotation-table", "--kind", "x90", "--lmax", std::to_string(b.lmax), "-o", table});
  REQUIRE(r.exit_code == 0);
  b.x90 = dir.file(json::parse(read_bytes(table))["data"]["file"].get<std::string>());
  return b;
}

std::optional<Render> render_glossy(const TempDir& dir, const Baked& b, const std::string& library, int size) {
  const std::string frag = dir.file("glossy.frag");
  write_bytes(frag, glossy_fragment(b, library));
  json job = glossy_job(b, size);
  job["fragment"] = frag;
  return gl_render(job, dir.path());
}

// The normal the shader computes at pixel (x, y), in float as it does (u, v and r2 are
// exact or rounded alike; sqrt is within a few ulp, covered by normal_sensitivity).
std::optional<Render> render_glossy_hlsl(const TempDir& dir, const Baked& b, int size) {
  const auto validator = find_tool("glslangValidator", "glslang-tools");
  if (!validator) return std::nullopt;
  // The vertex stage in SPIR-V too (a program is all SPIR-V or all GLSL); registers t0..t4
  // become bindings 0..4, the texture units gl_render binds; --auto-sampled-textures joins
  // the texture and its sampler, which OpenGL has no separate object for.
  write_bytes(dir.file("fullscreen.vert"), R"(#version 450
void main() {
  vec2 p = vec2(gl_VertexIndex == 1 ? 3.0 : -1.0, gl_VertexIndex == 2 ? 3.0 : -1.0);
  gl_Position = vec4(p, 0.0, 1.0);
}
)");
  write_bytes(dir.file("glossy.hlsl"), "#define SHBAKE_LMAX " + std::to_string(b.lmax) + "\n#define SHBAKE_COMPONENTS " +
                                           std::to_string(b.components) + "\n#define SHBAKE_SIZE " + std::to_string(size) +
                                           ".0\n" + glossy_hlsl() + R"(
Texture2DArray<float4> u_brdf : register(t0);
SamplerState u_linear_clamp : register(s0);
Buffer<float3> u_light : register(t1);
Buffer<uint> u_row_start : register(t2);
Buffer<uint> u_column : register(t3);
Buffer<float> u_value : register(t4);
float4 main(float4 position : SV_Position) : SV_Target {
  // Pixel centres, y from the top.
  float u = 2.0 * position.x / SHBAKE_SIZE - 1.0;
  float v = 1.0 - 2.0 * position.y / SHBAKE_SIZE;
  float r2 = u * u + v * v;
  if (r2 > 1.0) return float4(0.0, 0.0, 0.0, 0.0);
  float3 n = float3(u, v, sqrt(1.0 - r2));
  return float4(shbake_glossy(u_light, u_brdf, u_linear_clamp, n, float3(0.0, 0.0, 1.0), u_row_start, u_column,
                              u_value), 1.0);
}
)");
  for (const auto& [stage, src, out] : {std::array<std::string, 3>{"vert", "fullscreen.vert", "fullscreen.spv"},
                                        std::array<std::string, 3>{"frag", "glossy.hlsl", "glossy.spv"}}) {
    std::vector<std::string> args{"-V", "-S", stage, dir.file(src), "-o", dir.file(out)};
    if (stage == "frag") args.insert(args.begin(), {"-D", "--auto-sampled-textures", "-e", "main"});
    const RunResult r = run_program(*validator, args);
    INFO(r.out << r.err);
    REQUIRE(r.exit_code == 0);
  }
  json job = glossy_job(b, size);
  job["vertex_spirv"] = dir.file("fullscreen.spv");
  job["fragment_spirv"] = dir.file("glossy.spv");
  return gl_render(job, dir.path());
}

std::optional<Render> render_glossy_frames(const TempDir& dir, const Baked& b, const std::string& library,
                                           int resolution) {
  const std::string table = dir.file("frames-" + std::to_string(b.lmax) + ".json");
  const RunResult r = run_shbake({"rotation-table", "--kind", "frames", "--storage", "matrices", "--grid", "paraboloid",
                                  "--resolution", std::to_string(resolution), "--lmax", std::to_string(b.lmax), "-o",
                                  table});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const std::string frag = dir.file("glossy_frames.frag");
  write_bytes(frag, "#version 330 core\n#define SHBAKE_LMAX " + std::to_string(b.lmax) + "\n#define SHBAKE_COMPONENTS " +
                        std::to_string(b.components) + "\n" + library + R"(
uniform sampler2DArray u_brdf;
uniform samplerBuffer u_light;
uniform samplerBuffer u_frames;
uniform samplerBuffer u_world_to_local;
uniform float u_size;
out vec4 color;
void main() {
  // Pixel (i, j) from the top-left: texel j R + i of the grid.
  int r = int(u_size);
  int k = (r - 1 - int(gl_FragCoord.y)) * r + int(gl_FragCoord.x);
  vec3 w[3];
  for (int row = 0; row < 3; ++row) {
    w[row] = vec3(texelFetch(u_world_to_local, 9 * k + 3 * row).r, texelFetch(u_world_to_local, 9 * k + 3 * row + 1).r,
                  texelFetch(u_world_to_local, 9 * k + 3 * row + 2).r);
  }
  vec3 v = vec3(0.0, 0.0, 1.0);
  vec3 wo = vec3(dot(w[0], v), dot(w[1], v), dot(w[2], v));
  color = vec4(shbake_glossy_matrices(u_light, u_brdf, wo, u_frames, k, SHBAKE_LMAX), 1.0);
}
)");
  json job = glossy_job(b, resolution);
  job["fragment"] = frag;
  job["rotation_table"] = {{"file", dir.file("frames-" + std::to_string(b.lmax) + ".bin")},
                           {"kind", "frames"},
                           {"lmax", b.lmax},
                           {"items", resolution * resolution},
                           {"units",
                            {{"frame_matrices", {"u_frames", 2}}, {"frame_world_to_local", {"u_world_to_local", 3}}}}};
  return gl_render(job, dir.path());
}

Vec3 paraboloid_grid_direction(int i, int j, int resolution) {
  const double s = 2.0 * (i + 0.5) / resolution - 1.0, t = 1.0 - 2.0 * (j + 0.5) / resolution;
  const double r2 = s * s + t * t;
  if (r2 > 1.0) {
    const double r = std::sqrt(r2);
    return {s / r, t / r, 0.0};
  }
  return {2.0 * s / (1.0 + r2), 2.0 * t / (1.0 + r2), (1.0 - r2) / (1.0 + r2)};
}

bool shader_normal(int x, int y, int size, Vec3& n) {
  const float u = 2.0f * (static_cast<float>(x) + 0.5f) / static_cast<float>(size) - 1.0f;
  const float v = 2.0f * (static_cast<float>(size - 1 - y) + 0.5f) / static_cast<float>(size) - 1.0f;
  const float r2 = u * u + v * v;
  if (r2 > 1.0f) return false;
  n = {u, v, std::sqrt(1.0f - r2)};
  return true;
}

// The CPU reference at a pixel and the bound on the GPU's deviation from it:
//  * rotation in float: each of the five zxzxz stages maps band l by an orthogonal matrix
//    with at most 2l+1 terms per row, so |error| <= gamma_{2l+1} sqrt(2l+1) |f_l| per stage;
//    Dz's cos(mt), sin(mt) by recurrence carry m roundings; the angles from the float normal
//    a few more: C_l u |f_l| |B_l| with C_l = 2 (2l+1)^1.5 + 3 (2l + 4) + 12 l + 1;
//  * filtering: a weight off by e (kWeightSafety times the driver's measured error) moves
//    B_i by e times the larger difference between the texels it blends, along x and y;
//  * the lerps and the dot product in float: (N + 8) u sum |f_i B_i|;
//  * the normal: the shader's sqrt within 4 ulp; the CPU's own change when n_z moves by
//    that (normal_sensitivity).
PixelBound cpu_reference(brdf::GlossyShader& shader, const Baked& b, Vec3 n, double weight_error) {
  const Vec3 view{0.0, 0.0, 1.0};
  PixelBound out;
  out.value = shader.shade(n, view);
  const std::vector<double> f = shader.local_lighting(n);
  const Vec3 wo = envmap::tangent_frame(n) * view;
  const int res = kTextureResolution, nc = sh::num_coeffs(b.lmax), bc = b.components;
  const auto [x, y] = brdf::paraboloid_texel_coords(wo, res);
  const auto clamp = [res](double c) { return std::clamp(static_cast<int>(std::floor(c)), 0, res - 1); };
  const int x0 = clamp(x), x1 = clamp(x + 1.0), y0 = clamp(y), y1 = clamp(y + 1.0);
  const auto texel = [&](int i, int j, int k, int comp) {
    return b.texels.coeffs[static_cast<std::size_t>(((j * res + i) * nc + k) * bc + comp)];
  };
  std::vector<double> bl(static_cast<std::size_t>(nc * bc));
  brdf::sample_paraboloid({&b.texels, res}, wo, bl);
  Vec3 moved = n;
  moved.z *= 1.0 + 4.0 * 2.0 * kU;
  const std::vector<double> shifted = shader.shade(moved, view);
  for (int c = 0; c < 3; ++c) {
    const int comp = bc == 1 ? 0 : c;
    double rotation = 0.0, filtering = 0.0, dot = 0.0;
    for (int l = 0; l <= b.lmax; ++l) {
      double fl = 0.0, bl2 = 0.0;
      for (int k = l * l; k < (l + 1) * (l + 1); ++k) {
        fl += f[static_cast<std::size_t>(k * 3 + c)] * f[static_cast<std::size_t>(k * 3 + c)];
        bl2 += bl[static_cast<std::size_t>(k * bc + comp)] * bl[static_cast<std::size_t>(k * bc + comp)];
      }
      const double cl = 2.0 * std::pow(2 * l + 1, 1.5) + 3.0 * (2 * l + 4) + 12.0 * l + 1.0;
      rotation += cl * kU * std::sqrt(fl * bl2);
    }
    for (int k = 0; k < nc; ++k) {
      const double fk = std::fabs(f[static_cast<std::size_t>(k * 3 + c)]);
      const double dx = std::fmax(std::fabs(texel(x1, y0, k, comp) - texel(x0, y0, k, comp)),
                                  std::fabs(texel(x1, y1, k, comp) - texel(x0, y1, k, comp)));
      const double dy = std::fmax(std::fabs(texel(x0, y1, k, comp) - texel(x0, y0, k, comp)),
                                  std::fabs(texel(x1, y1, k, comp) - texel(x1, y0, k, comp)));
      filtering += weight_error * fk * (dx + dy);
      dot += fk * std::fabs(bl[static_cast<std::size_t>(k * bc + comp)]);
    }
    const double normal = std::fabs(shifted[static_cast<std::size_t>(c)] - out.value[static_cast<std::size_t>(c)]);
    out.bound.push_back(rotation + filtering + (nc + 8) * kU * dot + normal);
  }
  return out;
}

Comparison compare_with_cpu(const Render& img, const Baked& b, double weight_error) {
  brdf::GlossyShader shader(b.lighting, {&b.texels, kTextureResolution});
  Comparison cmp;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      Vec3 n;
      if (!shader_normal(x, y, img.width, n)) {
        for (int c = 0; c < 4; ++c) CHECK(img.at(x, y, c) == 0.0f);
        continue;
      }
      ++cmp.pixels;
      const PixelBound ref = cpu_reference(shader, b, n, weight_error);
      for (int c = 0; c < 3; ++c) {
        const double d = std::fabs(img.at(x, y, c) - ref.value[static_cast<std::size_t>(c)]);
        const double bound = ref.bound[static_cast<std::size_t>(c)];
        cmp.worst_ratio = std::fmax(cmp.worst_ratio, d / bound);
        if (!(d <= bound)) ++cmp.outside;
      }
    }
  }
  return cmp;
}

}  // namespace shbake::test
