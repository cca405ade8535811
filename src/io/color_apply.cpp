// SPDX-License-Identifier: MIT
// ColorConversion::apply (io/color.h): the texels of a strip through the composed matrix or
// OpenColorIO's CPU processor, in fixed parts spread over threads.
#include <OpenColorIO/OpenColorIO.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "core/error.h"
#include "core/parallel.h"
#include "io/color.h"
#include "io/color_ocio.h"

namespace shbake::io {

namespace {

// working = m * input for every texel, in double, rounded to float once; values beyond the
// float range are saturated and counted.
// n texels whose R, G, B are r[t s], g[t s], b[t s].
std::int64_t apply_matrix(const Mat3& m, float* r, float* g, float* b, std::size_t n,
                          std::size_t s) {
  constexpr double kMax = std::numeric_limits<float>::max();
  const double m00 = m(0, 0), m01 = m(0, 1), m02 = m(0, 2);
  const double m10 = m(1, 0), m11 = m(1, 1), m12 = m(1, 2);
  const double m20 = m(2, 0), m21 = m(2, 1), m22 = m(2, 2);
  std::int64_t saturated = 0;
  auto store = [&](float& out, double v) {
    if (!(std::fabs(v) <= kMax)) {
      v = std::copysign(kMax, v);
      ++saturated;
    }
    out = static_cast<float>(v);
  };
  for (std::size_t t = 0; t < n * s; t += s) {
    const double vr = r[t], vg = g[t], vb = b[t];
    store(r[t], m00 * vr + m01 * vg + m02 * vb);
    store(g[t], m10 * vr + m11 * vg + m12 * vb);
    store(b[t], m20 * vr + m21 * vg + m22 * vb);
  }
  return saturated;
}

// After an OCIO transform: throws for a NaN, saturates infinities (returns how many).
std::int64_t check_ocio_output(std::span<float> values, const ColorSpaceRecord& record) {
  std::int64_t saturated = 0;
  for (float& v : values) {
    if (std::isnan(v)) {
      throw Error(ErrorKind::unsupported,
                  "colour conversion " + record.input + " -> " + record.working +
                      " turned a finite value into NaN; give another --input-colorspace");
    }
    if (std::isinf(v)) {
      v = std::copysign(std::numeric_limits<float>::max(), v);
      ++saturated;
    }
  }
  return saturated;
}

// Texels per part: parts are converted independently, each texel on its own, so the result
// does not depend on how parts are spread over threads.
constexpr std::size_t kPartTexels = 8192;

}  // namespace

std::int64_t ColorConversion::apply(std::span<float> rgb, const Exec& exec) const {
  if (kind_ == Kind::none) return 0;
  const std::size_t texels = rgb.size() / 3;
  const std::size_t parts = (texels + kPartTexels - 1) / kPartTexels;
  std::vector<std::int64_t> saturated(parts, 0);
  parallel_for(exec, parts, [&](std::size_t p) {
    const std::size_t t0 = p * kPartTexels;
    const std::size_t n = std::min(kPartTexels, texels - t0);
    const std::span<float> part = rgb.subspan(3 * t0, 3 * n);
    if (kind_ == Kind::matrix) {
      saturated[p] = apply_matrix(matrix_, part.data(), part.data() + 1, part.data() + 2, n, 3);
      return;
    }
    OCIO::PackedImageDesc desc(part.data(), static_cast<long>(n), 1, 3);
    cpu_->processor->apply(desc);
    saturated[p] = check_ocio_output(part, record_);
  });
  std::int64_t total = 0;
  for (const std::int64_t s : saturated) total += s;
  return total;
}

std::int64_t ColorConversion::apply(std::span<float> rgb, int width, RgbLayout layout,
                                    const Exec& exec) const {
  if (layout == RgbLayout::interleaved) return apply(rgb, exec);
  if (kind_ == Kind::none) return 0;
  // Parts of whole rows, about kPartTexels each.
  const auto w = static_cast<std::size_t>(width);
  const std::size_t rows = rgb.size() / (3 * w);
  const std::size_t part_rows = std::max<std::size_t>(1, kPartTexels / w);
  const std::size_t parts = (rows + part_rows - 1) / part_rows;
  std::vector<std::int64_t> saturated(parts, 0);
  parallel_for(exec, parts, [&](std::size_t p) {
    const std::size_t r0 = p * part_rows, n = std::min(part_rows, rows - r0);
    const std::span<float> part = rgb.subspan(3 * w * r0, 3 * w * n);
    if (kind_ == Kind::matrix) {
      for (std::size_t y = 0; y < n; ++y) {
        float* r = part.data() + 3 * w * y;
        saturated[p] += apply_matrix(matrix_, r, r + w, r + 2 * w, w, 1);
      }
      return;
    }
    float* r = part.data();
    OCIO::PlanarImageDesc desc(r, r + w, r + 2 * w, nullptr, static_cast<long>(w),
                               static_cast<long>(n), OCIO::BIT_DEPTH_F32, sizeof(float),
                               static_cast<std::ptrdiff_t>(3 * w * sizeof(float)));
    cpu_->processor->apply(desc);
    saturated[p] = check_ocio_output(part, record_);
  });
  std::int64_t total = 0;
  for (const std::int64_t s : saturated) total += s;
  return total;
}

}  // namespace shbake::io
