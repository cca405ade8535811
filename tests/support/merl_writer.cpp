// SPDX-License-Identifier: MIT
#include "support/merl_writer.h"

#include <cmath>
#include <cstdint>
#include <cstring>

#include "brdf/models.h"

namespace shbake::test {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kScale[3] = {1.0 / 1500.0, 1.15 / 1500.0, 1.66 / 1500.0};

void put_le(std::string& out, const void* p, int bytes) {
  unsigned char b[8];
  std::memcpy(b, p, static_cast<std::size_t>(bytes));
  // The hosts this runs on (x86-64, aarch64 Linux) are little-endian: append as stored.
  out.append(reinterpret_cast<const char*>(b), static_cast<std::size_t>(bytes));
}

}  // namespace

std::array<double, 3> analytic_merl_brdf(Vec3 wi, Vec3 wo) {
  const double d = brdf::lambert(wi, wo, {1.0});
  const double s = brdf::blinn_phong(wi, wo, {30.0, 1.0});
  return {0.5 * d + 0.3 * s, 0.3 * d + 0.3 * s, 0.1 * d + 0.3 * s};
}

HalfDiffDirs from_half_diff(double theta_h, double theta_d, double phi_d) {
  const Vec3 h{std::sin(theta_h), 0.0, std::cos(theta_h)};
  const Vec3 d{std::sin(theta_d) * std::cos(phi_d), std::sin(theta_d) * std::sin(phi_d), std::cos(theta_d)};
  // Undo "turn by -theta_h about y": turn d by +theta_h about y.
  const Vec3 wi{d.x * std::cos(theta_h) + d.z * std::sin(theta_h), d.y,
                -d.x * std::sin(theta_h) + d.z * std::cos(theta_h)};
  const Vec3 wo = 2.0 * dot(wi, h) * h - wi;
  return {wi, wo};
}

double sample_theta_h(double u, int n) { return (u / n) * (u / n) * 0.5 * kPi; }

std::vector<double> make_merl_values(int nh, int nd, int np) {
  const std::size_t n = static_cast<std::size_t>(nh) * nd * np;
  std::vector<double> v(3 * n);
  for (int ih = 0; ih < nh; ++ih) {
    for (int id = 0; id < nd; ++id) {
      for (int ip = 0; ip < np; ++ip) {
        const HalfDiffDirs s = from_half_diff(sample_theta_h(ih, nh), id * 0.5 * kPi / nd, ip * kPi / np);
        const std::size_t at = static_cast<std::size_t>(ip + np * (id + nd * ih));
        const bool valid = s.wi.z > 0.0 && s.wo.z > 0.0;
        const auto f = analytic_merl_brdf(s.wi, s.wo);
        for (int c = 0; c < 3; ++c) v[c * n + at] = valid ? f[static_cast<std::size_t>(c)] / kScale[c] : -1.0;
      }
    }
  }
  return v;
}

std::string merl_bytes(int nh, int nd, int np, const std::vector<double>& values) {
  std::string out;
  const std::int32_t dims[3] = {nh, nd, np};
  for (const auto d : dims) put_le(out, &d, 4);
  for (const double x : values) put_le(out, &x, 8);
  return out;
}

}  // namespace shbake::test
