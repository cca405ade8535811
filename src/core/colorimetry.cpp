// SPDX-License-Identifier: MIT
#include "core/colorimetry.h"

#include <cmath>
#include <sstream>

namespace shbake {
namespace {

// Bradford cone response (Lam 1985), as tabulated by Lindbloom and used by aces-dev
// (CONE_RESP_MAT_BRADFORD) and OpenColorIO.
constexpr Mat3 kBradford{{{{0.8951, 0.2664, -0.1614},
                           {-0.7502, 1.7135, 0.0367},
                           {0.0389, -0.0685, 1.0296}}}};

Mat3 diagonal(Vec3 d) {
  return {{{{d.x, 0.0, 0.0}, {0.0, d.y, 0.0}, {0.0, 0.0, d.z}}}};
}

// Columns: the XYZ (Y = 1) of the three primaries.
Mat3 primary_columns(const Primaries& p) {
  const Vec3 r = xyz_of(p.red), g = xyz_of(p.green), b = xyz_of(p.blue);
  return Mat3::from_rows({r.x, g.x, b.x}, {r.y, g.y, b.y}, {r.z, g.z, b.z});
}

}  // namespace

Vec3 xyz_of(Chromaticity c) noexcept { return {c.x / c.y, 1.0, (1.0 - c.x - c.y) / c.y}; }

Mat3 inverse(const Mat3& m) noexcept {
  // Row i of the inverse is the cross product of columns j and k of m, over det(m).
  const Vec3 c0 = m.col(0), c1 = m.col(1), c2 = m.col(2);
  const double inv_det = 1.0 / dot(c0, cross(c1, c2));
  return Mat3::from_rows(inv_det * cross(c1, c2), inv_det * cross(c2, c0),
                         inv_det * cross(c0, c1));
}

Mat3 rgb_to_xyz(const Primaries& p) noexcept {
  const Mat3 cols = primary_columns(p);
  const Vec3 s = inverse(cols) * xyz_of(p.white);
  return cols * diagonal(s);
}

Mat3 bradford_adaptation(Chromaticity from, Chromaticity to) noexcept {
  if (from.x == to.x && from.y == to.y) return Mat3::identity();
  const Vec3 src = kBradford * xyz_of(from);
  const Vec3 dst = kBradford * xyz_of(to);
  return inverse(kBradford) * diagonal({dst.x / src.x, dst.y / src.y, dst.z / src.z}) * kBradford;
}

Mat3 rgb_conversion(const Primaries& src, const Primaries& dst) noexcept {
  return inverse(rgb_to_xyz(dst)) * bradford_adaptation(src.white, dst.white) * rgb_to_xyz(src);
}

std::string primaries_problem(const Primaries& p) {
  const Chromaticity all[4] = {p.red, p.green, p.blue, p.white};
  const char* names[4] = {"red", "green", "blue", "white"};
  for (int i = 0; i < 4; ++i) {
    const Chromaticity c = all[i];
    std::ostringstream where;
    where << names[i] << " (" << c.x << ", " << c.y << ")";
    if (!std::isfinite(c.x) || !std::isfinite(c.y) || std::fabs(c.x) > 10 || std::fabs(c.y) > 10) {
      return where.str() + " is not a plausible chromaticity";
    }
    if (std::fabs(c.y) < 1e-9) return where.str() + " has y = 0";
  }
  if (p.white.y <= 0) return "the white point has y <= 0";
  const Mat3 cols = primary_columns(p);
  // The primaries' xy triangle must not be degenerate: det of the rows (x, y, 1 - x - y).
  const Mat3 xyz = Mat3::from_rows({p.red.x, p.red.y, 1 - p.red.x - p.red.y},
                                   {p.green.x, p.green.y, 1 - p.green.x - p.green.y},
                                   {p.blue.x, p.blue.y, 1 - p.blue.x - p.blue.y});
  if (std::fabs(determinant(xyz)) < 1e-9) return "the primaries are collinear";
  // White = sum of the primaries' XYZ with weights s_i; s_i / y_i is the weight of primary i
  // in x + y + z units, positive exactly when the white lies inside the triangle.
  const Vec3 s = inverse(cols) * xyz_of(p.white);
  const double w[3] = {s.x / p.red.y, s.y / p.green.y, s.z / p.blue.y};
  for (int i = 0; i < 3; ++i) {
    if (!(w[i] > 0)) return "the white point lies outside the primaries' triangle";
  }
  return {};
}

bool same_primaries(const Primaries& a, const Primaries& b, double tolerance) noexcept {
  const Chromaticity ca[4] = {a.red, a.green, a.blue, a.white};
  const Chromaticity cb[4] = {b.red, b.green, b.blue, b.white};
  for (int i = 0; i < 4; ++i) {
    if (!(std::fabs(ca[i].x - cb[i].x) <= tolerance && std::fabs(ca[i].y - cb[i].y) <= tolerance)) {
      return false;
    }
  }
  return true;
}

}  // namespace shbake
