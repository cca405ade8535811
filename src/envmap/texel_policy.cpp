// SPDX-License-Identifier: MIT
#include "envmap/texel_policy.h"

#include <cmath>
#include <limits>

namespace shbake::envmap {

std::string_view policy_name(NonFinitePolicy p) noexcept {
  switch (p) {
    case NonFinitePolicy::error: return "error";
    case NonFinitePolicy::zero: return "zero";
    case NonFinitePolicy::clamp: return "clamp";
  }
  return "error";
}

std::string_view policy_name(NegativePolicy p) noexcept {
  switch (p) {
    case NegativePolicy::keep: return "keep";
    case NegativePolicy::clamp: return "clamp";
  }
  return "keep";
}

void apply_nonfinite_policy(std::span<float> rgb, int width, int y0, const TexelPolicy& policy,
                            TexelReport& report) noexcept {
  const auto w = static_cast<std::size_t>(width);
  for (std::size_t i = 0; i < rgb.size(); ++i) {
    float& v = rgb[i];
    if (std::isfinite(v)) continue;
    const auto texel = i / 3;
    if (std::isnan(v)) ++report.nan; else ++report.inf;
    if (report.first_nonfinite.x < 0) {
      report.first_nonfinite = {static_cast<int>(texel % w), y0 + static_cast<int>(texel / w)};
    }
    switch (policy.nonfinite) {
      case NonFinitePolicy::error: break;
      case NonFinitePolicy::zero: v = 0.0f; break;
      case NonFinitePolicy::clamp:
        v = std::isnan(v) ? 0.0f
                          : (v > 0 ? std::numeric_limits<float>::max()
                                   : std::numeric_limits<float>::lowest());
        break;
    }
  }
}

void apply_negative_policy(std::span<float> rgb, int width, int y0, const TexelPolicy& policy,
                           TexelReport& report) noexcept {
  const auto w = static_cast<std::size_t>(width);
  for (std::size_t i = 0; i < rgb.size(); ++i) {
    float& v = rgb[i];
    if (!(v < 0.0f)) continue;
    const auto texel = i / 3;
    ++report.negative;
    if (report.first_negative.x < 0) {
      report.first_negative = {static_cast<int>(texel % w), y0 + static_cast<int>(texel / w)};
    }
    if (policy.negative == NegativePolicy::clamp) v = 0.0f;
  }
}

void apply_texel_policy(std::span<float> rgb, int width, int y0, const TexelPolicy& policy,
                        TexelReport& report) noexcept {
  apply_nonfinite_policy(rgb, width, y0, policy, report);
  apply_negative_policy(rgb, width, y0, policy, report);
}

}  // namespace shbake::envmap
