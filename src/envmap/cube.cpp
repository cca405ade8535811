// SPDX-License-Identifier: MIT
#include "envmap/cube.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.h"

namespace shbake::envmap {
namespace {

constexpr Vec3 kPx{1, 0, 0}, kNx{-1, 0, 0}, kPy{0, 1, 0}, kNy{0, -1, 0}, kPz{0, 0, 1},
    kNz{0, 0, -1};

// Face frames in file order +X, -X, +Y, -Y, +Z, -Z (formats/conventions.md, "Cube maps").
// OpenEXR: from ImfEnvmap's CubeMap::direction composed with CubeMap::pixelPosition.
constexpr std::array<FaceFrame, 6> kOpenExrFaces{{
    {kPx, kPz, kNy},
    {kNx, kNz, kNy},
    {kPy, kPx, kNz},
    {kNy, kPx, kPz},
    {kPz, kNx, kNy},
    {kNz, kPx, kNy},
}};
// OpenGL / Direct3D table 8.19 (s = a, t = b), with its left-handed frame mapped to
// shbake's by x -> -x.
constexpr std::array<FaceFrame, 6> kGlFaces{{
    {kNx, kNz, kNy},
    {kPx, kPz, kNy},
    {kPy, kNx, kPz},
    {kNy, kNx, kNz},
    {kPz, kNx, kNy},
    {kNz, kPx, kNy},
}};
// Cross cells, unfolded from the inside.
constexpr FaceFrame kCrossTop{kPy, kNx, kPz};
constexpr FaceFrame kCrossLeft{kPx, kPz, kNy};
constexpr FaceFrame kCrossFront{kPz, kNx, kNy};
constexpr FaceFrame kCrossRight{kNx, kNz, kNy};
constexpr FaceFrame kCrossBack{kNz, kPx, kNy};
constexpr FaceFrame kCrossBottom{kNy, kNx, kNz};
constexpr FaceFrame kCrossBackUpsideDown{kNz, kNx, kPy};

// Solid angle of the spherical triangle (p, q, r), vectors not necessarily unit, with
// Van Oosterom and Strackee's formula; `triple` = |p . (q x r)|, passed in because the
// caller knows it exactly.
double triangle_solid_angle(Vec3 p, Vec3 q, Vec3 r, double triple) noexcept {
  const double lp = length(p), lq = length(q), lr = length(r);
  const double den = lp * lq * lr + dot(p, q) * lr + dot(p, r) * lq + dot(q, r) * lp;
  return 2.0 * std::atan2(triple, den);
}

}  // namespace

const WordTable<CubeConvention>& cube_conventions() {
  static const WordTable<CubeConvention> table{{"openexr", CubeConvention::openexr}, {"gl", CubeConvention::gl}};
  return table;
}

std::string_view convention_name(CubeConvention c) noexcept {
  return cube_conventions()[static_cast<std::size_t>(c)].first;
}

FaceFrame cube_face_frame(CubeFace face, CubeConvention convention) noexcept {
  const auto k = static_cast<std::size_t>(face);
  return convention == CubeConvention::openexr ? kOpenExrFaces[k] : kGlFaces[k];
}

Vec3 face_dir(const FaceFrame& f, double a, double b) noexcept {
  return normalize(f.centre + a * f.right + b * f.down);
}

double cube_texel_solid_angle(int i, int j, int n) noexcept {
  // The face's symmetry, applied exactly: every mirror image of a texel gets the same bits.
  i = std::min(i, n - 1 - i);
  j = std::min(j, n - 1 - j);
  // Corners in face coordinates from exact integer numerators: one rounding each.
  const double nn = static_cast<double>(n);
  const double a0 = (2.0 * i - nn) / nn, a1 = (2.0 * (i + 1) - nn) / nn;
  const double b0 = (2.0 * j - nn) / nn, b1 = (2.0 * (j + 1) - nn) / nn;
  const Vec3 p00{a0, b0, 1}, p10{a1, b0, 1}, p11{a1, b1, 1}, p01{a0, b1, 1};
  // For corners on the plane z = 1 each triangle's triple product is (a1-a0)(b1-b0).
  const double triple = (a1 - a0) * (b1 - b0);
  return triangle_solid_angle(p00, p10, p11, triple) + triangle_solid_angle(p00, p11, p01, triple);
}

CellGrid cell_grid(CubeArrangement arrangement) noexcept {
  switch (arrangement) {
    case CubeArrangement::cross_h: return {4, 3};
    case CubeArrangement::cross_v: return {3, 4};
    case CubeArrangement::strip_h: return {6, 1};
    case CubeArrangement::strip_v: return {1, 6};
    case CubeArrangement::faces: return {1, 6};
  }
  return {1, 6};
}

int CubeLayout::face_size_for(CubeArrangement arrangement, int width, int height) noexcept {
  const CellGrid g = cell_grid(arrangement);
  if (width < 1 || height < 1 || width % g.columns != 0 || height % g.rows != 0) return 0;
  const int n = width / g.columns;
  return n == height / g.rows ? n : 0;
}

CubeLayout::CubeLayout(CubeArrangement arrangement, int face_size, CubeConvention convention)
    : arrangement_(arrangement), convention_(convention), face_size_(face_size),
      grid_(cell_grid(arrangement)) {
  const int largest = std::max(grid_.columns, grid_.rows);
  if (face_size < 1 || face_size > std::numeric_limits<int>::max() / largest) {
    throw Error(ErrorKind::invalid_argument,
                "cube layout needs a face size >= 1, got " + std::to_string(face_size));
  }
  cells_.assign(static_cast<std::size_t>(grid_.columns * grid_.rows), Cell{});
  auto put = [&](int col, int row, const FaceFrame& f) {
    cells_[static_cast<std::size_t>(row * grid_.columns + col)] = Cell{true, f};
  };
  switch (arrangement) {
    case CubeArrangement::cross_h:
      put(1, 0, kCrossTop);
      put(0, 1, kCrossLeft);
      put(1, 1, kCrossFront);
      put(2, 1, kCrossRight);
      put(3, 1, kCrossBack);
      put(1, 2, kCrossBottom);
      break;
    case CubeArrangement::cross_v:
      put(1, 0, kCrossTop);
      put(0, 1, kCrossLeft);
      put(1, 1, kCrossFront);
      put(2, 1, kCrossRight);
      put(1, 2, kCrossBottom);
      put(1, 3, kCrossBackUpsideDown);
      break;
    case CubeArrangement::strip_h:
      for (int k = 0; k < 6; ++k) put(k, 0, cube_face_frame(static_cast<CubeFace>(k), convention));
      break;
    case CubeArrangement::strip_v:
    case CubeArrangement::faces:
      for (int k = 0; k < 6; ++k) put(0, k, cube_face_frame(static_cast<CubeFace>(k), convention));
      break;
  }
}

std::string_view CubeLayout::name() const noexcept {
  switch (arrangement_) {
    case CubeArrangement::cross_h: return "cross-h";
    case CubeArrangement::cross_v: return "cross-v";
    case CubeArrangement::strip_h: return "strip-h";
    case CubeArrangement::strip_v: return "strip-v";
    case CubeArrangement::faces: return "faces";
  }
  return "cube";
}

void CubeLayout::row_geometry(int y, std::span<Vec3> dirs,
                              std::span<double> solid_angles) const noexcept {
  const int n = face_size_;
  const int row = y / n, j = y % n;
  const double nn = static_cast<double>(n);
  const double b = (2.0 * j + 1.0 - nn) / nn;
  // Every used cell of this row shares the face row j, hence the same n solid angles:
  // computed for the first used cell and copied to the others.
  int first_used = -1;
  for (int col = 0; col < grid_.columns; ++col) {
    const Cell& cell = cells_[static_cast<std::size_t>(row * grid_.columns + col)];
    for (int i = 0; i < n; ++i) {
      const auto x = static_cast<std::size_t>(col * n + i);
      if (!cell.used) {
        dirs[x] = {0, 0, 1};
        solid_angles[x] = 0.0;
        continue;
      }
      const double a = (2.0 * i + 1.0 - nn) / nn;
      dirs[x] = face_dir(cell.frame, a, b);
      // Omega(i, j) = Omega(n - 1 - i, j): the right half of the first used cell mirrors its
      // left half.
      const int mirror = n - 1 - i;
      solid_angles[x] =
          first_used >= 0 ? solid_angles[static_cast<std::size_t>(first_used * n + i)]
          : mirror < i    ? solid_angles[static_cast<std::size_t>(col * n + mirror)]
                          : cube_texel_solid_angle(i, j, n);
    }
    if (cell.used && first_used < 0) first_used = col;
  }
}

}  // namespace shbake::envmap
