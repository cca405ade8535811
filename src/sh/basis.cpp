// SPDX-License-Identifier: MIT
#include "sh/basis.h"

#include <cassert>
#include <cmath>

#include "core/constants.h"

namespace shbake::sh {
namespace {

constexpr std::size_t tri(int l, int m) noexcept {
  return static_cast<std::size_t>(l) * static_cast<std::size_t>(l + 1) / 2 +
         static_cast<std::size_t>(m);
}

constexpr int kScaleExp = 600;                // scale step 2^600
const double kScaleUp = std::ldexp(1.0, kScaleExp);
const double kScaleDown = std::ldexp(1.0, -kScaleExp);
constexpr double kSqrt2 = 1.41421356237309504880168872420969808;

// Column m of the recurrence, l = m + 1 .. lmax, from P̄_mm = pmm (values scaled by 2^-e,
// e rising towards 0 as they grow out of the underflow range; emit(l, p) stores P̄_lm).
// times_z(p) is z p as Basis::eval_recurrence forms it.
template <class TimesZ, class Emit>
inline void column(int m, int lmax, double pmm, double first, const std::vector<double>& a,
                   const std::vector<double>& b, const TimesZ& times_z, int& e, const Emit& emit) {
  double p_prev = pmm;
  double p_curr = first * times_z(pmm);
  emit(m + 1, p_curr);
  for (int l = m + 2; l <= lmax; ++l) {
    const std::size_t t = tri(l, m);
    const double p_next = a[t] * (times_z(p_curr) - b[t] * p_prev);
    p_prev = p_curr;
    p_curr = p_next;
    if (e < 0 && std::fabs(p_curr) > kScaleUp) {
      p_curr *= kScaleDown;
      p_prev *= kScaleDown;
      e += kScaleExp;
    }
    emit(l, p_curr);
  }
}

// The same column carried as p = q + d: q the recurrence with z = sign(z), d the
// correction, linear in u = 1 - |z|.
template <class Emit>
inline void split_column(int m, int lmax, double pmm, double first, const std::vector<double>& a,
                         const std::vector<double>& b, double z_sign, double u, int& e, const Emit& emit) {
  double q_prev = pmm, d_prev = 0.0;
  double q_curr = first * z_sign * pmm;
  double d_curr = -first * z_sign * u * pmm;
  emit(m + 1, q_curr + d_curr);
  for (int l = m + 2; l <= lmax; ++l) {
    const std::size_t t = tri(l, m);
    const double q_next = a[t] * (z_sign * q_curr - b[t] * q_prev);
    const double d_next =
        a[t] * (z_sign * d_curr - b[t] * d_prev - z_sign * u * (q_curr + d_curr));
    q_prev = q_curr;
    q_curr = q_next;
    d_prev = d_curr;
    d_curr = d_next;
    if (e < 0 && std::fabs(q_curr) > kScaleUp) {
      q_curr *= kScaleDown;
      q_prev *= kScaleDown;
      d_curr *= kScaleDown;
      d_prev *= kScaleDown;
      e += kScaleExp;
    }
    emit(l, q_curr + d_curr);
  }
}

}  // namespace

Basis::Basis(int lmax) : lmax_(lmax) {
  (void)ShCoeffs(lmax, 1);  // validates the range with the library's one message
  const std::size_t n = tri(lmax, lmax) + 1;
  a_.assign(n, 0.0);
  b_.assign(n, 0.0);
  for (int m = 0; m <= lmax; ++m) {
    for (int l = m + 2; l <= lmax; ++l) {
      const double dl = l, dm = m;
      a_[tri(l, m)] = std::sqrt((4.0 * dl * dl - 1.0) / ((dl - dm) * (dl + dm)));
      b_[tri(l, m)] = std::sqrt(((dl - 1.0 - dm) * (dl - 1.0 + dm)) /
                                (4.0 * (dl - 1.0) * (dl - 1.0) - 1.0));
    }
  }
  seed_.assign(static_cast<std::size_t>(lmax) + 1, 0.0);
  first_.assign(static_cast<std::size_t>(lmax) + 1, 0.0);
  for (int m = 0; m <= lmax; ++m) {
    if (m > 0) seed_[static_cast<std::size_t>(m)] = std::sqrt((2.0 * m + 1.0) / (2.0 * m));
    first_[static_cast<std::size_t>(m)] = std::sqrt(2.0 * m + 3.0);
  }
}

void Basis::eval(Vec3 dir, std::span<double> out) const noexcept {
  if (lmax_ <= kMaxFixedLmax) {
    eval_fixed(lmax_, dir, out);
  } else {
    eval_recurrence(dir, out);
  }
}

void Basis::eval_recurrence(Vec3 dir, std::span<double> out) const noexcept {
  assert(out.size() >= static_cast<std::size_t>(size()));
  const int lmax = lmax_;
  const double z = dir.z;
  const double s = std::hypot(dir.x, dir.y);
  const double cos_phi = s > 0.0 ? dir.x / s : 1.0;
  const double sin_phi = s > 0.0 ? dir.y / s : 0.0;
  // Near the poles z carries only absolute precision: at sin(theta) = 1e-3 the rounding of
  // z = cos(theta) shifts P_l by (l / s) 1e-16 (2e-10 at l = 2000), and at 1e-8 the double
  // z is exactly 1, having lost 1 - cos(theta) = 5e-17, which P_l depends on as l^2.
  // For |z| > 1/2 the products z p are therefore formed as sign(z) (p - u p) with
  // u = 1 - |z| = s^2 / (1 + |z|) taken from s (exact to rounding). When u is so small
  // that p - u p rounds back to p, each column is carried as p = q + d, q the recurrence at
  // the pole and d the part proportional to u, which stays small there (u lmax^2 < 1e-5).
  const bool polar = std::fabs(z) > 0.5;
  const double u = s * s / (1.0 + std::fabs(z));
  const double z_sign = z < 0.0 ? -1.0 : 1.0;
  const bool split = polar && u < 0x1p-40;
  auto times_z = [&](double p) noexcept { return polar ? z_sign * (p - u * p) : z * p; };

  double cos_m = 1.0, sin_m = 0.0;  // cos(m phi), sin(m phi)
  double pmm = kInvSqrtFourPi;      // P̄_mm = pmm * 2^seed_exp
  int seed_exp = 0;

  for (int m = 0; m <= lmax; ++m) {
    const auto um = static_cast<std::size_t>(m);
    if (m > 0) {
      pmm *= seed_[um] * s;
      if (pmm != 0.0 && std::fabs(pmm) < kScaleDown) {
        pmm *= kScaleUp;
        seed_exp -= kScaleExp;
      }
      const double c = cos_m * cos_phi - sin_m * sin_phi;
      sin_m = sin_m * cos_phi + cos_m * sin_phi;
      cos_m = c;
    }
    const double fc = m == 0 ? 1.0 : kSqrt2 * cos_m;
    const double fs = kSqrt2 * sin_m;

    // The column m runs on values scaled by 2^-e; e starts at the seed's exponent and rises
    // towards 0 as the recurrence grows out of the underflow range.
    int e = seed_exp;
    auto emit = [&](int l, double p) {
      const double v = e == 0 ? p : std::ldexp(p, e);
      const auto centre = static_cast<std::size_t>(l) * static_cast<std::size_t>(l + 1);
      out[centre + um] = v * fc;
      if (m > 0) out[centre - um] = v * fs;
    };

    emit(m, pmm);
    if (m == lmax) break;
    if (split) {
      // q: the recurrence with z = sign(z); d: the correction, linear in u.
      split_column(m, lmax, pmm, first_[um], a_, b_, z_sign, u, e, emit);
      continue;
    }
    column(m, lmax, pmm, first_[um], a_, b_, times_z, e, emit);
  }
}

}  // namespace shbake::sh
