// SPDX-License-Identifier: MIT
// How far the SH glossy shading of a bake may lie from the brute-force sum over the map's
// texels, at one normal and view: the allowance the render tests (tests/cli/glossy_render_test.cpp)
// and preview's glossy reference test (tests/cli/preview_glossy_cli_test.cpp) both use.
//
// SH shading sums sum_lm (R L)_lm B~_lm(w_o), with L_lm the texel sum of L Y_lm dw and B~ the
// texture's value at w_o; the brute force sums L g dw over the same texels, g = f max(0, cos)
// in the local frame. Since sum_lm L_lm B_lm = sum_t L g_lmax dw exactly (g_lmax = the SH of g
// up to lmax, evaluated at the texels), the difference splits into
//  * truncation: sum_t L h dw with h = g - g_lmax, at most sqrt(sum L^2 dw) sqrt(sum h^2 dw)
//    (Cauchy-Schwarz, exact);
//  * the texture between texel centres: bilinear error <= kCurvatureSafety (|B_xx| + |B_yy|) / 8
//    from the second differences around the lookup, plus half rounding of B (kHalfRounding);
//  * the quadrature tolerance on each B_lm (the sidecar's),
// the last two weighted by |(R L)_lm|.
#pragma once

#include <array>
#include <span>

#include "brdf/lobe_quadrature.h"
#include "brdf/material.h"
#include "sh/basis.h"
#include "support/glossy_scene.h"

namespace shbake::test {

struct BruteAllowance {
  std::array<double, 3> truncation{};
  std::array<double, 3> interpolation{};
  std::array<double, 3> quadrature{};
  double total(int c) const noexcept {
    const auto k = static_cast<std::size_t>(c);
    return truncation[k] + interpolation[k] + quadrature[k];
  }
};

class BruteForceBound {
 public:
  /// For the material `m` baked as `b` and lit by `map`'s texels (their radiance norms are
  /// summed here once).
  BruteForceBound(const Map& map, const Baked& b, const MaterialCase& m);

  /// At unit normal n seen from unit direction v (towards the viewer), both in the map's
  /// frame; `local_lighting` is brdf::GlossyShader::local_lighting(n) (3 values per
  /// coefficient, the lighting rotated into n's tangent frame).
  BruteAllowance at(Vec3 n, Vec3 v, std::span<const double> local_lighting) const;

  const brdf::Material& material() const noexcept { return material_; }

 private:
  const Map& map_;
  const Baked& baked_;
  brdf::Material material_;
  brdf::LobeProjector projector_;
  sh::Basis basis_;
  std::array<double, 3> light_norm2_{};
};

}  // namespace shbake::test
