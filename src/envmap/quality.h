// SPDX-License-Identifier: MIT
// Quality settings: on which grid a map is integrated.
//
//   reference  every texel of the source layout: exact full-resolution integration;
//   auto       the default: the fastest setting that is never slower than reference, on
//              every layout and lmax (resolve_quality; the rule: kDefaultQuality below).
//
// There are no reduced-grid presets. `draft` (a lat-long grid of max(4 (lmax + 1), 64)
// rows for the degrees above 4) and `balanced` (max(12 (lmax + 1), 128) rows) would have to be
// 3 and 1.5 times as fast as reference on every layout at every lmax above 4 to be worth
// their error; measured side by side (bench/bench_tradeoff, docs/performance.md#tradeoff)
// neither is on any layout: on lat-long maps the exact path reads each texel once at about
// the memory bandwidth (row kernel to lmax 4, separable transform above), which downsampling
// must do too, so no grid can be faster there (draft 0.06-0.44x, balanced 0.24-0.93x at
// lmax 8-32); on cubes and mirror balls the per-texel path is O(texels lmax^2) and a grid
// wins only at high lmax (on the cube strips draft 1.28x at lmax 8 and 3.6-5.2x at 16-32,
// balanced 1.06-1.51x). Their
// names are refused with a pointer to what to use (removed_quality_hint).
//
// The reduced grid serves `max_resolution` N, which caps the grid height H at N
// for the degrees above kExactLmax = 4: degrees l <= 4 are always integrated exactly, from
// every source texel (they hold 99.8 % of the clamped-cosine kernel, so irradiance is
// almost entirely these bands). The grid is used only when the source has at least
// kMinReduction times as many texels as the grid has cells (width x height >=
// kMinReduction 2 H^2): a grid that is not much smaller than the map costs more to project
// (a few points per cell) than the map. A grid that would need more than kMaxGridBytes falls
// back to the source texels (exact, streaming). The source is reduced to the grid by
// envmap/downsample.h: total flux exact, and every cell, per channel and sign, a point at
// the flux-weighted centroid of its texels, so compact bright sources stay where they are.
// Its errors on real maps: formats/conventions.md, "Quality".
//
// Minimum height. A grid of H rows carries degrees up to H - 1 at best: the product of two
// functions of degree <= lmax holds azimuthal frequencies up to 2 lmax, which a ring of 2H
// equally spaced cells sums exactly only up to 2H - 1, and in latitude a rule on H rows is
// exact for polynomials of degree 2H - 1 at most (Gauss-Legendre, which no rule on H nodes
// beats). So the 2H x H Gauss-Legendre grid integrates products of band-limited functions
// exactly up to degree H - 1, and no grid of H rows does so for degree H. The reduced grid
// (points at flux centroids, not a quadrature rule: exact for degrees <= 1 only) has the
// same limit: from H = lmax + 1 on, its error falls as (lmax / H)^2 (the bound in
// formats/conventions.md, measured 0.11 of degree 16 at H = 17); below, degrees
// alias, and from H <= lmax / 2 on, the map's mean itself folds into degree lmax (an error
// about 7 times the degree's own size on a band-limited map,
// tests/unit/bake/quality_projection_test.cpp). Hence min_grid_rows(lmax) = lmax + 1:
// a cap below it is refused (check_grid_cap).
#pragma once

#include <cstddef>
#include <string_view>

#include "core/word_table.h"
#include "envmap/layout.h"

namespace shbake::envmap {

enum class Quality { automatic, reference };

struct QualityOptions {
  Quality quality = Quality::reference;
  int max_resolution = 0;  ///< cap on the grid height H; 0 for none
};

/// What the command line and scene manifests use when no quality is given. The rule auto
/// resolves by: the fastest setting that is not slower than reference on the layout at the
/// lmax, where "faster" needs a measured speed-up of at least 1.5 times at every lmax above
/// kExactLmax on every real map of that layout (bench/bench_tradeoff); no reduced grid has
/// one on any layout (see above), so auto resolves to reference everywhere.
inline constexpr Quality kDefaultQuality = Quality::automatic;

/// Degrees integrated exactly at every quality (see above).
inline constexpr int kExactLmax = 4;

/// How many source texels per grid cell the reduced grid needs to be used (see above).
inline constexpr int kMinReduction = 8;

/// Largest reduced grid, its accumulators and the reduced map together (envmap::Downsampler
/// kCellBytes + kReducedTexelBytes, 448 bytes a cell); beyond it the source is integrated as
/// it is. A grid of 396 rows (140 MiB) fits.
inline constexpr std::size_t kMaxGridBytes = std::size_t{160} << 20;

/// The fewest grid rows that carry degree lmax (see "Minimum height" above): lmax + 1.
constexpr int min_grid_rows(int lmax) noexcept { return lmax + 1; }

/// Throws Error(invalid_argument) when options.max_resolution is set, lmax > kExactLmax (a
/// grid is possible) and the cap is below min_grid_rows(lmax): such a grid cannot give the
/// degrees it would be asked for, whatever the map.
void check_grid_cap(const QualityOptions& options, int lmax);

/// Every quality by name, in declaration order: "auto", "reference" (--quality, a manifest's
/// quality, the records).
const WordTable<Quality>& qualities();
std::string_view quality_name(Quality q) noexcept;

/// For a setting this version does not offer ("draft", "balanced"): why, in one clause
/// without a trailing period ("is not offered: ..."), for the caller to follow with what to
/// use instead; empty for any other name.
std::string_view removed_quality_hint(std::string_view name) noexcept;

/// The setting `q` means for `layout` at `lmax` (see kDefaultQuality): automatic becomes
/// reference for every layout and lmax; reference is returned as it is.
Quality resolve_quality(Quality q, const Layout& layout, int lmax) noexcept;

/// The height H of the reduced lat-long grid (width 2 H) to integrate the degrees above
/// kExactLmax of `layout` on at lmax, or 0 when the layout's own texels are integrated
/// (no max_resolution, lmax <= kExactLmax, a map with fewer than kMinReduction texels per
/// cell, or a grid beyond kMaxGridBytes).
int reduced_rows(const Layout& layout, int lmax, const QualityOptions& options) noexcept;

}  // namespace shbake::envmap
