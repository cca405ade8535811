// SPDX-License-Identifier: MIT
#include "envmap/downsample.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "envmap/latlong.h"

namespace shbake::envmap {
namespace {

// Accumulators of one cell, in this order.
enum : std::size_t { kFluxR, kFluxG, kFluxB, kOmega, kDirX, kDirY, kDirZ, kSlots };
static_assert(kSlots * sizeof(double) == Downsampler::kCellBytes);

}  // namespace

struct Downsampler::Lane {
  std::vector<double> acc;  // kSlots per cell, row-major cells
  std::int64_t texels = 0;
  double solid_angle = 0.0;
};

int Downsampler::lane_count(std::size_t cells) noexcept {
  const std::size_t fit = kLaneBudgetBytes / std::max<std::size_t>(cells * kCellBytes, 1);
  return static_cast<int>(std::clamp<std::size_t>(fit, 1, kMaxLanes));
}

Downsampler::Downsampler(const Layout& source, int rows, const Exec& exec)
    : source_(source), exec_(exec), width_(2 * rows), height_(rows),
      latlong_(dynamic_cast<const LatLongLayout*>(&source) != nullptr), lane_count_(1) {
  if (rows < 1 || rows > (1 << 20)) {
    throw Error(ErrorKind::invalid_argument,
                "Downsampler: grid height " + std::to_string(rows) + " is outside [1, 2^20]");
  }
  const auto cells = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  lane_count_ = lane_count(cells);
  lanes_.resize(static_cast<std::size_t>(lane_count_));
  for (Lane& lane : lanes_) lane.acc.assign(cells * kSlots, 0.0);
  if (latlong_) {
    const auto w = static_cast<std::int64_t>(source.width());
    column_cell_.resize(static_cast<std::size_t>(w));
    for (std::int64_t x = 0; x < w; ++x) {
      column_cell_[static_cast<std::size_t>(x)] = static_cast<int>((2 * x + 1) * width_ / (2 * w));
    }
  }
}

Downsampler::~Downsampler() = default;

void Downsampler::add_row(Lane& lane, int y, std::span<const float> px, std::span<Vec3> dirs,
                          std::span<double> omega, std::span<int> cell) const {
  source_.row_geometry(y, dirs, omega);
  const std::size_t w = dirs.size();
  if (latlong_) {
    const auto h = static_cast<std::int64_t>(source_.height());
    const int row = static_cast<int>((2 * static_cast<std::int64_t>(y) + 1) * height_ / (2 * h));
    for (std::size_t x = 0; x < w; ++x) cell[x] = row * width_ + column_cell_[x];
  } else {
    for (std::size_t x = 0; x < w; ++x) {
      if (omega[x] == 0.0) continue;
      const LatLongUv uv = dir_to_latlong(dirs[x]);
      const int col = std::min(width_ - 1, static_cast<int>(uv.u * width_));
      const int row = std::min(height_ - 1, static_cast<int>(uv.v * height_));
      cell[x] = row * width_ + col;
    }
  }
  for (std::size_t x = 0; x < w; ++x) {
    const double dw = omega[x];
    if (dw == 0.0) continue;
    const double r = static_cast<double>(px[3 * x]);
    const double g = static_cast<double>(px[3 * x + 1]);
    const double b = static_cast<double>(px[3 * x + 2]);
    const double weight = dw * (std::max(r, 0.0) + std::max(g, 0.0) + std::max(b, 0.0));
    double* a = lane.acc.data() + static_cast<std::size_t>(cell[x]) * kSlots;
    a[kFluxR] += dw * r;
    a[kFluxG] += dw * g;
    a[kFluxB] += dw * b;
    a[kOmega] += dw;
    a[kDirX] += weight * dirs[x].x;
    a[kDirY] += weight * dirs[x].y;
    a[kDirZ] += weight * dirs[x].z;
    lane.texels += 1;
    lane.solid_angle += dw;
  }
}

void Downsampler::add_rows(int y0, int rows, std::span<const float> rgb) {
  const int width = source_.width();
  if (y0 != next_row_ || rows < 1 || y0 + rows > source_.height() ||
      rgb.size() != static_cast<std::size_t>(3) * static_cast<std::size_t>(width) *
                        static_cast<std::size_t>(rows)) {
    throw Error(ErrorKind::internal, "Downsampler::add_rows: strip at row " + std::to_string(y0) +
                                         " does not follow row " + std::to_string(next_row_));
  }
  const auto w = static_cast<std::size_t>(width);
  parallel_for(exec_, static_cast<std::size_t>(lane_count_), [&](std::size_t k) {
    std::vector<Vec3> dirs(w);
    std::vector<double> omega(w);
    std::vector<int> cell(w);
    const int p = lane_count_;
    // First row of this strip that belongs to lane k (rows y with y mod P == k).
    const int first = y0 + (static_cast<int>(k) - y0 % p + p) % p;
    for (int y = first; y < y0 + rows; y += p) {
      add_row(lanes_[k], y, rgb.subspan(static_cast<std::size_t>(y - y0) * w * 3, w * 3), dirs,
              omega, cell);
    }
  });
  next_row_ = y0 + rows;
}

bool Downsampler::complete() const noexcept { return next_row_ == source_.height(); }

std::int64_t Downsampler::texel_count() const noexcept {
  std::int64_t total = 0;
  for (const Lane& lane : lanes_) total += lane.texels;
  return total;
}

double Downsampler::solid_angle_sum() const noexcept {
  double total = 0.0;
  for (const Lane& lane : lanes_) total += lane.solid_angle;
  return total;
}

ReducedMap Downsampler::finish() const {
  if (!complete()) {
    throw Error(ErrorKind::internal, "Downsampler::finish: only " + std::to_string(next_row_) +
                                         " of " + std::to_string(source_.height()) +
                                         " rows were added");
  }
  ReducedMap out;
  out.width = width_;
  out.height = height_;
  const std::size_t cells = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  std::vector<double> sum(lanes_.front().acc);
  for (std::size_t k = 1; k < lanes_.size(); ++k) {
    const std::vector<double>& acc = lanes_[k].acc;
    for (std::size_t i = 0; i < sum.size(); ++i) sum[i] += acc[i];
  }
  out.source_texels = texel_count();
  out.source_solid_angle = solid_angle_sum();
  out.texels.resize(cells);
  for (std::size_t i = 0; i < cells; ++i) {
    const double* a = sum.data() + i * kSlots;
    ReducedTexel& t = out.texels[i];
    t.flux = {a[kFluxR], a[kFluxG], a[kFluxB]};
    t.solid_angle = a[kOmega];
    // Scaled first: the sums of weight x direction may be beyond the range of a square.
    const double scale = std::max({std::fabs(a[kDirX]), std::fabs(a[kDirY]), std::fabs(a[kDirZ])});
    if (scale > 0.0) {
      const Vec3 m{a[kDirX] / scale, a[kDirY] / scale, a[kDirZ] / scale};
      const double len = length(m);
      t.dir = {m.x / len, m.y / len, m.z / len};
    } else {
      const auto col = static_cast<int>(i % static_cast<std::size_t>(width_));
      const auto row = static_cast<int>(i / static_cast<std::size_t>(width_));
      t.dir = latlong_to_dir((col + 0.5) / width_, (row + 0.5) / height_);
    }
  }
  return out;
}

}  // namespace shbake::envmap
