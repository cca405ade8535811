// SPDX-License-Identifier: MIT
// Angular-map and mirror-ball layouts against prefilter.c's probe mapping, the law of
// reflection, and long-double evaluations of their texel solid angles by other algorithms.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <vector>

#include "core/constants.h"
#include "envmap/probe.h"

namespace t_unit_envmap_probe_test {

using shbake::Vec3;
using namespace shbake::envmap;

namespace {

using LD = long double;
const LD kPiL = 3.141592653589793238462643383279502884L;

double distance(Vec3 a, Vec3 b) { return shbake::length(a - b); }

// Gauss-Legendre rule in long double (Newton on P_m), for the reference integrals.
struct Rule {
  std::vector<LD> x, w;
};
Rule gauss(int m) {
  Rule r;
  for (int i = 0; i < m; ++i) {
    LD x = std::cos(kPiL * (i + 0.75L) / (m + 0.5L)), dp = 1;
    for (int it = 0; it < 100; ++it) {
      LD p0 = 1, p1 = x;
      for (int k = 2; k <= m; ++k) {
        const LD p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = m * (x * p1 - p0) / (x * x - 1);
      const LD step = p1 / dp;
      x -= step;
      if (std::fabs(step) < 1e-22L) break;
    }
    r.x.push_back(x);
    r.w.push_back(2 / ((1 - x * x) * dp * dp));
  }
  return r;
}

template <class F>
LD integrate(const Rule& g, LD lo, LD hi, F&& f) {
  LD s = 0;
  for (std::size_t i = 0; i < g.x.size(); ++i) s += g.w[i] * f((lo + hi) / 2 + (hi - lo) / 2 * g.x[i]);
  return s * (hi - lo) / 2;
}

LD angular_jacobian(LD x, LD y) {
  const LD r = std::sqrt(x * x + y * y);
  return r < 1e-9L ? kPiL * kPiL : kPiL * std::sin(kPiL * r) / r;
}

// Reference angular solid angle of [a, b] x [c, d] (a, c >= 0) inside the disk, nested in
// Cartesian coordinates (not polar, unlike the library): a full-height part in x, and the
// part under the rim in t with x = cos t, which makes the rim y = sin t smooth.
LD angular_piece(LD a, LD b, LD c, LD d) {
  static const Rule g = gauss(24);
  if (a * a + c * c >= 1) return 0;
  const LD xb = d < 1 ? std::sqrt(1 - d * d) : 0;  // rim meets y = d
  const LD xe = std::sqrt(1 - c * c);              // rim meets y = c
  LD total = 0;
  const LD full_hi = std::min(b, xb);
  if (full_hi > a) {
    total += integrate(g, a, full_hi, [&](LD x) {
      return integrate(g, c, d, [&](LD y) { return angular_jacobian(x, y); });
    });
  }
  const LD x_lo = std::max(a, xb), x_hi = std::min(b, xe);
  if (x_hi > x_lo) {
    total += integrate(g, std::acos(x_hi), std::acos(x_lo), [&](LD t) {
      const LD x = std::cos(t), top = std::sin(t);
      return std::sin(t) * integrate(g, c, top, [&](LD y) { return angular_jacobian(x, y); });
    });
  }
  return total;
}

// Reference mirror-ball solid angle: 4 x the area inside the disk, by inclusion-exclusion
// of the closed-form area of [0, x] x [0, y] inside the disk.
LD disk_corner_area(LD x, LD y) {
  const LD sx = x < 0 ? -1 : 1, sy = y < 0 ? -1 : 1;
  LD ax = std::min<LD>(std::fabs(x), 1), ay = std::min<LD>(std::fabs(y), 1);
  auto f = [](LD t) { return (t * std::sqrt(1 - t * t) + std::asin(t)) / 2; };  // int sqrt(1-t^2)
  LD area;
  if (ax * ax + ay * ay <= 1) {
    area = ax * ay;
  } else {
    const LD xs = std::sqrt(1 - ay * ay);
    area = ay * xs + f(ax) - f(xs);
  }
  return sx * sy * area;
}

// Either reference over a texel of an n x n probe, splitting at the axes.
LD reference_solid_angle(ProbeKind kind, int x, int y, int n) {
  const LD u0 = (2.0L * x - n) / n, u1 = (2.0L * x + 2 - n) / n;
  const LD v1 = (n - 2.0L * y) / n, v0 = (n - 2.0L * y - 2) / n;
  if (kind == ProbeKind::mirrorball) {
    return 4 * (disk_corner_area(u1, v1) - disk_corner_area(u0, v1) - disk_corner_area(u1, v0) +
                disk_corner_area(u0, v0));
  }
  auto pieces = [](LD lo, LD hi) {
    std::vector<std::pair<LD, LD>> p;
    if (lo >= 0) p.emplace_back(lo, hi);
    else if (hi <= 0) p.emplace_back(-hi, -lo);
    else {
      p.emplace_back(0, hi);
      p.emplace_back(0, -lo);
    }
    return p;
  };
  LD total = 0;
  for (auto [a, b] : pieces(u0, u1)) {
    for (auto [c, d] : pieces(v0, v1)) total += angular_piece(a, b, c, d);
  }
  return total;
}

std::vector<double> row_omega(const ProbeLayout& layout, int y, std::vector<Vec3>* dirs = nullptr) {
  const auto n = static_cast<std::size_t>(layout.width());
  std::vector<Vec3> d(n);
  std::vector<double> omega(n);
  layout.row_geometry(y, d, omega);
  if (dirs) *dirs = d;
  return omega;
}

}  // namespace

TEST_CASE("angular map directions follow prefilter.c's probe mapping", "[envmap][probe]") {
  // prefilter.c: u = (i - W/2) / (W/2), v = (H/2 - j) / (H/2) at pixel position (i, j),
  // r = |(u, v)|, theta = pi r, phi = atan2(v, u), d = (sin theta cos phi, sin theta sin phi,
  // cos theta); shbake's texel centre is position (i + 0.5, j + 0.5). Written out in long
  // double here, independently of the library.
  for (int n : {7, 64, 101}) {
    const ProbeLayout layout(ProbeKind::angular, n);
    for (int y = 0; y < n; ++y) {
      std::vector<Vec3> dirs;
      row_omega(layout, y, &dirs);
      for (int x = 0; x < n; ++x) {
        const LD u = (x + 0.5L - n / 2.0L) / (n / 2.0L), v = (n / 2.0L - y - 0.5L) / (n / 2.0L);
        const LD r = std::sqrt(u * u + v * v);
        if (r > 1) continue;
        const LD theta = kPiL * r, phi = std::atan2(v, u);
        const Vec3 expect{static_cast<double>(std::sin(theta) * std::cos(phi)),
                          static_cast<double>(std::sin(theta) * std::sin(phi)),
                          static_cast<double>(std::cos(theta))};
        INFO(n << ": texel (" << x << ", " << y << ")");
        CHECK(distance(dirs[static_cast<std::size_t>(x)], expect) <= 1e-14);
      }
    }
  }
}

TEST_CASE("mirror-ball directions are view rays reflected by the ball", "[envmap][probe]") {
  // Orthographic camera looking along -Z at a unit ball; the ball's normal at disk point
  // (u, v) is (u, v, sqrt(1 - r^2)); the reflected ray is D - 2 (D . N) N.
  for (int n : {8, 63}) {
    const ProbeLayout layout(ProbeKind::mirrorball, n);
    for (int y = 0; y < n; ++y) {
      std::vector<Vec3> dirs;
      row_omega(layout, y, &dirs);
      for (int x = 0; x < n; ++x) {
        const double u = (2.0 * x + 1 - n) / n, v = (n - 2.0 * y - 1) / n;
        if (u * u + v * v > 1) {
          CHECK(dirs[static_cast<std::size_t>(x)] == Vec3{0, 0, -1});  // the rim direction
          continue;
        }
        const Vec3 normal{u, v, std::sqrt(1 - u * u - v * v)};
        const Vec3 view{0, 0, -1};
        const Vec3 expect = view - 2.0 * shbake::dot(view, normal) * normal;
        INFO(n << ": texel (" << x << ", " << y << ")");
        CHECK(distance(dirs[static_cast<std::size_t>(x)], expect) <= 1e-14);
      }
    }
  }
}

TEST_CASE("probe landmarks: centre +Z, top +Y, right +X, rim -Z", "[envmap][probe]") {
  for (auto kind : {ProbeKind::angular, ProbeKind::mirrorball}) {
    CHECK(distance(probe_to_dir(kind, 0, 0), {0, 0, 1}) == 0.0);
    CHECK(distance(probe_to_dir(kind, 0, 1), {0, 0, -1}) <= 1e-15);
    CHECK(distance(probe_to_dir(kind, 2, 0), {0, 0, -1}) == 0.0);
  }
  CHECK(distance(probe_to_dir(ProbeKind::angular, 0.5, 0), {1, 0, 0}) <= 1e-15);
  CHECK(distance(probe_to_dir(ProbeKind::angular, 0, 0.5), {0, 1, 0}) <= 1e-15);
  const double s = std::sqrt(0.5);  // r = sin(theta/2) = sin(pi/4): the mirror ball's equator
  CHECK(distance(probe_to_dir(ProbeKind::mirrorball, s, 0), {1, 0, 0}) <= 1e-15);
  CHECK(distance(probe_to_dir(ProbeKind::mirrorball, 0, s), {0, 1, 0}) <= 1e-15);
}

TEST_CASE("probe texel solid angles sum to 4 pi at every size", "[envmap][probe]") {
  for (auto kind : {ProbeKind::angular, ProbeKind::mirrorball}) {
    for (int n : {1, 2, 3, 4, 5, 7, 16, 31, 64, 101, 256, 1000, 1023}) {
      const ProbeLayout layout(kind, n);
      long double total = 0;
      std::int64_t used = 0, touching = 0;
      for (int y = 0; y < n; ++y) {
        const std::vector<double> omega = row_omega(layout, y);
        for (int x = 0; x < n; ++x) {
          total += omega[static_cast<std::size_t>(x)];
          used += omega[static_cast<std::size_t>(x)] > 0 ? 1 : 0;
          // The texel's nearest point to the centre, in integers: inside the open disk?
          const std::int64_t u0 = 2 * x - n, u1 = u0 + 2, v1 = n - 2 * y, v0 = v1 - 2;
          const std::int64_t nu = u0 > 0 ? u0 : (u1 < 0 ? u1 : 0), nv = v0 > 0 ? v0 : (v1 < 0 ? v1 : 0);
          touching += nu * nu + nv * nv < std::int64_t{n} * n ? 1 : 0;
        }
      }
      INFO(layout.name() << " " << n << "x" << n);
      // Exact per texel; about n^2 terms summed in long double: 1e-12 holds with margin.
      CHECK(std::fabs(static_cast<double>(total) - shbake::kFourPi) / shbake::kFourPi <= 1e-12);
      CHECK(used == touching);  // every texel that meets the disk, and no other
    }
  }
}

TEST_CASE("probe texel solid angles at 4096 match long-double references to 1e-9",
          "[envmap][probe]") {
  // Mirror ball: 4 x the closed-form area (inclusion-exclusion, its own cancellation below
  // 2e-12 of a full texel). Angular: nested Gauss-Legendre in Cartesian coordinates, to
  // ~1e-18. Relative 1e-9 for every texel, except that slivers of the rim (below 1 % of a
  // whole texel) are judged against 1e-11 of a whole texel, the references' own floor.
  constexpr double kRelative = 1e-9;
  constexpr double kSliverFloor = 1e-11;
  const int n = 4096;
  for (auto kind : {ProbeKind::angular, ProbeKind::mirrorball}) {
    const ProbeLayout layout(kind, n);
    double worst = 0;
    for (int y : {0, 1, 300, 2047, 2048, 4095}) {
      const std::vector<double> omega = row_omega(layout, y);
      for (int x = 0; x < n; ++x) {
        const LD ref = reference_solid_angle(kind, x, y, n);
        const LD full = probe_texel_solid_angle(kind, n / 2, n / 2, n);  // a whole central texel
        const LD err = std::fabs(omega[static_cast<std::size_t>(x)] - ref);
        const LD allowed = kRelative * ref + kSliverFloor * full;
        worst = std::max(worst, static_cast<double>(err / allowed));
        if (ref == 0) CHECK(omega[static_cast<std::size_t>(x)] == 0.0);
      }
    }
    INFO(layout.name() << ": worst error as a fraction of its bound " << worst);
    CHECK(worst <= 1.0);
  }
}

TEST_CASE("probe solid angle of any rectangle, inside or cut by the rim", "[envmap][probe]") {
  // Whole disk = 4 pi; a quadrant = pi; the inner square of side sqrt(2) for the mirror
  // ball = 4 x 2; and the angular map's cap r <= 1/2 (theta <= pi/2) is a hemisphere.
  for (auto kind : {ProbeKind::angular, ProbeKind::mirrorball}) {
    CHECK(probe_rect_solid_angle(kind, -1, 1, -1, 1) == Approx(shbake::kFourPi).epsilon(1e-14));
    CHECK(probe_rect_solid_angle(kind, -3, 3, -2, 5) == Approx(shbake::kFourPi).epsilon(1e-14));
    CHECK(probe_rect_solid_angle(kind, 0, 1, 0, 1) == Approx(shbake::kPi).epsilon(1e-14));
    CHECK(probe_rect_solid_angle(kind, 1, 2, -1, 1) == 0.0);
  }
  const double h = std::sqrt(0.5);
  CHECK(probe_rect_solid_angle(ProbeKind::mirrorball, -h, h, -h, h) == Approx(8.0).epsilon(1e-14));
  CHECK_THROWS(ProbeLayout(ProbeKind::angular, 0));
}

}  // namespace t_unit_envmap_probe_test
