// SPDX-License-Identifier: MIT
#include "brdf/merl.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/constants.h"
#include "core/error.h"

namespace shbake::brdf {
namespace {

double clamp_unit(double v) noexcept { return std::clamp(v, -1.0, 1.0); }

int clamp_index(double u, int n) noexcept {
  if (!(u > 0.0)) return 0;
  if (u >= n - 1) return n - 1;
  return static_cast<int>(u);
}

struct Coords {
  double h, d, p;  // continuous sample coordinates
};

// The rotations of half_diff_angles with cos/sin of phi_h and theta_h taken from h's
// components (no trigonometric calls but the two angles the table needs), then the
// continuous sample coordinates.
Coords coords(const MerlTable& t, Vec3 wi, Vec3 wo) noexcept {
  const Vec3 h = normalize(wi + wo);
  const double st = std::hypot(h.x, h.y), ct = h.z;
  const double cp = st > 0.0 ? h.x / st : 1.0, sp = st > 0.0 ? h.y / st : 0.0;
  const Vec3 r{wi.x * cp + wi.y * sp, -wi.x * sp + wi.y * cp, wi.z};
  const Vec3 d{r.x * ct - r.z * st, r.y, r.x * st + r.z * ct};
  const double theta_h = std::atan2(st, ct), theta_d = std::acos(clamp_unit(d.z));
  double phi_d = std::atan2(d.y, d.x);
  if (phi_d < 0.0) phi_d += kPi;
  const double uh = theta_h > 0.0 ? t.n_h * std::sqrt(theta_h / (0.5 * kPi)) : 0.0;
  return {uh, theta_d / (0.5 * kPi) * t.n_d, phi_d / kPi * t.n_p};
}

double sample(const MerlTable& t, int c, int ih, int id, int ip) noexcept {
  return std::fmax(0.0, t.raw(c, ih, id, ip));
}

}  // namespace

const WordTable<MerlLookup>& merl_lookups() {
  static const WordTable<MerlLookup> table{{"linear", MerlLookup::linear}, {"reference", MerlLookup::reference}};
  return table;
}

HalfDiff half_diff_angles(Vec3 wi, Vec3 wo) noexcept {
  const Vec3 h = normalize(wi + wo);
  HalfDiff a;
  a.theta_h = std::acos(clamp_unit(h.z));
  a.phi_h = std::atan2(h.y, h.x);
  // w_i turned by -phi_h about z, then by -theta_h about y.
  const double cp = std::cos(a.phi_h), sp = std::sin(a.phi_h);
  const Vec3 t{wi.x * cp + wi.y * sp, -wi.x * sp + wi.y * cp, wi.z};
  const double ct = std::cos(a.theta_h), st = std::sin(a.theta_h);
  const Vec3 d{t.x * ct - t.z * st, t.y, t.x * st + t.z * ct};
  a.theta_d = std::acos(clamp_unit(d.z));
  a.phi_d = std::atan2(d.y, d.x);
  return a;
}

MerlTable merl_table_from_planar(int n_h, int n_d, int n_p, std::span<const double> planar) {
  MerlTable t;
  t.n_h = n_h;
  t.n_d = n_d;
  t.n_p = n_p;
  if (n_h < 1 || n_d < 1 || n_p < 1 || planar.size() != 3 * t.channel_size()) {
    throw Error(ErrorKind::invalid_argument,
                "MERL table: " + std::to_string(planar.size()) + " values for " +
                    std::to_string(n_h) + " x " + std::to_string(n_d) + " x " +
                    std::to_string(n_p) + " x 3 samples");
  }
  const std::size_t n = t.channel_size();
  t.rgb.resize(3 * n);
  for (std::size_t c = 0; c < 3; ++c) {
    for (std::size_t k = 0; k < n; ++k) t.rgb[3 * k + c] = planar[c * n + k];
  }
  return t;
}

std::size_t MerlTable::channel_size() const noexcept {
  return static_cast<std::size_t>(n_h) * static_cast<std::size_t>(n_d) *
         static_cast<std::size_t>(n_p);
}

std::array<double, 3> merl_eval(const MerlTable& t, Vec3 wi, Vec3 wo,
                                MerlLookup lookup) noexcept {
  std::array<double, 3> rgb{0.0, 0.0, 0.0};
  if (!(wi.z > 0.0) || wo.z < 0.0) return rgb;
  const Coords u = coords(t, wi, wo);
  if (lookup == MerlLookup::reference) {
    const int ih = clamp_index(u.h, t.n_h), id = clamp_index(u.d, t.n_d),
              ip = clamp_index(u.p, t.n_p);
    for (int c = 0; c < 3; ++c) rgb[static_cast<std::size_t>(c)] = sample(t, c, ih, id, ip) * kMerlScale[static_cast<std::size_t>(c)];
    return rgb;
  }
  // Multilinear: clamped in h and d, periodic in p (sample n_p is sample 0). Missing
  // corners (negative values) are left out and the weights of the others renormalised.
  const double h = std::clamp(u.h, 0.0, static_cast<double>(t.n_h - 1));
  const double d = std::clamp(u.d, 0.0, static_cast<double>(t.n_d - 1));
  const int h0 = std::min(static_cast<int>(h), std::max(t.n_h - 2, 0));
  const int d0 = std::min(static_cast<int>(d), std::max(t.n_d - 2, 0));
  const int h1 = std::min(h0 + 1, t.n_h - 1), d1 = std::min(d0 + 1, t.n_d - 1);
  const double p = std::clamp(u.p, 0.0, static_cast<double>(t.n_p));
  const int p0 = std::min(static_cast<int>(p), t.n_p - 1);
  const int p1 = (p0 + 1) % t.n_p;
  const double fh = h - h0, fd = d - d0, fp = p - p0;
  const int ih[2] = {h0, h1}, id[2] = {d0, d1}, ip[2] = {p0, p1};
  const double wh[2] = {1.0 - fh, fh}, wd[2] = {1.0 - fd, fd}, wp[2] = {1.0 - fp, fp};
  std::array<double, 3> sum{0.0, 0.0, 0.0}, weight{0.0, 0.0, 0.0};
  for (int a = 0; a < 2; ++a) {
    for (int b = 0; b < 2; ++b) {
      for (int e = 0; e < 2; ++e) {
        const double w = wh[a] * wd[b] * wp[e];
        for (std::size_t c = 0; c < 3; ++c) {
          const double v = t.raw(static_cast<int>(c), ih[a], id[b], ip[e]);
          if (v < 0.0) continue;
          sum[c] += w * v;
          weight[c] += w;
        }
      }
    }
  }
  for (std::size_t c = 0; c < 3; ++c) {
    rgb[c] = weight[c] > 0.0 ? sum[c] / weight[c] * kMerlScale[c] : 0.0;
  }
  return rgb;
}

}  // namespace shbake::brdf
