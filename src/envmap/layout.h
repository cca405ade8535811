// SPDX-License-Identifier: MIT
// Environment-map layouts: how the texels of a W x H image stand for directions.
//
// Common principles for src/envmap (mirrored in formats/conventions.md):
//  * Frame: OpenEXR's environment-map frame (ImfEnvmap.h): right-handed, +Y up; the centre
//    of a lat-long image looks along +Z, and moving right in the image turns towards -X
//    (the image is the sphere seen from inside).
//  * Image coordinates: texel (x, y) covers [x, x+1) x [y, y+1) of the image's data window,
//    row 0 at the top as stored; its direction is that of its centre (x + 0.5, y + 0.5).
//  * Every texel carries the exact solid angle (steradians) of its cell, computed in
//    double; texels that stand for no direction (outside a disk, unused cross cells) have
//    solid angle 0 and are ignored. The solid angles of a complete layout sum to 4 pi.
#pragma once

#include <span>
#include <string_view>

#include "core/vec3.h"

namespace shbake::envmap {

class Layout {
 public:
  virtual ~Layout() = default;

  /// Layout name as used by --layout and recorded in outputs ("latlong", ...).
  virtual std::string_view name() const noexcept = 0;
  virtual int width() const noexcept = 0;
  virtual int height() const noexcept = 0;

  /// Fills the unit direction and the solid angle (sr) of every texel of row y.
  /// Preconditions: 0 <= y < height(); dirs.size() == solid_angles.size() == width().
  virtual void row_geometry(int y, std::span<Vec3> dirs,
                            std::span<double> solid_angles) const noexcept = 0;
};

}  // namespace shbake::envmap
