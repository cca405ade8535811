// SPDX-License-Identifier: MIT
#include "envmap/quality_projection.h"

#include <string>

#include "core/error.h"
#include "envmap/project_reduced.h"

namespace shbake::envmap {

QualityIntegrator::QualityIntegrator(ProjectionMethod requested, const Layout& layout,
                                     const ProjectOptions& options,
                                     const QualityOptions& quality, const std::string& file)
    : layout_(layout), options_(options), quality_(quality) {
  // Validates the request at the whole lmax (and the lmax range) before anything is built.
  const ProjectionMethod method = resolve_projection_method(requested, layout, options, file);
  try {
    check_grid_cap(quality, options.lmax);
  } catch (const Error& e) {
    throw Error(e.kind(), file + ": " + e.what());
  }
  const int rows = reduced_rows(layout, options.lmax, quality);
  if (rows == 0) {
    exact_ = make_integrator(method, layout, options);
    return;
  }
  if (options.lmax > sh::kMaxLmax) {  // as Projector would for the whole lmax
    throw Error(ErrorKind::invalid_argument, "lmax " + std::to_string(options.lmax) +
                                                 " is outside [0, " + std::to_string(sh::kMaxLmax) + "]");
  }
  ProjectOptions low = options;
  low.lmax = kExactLmax;
  const ProjectionMethod low_method = requested == ProjectionMethod::automatic
                                          ? resolve_projection_method(requested, layout, low, file)
                                          : method;
  exact_ = make_integrator(low_method, layout, low);
  reduced_.emplace(layout, rows, options.exec);
}

void QualityIntegrator::add_rows(const Strip& strip) {
  if (reduced_ && strip.layout != RgbLayout::interleaved) {
    throw Error(ErrorKind::internal, "QualityIntegrator: a reduced grid takes interleaved strips");
  }
  exact_->add_rows(strip);
  if (reduced_) reduced_->add_rows(strip);
}

sh::ShCoeffs QualityIntegrator::result() const {
  if (!reduced_) return exact_->result();
  const sh::ShCoeffs low = exact_->result();
  sh::ShCoeffs out = project_reduced(reduced_->finish(), options_);
  for (int i = 0; i < low.size(); ++i) {
    for (int c = 0; c < low.channels(); ++c) out(i, c) = low(i, c);
  }
  return out;
}

ProjectionSummary QualityIntegrator::summary() const {
  ProjectionSummary out;
  out.method = method();
  out.quality = resolve_quality(quality_.quality, layout_, options_.lmax);
  out.reduced = reduced_.has_value();
  out.grid_width = reduced_ ? reduced_->width() : layout_.width();
  out.grid_height = reduced_ ? reduced_->height() : layout_.height();
  out.max_resolution = quality_.max_resolution;
  out.exact_lmax = reduced_ ? kExactLmax : options_.lmax;
  return out;
}

}  // namespace shbake::envmap
