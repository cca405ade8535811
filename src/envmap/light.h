// SPDX-License-Identifier: MIT
// An analytic light taken out of a map (envmap/sun.h finds them): what the irradiance file
// records of it (formats/irradiance.schema.json, "lights") and what engine targets convert
// (targets/lights.h). A plain value in the math layer, so that targets/ needs no io/.
#pragma once

#include <array>
#include <cstdint>

#include "core/vec3.h"

namespace shbake::envmap {

struct LightRecord {
  Vec3 direction;                    ///< flux-weighted centroid, unit, in the output frame
  double solid_angle = 0;            ///< sr, sum of the removed texels' solid angles
  double angular_radius = 0;         ///< radians, of the cap with that solid angle
  std::array<double, 3> radiance{};  ///< mean radiance over the solid angle
  std::array<double, 3> irradiance{};///< at normal incidence: sum of L (d . direction) dOmega
  std::int64_t texels = 0;
  double flux_fraction = 0;          ///< share of the map's luminous flux
};

}  // namespace shbake::envmap
