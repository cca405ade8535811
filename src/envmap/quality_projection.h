// SPDX-License-Identifier: MIT
// The integration stage of bake::project_map at a quality setting (envmap/quality.h), as a
// Integrator:
//
//  * no reduced grid (reference, lmax <= kExactLmax, or a map with too few texels
//    for its grid: reduced_rows == 0): exactly make_integrator(method, layout,
//    options) with the method resolve_projection_method gives for the whole lmax. Nothing
//    else runs, so the coefficients are those of that integrator, byte for byte;
//  * a reduced grid: two consumers of the same strips.
//      - degrees l <= kExactLmax: main's exact integrator at lmax kExactLmax, with the method
//        `requested` resolves to at that lmax (auto: the row kernel for lat-long maps,
//        per-texel for other layouts; an explicit --method as given);
//      - degrees above: Downsampler onto the (2 H) x H lat-long grid, then
//        project_reduced (points at flux-weighted centroids, with their spread).
//    The result takes every coefficient of degree <= kExactLmax from the first, the rest
//    from the second. The reduced grid is not a layout of its own (its cells are points at
//    centroids, not texels at cell centres), so it runs beside the exact integrator rather
//    than between conditioning and integration.
//
// The --method validation is that of resolve_projection_method at the requested lmax,
// whatever the quality (so --method row-kernel above lmax 4 is refused at every quality).
// Rotations: the exact part reaches the frame by its own method (method(),
// rotation_method()); the reduced part always by rotating the cell points' directions.
// Byte-identical results for any thread count either way.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>

#include "envmap/downsample.h"
#include "envmap/project.h"
#include "envmap/projection_method.h"
#include "envmap/quality.h"
#include "sh/coeffs.h"

namespace shbake::envmap {

/// What a projection was planned as, for the output's projection record.
struct ProjectionSummary {
  ProjectionMethod method = ProjectionMethod::per_texel;  ///< of the degrees <= exact_lmax
  Quality quality = Quality::reference;  ///< as auto resolved
  bool reduced = false;                  ///< degrees above exact_lmax on the reduced grid
  int grid_width = 0;                    ///< the grid integrated (the layout's, or reduced)
  int grid_height = 0;
  int max_resolution = 0;                ///< QualityOptions::max_resolution
  int exact_lmax = 0;                    ///< degrees <= this integrated from every texel
};

class QualityIntegrator final : public Integrator {
 public:
  /// `layout` must outlive the integrator; `file` names the map in errors. Throws as
  /// resolve_projection_method and make_integrator do.
  QualityIntegrator(ProjectionMethod requested, const Layout& layout,
                    const ProjectOptions& options, const QualityOptions& quality,
                    const std::string& file);

  /// The exact integrator's layout without a reduced grid; interleaved with one (the
  /// downsampler reads interleaved strips).
  RgbLayout strip_layout() const noexcept override {
    return reduced_ ? RgbLayout::interleaved : exact_->strip_layout();
  }
  void add_rows(const Strip& strip) override;
  sh::ShCoeffs result() const override;
  std::int64_t texel_count() const override { return exact_->texel_count(); }
  double solid_angle_sum() const override { return exact_->solid_angle_sum(); }
  /// The method of the exact part (every degree without a reduced grid).
  ProjectionMethod method() const noexcept override { return exact_->method(); }
  std::string rotation_method() const override { return exact_->rotation_method(); }

  /// Whether degrees above kExactLmax go through the reduced grid.
  bool reduced() const noexcept { return reduced_.has_value(); }

  /// The plan it carries out (method, quality, grid, exact_lmax, max_resolution).
  ProjectionSummary summary() const;

 private:
  const Layout& layout_;
  ProjectOptions options_;
  QualityOptions quality_;
  std::unique_ptr<Integrator> exact_;       // every degree, or degrees <= kExactLmax
  std::optional<Downsampler> reduced_;  // the degrees above kExactLmax
};

}  // namespace shbake::envmap
