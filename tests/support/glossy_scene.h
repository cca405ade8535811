// SPDX-License-Identifier: MIT
// The scene of the render tests (tests/cli/glossy_render_test.cpp, shader_render_test.cpp):
// the sample map box-averaged to 128 x 64, the bakes of one material for it (BRDF texture as
// KTX2 and OpenEXR parts, lighting, x90 table), the sphere drawn by the shader library users
// copy on the driver (support/render.h), and shbake's CPU reference of every pixel with the
// bound on a float GPU's deviation from it.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "bake/brdf_texture.h"
#include "brdf/glossy_shading.h"
#include "brdf/sh_texture.h"
#include "core/vec3.h"
#include "sh/coeffs.h"
#include "support/render.h"
#include "support/temp_dir.h"

namespace shbake::test {

// Float arithmetic: unit roundoff of binary32.
constexpr double kU = 0x1p-24;
// Bilinear filtering weights: GL leaves their precision to the implementation (Direct3D 10+
// requires 8 bits, Vulkan at least 4). The driver's own is measured first
// (filter_weight_error): twice the largest error it makes on a ramp of 1000 positions.
constexpr double kWeightSafety = 2.0;
// A half texel keeps 11 significant bits: relative rounding 2^-11.
constexpr double kHalfRounding = 0x1p-11;
// Bilinear interpolation error <= (|B_xx| + |B_yy|) / 8 in texel units; the second
// differences at the four texels around the lookup stand for the curvature between them,
// with this factor for its variation (as the isotropic-texture test uses).
constexpr double kCurvatureSafety = 2.0;
constexpr int kTextureResolution = 32;
constexpr int kSphere = 64;
constexpr int kBruteSphere = 16;
// The map: data/sample/studio.exr box-averaged in 8 x 8 blocks; the SH projection and the
// brute force read the same 128 x 64 texels.
constexpr int kMapWidth = 128, kMapHeight = 64, kBlock = 8;


struct MaterialCase {
  std::string name;
  std::vector<std::string> args;  // shbake brdf options
  shbake::bake::MaterialSpec spec;
};

struct Map {
  std::string path;
  std::vector<float> rgb;       // kMapWidth x kMapHeight x 3
  std::vector<Vec3> dirs;       // texel centres (formats/conventions.md), written out here
  std::vector<double> omega;    // exact solid angles of the texels
};

// What the bakes wrote for one material.
struct Baked {
  int lmax = 0;
  int components = 1;
  double quadrature_tolerance = 0.0;
  std::string ktx2, x90;
  shbake::brdf::LobeTable texels;  // the stored (half) texels, as the GPU reads them
  shbake::sh::ShCoeffs lighting{0, 3};  // world frame, rounded to float as uploaded
  std::string lighting_file;
};

struct PixelBound {
  std::vector<double> value;  // CPU reference per channel
  std::vector<double> bound;  // allowed |GPU - CPU| per channel
};

struct Comparison {
  int pixels = 0;
  int outside = 0;       // channels beyond the bound
  double worst_ratio = 0.0;  // max |GPU - CPU| / bound
};


/// The map (written into `dir`) with its texel directions and solid angles.
Map small_map(const TempDir& dir);

/// Lambert (lmax chosen), GGX at roughness 0.8 (lmax chosen within 80 degrees) and 0.5
/// (lmax 12), and a MERL-format table of an analytic coloured BRDF (lmax 6, written into
/// `dir`).
std::vector<MaterialCase> standard_materials(const TempDir& dir);

/// The bilinear weight error the bounds allow: kWeightSafety times the driver's own, measured
/// on a ramp; nullopt without a driver (after gl_render's skip or failure).
std::optional<double> allowed_weight_error(const TempDir& dir);

/// Runs shbake brdf (half, kTextureResolution), project (at the texture's lmax) and
/// rotation-table --kind x90 for the material; REQUIREs success.
Baked bake(const TempDir& dir, const Map& map, const MaterialCase& m);

/// The sphere (size x size, from +Z, viewer at +Z) drawn by `library` (the GLSL text of
/// shaders/shbake_glossy.glsl, or a mutation of it) through shbake_glossy.
std::optional<Render> render_glossy(const TempDir& dir, const Baked& b, const std::string& library, int size);

/// The same through shaders/shbake_glossy.hlsl, compiled by glslang's HLSL front end to
/// SPIR-V and loaded with GL_ARB_gl_spirv; nullopt (after a skip, or a failure under CI=true)
/// without glslangValidator.
std::optional<Render> render_glossy_hlsl(const TempDir& dir, const Baked& b, int size);

/// The R x R paraboloid grid of a per-texel frame table (`shbake rotation-table --kind frames
/// --storage matrices --resolution R` at the texture's lmax, which must be <= 8) drawn by
/// `library`'s shbake_glossy_matrices: pixel (i, j) from the top-left shades texel j R + i
/// with that texel's matrices D(W) and w_o = W v, W its frame_world_to_local and v = +Z.
std::optional<Render> render_glossy_frames(const TempDir& dir, const Baked& b, const std::string& library,
                                           int resolution);

/// The direction of texel (i, j) of the R x R paraboloid grid, written out from
/// formats/rotation-tables.md ("Direction grids").
Vec3 paraboloid_grid_direction(int i, int j, int resolution);

/// A GLSL main() for the sphere view: the normal n of each pixel (as shader_normal), color =
/// vec4(`expression`, 1) inside the disk (a GLSL expression of n), 0 outside; needs the
/// uniform u_size (the view's size) set.
std::string sphere_main(const std::string& expression);

/// The normal the shaders compute at pixel (x, y) of a size x size view, in float as they
/// do; false outside the disk.
bool shader_normal(int x, int y, int size, Vec3& n);

/// The CPU reference at normal n and the bound on the GPU's deviation from it.
PixelBound cpu_reference(brdf::GlossyShader& shader, const Baked& b, Vec3 n, double weight_error);

/// Every pixel of a render against cpu_reference (pixels outside the disk must be 0).
Comparison compare_with_cpu(const Render& img, const Baked& b, double weight_error);

}  // namespace shbake::test
