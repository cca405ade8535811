// SPDX-License-Identifier: MIT
#include "bake/quality_projection.h"

#include <string>

#include "core/error.h"
#include "envmap/project_reduced.h"

namespace shbake::bake {

QualityIntegrator::QualityIntegrator(envmap::ProjectionMethod requested, const envmap::Layout& layout,
                                     const envmap::ProjectOptions& options,
                                     const envmap::QualityOptions& quality, const std::string& file)
    : layout_(layout), options_(options), quality_(quality) {
  // Validates the request at the whole lmax (and the lmax range) before anything is built.
  const envmap::ProjectionMethod method = envmap::resolve_projection_method(requested, layout, options, file);
  try {
    envmap::check_grid_cap(quality, options.lmax);
  } catch (const Error& e) {
    throw Error(e.kind(), file + ": " + e.what());
  }
  const int rows = envmap::reduced_rows(layout, options.lmax, quality);
  if (rows == 0) {
    exact_ = envmap::make_integrator(method, layout, options);
    return;
  }
  if (options.lmax > sh::kMaxLmax) {  // as envmap::Projector would for the whole lmax
    throw Error(ErrorKind::invalid_argument, "lmax " + std::to_string(options.lmax) +
                                                 " is outside [0, " + std::to_string(sh::kMaxLmax) + "]");
  }
  envmap::ProjectOptions low = options;
  low.lmax = envmap::kExactLmax;
  const envmap::ProjectionMethod low_method = requested == envmap::ProjectionMethod::automatic
                                          ? envmap::resolve_projection_method(requested, layout, low, file)
                                          : method;
  exact_ = envmap::make_integrator(low_method, layout, low);
  reduced_.emplace(layout, rows, options.exec);
}

void QualityIntegrator::add_rows(int y0, int rows, std::span<const float> rgb, RgbLayout layout) {
  if (reduced_ && layout != RgbLayout::interleaved) {
    throw Error(ErrorKind::internal, "QualityIntegrator: a reduced grid takes interleaved strips");
  }
  exact_->add_rows(y0, rows, rgb, layout);
  if (reduced_) reduced_->add_rows(y0, rows, rgb);
}

sh::ShCoeffs QualityIntegrator::result() const {
  if (!reduced_) return exact_->result();
  const sh::ShCoeffs low = exact_->result();
  sh::ShCoeffs out = envmap::project_reduced(reduced_->finish(), options_);
  for (int i = 0; i < low.size(); ++i) {
    for (int c = 0; c < low.channels(); ++c) out(i, c) = low(i, c);
  }
  return out;
}

void QualityIntegrator::record(io::ProjectionRecord& record) const {
  record.method = std::string(envmap::projection_method_name(method()));
  record.quality = std::string(envmap::quality_name(envmap::resolve_quality(quality_.quality, layout_, options_.lmax)));
  record.grid = reduced_ ? "latlong" : "source";
  record.grid_width = reduced_ ? reduced_->width() : layout_.width();
  record.grid_height = reduced_ ? reduced_->height() : layout_.height();
  record.max_resolution = quality_.max_resolution;
  record.exact_lmax = reduced_ ? envmap::kExactLmax : options_.lmax;
}

}  // namespace shbake::bake
