// SPDX-License-Identifier: MIT
#include "bake/irradiance_check.h"

#include <algorithm>
#include <cmath>

#include "bake/verify.h"
#include "core/error.h"
#include "sh/basis.h"
#include "sh/evaluate.h"

namespace shbake::bake {
namespace {

constexpr std::size_t kNormalPart = 64;  // normals per part of the parallel evaluation

int ceil_div(int a, int b) { return (a + b - 1) / b; }

}  // namespace

BlockSums::BlockSums(const envmap::Layout& layout, int max_blocks, const std::array<double, 3>& weights)
    : block_(1), weights_(weights) {
  if (max_blocks < 1) throw Error(ErrorKind::internal, "BlockSums: max_blocks must be at least 1");
  const int w = layout.width(), h = layout.height();
  while (static_cast<std::int64_t>(ceil_div(w, block_)) * ceil_div(h, block_) > max_blocks) ++block_;
  columns_ = ceil_div(w, block_);
  moments_.assign(static_cast<std::size_t>(columns_) * static_cast<std::size_t>(ceil_div(h, block_)), Vec3{});
  dirs_.resize(static_cast<std::size_t>(w));
  omega_.resize(static_cast<std::size_t>(w));
}

void BlockSums::add_rows(const envmap::Layout& layout, int y0, int rows, std::span<const float> rgb,
                         RgbLayout texels) {
  const int w = layout.width();
  const auto uw = static_cast<std::size_t>(w);
  const std::size_t stride = rgb_offset(texels, uw, 0, 1);  // from one channel to the next
  const double wr = weights_[0], wg = weights_[1], wb = weights_[2];
  for (int r = 0; r < rows; ++r) {
    const int y = y0 + r;
    layout.row_geometry(y, dirs_, omega_);
    const float* px = &rgb[static_cast<std::size_t>(r) * uw * 3];
    Vec3* moments = &moments_[static_cast<std::size_t>(y / block_) * static_cast<std::size_t>(columns_)];
    const auto term = [&](std::size_t x) {
      const float* p = px + rgb_offset(texels, uw, x, 0);
      const double l = wr * static_cast<double>(p[0]) + wg * static_cast<double>(p[stride]) +
                       wb * static_cast<double>(p[2 * stride]);
      return (l * omega_[x]) * dirs_[x];
    };
    for (int x0 = 0, column = 0; x0 < w; x0 += block_, ++column) {
      // The block's part of the row in registers, added once (texels with zero solid angle
      // add zero).
      Vec3 sum{};
      const auto x1 = static_cast<std::size_t>(std::min(w, x0 + block_));
      for (auto x = static_cast<std::size_t>(x0); x < x1; ++x) sum = sum + term(x);
      moments[column] = moments[column] + sum;
    }
  }
}

double BlockSums::irradiance(Vec3 n) const noexcept {
  double e = 0.0;
  for (const Vec3& m : moments_) e += std::max(0.0, dot(n, m));
  return e;
}

io::ErrorEstimateRecord check_irradiance(const BlockSums& map, const sh::ShCoeffs& irradiance,
                                         std::span<const io::LightRecord> lights, const Axes& frame,
                                         const std::vector<double>& minimum, const ErrorCheckOptions& options,
                                         const Exec& exec) {
  if (irradiance.channels() != 3) throw Error(ErrorKind::internal, "check_irradiance: R, G, B expected");
  const std::array<double, 3>& w = options.luminance_weights;
  // The luminance of the SH and of the lights.
  sh::ShCoeffs y(irradiance.lmax(), 1);
  for (int i = 0; i < y.size(); ++i) {
    y(i, 0) = w[0] * irradiance(i, 0) + w[1] * irradiance(i, 1) + w[2] * irradiance(i, 2);
  }
  const std::vector<Vec3> normals = fibonacci_sphere(options.normals);
  std::vector<double> ref(normals.size()), got(normals.size());
  const sh::Basis basis(y.lmax());
  parallel_for(exec, (normals.size() + kNormalPart - 1) / kNormalPart, [&](std::size_t part) {
    const std::size_t begin = part * kNormalPart;
    const std::size_t end = std::min(normals.size(), begin + kNormalPart);
    std::vector<Vec3> framed;
    for (std::size_t k = begin; k < end; ++k) framed.push_back(frame.apply(normals[k]));
    // The part's normals at once (the same bits as one at a time, sh/evaluate.h).
    sh::evaluate(y, basis, framed, std::span(got).subspan(begin, end - begin));
    for (std::size_t k = begin; k < end; ++k) {
      ref[k] = map.irradiance(normals[k]);
      const Vec3 n = framed[k - begin];
      for (const io::LightRecord& l : lights) {
        const double cosine = dot(n, l.direction);
        if (cosine <= 0.0) continue;
        got[k] += (w[0] * l.irradiance[0] + w[1] * l.irradiance[1] + w[2] * l.irradiance[2]) * cosine;
      }
    }
  });
  io::ErrorEstimateRecord out;
  out.normals = options.normals;
  out.blocks = static_cast<std::int64_t>(map.blocks());
  out.block_size = map.block_size();
  out.relative_floor = kRelativeFloor;
  out.luminance_weights = w;
  out.threshold = options.threshold;
  out.minimum = minimum;
  const double peak = *std::max_element(ref.begin(), ref.end());
  double sum = 0.0;
  for (std::size_t k = 0; k < normals.size(); ++k) {
    const double diff = std::fabs(got[k] - ref[k]);
    const double denom = std::max(ref[k], kRelativeFloor * peak);
    const double rel = denom > 0.0 ? diff / denom : diff;
    sum += rel;
    out.max_relative = std::max(out.max_relative, rel);
    if (peak > 0.0) out.max_over_peak = std::max(out.max_over_peak, diff / peak);
  }
  out.mean_relative = sum / static_cast<double>(normals.size());
  const bool negative = std::any_of(minimum.begin(), minimum.end(), [](double v) { return v < 0.0; });
  out.misleads = out.mean_relative > options.threshold || negative;
  return out;
}

}  // namespace shbake::bake
