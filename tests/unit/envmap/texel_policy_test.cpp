// SPDX-License-Identifier: MIT
// The texel policies (envmap/texel_policy.h) on a strip with hand-placed NaN, infinities
// and negative values: counts, first coordinates and replaced values against what was
// placed, in interleaved texels and in planar rows (core/rgb_layout.h), which must report
// the same texels, including when a later value of a planar row belongs to an earlier texel.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "core/rgb_layout.h"
#include "envmap/texel_policy.h"

namespace t_unit_envmap_texel_policy_test {

using shbake::RgbLayout;
using shbake::envmap::NegativePolicy;
using shbake::envmap::NonFinitePolicy;
using shbake::envmap::TexelPolicy;
using shbake::envmap::TexelReport;

namespace {

constexpr int kWidth = 5;
constexpr int kRows = 3;
constexpr int kY0 = 7;  // the strip's first image row

struct Value {
  int x, y, c;  // texel (x, strip row y), channel c
  float v;
};

// The strip of 1.0 values with `values` placed, in `layout`.
std::vector<float> strip(RgbLayout layout, const std::vector<Value>& values) {
  std::vector<float> rgb(3 * kWidth * kRows, 1.0f);
  for (const Value& p : values) {
    rgb[static_cast<std::size_t>(3 * kWidth * p.y) +
        shbake::rgb_offset(layout, kWidth, static_cast<std::size_t>(p.x), static_cast<std::size_t>(p.c))] = p.v;
  }
  return rgb;
}

float at(const std::vector<float>& rgb, RgbLayout layout, int x, int y, int c) {
  return rgb[static_cast<std::size_t>(3 * kWidth * y) +
             shbake::rgb_offset(layout, kWidth, static_cast<std::size_t>(x), static_cast<std::size_t>(c))];
}

}  // namespace

TEST_CASE("texel policies report the same texels and values in either layout",
          "[envmap][texel_policy]") {
  const float inf = std::numeric_limits<float>::infinity();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  // Row 1: texel 3's R is +Inf, texel 1's B is NaN (earlier texel, later in a planar row);
  // row 2: texel 4's G is -Inf. Negatives: texel 2's G in row 0 after texel 4's R.
  const std::vector<Value> placed{{3, 1, 0, inf}, {1, 1, 2, nan}, {4, 2, 1, -inf},
                                  {4, 0, 0, -3.0f}, {2, 0, 1, -2.0f}};
  for (RgbLayout layout : {RgbLayout::interleaved, RgbLayout::planar_rows}) {
    INFO(shbake::rgb_layout_name(layout));
    std::vector<float> rgb = strip(layout, placed);
    TexelReport report;
    const TexelPolicy policy{NonFinitePolicy::clamp, NegativePolicy::clamp};
    shbake::envmap::apply_texel_policy(rgb, kWidth, kY0, policy, report, layout);
    CHECK(report.nan == 1);
    CHECK(report.inf == 2);
    // -3, -2, and -Inf clamped to the lowest float before the negative policy sees it.
    CHECK(report.negative == 3);
    CHECK(report.first_nonfinite.x == 1);
    CHECK(report.first_nonfinite.y == kY0 + 1);
    CHECK(report.first_negative.x == 2);
    CHECK(report.first_negative.y == kY0);
    CHECK(at(rgb, layout, 3, 1, 0) == std::numeric_limits<float>::max());
    CHECK(at(rgb, layout, 1, 1, 2) == 0.0f);
    CHECK(at(rgb, layout, 4, 2, 1) == 0.0f);  // lowest float, then clamped to 0
    CHECK(at(rgb, layout, 4, 0, 0) == 0.0f);
    CHECK(at(rgb, layout, 2, 0, 1) == 0.0f);
    CHECK(at(rgb, layout, 0, 0, 0) == 1.0f);
  }
}

TEST_CASE("a first texel from an earlier strip stays the first", "[envmap][texel_policy]") {
  // The next strip of the same file (rows below), and the first strip of the next face
  // file, which starts again at row 0 and here holds an earlier texel of the same row.
  for (RgbLayout layout : {RgbLayout::interleaved, RgbLayout::planar_rows}) {
    for (int next_y0 : {kRows, 0}) {
      INFO(shbake::rgb_layout_name(layout) << ", next strip at row " << next_y0);
      TexelReport report;
      std::vector<float> first = strip(layout, {{4, 2, 2, -1.0f}});
      shbake::envmap::apply_negative_policy(first, kWidth, 0, TexelPolicy{}, report, layout);
      const int row = next_y0 == 0 ? 2 : 0;  // image row 2 (the first's row) or 3
      std::vector<float> second = strip(layout, {{0, row, 0, -1.0f}});
      shbake::envmap::apply_negative_policy(second, kWidth, next_y0, TexelPolicy{}, report, layout);
      CHECK(report.negative == 2);
      CHECK(report.first_negative.x == 4);
      CHECK(report.first_negative.y == 2);
      CHECK(at(second, layout, 0, row, 0) == -1.0f);  // kept (NegativePolicy::keep)
    }
  }
}

}  // namespace t_unit_envmap_texel_policy_test
