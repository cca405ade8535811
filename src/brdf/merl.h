// SPDX-License-Identifier: MIT
// Measured isotropic BRDFs in the MERL table layout [1], and their evaluation.
//
// Table: n_h x n_d x n_p samples per colour channel (MERL: 90 x 90 x 180), indexed by the
// half/difference angles of Rusinkiewicz [2]: h = normalize(w_i + w_o),
// theta_h = acos(h.z), phi_h = atan2(h.y, h.x); the difference vector is w_i turned by
// -phi_h about z and then by -theta_h about y, with polar angles (theta_d, phi_d).
// Sample (ih, id, ip) stands for
//   theta_h = (ih / n_h)^2 pi / 2   (denser near the specular peak),
//   theta_d = id / n_d pi / 2,      phi_d = ip / n_p pi,
// phi_d only over [0, pi): reciprocity gives f(phi_d + pi) = f(phi_d). The stored value
// times the channel scale (1/1500, 1.15/1500, 1.66/1500 for R, G, B) is f in 1/sr.
// Negative stored values mark missing samples (a direction below the horizon).
//
// Two lookups:
//  * reference: the bin lookup of MERL's BRDFRead.cpp: each index is the floor of its
//    continuous coordinate (u_h = n_h sqrt(theta_h / (pi/2)), u_d = n_d theta_d / (pi/2),
//    u_p = n_p phi_d / pi, phi_d folded into [0, pi)), clamped to the table; piecewise
//    constant; a missing sample reads as 0.
//  * linear: multilinear interpolation between the samples at those same coordinates
//    (clamped in theta_h and theta_d, periodic in phi_d); continuous, which suits the
//    adaptive quadrature better. This is the default of `shbake brdf`. Missing corners of
//    the interpolation cell are left out and the weights of the others renormalised (0 if
//    all eight are missing): a missing sample is unmeasured, not black. Reading it as 0
//    instead halves f along the table's horizon: for a table written from an analytic BRDF
//    the albedo of a view 1.55 rad from the normal came out 3 % low and of an exactly
//    grazing one 50 % low, and the jump kept the quadrature from converging there.
//
// [1] W. Matusik, H. Pfister, M. Brand, L. McMillan, "A Data-Driven Reflectance Model",
//     SIGGRAPH 2003; the MERL BRDF database and its BRDFRead.cpp.
// [2] S. Rusinkiewicz, "A New Change of Variables for Efficient BRDF Representation",
//     EGWR 1998.
#pragma once

#include <array>
#include <span>
#include <vector>

#include "core/vec3.h"
#include "core/word_table.h"

namespace shbake::brdf {

inline constexpr std::array<double, 3> kMerlScale{1.0 / 1500.0, 1.15 / 1500.0, 1.66 / 1500.0};

enum class MerlLookup { reference, linear };
/// The lookups by name, linear (the default) first: --merl-lookup, a manifest material's
/// merl_lookup, the texture records' lookup.
const WordTable<MerlLookup>& merl_lookups();

struct HalfDiff {
  double theta_h = 0.0;
  double phi_h = 0.0;
  double theta_d = 0.0;
  double phi_d = 0.0;
};
/// Rusinkiewicz's half/difference angles of (w_i, w_o) (unit vectors, local frame).
HalfDiff half_diff_angles(Vec3 wi, Vec3 wo) noexcept;

struct MerlTable {
  int n_h = 90;
  int n_d = 90;
  int n_p = 180;
  /// 3 * n_h * n_d * n_p raw values, the three colours of a sample side by side: channel c of
  /// sample (ih, id, ip) is rgb[3 (ip + n_p (id + n_d ih)) + c]. (Files store all of R, then
  /// G, then B; interleaved, the eight corners of an interpolation touch about four cache
  /// lines instead of twelve.)
  std::vector<double> rgb;

  std::size_t channel_size() const noexcept;
  /// The raw value of channel c at a sample (negative if missing). Preconditions: indices in
  /// range, the table complete.
  double raw(int c, int ih, int id, int ip) const noexcept {
    return rgb[3 * (static_cast<std::size_t>(ip) +
                    static_cast<std::size_t>(n_p) *
                        (static_cast<std::size_t>(id) + static_cast<std::size_t>(n_d) * static_cast<std::size_t>(ih))) +
               static_cast<std::size_t>(c)];
  }
};

/// A table from values in the file's planar order (all of R, then G, then B; within a channel
/// ip + n_p (id + n_d ih)). Throws Error(invalid_argument) unless every n >= 1 and
/// planar.size() == 3 n_h n_d n_p.
MerlTable merl_table_from_planar(int n_h, int n_d, int n_p, std::span<const double> planar);

/// f(w_i, w_o) as R, G, B in 1/sr; 0 below the surface. Precondition: the table is complete
/// (rgb.size() == 3 * channel_size(), every n >= 1).
std::array<double, 3> merl_eval(const MerlTable& table, Vec3 wi, Vec3 wo,
                                MerlLookup lookup) noexcept;

}  // namespace shbake::brdf
