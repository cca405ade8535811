// SPDX-License-Identifier: MIT
#include "envmap/texel_policy.h"

#include <cmath>
#include <limits>

namespace shbake::envmap {

const WordTable<NonFinitePolicy>& nonfinite_policies() {
  static const WordTable<NonFinitePolicy> table{
      {"error", NonFinitePolicy::error}, {"zero", NonFinitePolicy::zero}, {"clamp", NonFinitePolicy::clamp}};
  return table;
}

const WordTable<NegativePolicy>& negative_policies() {
  static const WordTable<NegativePolicy> table{{"keep", NegativePolicy::keep}, {"clamp", NegativePolicy::clamp}};
  return table;
}

std::string_view policy_name(NonFinitePolicy p) noexcept {
  return nonfinite_policies()[static_cast<std::size_t>(p)].first;
}

std::string_view policy_name(NegativePolicy p) noexcept {
  return negative_policies()[static_cast<std::size_t>(p)].first;
}

namespace {

// Records the texel of the value at index i of a strip starting at row y0 in `first`
// unless an earlier texel of this strip (in row-major order) is there: in planar rows a
// later value of a row can belong to an earlier texel, so the first is the same in both
// layouts. A first from an earlier call (`earlier`) stays: strips arrive in order, and
// the strips of the next face file start again at row 0.
void note_first(Coord& first, bool earlier, std::size_t i, std::size_t w, int y0,
                RgbLayout layout) noexcept {
  if (earlier) return;
  const Coord c{static_cast<int>(rgb_texel(layout, w, i % (3 * w))),
                y0 + static_cast<int>(i / (3 * w))};
  if (first.x < 0 || (c.y == first.y && c.x < first.x)) first = c;
}

}  // namespace

void apply_nonfinite_policy(std::span<float> rgb, int width, int y0, const TexelPolicy& policy,
                            TexelReport& report, RgbLayout layout) noexcept {
  const auto w = static_cast<std::size_t>(width);
  const bool earlier = report.first_nonfinite.x >= 0;
  for (std::size_t i = 0; i < rgb.size(); ++i) {
    float& v = rgb[i];
    if (std::isfinite(v)) continue;
    if (std::isnan(v)) ++report.nan; else ++report.inf;
    note_first(report.first_nonfinite, earlier, i, w, y0, layout);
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
                           TexelReport& report, RgbLayout layout) noexcept {
  const auto w = static_cast<std::size_t>(width);
  const bool earlier = report.first_negative.x >= 0;
  for (std::size_t i = 0; i < rgb.size(); ++i) {
    float& v = rgb[i];
    if (!(v < 0.0f)) continue;
    ++report.negative;
    note_first(report.first_negative, earlier, i, w, y0, layout);
    if (policy.negative == NegativePolicy::clamp) v = 0.0f;
  }
}

void apply_texel_policy(std::span<float> rgb, int width, int y0, const TexelPolicy& policy,
                        TexelReport& report, RgbLayout layout) noexcept {
  apply_nonfinite_policy(rgb, width, y0, policy, report, layout);
  apply_negative_policy(rgb, width, y0, policy, report, layout);
}

}  // namespace shbake::envmap
