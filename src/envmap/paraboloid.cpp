// SPDX-License-Identifier: MIT
#include "envmap/paraboloid.h"

#include <cmath>

namespace shbake::envmap {

Vec3 paraboloid_to_dir(ParaboloidSt st) noexcept {
  double s = st.s, t = st.t;
  const double r2 = s * s + t * t;
  if (r2 > 1.0) {
    const double r = std::sqrt(r2);
    s /= r;
    t /= r;
    return {s, t, 0.0};
  }
  const double k = 1.0 / (1.0 + r2);
  return {2.0 * s * k, 2.0 * t * k, (1.0 - r2) * k};
}

ParaboloidSt dir_to_paraboloid(Vec3 d) noexcept {
  const double k = 1.0 / (1.0 + d.z);
  return {d.x * k, d.y * k};
}

ParaboloidSt paraboloid_texel_centre(int i, int j, int resolution) noexcept {
  const double r = static_cast<double>(resolution);
  return {2.0 * (i + 0.5) / r - 1.0, 1.0 - 2.0 * (j + 0.5) / r};
}

bool paraboloid_texel_inside(int i, int j, int resolution) noexcept {
  const ParaboloidSt st = paraboloid_texel_centre(i, j, resolution);
  return st.s * st.s + st.t * st.t <= 1.0;
}

double paraboloid_jacobian(ParaboloidSt st) noexcept {
  const double q = 1.0 + st.s * st.s + st.t * st.t;
  return 4.0 / (q * q);
}

}  // namespace shbake::envmap
