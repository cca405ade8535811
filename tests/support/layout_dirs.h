// SPDX-License-Identifier: MIT
// Texel-centre directions of every layout, written out for the tests from
// formats/conventions.md and from OpenEXR's own CubeMap functions, independently of the
// library's src/envmap. Used to render synthetic maps in any layout.
#pragma once

#include <string>

#include "core/vec3.h"

namespace shbake::test {

/// OpenEXR's direction (Imf::CubeMap::direction) for the centre of texel (i, j) of face
/// `face` (CubeMapFace order +X, -X, +Y, -Y, +Z, -Z) in an n x 6n cube, unit length.
Vec3 exr_face_texel_dir(int face, int i, int j, int n);

/// The centre direction of texel (x, y) of a width x height image in `layout` (a --layout
/// name; "faces" is a 1x6 strip of the six files), with cube faces in `convention`
/// ("openexr" or "gl"). Probe texels whose centre is outside the disk give the rim, -Z.
Vec3 layout_texel_dir(const std::string& layout, const std::string& convention, int x, int y,
                      int width, int height);

/// Image size of `layout` with faces (or a probe, or a lat-long height) of size n.
void layout_size(const std::string& layout, int n, int& width, int& height);

}  // namespace shbake::test
