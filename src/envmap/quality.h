// SPDX-License-Identifier: MIT
// Quality settings: on which grid a map is integrated.
//
//   reference  every texel of the source layout: exact full-resolution integration;
//   balanced   a lat-long grid of height H = max(8 (lmax + 1), 128) and width 2 H;
//   draft      a lat-long grid of height H = max(4 (lmax + 1), 64) and width 2 H.
//
// The reduced grid is used only when it has fewer cells than the source has texels
// (2 H^2 < width x height of the layout); a smaller map is integrated as it is, exactly.
// `max_resolution` N caps H at N for every setting (reference included), and a grid that
// would need more than kMaxGridBytes falls back to the source texels (exact, streaming).
// The source is reduced to the grid by envmap/downsample.h: total flux exact, every cell a
// point at the flux-weighted centroid of its texels, so compact bright sources stay where
// they are. Why these heights, and the errors they give on real maps: formats/conventions.md,
// "Quality".
#pragma once

#include <cstddef>
#include <string_view>

#include "envmap/layout.h"

namespace shbake::envmap {

enum class Quality { draft, balanced, reference };

struct QualityOptions {
  Quality quality = Quality::reference;
  int max_resolution = 0;  ///< cap on the grid height H; 0 for none
};

/// What the command line uses when --quality is not given: the fastest setting whose
/// irradiance stays within 0.1 % of the reference on every map in ../shared/hdri
/// (measured by bench/bench_tradeoff; formats/conventions.md, "Quality").
inline constexpr Quality kDefaultQuality = Quality::draft;

/// Heights per degree and minimum heights of the reduced grids (see above).
inline constexpr int kDraftRowsPerDegree = 4;
inline constexpr int kDraftMinRows = 64;
inline constexpr int kBalancedRowsPerDegree = 8;
inline constexpr int kBalancedMinRows = 128;

/// Largest reduced grid (all its accumulators); beyond it the source is integrated as it is.
inline constexpr std::size_t kMaxGridBytes = std::size_t{64} << 20;

/// "draft", "balanced" or "reference".
std::string_view quality_name(Quality q) noexcept;

/// The grid height a setting asks for at lmax, before any cap; 0 for reference (no limit).
int quality_rows(Quality q, int lmax) noexcept;

/// The height H of the reduced lat-long grid (width 2 H) to integrate `layout` on at lmax,
/// or 0 when the layout's own texels are integrated (reference, a map no larger than the
/// grid, or a grid beyond kMaxGridBytes).
int reduced_rows(const Layout& layout, int lmax, const QualityOptions& options) noexcept;

}  // namespace shbake::envmap
