// SPDX-License-Identifier: MIT
// The glossy spheres of `shbake preview` with a BRDF texture (bake/preview.h): the SH
// glossy shading of the shipped shaders (brdf/glossy_shading.h on the texture's stored
// texels) and its brute-force reference (brdf/glossy_reference.h), at the normals of the
// spheres view, each view seen by its own orthographic camera: v = +Z for the left disk,
// v = -Z for the right. Normals, v and the lighting are taken in the SH file's frame
// (n_f = Q A n), as a shader fed that file's coefficients computes them. Internal to
// src/bake (preview.cpp and preview_glossy.cpp).
#pragma once

#include <string>

#include "brdf/glossy_reference.h"
#include "brdf/glossy_shading.h"
#include "core/mat3.h"
#include "core/parallel.h"
#include "io/preview_files.h"
#include "sh/coeffs.h"

namespace shbake::bake {

/// A preview image of w x h pixels (RGBA if alpha), zeroed; its name must be one of
/// kPreviewImageNames (Error(internal) otherwise).
io::PreviewImage new_preview_image(const std::string& name, const std::string& view, const std::string& quantity,
                                   const std::string& description, int w, int h, bool alpha);

/// The base-frame normal of pixel (i, j) of the 2s x s spheres view and whether the pixel
/// is on a disk; `back` is set for the right disk (seen from -Z).
bool sphere_normal(int i, int j, int s, Vec3& n, bool& back) noexcept;

struct GlossyScene {
  const sh::ShCoeffs* lighting = nullptr;   ///< file-frame radiance coefficients
  brdf::ParaboloidTexture texture;          ///< the stored texels
  const brdf::Material* material = nullptr; ///< for the reference
  brdf::RadianceSamples samples;            ///< the map's cells, in the file frame
  Mat3 frame;                               ///< base frame to file frame (Q A)
  double relative_floor = 0.0;
};

struct GlossySpheres {
  io::PreviewImage shaded, reference, error;
  double mean_relative_error = 0.0;  ///< over the disks' pixels, largest channel per pixel
  double max_relative_error = 0.0;
};

/// The three images spheres_glossy, spheres_glossy_reference, spheres_glossy_error
/// (2s x s, A = 1 on the disks) and the error figures. The error is
/// |G - G_ref| / max(G_ref, relative_floor * peak) per channel, peak the channel's largest
/// G_ref over the disks. Throws Cancelled once exec.cancel is set; identical for any Exec.
GlossySpheres render_glossy_spheres(const GlossyScene& scene, int s, const Exec& exec);

}  // namespace shbake::bake
