// SPDX-License-Identifier: MIT
// Hard-coded real SH polynomials for l <= 4, no Condon-Shortley phase (sh/basis.h).
// Each line is Y_lm written as K_lm times a polynomial in the unit vector (x, y, z); the
// constants are exact expressions, not rounded decimals.
#include <cassert>
#include <cmath>
#include <numbers>

#include "sh/basis.h"

namespace shbake::sh {
namespace {

using std::numbers::inv_sqrtpi;                  // 1 / sqrt(pi)
const double kInvSqrtPi = inv_sqrtpi;
const double k00 = 0.5 * kInvSqrtPi;                              // 1/(2 sqrt(pi))
const double k1 = std::sqrt(3.0) * 0.5 * kInvSqrtPi;              // sqrt(3/(4 pi))
const double k2a = 0.5 * std::sqrt(15.0) * kInvSqrtPi;            // (1/2) sqrt(15/pi)
const double k20 = 0.25 * std::sqrt(5.0) * kInvSqrtPi;            // (1/4) sqrt(5/pi)
const double k22 = 0.25 * std::sqrt(15.0) * kInvSqrtPi;           // (1/4) sqrt(15/pi)
const double k33 = 0.25 * std::sqrt(35.0 / 2.0) * kInvSqrtPi;     // (1/4) sqrt(35/(2 pi))
const double k32a = 0.5 * std::sqrt(105.0) * kInvSqrtPi;          // (1/2) sqrt(105/pi)
const double k31 = 0.25 * std::sqrt(21.0 / 2.0) * kInvSqrtPi;     // (1/4) sqrt(21/(2 pi))
const double k30 = 0.25 * std::sqrt(7.0) * kInvSqrtPi;            // (1/4) sqrt(7/pi)
const double k32 = 0.25 * std::sqrt(105.0) * kInvSqrtPi;          // (1/4) sqrt(105/pi)
const double k44a = 0.75 * std::sqrt(35.0) * kInvSqrtPi;          // (3/4) sqrt(35/pi)
const double k43 = 0.75 * std::sqrt(35.0 / 2.0) * kInvSqrtPi;     // (3/4) sqrt(35/(2 pi))
const double k42a = 0.75 * std::sqrt(5.0) * kInvSqrtPi;           // (3/4) sqrt(5/pi)
const double k41 = 0.75 * std::sqrt(5.0 / 2.0) * kInvSqrtPi;      // (3/4) sqrt(5/(2 pi))
const double k40 = (3.0 / 16.0) * kInvSqrtPi;                     // (3/16) sqrt(1/pi)
const double k42 = (3.0 / 8.0) * std::sqrt(5.0) * kInvSqrtPi;     // (3/8) sqrt(5/pi)
const double k44 = (3.0 / 16.0) * std::sqrt(35.0) * kInvSqrtPi;   // (3/16) sqrt(35/pi)

}  // namespace

void eval_fixed(int lmax, Vec3 d, std::span<double> out) noexcept {
  assert(lmax >= 0 && lmax <= kMaxFixedLmax);
  assert(out.size() >= static_cast<std::size_t>(num_coeffs(lmax)));
  const double x = d.x, y = d.y, z = d.z;
  out[0] = k00;
  if (lmax < 1) return;
  out[1] = k1 * y;
  out[2] = k1 * z;
  out[3] = k1 * x;
  if (lmax < 2) return;
  const double x2 = x * x, y2 = y * y, z2 = z * z;
  out[4] = k2a * x * y;
  out[5] = k2a * y * z;
  out[6] = k20 * (3.0 * z2 - 1.0);
  out[7] = k2a * x * z;
  out[8] = k22 * (x2 - y2);
  if (lmax < 3) return;
  out[9] = k33 * y * (3.0 * x2 - y2);
  out[10] = k32a * x * y * z;
  out[11] = k31 * y * (5.0 * z2 - 1.0);
  out[12] = k30 * z * (5.0 * z2 - 3.0);
  out[13] = k31 * x * (5.0 * z2 - 1.0);
  out[14] = k32 * z * (x2 - y2);
  out[15] = k33 * x * (x2 - 3.0 * y2);
  if (lmax < 4) return;
  out[16] = k44a * x * y * (x2 - y2);
  out[17] = k43 * y * z * (3.0 * x2 - y2);
  out[18] = k42a * x * y * (7.0 * z2 - 1.0);
  out[19] = k41 * y * z * (7.0 * z2 - 3.0);
  out[20] = k40 * (35.0 * z2 * z2 - 30.0 * z2 + 3.0);
  out[21] = k41 * x * z * (7.0 * z2 - 3.0);
  out[22] = k42 * (x2 - y2) * (7.0 * z2 - 1.0);
  out[23] = k43 * x * z * (x2 - 3.0 * y2);
  out[24] = k44 * (x2 * (x2 - 3.0 * y2) - y2 * (3.0 * x2 - y2));
}

}  // namespace shbake::sh
