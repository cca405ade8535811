// SPDX-License-Identifier: MIT
// 3x3 double matrices, row-major, acting on column vectors: (M v)_i = sum_j M[i][j] v_j.
// Used for rotations (orthonormal, determinant +1) and frame changes (possibly mirrors).
#pragma once

#include <array>
#include <cmath>

#include "core/vec3.h"

namespace shbake {

struct Mat3 {
  std::array<std::array<double, 3>, 3> m{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};

  static constexpr Mat3 identity() { return {}; }
  static constexpr Mat3 from_rows(Vec3 r0, Vec3 r1, Vec3 r2) {
    return {{{{r0.x, r0.y, r0.z}, {r1.x, r1.y, r1.z}, {r2.x, r2.y, r2.z}}}};
  }
  constexpr Vec3 row(int i) const {
    const auto& r = m[static_cast<std::size_t>(i)];
    return {r[0], r[1], r[2]};
  }
  constexpr Vec3 col(int j) const {
    const auto uj = static_cast<std::size_t>(j);
    return {m[0][uj], m[1][uj], m[2][uj]};
  }
  constexpr double operator()(int i, int j) const {
    return m[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
  }

  friend constexpr Vec3 operator*(const Mat3& a, Vec3 v) {
    return {dot(a.row(0), v), dot(a.row(1), v), dot(a.row(2), v)};
  }
  friend constexpr Mat3 operator*(const Mat3& a, const Mat3& b) {
    Mat3 r;
    for (std::size_t i = 0; i < 3; ++i) {
      for (std::size_t j = 0; j < 3; ++j) {
        r.m[i][j] = a.m[i][0] * b.m[0][j] + a.m[i][1] * b.m[1][j] + a.m[i][2] * b.m[2][j];
      }
    }
    return r;
  }
  friend constexpr bool operator==(const Mat3&, const Mat3&) = default;
};

constexpr Mat3 transpose(const Mat3& a) { return Mat3::from_rows(a.col(0), a.col(1), a.col(2)); }

constexpr double determinant(const Mat3& a) { return dot(a.row(0), cross(a.row(1), a.row(2))); }

/// max |(A A^T - I)_ij|: 0 for an exactly orthogonal matrix.
inline double orthogonality_error(const Mat3& a) {
  const Mat3 p = a * transpose(a);
  double worst = 0.0;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) worst = std::fmax(worst, std::fabs(p(i, j) - (i == j ? 1.0 : 0.0)));
  }
  return worst;
}

}  // namespace shbake
