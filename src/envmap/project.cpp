// SPDX-License-Identifier: MIT
#include "envmap/project.h"

#include <algorithm>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/rotation.h"
#include "envmap/latlong.h"
#include "envmap/latlong_rows.h"

namespace shbake::envmap {
namespace {

constexpr std::size_t kLaneMemoryBudget = std::size_t{64} << 20;  // bytes over all lanes
constexpr int kMaxLanes = 64;

}  // namespace

struct Projector::Lane {
  std::vector<double> acc;  // num_coeffs * 3, index-major
  std::int64_t texels = 0;
  double solid_angle = 0.0;
};

const WordTable<ProjectionMethod>& projection_methods() {
  static const WordTable<ProjectionMethod> table{{"auto", ProjectionMethod::automatic},
                                                 {"per-texel", ProjectionMethod::per_texel},
                                                 {"separable", ProjectionMethod::separable},
                                                 {"row-kernel", ProjectionMethod::row_kernel}};
  return table;
}

std::string_view projection_method_name(ProjectionMethod method) noexcept {
  return word_of(projection_methods(), method);
}

int Projector::lane_count(int lmax) noexcept {
  const auto n = static_cast<std::size_t>(sh::num_coeffs(std::max(lmax, 0)));
  // Each lane holds an accumulator and, while it runs, a row partial: 2 * 3 doubles per coeff.
  const std::size_t per_lane = n * 3 * 2 * sizeof(double);
  const std::size_t fit = kLaneMemoryBudget / per_lane;
  return static_cast<int>(std::clamp<std::size_t>(fit, 1, kMaxLanes));
}

Projector::Projector(const Layout& layout, const ProjectOptions& options)
    : layout_(layout), options_(options), basis_(options.lmax),
      rotate_(!(options.rotation == Mat3::identity())), lane_count_(lane_count(options.lmax)) {
  lanes_ = std::make_unique<Lane[]>(static_cast<std::size_t>(lane_count_));
  const auto n = static_cast<std::size_t>(basis_.size()) * 3;
  for (int k = 0; k < lane_count_; ++k) lanes_[static_cast<std::size_t>(k)].acc.assign(n, 0.0);
  const auto* latlong = dynamic_cast<const LatLongLayout*>(&layout);
  const bool row_kernel = options.method == ProjectionMethod::automatic || options.method == ProjectionMethod::row_kernel;
  if (latlong != nullptr && row_kernel && options.lmax <= kMaxRowKernelLmax) {
    Mat3 frame = axes_matrix(options.axes);
    if (rotate_) frame = options.rotation * frame;
    row_kernel_ = std::make_unique<LatLongRowKernel>(latlong->width(), latlong->height(),
                                                     options.lmax, frame);
  }
}

std::string Projector::kernel_name() const {
  if (!row_kernel_) return "per-texel";
  return "latlong-rows (" + std::string(row_kernel_->isa_name()) + ")";
}

Projector::~Projector() = default;

void Projector::add_kernel_rows(Lane& lane, int first, int y0, int end, std::span<const float> rgb,
                                RgbLayout layout) const {
  const int width = layout_.width();
  const int p = lane_count_;
  const auto n = static_cast<std::size_t>(basis_.size());
  const auto w = static_cast<std::size_t>(width);
  // Same lanes and row order as add_texel_rows, in the kernel's grid frame (see result());
  // the solid angle is counted per row (W dOmega).
  LatLongRowKernel::Scratch scratch;
  std::vector<double> row(n * 3);
  const auto strip_row = [&](int r) {
    return rgb.subspan(static_cast<std::size_t>(r - y0) * w * 3, w * 3);
  };
  // The lane's rows go to the kernel two at a time (add_rows), each pair prefetching
  // the next pair; each row's result is added to the lane on its own, in row order.
  std::vector<double> second(n * 3);
  const auto next_of = [&](int r) {
    return r < end ? strip_row(r) : std::span<const float>{};
  };
  for (int yy = first; yy < end; yy += 2 * p) {
    std::fill(row.begin(), row.end(), 0.0);
    std::fill(second.begin(), second.end(), 0.0);
    const bool pair = yy + p < end;
    const LatLongRowKernel::Row pending[2] = {
        {yy, strip_row(yy), row, next_of(yy + 2 * p)},
        {yy + p, pair ? strip_row(yy + p) : std::span<const float>{}, second,
         next_of(yy + 3 * p)}};
    row_kernel_->add_rows({pending, pair ? std::size_t{2} : std::size_t{1}}, scratch, layout);
    for (int r = 0; r < (pair ? 2 : 1); ++r) {
      const int y = yy + r * p;
      lane.texels += width;
      lane.solid_angle += static_cast<double>(width) * row_kernel_->row_solid_angle(y);
      const std::vector<double>& result = r == 0 ? row : second;
      for (std::size_t i = 0; i < result.size(); ++i) lane.acc[i] += result[i];
    }
  }
}

void Projector::add_texel_rows(Lane& lane, int first, int y0, int end, std::span<const float> rgb,
                               RgbLayout layout) const {
  const int p = lane_count_;
  const auto n = static_cast<std::size_t>(basis_.size());
  const auto w = static_cast<std::size_t>(layout_.width());
  std::vector<Vec3> dirs(w);
  std::vector<double> omega(w);
  std::vector<double> y(n);
  std::vector<double> row(n * 3);
  // A texel is 4 n multiply-adds: at lmax 1000 a row is seconds of work, so the stop
  // request is polled per texel (core/cancel.h), not only per lane.
  CancelPoll poll(options_.exec.cancel, 4 * n);
  for (int yy = first; yy < end; yy += p) {
    layout_.row_geometry(yy, dirs, omega);
    std::fill(row.begin(), row.end(), 0.0);
    const float* px = rgb.data() + static_cast<std::size_t>(yy - y0) * w * 3;
    // Texel x's value of channel c at px[x ts + c cs] (core/rgb_layout.h).
    const std::size_t ts = rgb_offset(layout, w, 1, 0), cs = rgb_offset(layout, w, 0, 1);
    for (std::size_t x = 0; x < w; ++x) {
      poll.step();
      const double dw = omega[x];
      if (dw == 0.0) continue;
      const Vec3 d = options_.axes.apply(dirs[x]);
      basis_.eval(rotate_ ? options_.rotation * d : d, y);
      const double r = dw * static_cast<double>(px[x * ts]);
      const double g = dw * static_cast<double>(px[x * ts + cs]);
      const double b = dw * static_cast<double>(px[x * ts + 2 * cs]);
      for (std::size_t i = 0; i < n; ++i) {
        row[3 * i] += r * y[i];
        row[3 * i + 1] += g * y[i];
        row[3 * i + 2] += b * y[i];
      }
      lane.texels += 1;
      lane.solid_angle += dw;
    }
    for (std::size_t i = 0; i < row.size(); ++i) lane.acc[i] += row[i];
  }
}

void Projector::add_rows(const Strip& strip) {
  const int y0 = strip.y0, rows = strip.rows;
  const std::span<const float> rgb = strip.rgb;
  const RgbLayout layout = strip.layout;
  const int width = layout_.width();
  if (y0 != next_row_ || rows < 1 || y0 + rows > layout_.height() ||
      rgb.size() != static_cast<std::size_t>(3) * static_cast<std::size_t>(width) *
                        static_cast<std::size_t>(rows)) {
    throw Error(ErrorKind::internal, "Projector::add_rows: strip at row " + std::to_string(y0) +
                                         " does not follow row " + std::to_string(next_row_));
  }
  parallel_for(options_.exec, static_cast<std::size_t>(lane_count_), [&](std::size_t k) {
    const int p = lane_count_;
    // First row of this strip that belongs to lane k (rows y with y mod P == k).
    const int first = y0 + static_cast<int>((static_cast<int>(k) - y0 % p + p) % p);
    if (row_kernel_) {
      add_kernel_rows(lanes_[k], first, y0, y0 + rows, rgb, layout);
    } else {
      add_texel_rows(lanes_[k], first, y0, y0 + rows, rgb, layout);
    }
  });
  next_row_ = y0 + rows;
}

bool Projector::complete() const noexcept { return next_row_ == layout_.height(); }

sh::ShCoeffs Projector::result() const {
  if (!complete()) {
    throw Error(ErrorKind::internal, "Projector::result: only " + std::to_string(next_row_) +
                                         " of " + std::to_string(layout_.height()) +
                                         " rows were added");
  }
  sh::ShCoeffs out(options_.lmax, 3);
  auto data = out.data();
  for (int k = 0; k < lane_count_; ++k) {
    const auto& acc = lanes_[static_cast<std::size_t>(k)].acc;
    for (std::size_t i = 0; i < acc.size(); ++i) data[i] += acc[i];
  }
  if (row_kernel_) {  // the lanes hold grid-frame coefficients
    sh::ShCoeffs framed(options_.lmax, 3);
    row_kernel_->to_frame(out.data(), framed.data());
    return framed;
  }
  return out;
}

std::int64_t Projector::texel_count() const noexcept {
  std::int64_t total = 0;
  for (int k = 0; k < lane_count_; ++k) total += lanes_[static_cast<std::size_t>(k)].texels;
  return total;
}

double Projector::solid_angle_sum() const noexcept {
  double total = 0.0;
  for (int k = 0; k < lane_count_; ++k) total += lanes_[static_cast<std::size_t>(k)].solid_angle;
  return total;
}

}  // namespace shbake::envmap
