// SPDX-License-Identifier: MIT
#include "envmap/probe.h"

#include <algorithm>
#include <utility>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>

#include "core/constants.h"
#include "core/error.h"

namespace shbake::envmap {
namespace {

constexpr int kMaxGaussOrder = 16;
constexpr int kPolarOrder = 16;  // Gauss-Legendre nodes per smooth piece of a rim texel

struct GaussRule {
  int order = 0;
  std::array<double, kMaxGaussOrder> node{};
  std::array<double, kMaxGaussOrder> weight{};
};

// Gauss-Legendre nodes and weights on [-1, 1]: Newton on P_m in long double from the
// Tricomi initial guesses, accurate to the last bit of a double.
GaussRule make_gauss_rule(int m) {
  GaussRule g;
  g.order = m;
  const long double pi = 3.141592653589793238462643383279502884L;
  for (int i = 0; i < m; ++i) {
    long double x = std::cos(pi * (i + 0.75L) / (m + 0.5L));
    long double dp = 1;
    for (int iter = 0; iter < 100; ++iter) {
      long double p0 = 1, p1 = x;
      for (int k = 2; k <= m; ++k) {
        const long double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = m * (x * p1 - p0) / (x * x - 1);
      const long double step = p1 / dp;
      x -= step;
      if (std::fabs(step) < 1e-21L) break;
    }
    g.node[static_cast<std::size_t>(i)] = static_cast<double>(x);
    g.weight[static_cast<std::size_t>(i)] = static_cast<double>(2 / ((1 - x * x) * dp * dp));
  }
  return g;
}

const GaussRule& gauss_rule(int m) {
  static const std::array<GaussRule, kMaxGaussOrder + 1> rules = [] {
    std::array<GaussRule, kMaxGaussOrder + 1> r{};
    for (int k = 1; k <= kMaxGaussOrder; ++k) r[static_cast<std::size_t>(k)] = make_gauss_rule(k);
    return r;
  }();
  return rules[static_cast<std::size_t>(m)];
}

// Order of the tensor rule for inside texels of an n x n angular map. The m-point rule on a
// texel of side h = 2/n has relative error about (pi h)^(2m) (m!)^4 / ((2m+1) ((2m)!)^3)
// for the Jacobian pi^2 sinc(pi r) (its derivatives grow as pi^k); each order below keeps
// that under 1e-17 over its range of n.
int inside_order(int n) noexcept {
  if (n >= 1024) return 3;
  if (n >= 256) return 4;
  if (n >= 64) return 6;
  if (n >= 16) return 8;
  return kMaxGaussOrder;
}

// Angular-map Jacobian per unit disk area: pi sin(pi r) / r.
double angular_jacobian(double r2) noexcept {
  const double r = std::sqrt(r2);
  if (r < 1e-4) {
    const double t = kPi * kPi * r2;  // (pi r)^2; the next term, t^3 / 5040, is below 1e-22
    return kPi * kPi * (1.0 - t / 6.0 + t * t / 120.0);
  }
  return kPi * std::sin(kPi * r) / r;
}

// Phi(ro) - Phi(ri) for 0 <= ri <= ro <= 1, in cancellation-free product form.
double radial_difference(ProbeKind kind, double ri, double ro) noexcept {
  if (kind == ProbeKind::mirrorball) return 2.0 * (ro - ri) * (ro + ri);
  // (1 - cos(pi ro)) - (1 - cos(pi ri)) = 2 sin(pi (ro + ri) / 2) sin(pi (ro - ri) / 2)
  return 2.0 * std::sin(kPi * (ro + ri) / 2.0) * std::sin(kPi * (ro - ri) / 2.0);
}

// Solid angle of [a, b] x [c, d] inside the unit disk, for 0 <= a < b and 0 <= c < d,
// in polar form (see probe.h).
double quadrant_piece(ProbeKind kind, double a, double b, double c, double d) noexcept {
  if (a * a + c * c >= 1.0) return 0.0;
  const double lo = std::atan2(c, b), hi = std::atan2(d, a);
  const double phi_ll = std::atan2(c, a);  // entry edge changes from bottom to left
  const double phi_ur = std::atan2(d, b);  // exit edge changes from right to top
  const bool from_origin = a == 0.0 && c == 0.0;
  std::array<double, 8> cut{};
  std::size_t ncut = 0;
  cut[ncut++] = lo;
  cut[ncut++] = hi;
  auto add = [&](double phi) {
    if (phi > lo && phi < hi) cut[ncut++] = phi;
  };
  add(phi_ll);
  add(phi_ur);
  // Rim crossings of each edge: x = b and x = a at y = sqrt(1 - x^2), y = d and y = c at
  // x = sqrt(1 - y^2).
  for (const double x : {a, b}) {
    if (x < 1.0) {
      const double y = std::sqrt((1.0 - x) * (1.0 + x));
      if (y > c && y < d) add(std::atan2(y, x));
    }
  }
  for (const double y : {c, d}) {
    if (y < 1.0) {
      const double x = std::sqrt((1.0 - y) * (1.0 + y));
      if (x > a && x < b) add(std::atan2(y, x));
    }
  }
  // Insertion sort of at most 8 values (std::sort here trips GCC 12's -Warray-bounds).
  for (std::size_t i = 1; i < ncut; ++i) {
    for (std::size_t j = i; j > 0 && cut[j - 1] > cut[j]; --j) std::swap(cut[j - 1], cut[j]);
  }

  const GaussRule& g = gauss_rule(kPolarOrder);
  double total = 0.0;
  for (std::size_t k = 0; k + 1 < ncut; ++k) {
    const double p = cut[k], q = cut[k + 1];
    if (!(q > p)) continue;
    const double half = 0.5 * (q - p), mid = 0.5 * (p + q);
    double piece = 0.0;
    for (int i = 0; i < g.order; ++i) {
      const double phi = mid + half * g.node[static_cast<std::size_t>(i)];
      const double cs = std::cos(phi), sn = std::sin(phi);
      double ri = from_origin ? 0.0 : (phi < phi_ll ? c / sn : a / cs);
      double ro = phi < phi_ur ? b / cs : d / sn;
      ri = std::min(ri, 1.0);
      ro = std::min(ro, 1.0);
      if (ro > ri) piece += g.weight[static_cast<std::size_t>(i)] * radial_difference(kind, ri, ro);
    }
    total += half * piece;
  }
  return total;
}

// The pieces of [lo, hi] on either side of 0, as non-negative intervals (mirrored).
struct Span {
  double lo, hi;
};
int split_at_zero(double lo, double hi, std::array<Span, 2>& out) noexcept {
  if (lo >= 0.0) {
    out[0] = {lo, hi};
    return 1;
  }
  if (hi <= 0.0) {
    out[0] = {-hi, -lo};
    return 1;
  }
  out[0] = {0.0, hi};
  out[1] = {0.0, -lo};
  return 2;
}

}  // namespace

Vec3 probe_to_dir(ProbeKind kind, double u, double v) noexcept {
  const double r2 = u * u + v * v;
  if (r2 > 1.0) return {0, 0, -1};
  if (kind == ProbeKind::mirrorball) {
    const double s = std::sqrt((1.0 - r2));
    return {2.0 * u * s, 2.0 * v * s, 1.0 - 2.0 * r2};
  }
  const double r = std::sqrt(r2);
  if (r == 0.0) return {0, 0, 1};
  const double theta = kPi * r;
  const double k = std::sin(theta) / r;
  return {k * u, k * v, std::cos(theta)};
}

double probe_rect_solid_angle(ProbeKind kind, double u0, double u1, double v0,
                              double v1) noexcept {
  std::array<Span, 2> us{}, vs{};
  const int nu = split_at_zero(u0, u1, us), nv = split_at_zero(v0, v1, vs);
  double total = 0.0;
  for (int i = 0; i < nu; ++i) {
    for (int j = 0; j < nv; ++j) {
      const Span su = us[static_cast<std::size_t>(i)], sv = vs[static_cast<std::size_t>(j)];
      if (su.hi > su.lo && sv.hi > sv.lo) total += quadrant_piece(kind, su.lo, su.hi, sv.lo, sv.hi);
    }
  }
  return total;
}

double probe_texel_solid_angle(ProbeKind kind, int x, int y, int n) noexcept {
  // The disk's symmetry, applied exactly: every mirror image of a texel gets the same bits.
  x = std::min(x, n - 1 - x);
  y = std::min(y, n - 1 - y);
  // Edges as exact integer numerators over n: u in [U0, U1] / n, v in [V0, V1] / n.
  const std::int64_t nn = n;
  const std::int64_t u0 = 2 * std::int64_t{x} - nn, u1 = u0 + 2;
  const std::int64_t v1 = nn - 2 * std::int64_t{y}, v0 = v1 - 2;
  const std::int64_t far_u = std::max(u0 * u0, u1 * u1), far_v = std::max(v0 * v0, v1 * v1);
  const std::int64_t near_u = u0 > 0 ? u0 : (u1 < 0 ? u1 : 0);
  const std::int64_t near_v = v0 > 0 ? v0 : (v1 < 0 ? v1 : 0);
  if (near_u * near_u + near_v * near_v >= nn * nn) return 0.0;
  const double dn = static_cast<double>(n);
  const double h = 2.0 / dn;
  if (far_u + far_v <= nn * nn) {
    if (kind == ProbeKind::mirrorball) return 4.0 * h * h;
    const GaussRule& g = gauss_rule(inside_order(n));
    const double cu = static_cast<double>(u0 + 1) / dn, cv = static_cast<double>(v0 + 1) / dn;
    double sum = 0.0;
    for (int i = 0; i < g.order; ++i) {
      const double uu = cu + 0.5 * h * g.node[static_cast<std::size_t>(i)];
      double row = 0.0;
      for (int j = 0; j < g.order; ++j) {
        const double vv = cv + 0.5 * h * g.node[static_cast<std::size_t>(j)];
        row += g.weight[static_cast<std::size_t>(j)] * angular_jacobian(uu * uu + vv * vv);
      }
      sum += g.weight[static_cast<std::size_t>(i)] * row;
    }
    return sum * 0.25 * h * h;
  }
  return probe_rect_solid_angle(kind, static_cast<double>(u0) / dn, static_cast<double>(u1) / dn,
                                static_cast<double>(v0) / dn, static_cast<double>(v1) / dn);
}

ProbeLayout::ProbeLayout(ProbeKind kind, int size) : kind_(kind), size_(size) {
  if (size < 1 || size > (1 << 30)) {
    throw Error(ErrorKind::invalid_argument,
                "probe layout needs a size in [1, 2^30], got " + std::to_string(size));
  }
}

std::string_view ProbeLayout::name() const noexcept {
  return kind_ == ProbeKind::angular ? "angular" : "mirrorball";
}

void ProbeLayout::row_geometry(int y, std::span<Vec3> dirs,
                               std::span<double> solid_angles) const noexcept {
  const std::int64_t n = size_;
  const double dn = static_cast<double>(size_);
  const std::int64_t vn = n - 2 * std::int64_t{y} - 1;  // v = vn / n at the texel centre
  for (int x = 0; x < size_; ++x) {
    const auto k = static_cast<std::size_t>(x);
    // The solid angle only depends on |u| and |v|: mirror the right half onto the left.
    const int mirror = size_ - 1 - x;
    solid_angles[k] = mirror < x ? solid_angles[static_cast<std::size_t>(mirror)]
                                 : probe_texel_solid_angle(kind_, x, y, size_);
    const std::int64_t un = 2 * std::int64_t{x} + 1 - n;
    const std::int64_t q = un * un + vn * vn;  // r^2 n^2, exact
    if (q > n * n) {
      dirs[k] = {0, 0, -1};
      continue;
    }
    if (q == 0) {
      dirs[k] = {0, 0, 1};
      continue;
    }
    const double u = static_cast<double>(un) / dn, v = static_cast<double>(vn) / dn;
    const double one_minus_r2 = static_cast<double>(n * n - q) / (dn * dn);
    if (kind_ == ProbeKind::mirrorball) {
      const double s = std::sqrt(one_minus_r2);
      dirs[k] = {2.0 * u * s, 2.0 * v * s, static_cast<double>(n * n - 2 * q) / (dn * dn)};
      continue;
    }
    const double r = std::sqrt(static_cast<double>(q)) / dn;
    double sin_theta, cos_theta;
    if (r <= 0.5) {
      sin_theta = std::sin(kPi * r);
      cos_theta = std::cos(kPi * r);
    } else {
      // theta = pi - pi (1 - r), with 1 - r = (1 - r^2) / (1 + r) free of cancellation.
      const double rest = kPi * one_minus_r2 / (1.0 + r);
      sin_theta = std::sin(rest);
      cos_theta = -std::cos(rest);
    }
    const double f = sin_theta / r;
    dirs[k] = {f * u, f * v, cos_theta};
  }
}

}  // namespace shbake::envmap
