// SPDX-License-Identifier: MIT
#include "envmap/latlong.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/constants.h"
#include "core/error.h"

namespace shbake::envmap {
namespace {

// cos and sin of pi * t for t in [-1, 1], exact at the multiples of 1/2 so that the
// poles, the equator and the axis directions come out exactly.
struct CosSin {
  double c;
  double s;
};
CosSin cos_sin_pi(double t) noexcept {
  if (t == 0.0) return {1.0, 0.0};
  if (t == 0.5) return {0.0, 1.0};
  if (t == -0.5) return {0.0, -1.0};
  if (t == 1.0) return {-1.0, 0.0};
  if (t == -1.0) return {-1.0, 0.0};
  return {std::cos(kPi * t), std::sin(kPi * t)};
}

}  // namespace

Vec3 latlong_to_dir(double u, double v) noexcept {
  const CosSin lat = cos_sin_pi(0.5 - v);        // latitude = pi (1/2 - v)
  const CosSin lon = cos_sin_pi(2.0 * (0.5 - u));  // longitude = 2 pi (1/2 - u)
  return {lon.s * lat.c, lat.s, lon.c * lat.c};
}

LatLongUv dir_to_latlong(Vec3 d) noexcept {
  const double r = std::hypot(d.x, d.z);
  const double latitude = std::atan2(d.y, r);
  const double longitude = r > 0.0 ? std::atan2(d.x, d.z) : 0.0;
  double u = 0.5 - longitude / kTwoPi;
  if (u >= 1.0) u -= 1.0;
  return {u, 0.5 - latitude / kPi};
}

double latlong_texel_solid_angle(int y, int width, int height) noexcept {
  // cos(pi y / H) - cos(pi (y+1) / H) = 2 sin(pi (2y+1) / (2H)) sin(pi / (2H)):
  // the product form has no cancellation near the poles.
  // sin(pi (2y+1) / (2H)), with the argument folded below pi/2 so that rows near the
  // bottom pole do not lose relative accuracy to the rounding of an argument near pi.
  const double h = static_cast<double>(height);
  const int k = std::min(2 * y + 1, 2 * height - 2 * y - 1);
  const double s_mid = std::sin(kPi * static_cast<double>(k) / (2.0 * h));
  const double s_half = std::sin(kPi / (2.0 * h));
  return (kTwoPi / static_cast<double>(width)) * 2.0 * s_mid * s_half;
}

LatLongLayout::LatLongLayout(int width, int height) : width_(width), height_(height) {
  if (width < 1 || height < 1) {
    throw Error(ErrorKind::invalid_argument,
                "lat-long layout needs a positive size, got " + std::to_string(width) + "x" +
                    std::to_string(height));
  }
  cos_lon_.resize(static_cast<std::size_t>(width));
  sin_lon_.resize(static_cast<std::size_t>(width));
  for (int x = 0; x < width; ++x) {
    const double u = (x + 0.5) / width;
    const CosSin lon = cos_sin_pi(2.0 * (0.5 - u));
    cos_lon_[static_cast<std::size_t>(x)] = lon.c;
    sin_lon_[static_cast<std::size_t>(x)] = lon.s;
  }
}

void LatLongLayout::row_geometry(int y, std::span<Vec3> dirs,
                                 std::span<double> solid_angles) const noexcept {
  const double v = (y + 0.5) / height_;
  const CosSin lat = cos_sin_pi(0.5 - v);
  const double omega = latlong_texel_solid_angle(y, width_, height_);
  for (std::size_t x = 0; x < cos_lon_.size(); ++x) {
    dirs[x] = {sin_lon_[x] * lat.c, lat.s, cos_lon_[x] * lat.c};
    solid_angles[x] = omega;
  }
}

}  // namespace shbake::envmap
