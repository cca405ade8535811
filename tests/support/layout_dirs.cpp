// SPDX-License-Identifier: MIT
#include "support/layout_dirs.h"

#include <ImfEnvmap.h>

#include <cmath>
#include <stdexcept>

#include "support/maps.h"

namespace shbake::test {
namespace {

const long double kPiL = 3.141592653589793238462643383279502884L;

Vec3 to_vec(long double x, long double y, long double z) {
  const long double l = std::sqrt(x * x + y * y + z * z);
  return {static_cast<double>(x / l), static_cast<double>(y / l), static_cast<double>(z / l)};
}

// OpenGL 4.6 table 8.19 solved for the direction: face k texel (s, t) -> (rx, ry, rz), with
// sc = 2s - 1, tc = 2t - 1; then shbake's frame is the mirror x -> -x.
Vec3 gl_face_dir(int face, long double sc, long double tc) {
  long double x = 0, y = 0, z = 0;
  switch (face) {
    case 0: x = 1; z = -sc; y = -tc; break;   // +X: sc = -rz, tc = -ry
    case 1: x = -1; z = sc; y = -tc; break;   // -X: sc = +rz, tc = -ry
    case 2: y = 1; x = sc; z = tc; break;     // +Y: sc = +rx, tc = +rz
    case 3: y = -1; x = sc; z = -tc; break;   // -Y: sc = +rx, tc = -rz
    case 4: z = 1; x = sc; y = -tc; break;    // +Z: sc = +rx, tc = -ry
    default: z = -1; x = -sc; y = -tc; break; // -Z: sc = -rx, tc = -ry
  }
  return to_vec(-x, y, z);
}

}  // namespace

Vec3 exr_face_texel_dir(int face, int i, int j, int n) {
  const auto f = static_cast<Imf::CubeMapFace>(face);
  const Imath::Box2i dw({0, 0}, {n - 1, 6 * n - 1});
  if (n == 1) {
    const Imath::V3f d = Imf::CubeMap::direction(f, dw, {0, 0});
    return normalize({d.x, d.y, d.z});
  }
  // OpenEXR's pixel centres sit at integer positions 0..n-1: shbake's texel centre (i + 0.5)
  // is OpenEXR position (i + 0.5)(n - 1) / n. Invert the affine CubeMap::pixelPosition.
  const Imath::V2f p0 = Imf::CubeMap::pixelPosition(f, dw, {0, 0});
  const Imath::V2f ex = Imf::CubeMap::pixelPosition(f, dw, {1, 0}) - p0;
  const Imath::V2f ey = Imf::CubeMap::pixelPosition(f, dw, {0, 1}) - p0;
  const Imath::Box2i box = Imf::CubeMap::dataWindowForFace(f, dw);
  const double qx = box.min.x + (i + 0.5) * (n - 1) / n - p0.x;
  const double qy = box.min.y + (j + 0.5) * (n - 1) / n - p0.y;
  const double det = ex.x * ey.y - ex.y * ey.x;
  const double px = (qx * ey.y - qy * ey.x) / det, py = (ex.x * qy - ex.y * qx) / det;
  const Imath::V3f d = Imf::CubeMap::direction(
      f, dw, Imath::V2f(static_cast<float>(px), static_cast<float>(py)));
  return normalize({d.x, d.y, d.z});
}

void layout_size(const std::string& layout, int n, int& width, int& height) {
  if (layout == "latlong") { width = 2 * n; height = n; }
  else if (layout == "cross-h") { width = 4 * n; height = 3 * n; }
  else if (layout == "cross-v") { width = 3 * n; height = 4 * n; }
  else if (layout == "strip-h") { width = 6 * n; height = n; }
  else if (layout == "strip-v" || layout == "faces") { width = n; height = 6 * n; }
  else if (layout == "angular" || layout == "mirrorball") { width = n; height = n; }
  else throw std::runtime_error("unknown layout " + layout);
}

Vec3 layout_texel_dir(const std::string& layout, const std::string& convention, int x, int y,
                      int width, int height) {
  if (layout == "latlong") return latlong_texel_dir(x, y, width, height);
  if (layout == "angular" || layout == "mirrorball") {
    // prefilter.c's u, v at position (x + 0.5, y + 0.5).
    const long double u = (x + 0.5L - width / 2.0L) / (width / 2.0L);
    const long double v = (height / 2.0L - y - 0.5L) / (height / 2.0L);
    const long double r = std::sqrt(u * u + v * v);
    if (r > 1) return {0, 0, -1};
    if (layout == "angular") {
      const long double theta = kPiL * r, phi = std::atan2(v, u);
      return to_vec(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
    }
    const long double nz = std::sqrt(1 - r * r);  // reflect (0, 0, -1) by the normal (u, v, nz)
    return to_vec(2 * nz * u, 2 * nz * v, 2 * nz * nz - 1);
  }
  int n = 0, face = 0, i = 0, j = 0;
  bool turned = false;
  if (layout == "strip-v" || layout == "faces" || layout == "strip-h") {
    n = layout == "strip-h" ? height : width;
    face = layout == "strip-h" ? x / n : y / n;
    i = x % n;
    j = y % n;
    if (convention == "gl") {
      return gl_face_dir(face, 2 * (i + 0.5L) / n - 1, 2 * (j + 0.5L) / n - 1);
    }
  } else {
    // Crosses: OpenEXR faces, the sides as they are, +Y, -Y (and cross-v's -Z) turned by
    // 180 degrees (formats/conventions.md).
    const bool h = layout == "cross-h";
    n = h ? width / 4 : width / 3;
    const int col = x / n, row = y / n;
    i = x % n;
    j = y % n;
    if (row == 1) {
      const int sides[4] = {0, 4, 1, 5};  // +X, +Z, -X, -Z
      face = sides[col];
    } else if (col == 1 && row == 0) {
      face = 2;
      turned = true;
    } else if (col == 1 && row == 2) {
      face = 3;
      turned = true;
    } else if (!h && col == 1 && row == 3) {
      face = 5;
      turned = true;
    } else {
      return {0, 0, 1};  // an empty cell: any direction, its solid angle is 0
    }
  }
  return turned ? exr_face_texel_dir(face, n - 1 - i, n - 1 - j, n) : exr_face_texel_dir(face, i, j, n);
}

}  // namespace shbake::test
