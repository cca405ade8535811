// SPDX-License-Identifier: MIT
// MERL binary BRDF files written from an analytic BRDF, for tests (the MERL database itself
// is not available). Independent of the library: (w_i, w_o) are built from each sample's
// half/difference angles (theta_h = (ih/n_h)^2 pi/2, theta_d = id/n_d pi/2, phi_d = ip/n_p pi,
// phi_h = 0) as MERL defines them; the file stores f / scale per channel (scales 1/1500,
// 1.15/1500, 1.66/1500) and -1 where either direction is below the surface, as the database
// does; three little-endian int32 dimensions, then the doubles.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/vec3.h"

namespace shbake::test {

/// The coloured BRDF the files hold: a tinted Lambert part plus a Blinn-Phong 30 lobe.
std::array<double, 3> analytic_merl_brdf(Vec3 wi, Vec3 wo);

struct HalfDiffDirs {
  Vec3 wi, wo;
};
/// (w_i, w_o) of half/difference angles with phi_h = 0.
HalfDiffDirs from_half_diff(double theta_h, double theta_d, double phi_d);
/// theta_h of the continuous sample coordinate u: (u / n)^2 pi / 2.
double sample_theta_h(double u, int n);

/// Raw table values (R block, G block, B block).
std::vector<double> make_merl_values(int nh, int nd, int np);
/// The file's bytes.
std::string merl_bytes(int nh, int nd, int np, const std::vector<double>& values);

}  // namespace shbake::test
