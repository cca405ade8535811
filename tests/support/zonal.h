// SPDX-License-Identifier: MIT
// Closed forms for zonal (rotationally symmetric about z) functions used by BRDF tests.
#pragma once

namespace shbake::test {

/// Integral of u^k P_l(u) over [0, 1] (P_l Legendre), by an exact Gauss-Legendre rule in
/// long double with Bonnet's recurrence (the integrand is a polynomial of degree k + l).
long double legendre_moment(int k, int l);

/// A_l of Ramamoorthi-Hanrahan (the clamped cosine's Funk-Hecke eigenvalue):
/// 2 pi times the integral of max(0, u) P_l(u) over [-1, 1], in closed form.
double clamped_cosine_a(int l);

}  // namespace shbake::test
