// SPDX-License-Identifier: MIT
// Analytic BRDF models as plain functions of (w_i, w_o).
//
// Common principles for src/brdf:
//  * Local frame: z is the surface normal, x and y span the tangent plane (right-handed).
//    w_i points towards the light, w_o towards the viewer; both are unit vectors.
//  * A BRDF f(w_i, w_o) is in 1/sr. Every model here is isotropic (invariant under a common
//    rotation of w_i and w_o about z), reciprocal (f(w_i, w_o) = f(w_o, w_i)) and
//    non-negative; it returns 0 when w_i.z <= 0 or w_o.z < 0 (below the surface).
//  * "albedo" parameters are the directional albedo rho(w_o) = integral of
//    f max(0, cos theta_i) dw_i at normal incidence (w_o = z), between 0 and 1; GGX takes the
//    Fresnel reflectance F0 instead.
// tests/unit/brdf/models_test.cpp checks reciprocity, non-negativity, white-furnace bounds and
// the normal-incidence albedos against closed forms.
//
// References:
//   [1] E. Lafortune, Y. Willems, "Using the Modified Phong Reflectance Model for
//       Physically Based Rendering", KU Leuven CW 197, 1994.
//   [2] J. Blinn, "Models of Light Reflection for Computer Synthesized Pictures", 1977.
//   [3] B. Walter, S. Marschner, H. Li, K. Torrance, "Microfacet Models for Refraction
//       through Rough Surfaces", EGSR 2007 (GGX D, Smith Lambda).
//   [4] E. Heitz, "Understanding the Masking-Shadowing Function in Microfacet-Based BRDFs",
//       JCGT 3(2) 2014, eq. 99 (height-correlated Smith G2).
//   [5] C. Schlick, "An Inexpensive BRDF Model for Physically-based Rendering", 1994.
//   [6] B. Burley, "Physically-Based Shading at Disney", SIGGRAPH 2012 course
//       (perceptual roughness, alpha = roughness^2).
//   [7] M. Oren, S. Nayar, "Generalization of Lambert's Reflectance Model", SIGGRAPH 1994,
//       eq. 30 (the qualitative model).
#pragma once

#include "core/vec3.h"

namespace shbake::brdf {

/// Mirror direction of w about the normal z: (-x, -y, z).
constexpr Vec3 mirror(Vec3 w) noexcept { return {-w.x, -w.y, w.z}; }

struct LambertParams {
  double albedo = 1.0;  ///< rho in [0, 1]
};
/// f = rho / pi.
double lambert(Vec3 wi, Vec3 wo, const LambertParams& p) noexcept;

struct PhongParams {
  double exponent = 1.0;  ///< n >= 0
  double albedo = 1.0;    ///< k_s: the albedo at normal incidence, in [0, 1]
};
/// Energy-normalised (modified) Phong [1]: f = k_s (n + 2) / (2 pi) max(0, w_i . r)^n with
/// r = mirror(w_o). Its albedo is exactly k_s at normal incidence and smaller elsewhere.
double phong(Vec3 wi, Vec3 wo, const PhongParams& p) noexcept;

struct BlinnPhongParams {
  double exponent = 1.0;  ///< n >= 0
  double albedo = 1.0;    ///< k_s: the albedo at normal incidence, in [0, 1]
};
/// Blinn-Phong [2]: f = k_s c(n) (h . z)^n with h = normalize(w_i + w_o) and
/// c(n) = (n + 2)(n + 4) / (8 pi (n + 2^(-n/2))), the exact constant for albedo k_s at normal
/// incidence (the common (n + 8) / (8 pi) overshoots it by up to 8 %, at n ~ 10).
double blinn_phong(Vec3 wi, Vec3 wo, const BlinnPhongParams& p) noexcept;
double blinn_phong_normalization(double exponent) noexcept;

struct GgxParams {
  double alpha = 0.5;  ///< GGX alpha (the width of D), in (0, 1]; perceptual roughness^2 [6]
  double f0 = 0.04;    ///< Fresnel reflectance at normal incidence, in [0, 1]
};
/// Perceptual roughness r to GGX alpha: alpha = r^2 [6].
constexpr double ggx_alpha_from_roughness(double roughness) noexcept {
  return roughness * roughness;
}
/// GGX normal distribution D(h) = alpha^2 / (pi ((h.z)^2 (alpha^2 - 1) + 1)^2), in 1/sr;
/// the integral of D(h) h.z over the hemisphere of h is 1 [3].
double ggx_d(double cos_h, double alpha) noexcept;
/// Height-correlated Smith G2 / (4 cos_i cos_o) in the stable form
/// 1 / (2 (cos_o sqrt(cos_i^2 (1 - a^2) + a^2) + cos_i sqrt(cos_o^2 (1 - a^2) + a^2))),
/// from G2 = 1 / (1 + Lambda_i + Lambda_o), Lambda = (sqrt(1 + a^2 tan^2) - 1) / 2 [3, 4].
double ggx_visibility(double cos_i, double cos_o, double alpha) noexcept;
/// Cook-Torrance with GGX: f = D(h) G2(w_i, w_o) F(w_o . h) / (4 cos_i cos_o), with Schlick's
/// F = F0 + (1 - F0)(1 - w_o . h)^5 [5]. Single scattering: the albedo is below 1 even for
/// F0 = 1 (energy lost to masking grows with alpha and towards grazing).
double ggx(Vec3 wi, Vec3 wo, const GgxParams& p) noexcept;

struct OrenNayarParams {
  double sigma = 0.3;   ///< standard deviation of the facet slope angle, radians, >= 0
  double albedo = 1.0;  ///< rho: the Lambertian albedo the model reduces to at sigma = 0
};
/// Oren-Nayar qualitative model [7, eq. 30]:
/// f = rho / pi (A + B max(0, cos(phi_i - phi_o)) sin(alpha) tan(beta)),
/// A = 1 - 0.5 s^2 / (s^2 + 0.33), B = 0.45 s^2 / (s^2 + 0.09), alpha = max(theta_i, theta_o),
/// beta = min(theta_i, theta_o); evaluated without angles as
/// rho / pi (A + B max(0, x_i x_o + y_i y_o) / max(z_i, z_o)).
/// The model is not exactly energy conserving: its albedo exceeds rho slightly towards
/// grazing w_o for large sigma (bounded in models_test.cpp).
double oren_nayar(Vec3 wi, Vec3 wo, const OrenNayarParams& p) noexcept;

}  // namespace shbake::brdf
