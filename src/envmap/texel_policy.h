// SPDX-License-Identifier: MIT
// What to do with texels that are not finite or are negative, applied strip by strip
// before projection, with counts and the first offending coordinates for the report.
#pragma once

#include <cstdint>
#include <span>
#include <string_view>

#include "core/rgb_layout.h"
#include "core/word_table.h"

namespace shbake::envmap {

enum class NonFinitePolicy {
  error,  ///< refuse the map (default); the report counts them and gives the first one
  zero,   ///< NaN and +-Inf become 0
  clamp,  ///< NaN becomes 0, +Inf the largest float, -Inf the lowest float
};
enum class NegativePolicy {
  keep,   ///< keep negative values (default), counted in the report
  clamp,  ///< replace them by 0
};

struct TexelPolicy {
  NonFinitePolicy nonfinite = NonFinitePolicy::error;
  NegativePolicy negative = NegativePolicy::keep;
};

/// Every policy with its name, in declaration order: the one word list of --nonfinite and
/// --negative, a manifest's nonfinite and negative keys, and the records' fields.
const WordTable<NonFinitePolicy>& nonfinite_policies();
const WordTable<NegativePolicy>& negative_policies();
std::string_view policy_name(NonFinitePolicy p) noexcept;
std::string_view policy_name(NegativePolicy p) noexcept;

struct Coord {
  int x = -1;
  int y = -1;
};

/// Counts over texel values (one per channel value, not per texel).
struct TexelReport {
  std::int64_t nan = 0;
  std::int64_t inf = 0;
  std::int64_t negative = 0;  ///< negative values seen (before any clamp)
  Coord first_nonfinite;
  Coord first_negative;
  std::int64_t nonfinite() const noexcept { return nan + inf; }
};

/// Applies `policy` in place to rows [y0, y0 + rows) of float RGB (3 per texel, in
/// `layout`: core/rgb_layout.h, which only decides the coordinates reported) and adds
/// what it saw to `report`. Never throws: whether non-finite values are an error is the
/// caller's decision, after the whole image was seen (so the count is complete).
/// Equivalent to apply_nonfinite_policy followed by apply_negative_policy.
void apply_texel_policy(std::span<float> rgb, int width, int y0, const TexelPolicy& policy,
                        TexelReport& report, RgbLayout layout = RgbLayout::interleaved) noexcept;

/// The two halves of apply_texel_policy, for callers that convert colours in between:
/// non-finite values are judged on the file's values, negative ones on working-space values
/// (a gamut conversion creates and removes negatives; see formats/conventions.md, Colour).
void apply_nonfinite_policy(std::span<float> rgb, int width, int y0, const TexelPolicy& policy,
                            TexelReport& report, RgbLayout layout = RgbLayout::interleaved) noexcept;
void apply_negative_policy(std::span<float> rgb, int width, int y0, const TexelPolicy& policy,
                           TexelReport& report, RgbLayout layout = RgbLayout::interleaved) noexcept;

}  // namespace shbake::envmap
