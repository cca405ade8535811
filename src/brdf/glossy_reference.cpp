// SPDX-License-Identifier: MIT
#include "brdf/glossy_reference.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "envmap/direction_grid.h"
#include "envmap/latlong.h"

namespace shbake::brdf {

std::array<double, 3> brute_force_glossy(const brdf::Material& material, const RadianceSamples& samples, Vec3 n,
                                         Vec3 v) {
  const Mat3 w = envmap::tangent_frame(n);
  const Vec3 wo = w * v;
  const int bc = material.channels();
  std::array<double, 3> f{};
  std::array<double, 3> out{};
  for (std::size_t k = 0; k < samples.dirs.size(); ++k) {
    const Vec3 wi = w * samples.dirs[k];
    if (!(wi.z > 0.0)) continue;
    material.eval(wi, wo, std::span<double>(f.data(), static_cast<std::size_t>(bc)));
    const double weight = wi.z * samples.omega[k];
    for (std::size_t c = 0; c < 3; ++c) out[c] += samples.rgb[3 * k + c] * f[bc == 1 ? 0 : c] * weight;
  }
  return out;
}

GlossyCells::GlossyCells(int level) : level_(level) {
  if (level < 0 || level > kMaxGlossyLevel) {
    throw Error(ErrorKind::invalid_argument, "the glossy reference level must be from 0 to " +
                                                 std::to_string(kMaxGlossyLevel) + ", not " + std::to_string(level));
  }
  sums_.assign(static_cast<std::size_t>(columns()) * static_cast<std::size_t>(rows()), {});
}

void GlossyCells::add(std::span<const Vec3> dirs, std::span<const double> omega, std::span<const float> rgb) {
  const int cols = columns(), rws = rows();
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    if (omega[i] == 0.0) continue;
    const envmap::LatLongUv uv = envmap::dir_to_latlong(dirs[i]);
    const int x = std::clamp(static_cast<int>(uv.u * cols), 0, cols - 1);
    const int y = std::clamp(static_cast<int>(uv.v * rws), 0, rws - 1);
    std::array<double, 7>& s = sums_[static_cast<std::size_t>(y) * static_cast<std::size_t>(cols) +
                                     static_cast<std::size_t>(x)];
    for (std::size_t c = 0; c < 3; ++c) s[c] += static_cast<double>(rgb[3 * i + c]) * omega[i];
    s[3] += omega[i];
    s[4] += omega[i] * dirs[i].x;
    s[5] += omega[i] * dirs[i].y;
    s[6] += omega[i] * dirs[i].z;
  }
}

void GlossyCells::finish(const Mat3& frame) {
  for (const std::array<double, 7>& s : sums_) {
    const double len = std::sqrt(s[4] * s[4] + s[5] * s[5] + s[6] * s[6]);
    if (!(s[3] > 0.0) || !(len > 0.0)) continue;
    dirs_.push_back(frame * Vec3{s[4] / len, s[5] / len, s[6] / len});
    omega_.push_back(s[3]);
    for (std::size_t c = 0; c < 3; ++c) rgb_.push_back(s[c] / s[3]);
  }
  std::vector<std::array<double, 7>>().swap(sums_);
}

}  // namespace shbake::brdf
