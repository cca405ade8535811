// SPDX-License-Identifier: MIT
#include "envmap/direction_grid.h"

#include <cmath>

#include "core/constants.h"
#include "envmap/paraboloid.h"

namespace shbake::envmap {
namespace {

double sgn(double x) noexcept { return x < 0.0 ? -1.0 : 1.0; }

double centre(int i, int r) noexcept { return 2.0 * (i + 0.5) / r - 1.0; }

}  // namespace

const WordTable<DirectionGrid>& direction_grids() {
  static const WordTable<DirectionGrid> table{{"paraboloid", DirectionGrid::paraboloid},
                                              {"octahedral", DirectionGrid::octahedral},
                                              {"cube", DirectionGrid::cube}};
  return table;
}

std::string_view grid_name(DirectionGrid grid) noexcept { return word_of(direction_grids(), grid); }

int grid_width(DirectionGrid, int resolution) noexcept { return resolution; }

int grid_height(DirectionGrid grid, int resolution) noexcept {
  return grid == DirectionGrid::cube ? 6 * resolution : resolution;
}

Vec3 octahedral_to_dir(double u, double v) noexcept {
  Vec3 p{u, v, 1.0 - std::fabs(u) - std::fabs(v)};
  if (p.z < 0.0) p = {(1.0 - std::fabs(v)) * sgn(u), (1.0 - std::fabs(u)) * sgn(v), p.z};
  return normalize(p);
}

void dir_to_octahedral(Vec3 d, double& u, double& v) noexcept {
  const double s = std::fabs(d.x) + std::fabs(d.y) + std::fabs(d.z);
  const double x = d.x / s, y = d.y / s;
  if (d.z < 0.0) {
    u = (1.0 - std::fabs(y)) * sgn(x);
    v = (1.0 - std::fabs(x)) * sgn(y);
  } else {
    u = x;
    v = y;
  }
}

Vec3 grid_texel_dir(DirectionGrid grid, int i, int j, int resolution) noexcept {
  switch (grid) {
    case DirectionGrid::paraboloid:
      return paraboloid_to_dir(paraboloid_texel_centre(i, j, resolution));
    case DirectionGrid::octahedral:
      return octahedral_to_dir(centre(i, resolution), -centre(j, resolution));
    case DirectionGrid::cube: {
      const double u = centre(i, resolution), v = -centre(j % resolution, resolution);
      switch (j / resolution) {
        case 0: return normalize({1.0, v, u});
        case 1: return normalize({-1.0, v, -u});
        case 2: return normalize({u, 1.0, v});
        case 3: return normalize({u, -1.0, -v});
        case 4: return normalize({-u, v, 1.0});
        default: return normalize({u, v, -1.0});
      }
    }
  }
  return {0, 0, 1};
}

Mat3 tangent_frame(Vec3 n) noexcept {
  if (n.x == 0.0 && n.y == 0.0 && n.z < 0.0) {
    return Mat3::from_rows({-1, 0, 0}, {0, 1, 0}, {0, 0, -1});
  }
  // k = 1 / (1 + nz); below the equator 1 + nz cancels, so it is taken as
  // (1 - nz) / (nx^2 + ny^2), equal for a unit vector and accurate up to -z.
  const double k = n.z >= 0.0 ? 1.0 / (1.0 + n.z) : (1.0 - n.z) / (n.x * n.x + n.y * n.y);
  const double xy = -n.x * n.y * k;
  return Mat3::from_rows({1.0 - n.x * n.x * k, xy, -n.x}, {xy, 1.0 - n.y * n.y * k, -n.y}, n);
}

EulerZyz tangent_frame_zyz(Vec3 n) noexcept {
  const double s = std::hypot(n.x, n.y);
  const double theta = std::atan2(s, n.z);
  const double phi = s == 0.0 ? 0.0 : std::atan2(n.y, n.x);
  const double alpha = phi > 0.0 ? phi - kPi : phi + kPi;  // phi + pi wrapped to (-pi, pi]
  return {alpha, theta, -alpha};
}

}  // namespace shbake::envmap
