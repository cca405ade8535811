// SPDX-License-Identifier: MIT
#include "envmap/quality.h"

#include <algorithm>
#include <cstdint>
#include <string>

#include "core/error.h"
#include "envmap/downsample.h"

namespace shbake::envmap {

const WordTable<Quality>& qualities() {
  static const WordTable<Quality> table{{"auto", Quality::automatic}, {"reference", Quality::reference}};
  return table;
}

std::string_view quality_name(Quality q) noexcept { return word_of(qualities(), q); }

std::string_view removed_quality_hint(std::string_view name) noexcept {
  if (name == "draft") return "is not offered: on no layout is its grid 3 times as fast as reference at every lmax";
  if (name == "balanced") {
    return "is not offered: on no layout is its grid 1.5 times as fast as reference at every lmax";
  }
  return {};
}

Quality resolve_quality(Quality q, const Layout& /*layout*/, int /*lmax*/) noexcept {
  // No reduced-grid setting is faster than reference on any layout (quality.h).
  return q == Quality::automatic ? Quality::reference : q;
}

void check_grid_cap(const QualityOptions& options, int lmax) {
  if (options.max_resolution <= 0 || lmax <= kExactLmax || options.max_resolution >= min_grid_rows(lmax)) return;
  throw Error(ErrorKind::invalid_argument,
              "max_resolution " + std::to_string(options.max_resolution) + " is too coarse for lmax " +
                  std::to_string(lmax) + ": a lat-long grid of H rows carries degrees up to H - 1 only, so lmax " +
                  std::to_string(lmax) + " needs at least " + std::to_string(min_grid_rows(lmax)) +
                  " rows (or no cap)");
}

int reduced_rows(const Layout& layout, int lmax, const QualityOptions& options) noexcept {
  if (lmax <= kExactLmax) return 0;
  int rows = options.max_resolution;
  if (rows <= 0) return 0;
  rows = std::min(rows, 1 << 20);  // the largest grid a Downsampler accepts
  const auto cells = std::int64_t{2} * rows * rows;
  const auto texels = std::int64_t{layout.width()} * layout.height();
  if (cells * kMinReduction > texels) return 0;
  const std::size_t cell_bytes = Downsampler::kCellBytes + Downsampler::kReducedTexelBytes;
  if (static_cast<std::size_t>(cells) * cell_bytes > kMaxGridBytes) return 0;
  return rows;
}

}  // namespace shbake::envmap
