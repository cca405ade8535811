// SPDX-License-Identifier: MIT
// Colorimetry in double precision: RGB <-> CIE XYZ matrices from primaries and a white
// point, and chromatic adaptation between white points. No colour library: this is the math
// the built-in OpenColorIO config and the EXR `chromaticities` path are built from
// (src/io/color_builtin.cpp and src/io/color.cpp).
//
// - rgb_to_xyz: the normalised primary matrix of SMPTE RP 177-1993, section 3.3: the
//   columns are the XYZ of the primaries (luminance Y = 1) scaled so that RGB (1, 1, 1) maps
//   to the white point with Y = 1.
// - Chromatic adaptation: the von Kries transform in the Bradford cone space (Lam 1985; the
//   3x3 matrix of Lindbloom, "Chromatic Adaptation"), the same adaptation as the ACES
//   reference code (aces-dev ACESlib.Utilities_Color.ctl, calculate_cat_matrix, whose default
//   cone response is Bradford) and OpenColorIO's ACES built-in transforms (the "_BFD" ones).
//   Adapting W1 -> W2 -> W3 equals adapting W1 -> W3 exactly (diagonal scalings compose).
//
// Matrices act on column vectors: rgb_dst = M rgb_src.
#pragma once

#include <string>

#include "core/mat3.h"

namespace shbake {

/// CIE 1931 xy chromaticity.
struct Chromaticity {
  double x = 0.0;
  double y = 0.0;
};

/// An RGB colour space's primaries and white point (as stored by an EXR `chromaticities`
/// attribute: red, green, blue, white).
struct Primaries {
  Chromaticity red;
  Chromaticity green;
  Chromaticity blue;
  Chromaticity white;
};

/// Published primaries of the spaces shbake defines.
namespace primaries {
/// CIE D65 as used by sRGB, Rec.709, Rec.2020 and P3-D65 (4 decimals, as the standards).
inline constexpr Chromaticity kD65{0.3127, 0.3290};
/// The ACES white point (SMPTE ST 2065-1:2012; close to, not equal to, CIE D60).
inline constexpr Chromaticity kAcesWhite{0.32168, 0.33767};
/// ITU-R BT.709-6 item 1.3 (the same primaries as IEC 61966-2-1 sRGB).
inline constexpr Primaries kRec709{{0.640, 0.330}, {0.300, 0.600}, {0.150, 0.060}, kD65};
/// ITU-R BT.2020-2 table 3.
inline constexpr Primaries kRec2020{{0.708, 0.292}, {0.170, 0.797}, {0.131, 0.046}, kD65};
/// SMPTE EG 432-1:2010 P3 primaries with the D65 white (Apple's Display P3 gamut).
inline constexpr Primaries kP3D65{{0.680, 0.320}, {0.265, 0.690}, {0.150, 0.060}, kD65};
/// ACES AP0 (SMPTE ST 2065-1:2012), the primaries of ACES2065-1.
inline constexpr Primaries kAp0{{0.7347, 0.2653}, {0.0, 1.0}, {0.0001, -0.0770}, kAcesWhite};
/// ACES AP1 (Academy S-2014-004), the primaries of ACEScg.
inline constexpr Primaries kAp1{{0.713, 0.293}, {0.165, 0.830}, {0.128, 0.044}, kAcesWhite};
}  // namespace primaries

/// The XYZ of a chromaticity at luminance Y = 1: (x / y, 1, (1 - x - y) / y).
/// Precondition: c.y != 0.
Vec3 xyz_of(Chromaticity c) noexcept;

/// Inverse of a 3x3 matrix by the adjugate. Precondition: determinant(m) != 0.
Mat3 inverse(const Mat3& m) noexcept;

/// Normalised primary matrix (RP 177): XYZ = M rgb, with rgb (1, 1, 1) -> XYZ of the white,
/// Y = 1. Precondition: primaries_problem(p) is empty.
Mat3 rgb_to_xyz(const Primaries& p) noexcept;

/// Bradford adaptation: XYZ seen under white `from` -> corresponding XYZ under white `to`.
/// The identity when from == to. Preconditions: from.y, to.y != 0.
Mat3 bradford_adaptation(Chromaticity from, Chromaticity to) noexcept;

/// rgb_dst = M rgb_src through XYZ: rgb_to_xyz(dst)^-1 * Bradford(src white -> dst white) *
/// rgb_to_xyz(src). Preconditions as rgb_to_xyz for both.
Mat3 rgb_conversion(const Primaries& src, const Primaries& dst) noexcept;

/// Why `p` cannot define an RGB space (a non-finite or out-of-range coordinate, a zero y,
/// collinear primaries, a white whose primaries would need a zero or negative weight), or
/// empty when it can. Used on chromaticities read from files.
std::string primaries_problem(const Primaries& p);

/// True when every coordinate of a and b differs by at most `tolerance`.
bool same_primaries(const Primaries& a, const Primaries& b, double tolerance) noexcept;

}  // namespace shbake
