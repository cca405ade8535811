// SPDX-License-Identifier: MIT
#include "sh/polar_permutation.h"

#include <cmath>

#include "core/error.h"

namespace shbake::sh {

bool keeps_polar_axis(const Mat3& m) noexcept {
  if (m(0, 2) != 0.0 || m(1, 2) != 0.0 || m(2, 0) != 0.0 || m(2, 1) != 0.0) return false;
  if (std::fabs(m(2, 2)) != 1.0) return false;
  // B = the upper 2x2 block: exactly one +-1 in each row and column.
  const double b00 = m(0, 0), b01 = m(0, 1), b10 = m(1, 0), b11 = m(1, 1);
  const bool diagonal = std::fabs(b00) == 1.0 && std::fabs(b11) == 1.0 && b01 == 0.0 && b10 == 0.0;
  const bool anti = std::fabs(b01) == 1.0 && std::fabs(b10) == 1.0 && b00 == 0.0 && b11 == 0.0;
  return diagonal || anti;
}

ShCoeffs apply_polar_permutation(const ShCoeffs& c, const Mat3& m) {
  if (!keeps_polar_axis(m)) {
    throw Error(ErrorKind::invalid_argument,
                "sh::apply_polar_permutation: the matrix is not a signed permutation that "
                "keeps the z axis");
  }
  const bool flip_z = m(2, 2) < 0.0;
  const bool mirror = m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0) < 0.0;  // det B = -1
  // t = k * 90 degrees with (cos t, sin t) = (B00, B10).
  const int cos_t = static_cast<int>(m(0, 0)), sin_t = static_cast<int>(m(1, 0));
  const int k = cos_t == 1 ? 0 : sin_t == 1 ? 1 : cos_t == -1 ? 2 : 3;
  static constexpr int kCos[4] = {1, 0, -1, 0};
  static constexpr int kSin[4] = {0, 1, 0, -1};

  const int nc = c.channels();
  ShCoeffs out(c.lmax(), nc);
  for (int l = 0; l <= c.lmax(); ++l) {
    for (int ch = 0; ch < nc; ++ch) {
      const double z0 = flip_z && l % 2 == 1 ? -1.0 : 1.0;
      out(sh_index(l, 0), ch) = z0 * c(sh_index(l, 0), ch);
    }
    for (int mm = 1; mm <= l; ++mm) {
      const double z = flip_z && (l + mm) % 2 == 1 ? -1.0 : 1.0;
      const double y = mirror ? -1.0 : 1.0;
      const int cm = kCos[(mm * k) % 4], sm = kSin[(mm * k) % 4];
      for (int ch = 0; ch < nc; ++ch) {
        const double fp = z * c(sh_index(l, mm), ch);
        const double fn = y * z * c(sh_index(l, -mm), ch);
        // cm, sm: one is 0, the other +-1, so each sum has a single non-zero term.
        out(sh_index(l, mm), ch) = cm != 0 ? cm * fp : -sm * fn;
        out(sh_index(l, -mm), ch) = cm != 0 ? cm * fn : sm * fp;
      }
    }
  }
  return out;
}

}  // namespace shbake::sh
