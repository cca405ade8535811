// SPDX-License-Identifier: MIT
#include "envmap/project_reduced.h"

#include <algorithm>
#include <vector>

#include "sh/basis.h"

namespace shbake::envmap {
namespace {

constexpr std::size_t kLaneMemoryBudget = std::size_t{64} << 20;  // bytes over all lanes
constexpr int kMaxLanes = 64;

int lanes_for(int lmax) {
  // Each lane holds an accumulator and a row partial: 2 * 3 doubles per coefficient.
  const auto per_lane = static_cast<std::size_t>(sh::num_coeffs(lmax)) * 3 * 2 * sizeof(double);
  return static_cast<int>(std::clamp<std::size_t>(kLaneMemoryBudget / per_lane, 1, kMaxLanes));
}

}  // namespace

sh::ShCoeffs project_reduced(const ReducedMap& map, const ProjectOptions& options) {
  const sh::Basis basis(options.lmax);
  const bool rotate = !(options.rotation == Mat3::identity());
  const auto n = static_cast<std::size_t>(basis.size());
  const int p = lanes_for(options.lmax);
  std::vector<std::vector<double>> lanes(static_cast<std::size_t>(p));
  const auto w = static_cast<std::size_t>(map.width);
  parallel_for(options.exec, static_cast<std::size_t>(p), [&](std::size_t k) {
    std::vector<double>& acc = lanes[k];
    acc.assign(n * 3, 0.0);
    std::vector<double> y(n);
    std::vector<double> row(n * 3);
    for (int r = static_cast<int>(k); r < map.height; r += p) {
      std::fill(row.begin(), row.end(), 0.0);
      for (std::size_t x = 0; x < w; ++x) {
        const ReducedTexel& t = map.texels[static_cast<std::size_t>(r) * w + x];
        if (t.solid_angle == 0.0) continue;
        const Vec3 d = options.axes.apply(t.dir);
        basis.eval(rotate ? options.rotation * d : d, y);
        for (std::size_t i = 0; i < n; ++i) {
          row[3 * i] += t.flux[0] * y[i];
          row[3 * i + 1] += t.flux[1] * y[i];
          row[3 * i + 2] += t.flux[2] * y[i];
        }
      }
      for (std::size_t i = 0; i < row.size(); ++i) acc[i] += row[i];
    }
  });
  sh::ShCoeffs out(options.lmax, 3);
  auto data = out.data();
  for (const std::vector<double>& acc : lanes) {
    for (std::size_t i = 0; i < acc.size(); ++i) data[i] += acc[i];
  }
  return out;
}

}  // namespace shbake::envmap
