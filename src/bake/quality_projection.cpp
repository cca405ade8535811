// SPDX-License-Identifier: MIT
#include "bake/quality_projection.h"

#include <string>

#include "core/error.h"
#include "envmap/project_reduced.h"

namespace shbake::bake {

MapProjector::MapProjector(const envmap::Layout& layout, const envmap::ProjectOptions& options,
                           const envmap::QualityOptions& quality)
    : layout_(layout), options_(options), quality_(quality) {
  const int rows = envmap::reduced_rows(layout, options.lmax, quality);
  if (rows > 0) {
    if (options.lmax < 0 || options.lmax > sh::kMaxLmax) {
      throw Error(ErrorKind::invalid_argument,
                  "lmax " + std::to_string(options.lmax) + " is outside [0, " +
                      std::to_string(sh::kMaxLmax) + "]");
    }
    reduced_.emplace(layout, rows, options.exec);
    envmap::ProjectOptions low = options;
    low.lmax = envmap::kExactLmax;
    full_.emplace(layout, low);
  } else {
    full_.emplace(layout, options);
  }
}

void MapProjector::add_rows(int y0, int rows, std::span<const float> rgb) {
  full_->add_rows(y0, rows, rgb);
  if (reduced_) reduced_->add_rows(y0, rows, rgb);
}

sh::ShCoeffs MapProjector::result() const {
  if (!reduced_) return full_->result();
  sh::ShCoeffs out = envmap::project_reduced(reduced_->finish(), options_);
  const sh::ShCoeffs low = full_->result();
  for (int i = 0; i < low.size(); ++i) {
    for (int c = 0; c < low.channels(); ++c) out(i, c) = low(i, c);
  }
  return out;
}

std::int64_t MapProjector::texel_count() const noexcept { return full_->texel_count(); }

double MapProjector::solid_angle_sum() const noexcept { return full_->solid_angle_sum(); }

void MapProjector::record(io::ProjectionRecord& record) const {
  record.quality = std::string(envmap::quality_name(quality_.quality));
  record.grid = reduced_ ? "latlong" : "source";
  record.grid_width = reduced_ ? reduced_->width() : layout_.width();
  record.grid_height = reduced_ ? reduced_->height() : layout_.height();
  record.max_resolution = quality_.max_resolution;
  record.exact_lmax = reduced_ ? envmap::kExactLmax : options_.lmax;
}

}  // namespace shbake::bake
