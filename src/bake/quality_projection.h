// SPDX-License-Identifier: MIT
// The integration stage of bake::project_map at a quality setting (envmap/quality.h), as a
// envmap::Integrator:
//
//  * no reduced grid (reference, lmax <= envmap::kExactLmax, or a map with too few texels
//    for its grid: envmap::reduced_rows == 0): exactly envmap::make_integrator(method, layout,
//    options) with the method envmap::resolve_projection_method gives for the whole lmax. Nothing
//    else runs, so the coefficients are those of that integrator, byte for byte;
//  * a reduced grid: two consumers of the same strips.
//      - degrees l <= kExactLmax: main's exact integrator at lmax kExactLmax, with the method
//        `requested` resolves to at that lmax (auto: the row kernel for lat-long maps,
//        per-texel for other layouts; an explicit --method as given);
//      - degrees above: envmap::Downsampler onto the (2 H) x H lat-long grid, then
//        envmap::project_reduced (points at flux-weighted centroids, with their spread).
//    The result takes every coefficient of degree <= kExactLmax from the first, the rest
//    from the second. The reduced grid is not a layout of its own (its cells are points at
//    centroids, not texels at cell centres), so it runs beside the exact integrator rather
//    than between conditioning and integration.
//
// The --method validation is that of envmap::resolve_projection_method at the requested lmax,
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

#include "envmap/projection_method.h"
#include "envmap/downsample.h"
#include "envmap/project.h"
#include "envmap/quality.h"
#include "io/coeff_json.h"
#include "sh/coeffs.h"

namespace shbake::bake {

class QualityIntegrator final : public envmap::Integrator {
 public:
  /// `layout` must outlive the integrator; `file` names the map in errors. Throws as
  /// envmap::resolve_projection_method and envmap::make_integrator do.
  QualityIntegrator(envmap::ProjectionMethod requested, const envmap::Layout& layout,
                    const envmap::ProjectOptions& options, const envmap::QualityOptions& quality,
                    const std::string& file);

  /// The exact integrator's layout without a reduced grid; interleaved with one (the
  /// downsampler reads interleaved strips).
  RgbLayout strip_layout() const noexcept override {
    return reduced_ ? RgbLayout::interleaved : exact_->strip_layout();
  }
  void add_rows(int y0, int rows, std::span<const float> rgb,
                RgbLayout layout = RgbLayout::interleaved) override;
  sh::ShCoeffs result() const override;
  std::int64_t texel_count() const override { return exact_->texel_count(); }
  double solid_angle_sum() const override { return exact_->solid_angle_sum(); }
  /// The method of the exact part (every degree without a reduced grid).
  envmap::ProjectionMethod method() const noexcept override { return exact_->method(); }
  std::string rotation_method() const override { return exact_->rotation_method(); }

  /// Whether degrees above kExactLmax go through the reduced grid.
  bool reduced() const noexcept { return reduced_.has_value(); }

  /// Fills the method, quality, grid, exact_lmax and max_resolution fields of `record`.
  void record(io::ProjectionRecord& record) const;

 private:
  const envmap::Layout& layout_;
  envmap::ProjectOptions options_;
  envmap::QualityOptions quality_;
  std::unique_ptr<envmap::Integrator> exact_;       // every degree, or degrees <= kExactLmax
  std::optional<envmap::Downsampler> reduced_;  // the degrees above kExactLmax
};

}  // namespace shbake::bake
