// SPDX-License-Identifier: MIT
// Reference integrals over the upper hemisphere for BRDF tests, independent of the library's
// lobe quadrature: the plain product rule of the normal frame, Gauss-Legendre in theta_i on
// [0, pi/2] (split into equal panels) times the periodic trapezoid rule in phi_i.
//
// It knows nothing about where a lobe is, so it needs many points for glossy lobes; the
// tests that use it state the sizes and the accuracy those give.
#pragma once

#include <functional>
#include <vector>

#include "core/vec3.h"

namespace shbake::test {

struct HemisphereRule {
  int panels = 64;   ///< equal panels in theta_i
  int order = 8;     ///< Gauss-Legendre nodes per panel
  int n_phi = 512;   ///< trapezoid nodes in phi_i (offset by half a step)
};

/// Integral of g over the hemisphere z > 0.
double hemisphere_integral(const std::function<double(Vec3)>& g, const HemisphereRule& rule);

/// Integrals of g(w) Y_i(w) for every i < (lmax + 1)^2 (Y from sh::Basis).
std::vector<double> hemisphere_projection(const std::function<double(Vec3)>& g, int lmax,
                                          const HemisphereRule& rule);

}  // namespace shbake::test
