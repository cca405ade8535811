// SPDX-License-Identifier: MIT
#include "envmap/projection_method.h"

#include <optional>
#include <string>

#include "core/axes.h"
#include "core/error.h"
#include "core/rotation.h"
#include "envmap/latlong.h"
#include "envmap/latlong_rows.h"
#include "envmap/latlong_transform.h"
#include "sh/polar_permutation.h"
#include "sh/rotation.h"
#include "sh/rotation_banded.h"

namespace shbake::envmap {
namespace {

bool is_latlong(const Layout& layout) noexcept {
  return dynamic_cast<const LatLongLayout*>(&layout) != nullptr;
}

ProjectOptions with_method(ProjectOptions options, ProjectionMethod method) {
  options.method = method;
  return options;
}

// per-texel, or row-kernel: Projector with the kernel of that name.
class ProjectorIntegrator final : public Integrator {
 public:
  ProjectorIntegrator(const Layout& layout, const ProjectOptions& options,
                      ProjectionMethod method)
      : projector_(layout, with_method(options, method)),
        method_(method) {
    if (method == ProjectionMethod::row_kernel && !projector_.uses_row_kernel()) {
      throw Error(ErrorKind::internal, "make_integrator: the row kernel does not apply here");
    }
  }
  RgbLayout strip_layout() const noexcept override { return projector_.preferred_layout(); }
  void add_rows(const Strip& strip) override { projector_.add_rows(strip); }
  sh::ShCoeffs result() const override { return projector_.result(); }
  std::int64_t texel_count() const override { return projector_.texel_count(); }
  double solid_angle_sum() const override { return projector_.solid_angle_sum(); }
  ProjectionMethod method() const noexcept override { return method_; }
  std::string rotation_method() const override {
    if (method_ == ProjectionMethod::per_texel) return "texel directions";
    return std::string(sh::method_name(sh::RotationMethod::ivanic_ruedenberg));
  }

 private:
  Projector projector_;
  ProjectionMethod method_;
};

class Separable final : public Integrator {
 public:
  Separable(const Layout& layout, const ProjectOptions& options)
      : transform_(layout.width(), layout.height(), options.lmax, {options.exec}),
        frame_(grid_to_frame(options)), polar_(sh::keeps_polar_axis(frame_)),
        exec_(options.exec), width_(layout.width()), height_(layout.height()) {}

  RgbLayout strip_layout() const noexcept override { return RgbLayout::interleaved; }
  void add_rows(const Strip& strip) override {
    transform_.add_rows(strip);
    // Every lat-long texel has a non-zero solid angle; rows are summed in ascending order.
    for (int y = strip.y0; y < strip.y0 + strip.rows; ++y) {
      solid_angle_ += width_ * latlong_texel_solid_angle(y, width_, height_);
    }
    texels_ += std::int64_t{width_} * strip.rows;
  }

  sh::ShCoeffs result() const override {
    sh::ShCoeffs grid = transform_.result();
    if (frame_ == Mat3::identity()) return grid;  // the grid frame itself
    exec_.cancel.check();  // each stage passes over all coefficients: 0.1 s or more at lmax 2800
    if (polar_) return sh::apply_polar_permutation(grid, frame_);
    return sh::rotate_banded(grid, frame_, {exec_});
  }
  std::int64_t texel_count() const override { return texels_; }
  double solid_angle_sum() const override { return solid_angle_; }
  ProjectionMethod method() const noexcept override { return ProjectionMethod::separable; }
  std::string rotation_method() const override {
    return polar_ ? "signed permutation" : std::string(sh::method_name(sh::RotationMethod::zxzxz));
  }

 private:
  LatLongTransform transform_;
  Mat3 frame_;
  bool polar_;
  Exec exec_;
  int width_;
  int height_;
  double solid_angle_ = 0.0;
  std::int64_t texels_ = 0;
};

}  // namespace

Mat3 grid_to_frame(const ProjectOptions& options) {
  const Mat3 grid = axes_matrix(Axes::parse(kGridAxes));
  return options.rotation * axes_matrix(options.axes) * transpose(grid);
}

ProjectionMethod resolve_projection_method(ProjectionMethod requested,
                                           const Layout& layout,
                                           const ProjectOptions& options,
                                           const std::string& file) {
  switch (requested) {
    case ProjectionMethod::per_texel: return requested;
    case ProjectionMethod::separable:
      if (!is_latlong(layout)) {
        throw Error(ErrorKind::invalid_argument,
                    file + ": --method separable needs a lat-long map, the layout is " +
                        std::string(layout.name()) + " (use --method auto or per-texel)");
      }
      return requested;
    case ProjectionMethod::row_kernel:
      if (!is_latlong(layout) || options.lmax > kMaxRowKernelLmax) {
        throw Error(ErrorKind::invalid_argument,
                    file + ": --method row-kernel needs a lat-long map and lmax <= " +
                        std::to_string(kMaxRowKernelLmax) + " (the layout is " +
                        std::string(layout.name()) + ", lmax " + std::to_string(options.lmax) +
                        "; use --method auto)");
      }
      return requested;
    case ProjectionMethod::automatic: break;
  }
  if (is_latlong(layout) && options.lmax <= kMaxRowKernelLmax) {
    return ProjectionMethod::row_kernel;
  }
  if (is_latlong(layout) && options.lmax >= kSeparableMinLmax) {
    return ProjectionMethod::separable;
  }
  return ProjectionMethod::per_texel;
}

std::unique_ptr<Integrator> make_integrator(ProjectionMethod method,
                                               const Layout& layout,
                                               const ProjectOptions& options) {
  switch (method) {
    case ProjectionMethod::separable: return std::make_unique<Separable>(layout, options);
    case ProjectionMethod::per_texel:
    case ProjectionMethod::row_kernel:
      return std::make_unique<ProjectorIntegrator>(layout, options, method);
    case ProjectionMethod::automatic: break;
  }
  throw Error(ErrorKind::internal, "make_integrator: the method must be resolved first");
}

}  // namespace shbake::envmap
