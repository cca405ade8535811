// SPDX-License-Identifier: MIT
// The projection stage of bake::project_map at a quality setting (envmap/quality.h): the
// source's own texels through envmap::Projector (reference, lmax <= kExactLmax, or a map no
// larger than the grid); or, for draft, balanced or a --max-resolution cap, an exact
// envmap::Projector at lmax kExactLmax for degrees 0..4 and envmap::Downsampler followed by
// envmap::project_reduced for the degrees above, both fed the same strips. Same streaming
// interface as envmap::Projector; byte-identical results for any thread count either way.
#pragma once

#include <cstdint>
#include <optional>
#include <span>

#include "envmap/downsample.h"
#include "envmap/project.h"
#include "envmap/quality.h"
#include "io/coeff_json.h"
#include "sh/coeffs.h"

namespace shbake::bake {

class MapProjector {
 public:
  /// `layout` must outlive the projector. Throws as envmap::Projector does.
  MapProjector(const envmap::Layout& layout, const envmap::ProjectOptions& options,
               const envmap::QualityOptions& quality);

  /// As envmap::Projector::add_rows.
  void add_rows(int y0, int rows, std::span<const float> rgb);

  /// The coefficients (3 channels). Throws Error(internal) until every row was added.
  sh::ShCoeffs result() const;

  /// Source texels with non-zero solid angle seen so far, and the sum of their solid angles.
  std::int64_t texel_count() const noexcept;
  double solid_angle_sum() const noexcept;

  /// Fills the quality, grid, exact_lmax and max_resolution fields of `record`.
  void record(io::ProjectionRecord& record) const;

 private:
  const envmap::Layout& layout_;
  envmap::ProjectOptions options_;
  envmap::QualityOptions quality_;
  std::optional<envmap::Projector> full_;     // every degree, or degrees <= kExactLmax
  std::optional<envmap::Downsampler> reduced_;  // the degrees above kExactLmax
};

}  // namespace shbake::bake
