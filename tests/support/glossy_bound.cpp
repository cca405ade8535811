// SPDX-License-Identifier: MIT
#include "support/glossy_bound.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "brdf/glossy_shading.h"
#include "brdf/sh_texture.h"
#include "envmap/direction_grid.h"
#include "sh/coeffs.h"

namespace shbake::test {
namespace {

brdf::QuadratureOptions quadrature_of(const Baked& b) {
  brdf::QuadratureOptions q;
  q.tolerance = b.quadrature_tolerance;
  return q;
}

}  // namespace

BruteForceBound::BruteForceBound(const Map& map, const Baked& b, const MaterialCase& m)
    : map_(map),
      baked_(b),
      material_(bake::make_material(m.spec)),
      projector_(material_, b.lmax, quadrature_of(b)),
      basis_(b.lmax) {
  for (std::size_t k = 0; k < map.dirs.size(); ++k) {
    for (std::size_t c = 0; c < 3; ++c) {
      const double l = map.rgb[3 * k + c];
      light_norm2_[c] += l * l * map.omega[k];
    }
  }
}

BruteAllowance BruteForceBound::at(Vec3 n, Vec3 v, std::span<const double> f) const {
  const Baked& b = baked_;
  const int nc = sh::num_coeffs(b.lmax), bc = b.components, res = kTextureResolution;
  const Mat3 w = envmap::tangent_frame(n);
  const Vec3 wo = w * v;
  const brdf::LobeProjection exact = projector_.project(wo);
  std::vector<double> y(static_cast<std::size_t>(nc)), fv(static_cast<std::size_t>(bc));
  std::array<double, 3> h2{};
  for (std::size_t k = 0; k < map_.dirs.size(); ++k) {
    const Vec3 wi = w * map_.dirs[k];
    basis_.eval(wi, y);
    if (wi.z > 0.0) material_.eval(wi, wo, fv);
    for (int comp = 0; comp < bc; ++comp) {
      const double g = wi.z > 0.0 ? fv[static_cast<std::size_t>(comp)] * wi.z : 0.0;
      double glmax = 0.0;
      for (int i = 0; i < nc; ++i) glmax += exact.coeffs[static_cast<std::size_t>(i * bc + comp)] * y[static_cast<std::size_t>(i)];
      h2[static_cast<std::size_t>(comp)] += (g - glmax) * (g - glmax) * map_.omega[k];
    }
  }
  const auto [tx, ty] = brdf::paraboloid_texel_coords(wo, res);
  const auto texel = [&](int i, int j, int k, int comp) {
    i = std::clamp(i, 0, res - 1);
    j = std::clamp(j, 0, res - 1);
    return b.texels.coeffs[static_cast<std::size_t>(((j * res + i) * nc + k) * bc + comp)];
  };
  const int x0 = static_cast<int>(std::floor(tx)), y0 = static_cast<int>(std::floor(ty));
  BruteAllowance out;
  for (int c = 0; c < 3; ++c) {
    const int comp = bc == 1 ? 0 : c;
    double interp = 0.0, quad = 0.0;
    for (int k = 0; k < nc; ++k) {
      double bxx = 0.0, byy = 0.0, bmax = 0.0;
      for (int j = y0; j <= y0 + 1; ++j) {
        for (int i = x0; i <= x0 + 1; ++i) {
          bxx = std::fmax(bxx, std::fabs(texel(i - 1, j, k, comp) - 2 * texel(i, j, k, comp) + texel(i + 1, j, k, comp)));
          byy = std::fmax(byy, std::fabs(texel(i, j - 1, k, comp) - 2 * texel(i, j, k, comp) + texel(i, j + 1, k, comp)));
          bmax = std::fmax(bmax, std::fabs(texel(i, j, k, comp)));
        }
      }
      const double fk = std::fabs(f[static_cast<std::size_t>(k * 3 + c)]);
      interp += fk * (kCurvatureSafety * (bxx + byy) / 8.0 + kHalfRounding * bmax);
      quad += fk * b.quadrature_tolerance;
    }
    const auto cc = static_cast<std::size_t>(c);
    out.truncation[cc] = std::sqrt(light_norm2_[cc]) * std::sqrt(h2[static_cast<std::size_t>(comp)]);
    out.interpolation[cc] = interp;
    out.quadrature[cc] = quad;
  }
  return out;
}

}  // namespace shbake::test
