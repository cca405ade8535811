// SPDX-License-Identifier: MIT
// Signed axis permutations: the `--axes` frame option.
//
// A spec is three comma-separated entries, each an optional sign and one of x, y, z, every
// axis used once: "x,y,z" (identity), "-x,-y,z" (half turn about z), "x,z,-y" (a quarter
// turn about x). Entry i names the input component that becomes output component i:
// for "x,z,-y" a direction (x, y, z) is re-expressed as (x', y', z') = (x, z, -y).
// Rotations (determinant +1) and mirrors (determinant -1) are both allowed.
#pragma once

#include <array>
#include <string>
#include <string_view>

#include "core/vec3.h"

namespace shbake {

class Axes {
 public:
  /// The identity "x,y,z".
  Axes() = default;

  /// Parses a spec; throws Error(invalid_argument) naming the spec and what was expected.
  static Axes parse(std::string_view spec);

  /// Re-expresses direction d in the target frame.
  Vec3 apply(Vec3 d) const noexcept {
    return {sign_[0] * d[perm_[0]], sign_[1] * d[perm_[1]], sign_[2] * d[perm_[2]]};
  }

  /// Canonical spec, e.g. "x,z,-y".
  std::string to_string() const;
  bool is_identity() const noexcept;
  /// +1 for a rotation, -1 for a mirror.
  int determinant() const noexcept;

  /// Row-major 3x3 matrix A with apply(d) = A d.
  std::array<std::array<int, 3>, 3> matrix() const noexcept;

 private:
  std::array<int, 3> perm_{0, 1, 2};
  std::array<double, 3> sign_{1.0, 1.0, 1.0};
};

}  // namespace shbake
