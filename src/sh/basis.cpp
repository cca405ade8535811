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

// The recurrence's steps on one direction (sh/basis_steps.inc).
using LaneVec = double;
constexpr int kLaneCount = 1;
inline double lv_splat(double x) noexcept { return x; }
inline double lane(double v, int) noexcept { return v; }
inline void set_lane(double& v, int, double x) noexcept { v = x; }
inline bool any_above(double v, double t) noexcept { return std::fabs(v) > t; }
#include "sh/basis_steps.inc"

// Every column m of the recurrence in turn, l = m .. lmax, into out (sh/basis.h).
template <DirKind K>
void columns(const Basis::Factors& f, int lmax, const Geometry& g, std::span<double> out) noexcept {
  Seeds seeds;
  for (int m = 0; m <= lmax; ++m) {
    const auto um = static_cast<std::size_t>(m);
    if (m > 0) seeds.advance(f.seed[um], g);
    const double fc = seeds.fc(m), fs = seeds.fs();
    // The column runs on values scaled by 2^-e; e starts at the seed's exponent and rises
    // towards 0 as the recurrence grows out of the underflow range.
    Exponent e{};
    e.reset(seeds.exp);
    auto emit = [&](int l, double p) {
      const double v = e.apply(p);
      const auto centre = static_cast<std::size_t>(l) * static_cast<std::size_t>(l + 1);
      out[centre + um] = v * fc;
      if (m > 0) out[centre - um] = v * fs;
    };
    emit(m, seeds.pmm);
    if (m == lmax) break;
    Column<K> column;
    column.seed(seeds.pmm);
    column.start(f.first[um], g);
    emit(m + 1, column.value());
    for (int l = m + 2; l <= lmax; ++l) {
      const std::size_t t = tri(l, m);
      column.step(f.a[t], f.b[t], g);
      e.check(column);
      emit(l, column.value());
    }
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

Basis::Factors Basis::factors() const noexcept {
  return {a_.data(), b_.data(), seed_.data(), first_.data()};
}

DirKind dir_kind(Vec3 dir) noexcept {
  // Near the poles z carries only absolute precision: at sin(theta) = 1e-3 the rounding of
  // z = cos(theta) shifts P_l by (l / s) 1e-16 (2e-10 at l = 2000), and at 1e-8 the double
  // z is exactly 1, having lost 1 - cos(theta) = 5e-17, which P_l depends on as l^2.
  // For |z| > 1/2 the products z p are therefore formed as sign(z) (p - u p) with
  // u = 1 - |z| = s^2 / (1 + |z|) taken from s (exact to rounding). When u is so small
  // that p - u p rounds back to p, each column is carried as p = q + d, q the recurrence at
  // the pole and d the part proportional to u, which stays small there (u lmax^2 < 1e-5).
  if (!(std::fabs(dir.z) > 0.5)) return DirKind::plain;
  const double s = std::hypot(dir.x, dir.y);
  const double u = s * s / (1.0 + std::fabs(dir.z));
  return u < 0x1p-40 ? DirKind::split : DirKind::polar;
}

void Basis::eval_recurrence(Vec3 dir, std::span<double> out) const noexcept {
  assert(out.size() >= static_cast<std::size_t>(size()));
  const Geometry g = geometry_of(&dir);
  switch (dir_kind(dir)) {
    case DirKind::plain: columns<DirKind::plain>(factors(), lmax_, g, out); break;
    case DirKind::polar: columns<DirKind::polar>(factors(), lmax_, g, out); break;
    case DirKind::split: columns<DirKind::split>(factors(), lmax_, g, out); break;
  }
}

}  // namespace shbake::sh
