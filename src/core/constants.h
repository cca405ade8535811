// SPDX-License-Identifier: MIT
// Mathematical constants to full double precision.
#pragma once

namespace shbake {

inline constexpr double kPi = 3.14159265358979323846264338327950288;
inline constexpr double kTwoPi = 2.0 * kPi;
inline constexpr double kFourPi = 4.0 * kPi;
inline constexpr double kInvSqrtFourPi = 0.282094791773878143474039725780386293;  // 1/sqrt(4 pi)

}  // namespace shbake
