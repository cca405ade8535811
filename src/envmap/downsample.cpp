// SPDX-License-Identifier: MIT
#include "envmap/downsample.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "envmap/latlong.h"

namespace shbake::envmap {
namespace {

// Accumulators of one cell, in this order: the solid angle, then for each channel c and sign
// (0 positive, 1 negative) at kPart + (2 c + sign) * kPerPart the sum of |L| dOmega and its
// first moment.
enum : std::size_t {
  kOmega, kPart,
  kWeight = 0, kDirX, kDirY, kDirZ, kPerPart,
  kSlots = kPart + 6 * kPerPart
};
static_assert(kSlots * sizeof(double) == Downsampler::kCellBytes);

// Unit direction and length of the mean direction sum / total; false when sum is zero.
bool mean_direction(double sx, double sy, double sz, double total, Vec3& dir, double& length_out) {
  // Scaled first: the sums of weight x direction may be beyond the range of a square.
  const double scale = std::max({std::fabs(sx), std::fabs(sy), std::fabs(sz)});
  if (!(scale > 0.0) || !(total > 0.0)) return false;
  const Vec3 m{sx / scale, sy / scale, sz / scale};
  const double len = length(m);
  dir = {m.x / len, m.y / len, m.z / len};
  length_out = std::min(1.0, len * scale / total);
  return true;
}

// Adds a texel (direction d, solid angle dw, R, G, B at px) to its cell's accumulators.
inline void accumulate(double* a, Vec3 d, double dw, const float* px) {
  a[kOmega] += dw;
  for (std::size_t c = 0; c < 3; ++c) {
    const double v = static_cast<double>(px[c]);
    if (v == 0.0) continue;
    double* part = a + kPart + (2 * c + (v < 0.0 ? 1 : 0)) * kPerPart;
    const double weight = dw * std::fabs(v);
    part[kWeight] += weight;
    part[kDirX] += weight * d.x;
    part[kDirY] += weight * d.y;
    part[kDirZ] += weight * d.z;
  }
}

}  // namespace

struct Downsampler::Lane {
  std::vector<double> acc;            // kSlots per cell, row-major cells
  std::vector<std::int64_t> texels;   // per task (lat-long) or one (other layouts)
  std::vector<double> solid_angle;
};

int Downsampler::lane_count(std::size_t cells) noexcept {
  const std::size_t fit = kLaneBudgetBytes / std::max<std::size_t>(cells * kCellBytes, 1);
  return static_cast<int>(std::clamp<std::size_t>(fit, 1, kMaxLanes));
}

Downsampler::Downsampler(const Layout& source, int rows, const Exec& exec)
    : source_(source), exec_(exec), width_(2 * rows), height_(rows),
      latlong_(dynamic_cast<const LatLongLayout*>(&source) != nullptr) {
  if (rows < 1 || rows > (1 << 20)) {
    throw Error(ErrorKind::invalid_argument,
                "Downsampler: grid height " + std::to_string(rows) + " is outside [1, 2^20]");
  }
  const auto cells = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  if (latlong_) {
    const auto w = static_cast<std::int64_t>(source.width());
    column_cell_.resize(static_cast<std::size_t>(w));
    sin_lon_.resize(static_cast<std::size_t>(w));
    cos_lon_.resize(static_cast<std::size_t>(w));
    for (std::int64_t x = 0; x < w; ++x) {
      const auto i = static_cast<std::size_t>(x);
      column_cell_[i] = static_cast<int>((2 * x + 1) * width_ / (2 * w));
      // The texel's direction at the equator, as LatLongLayout::row_geometry computes it.
      const Vec3 e = latlong_to_dir((static_cast<double>(x) + 0.5) / static_cast<double>(w), 0.5);
      sin_lon_[i] = e.x;
      cos_lon_[i] = e.z;
    }
    blocks_ = std::min(kColumnBlocks, width_);
    block_begin_.resize(static_cast<std::size_t>(blocks_) + 1);
    std::size_t x = 0;
    for (int b = 0; b <= blocks_; ++b) {
      const int first_cell = b * width_ / blocks_;  // grid columns [first_cell, next first)
      while (x < column_cell_.size() && column_cell_[x] < first_cell) ++x;
      block_begin_[static_cast<std::size_t>(b)] = static_cast<int>(b == blocks_ ? column_cell_.size() : x);
    }
    lanes_.resize(1);
    lanes_[0].texels.assign(static_cast<std::size_t>(height_) * static_cast<std::size_t>(blocks_), 0);
    lanes_[0].solid_angle.assign(static_cast<std::size_t>(height_) * static_cast<std::size_t>(blocks_), 0.0);
  } else {
    lanes_.resize(static_cast<std::size_t>(lane_count(cells)));
    for (Lane& lane : lanes_) {
      lane.texels.assign(1, 0);
      lane.solid_angle.assign(1, 0.0);
    }
  }
  for (Lane& lane : lanes_) lane.acc.assign(cells * kSlots, 0.0);
}

Downsampler::~Downsampler() = default;

void Downsampler::add_rows(const Strip& strip) {
  const int y0 = strip.y0, rows = strip.rows;
  const std::span<const float> rgb = strip.rgb;
  if (strip.layout != RgbLayout::interleaved) {
    throw Error(ErrorKind::internal, std::string("Downsampler::add_rows: strips must be interleaved, got ") +
                                         rgb_layout_name(strip.layout));
  }
  const int width = source_.width();
  if (y0 != next_row_ || rows < 1 || y0 + rows > source_.height() ||
      rgb.size() != static_cast<std::size_t>(3) * static_cast<std::size_t>(width) *
                        static_cast<std::size_t>(rows)) {
    throw Error(ErrorKind::internal, "Downsampler::add_rows: strip at row " + std::to_string(y0) +
                                         " does not follow row " + std::to_string(next_row_));
  }
  if (latlong_) {
    add_latlong_rows(y0, rows, rgb);
  } else {
    add_lane_rows(y0, rows, rgb);
  }
  next_row_ = y0 + rows;
}

void Downsampler::add_latlong_rows(int y0, int rows, std::span<const float> rgb) {
  const auto w = static_cast<std::size_t>(source_.width());
  const auto h = static_cast<std::int64_t>(source_.height());
  const auto grid_row = [&](int y) {
    return static_cast<int>((2 * static_cast<std::int64_t>(y) + 1) * height_ / (2 * h));
  };
  const int first = grid_row(y0), last = grid_row(y0 + rows - 1);
  const auto tasks = static_cast<std::size_t>(last - first + 1) * static_cast<std::size_t>(blocks_);
  Lane& lane = lanes_[0];
  parallel_for(exec_, tasks, [&](std::size_t k) {
    const int r = first + static_cast<int>(k / static_cast<std::size_t>(blocks_));
    const auto b = k % static_cast<std::size_t>(blocks_);
    const auto x0 = static_cast<std::size_t>(block_begin_[b]), x1 = static_cast<std::size_t>(block_begin_[b + 1]);
    const std::size_t counter = static_cast<std::size_t>(r) * static_cast<std::size_t>(blocks_) + b;
    double* row_cells = lane.acc.data() + static_cast<std::size_t>(r) * static_cast<std::size_t>(width_) * kSlots;
    for (int y = y0; y < y0 + rows; ++y) {
      if (grid_row(y) != r) continue;
      const double v = (y + 0.5) / static_cast<double>(h);
      const Vec3 lat = latlong_to_dir(0.5, v);  // (0, sin lat, cos lat), as row_geometry has it
      const double dw = latlong_texel_solid_angle(y, static_cast<int>(w), static_cast<int>(h));
      const float* px = rgb.data() + static_cast<std::size_t>(y - y0) * w * 3;
      for (std::size_t x = x0; x < x1; ++x) {
        const Vec3 d{sin_lon_[x] * lat.z, lat.y, cos_lon_[x] * lat.z};
        accumulate(row_cells + static_cast<std::size_t>(column_cell_[x]) * kSlots, d, dw, px + 3 * x);
      }
      lane.texels[counter] += static_cast<std::int64_t>(x1 - x0);
      lane.solid_angle[counter] += dw * static_cast<double>(x1 - x0);
    }
  });
}

void Downsampler::add_lane_rows(int y0, int rows, std::span<const float> rgb) {
  const auto w = static_cast<std::size_t>(source_.width());
  const int p = static_cast<int>(lanes_.size());
  parallel_for(exec_, lanes_.size(), [&](std::size_t k) {
    Lane& lane = lanes_[k];
    std::vector<Vec3> dirs(w);
    std::vector<double> omega(w);
    // First row of this strip that belongs to lane k (rows y with y mod P == k).
    for (int y = y0 + (static_cast<int>(k) - y0 % p + p) % p; y < y0 + rows; y += p) {
      source_.row_geometry(y, dirs, omega);
      const float* px = rgb.data() + static_cast<std::size_t>(y - y0) * w * 3;
      for (std::size_t x = 0; x < w; ++x) {
        const double dw = omega[x];
        if (dw == 0.0) continue;
        const LatLongUv uv = dir_to_latlong(dirs[x]);
        const int col = std::min(width_ - 1, static_cast<int>(uv.u * width_));
        const int row = std::min(height_ - 1, static_cast<int>(uv.v * height_));
        const auto cell = static_cast<std::size_t>(row) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(col);
        accumulate(lane.acc.data() + cell * kSlots, dirs[x], dw, px + 3 * x);
        lane.texels[0] += 1;
        lane.solid_angle[0] += dw;
      }
    }
  });
}

bool Downsampler::complete() const noexcept { return next_row_ == source_.height(); }

std::int64_t Downsampler::texel_count() const noexcept {
  std::int64_t total = 0;
  for (const Lane& lane : lanes_) {
    for (const std::int64_t n : lane.texels) total += n;
  }
  return total;
}

double Downsampler::solid_angle_sum() const noexcept {
  double total = 0.0;
  for (const Lane& lane : lanes_) {
    for (const double o : lane.solid_angle) total += o;
  }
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
  // One lane (every lat-long source) is read in place; more are added in ascending order.
  std::vector<double> added;
  if (lanes_.size() > 1) {
    added = lanes_.front().acc;
    for (std::size_t k = 1; k < lanes_.size(); ++k) {
      const std::vector<double>& acc = lanes_[k].acc;
      for (std::size_t i = 0; i < added.size(); ++i) added[i] += acc[i];
    }
  }
  const std::vector<double>& sum = lanes_.size() > 1 ? added : lanes_.front().acc;
  out.source_texels = texel_count();
  out.source_solid_angle = solid_angle_sum();
  out.texels.resize(cells);
  for (std::size_t i = 0; i < cells; ++i) {
    const double* a = sum.data() + i * kSlots;
    ReducedTexel& t = out.texels[i];
    t.solid_angle = a[kOmega];
    for (std::size_t k = 0; k < t.parts.size(); ++k) {
      const double* part = a + kPart + k * kPerPart;
      ReducedPart& r = t.parts[k];
      if (!mean_direction(part[kDirX], part[kDirY], part[kDirZ], part[kWeight], r.dir, r.mean_length)) {
        // No texel (or directions cancelling exactly): nothing to place; the cell centre.
        const auto col = static_cast<int>(i % static_cast<std::size_t>(width_));
        const auto row = static_cast<int>(i / static_cast<std::size_t>(width_));
        r.dir = latlong_to_dir((col + 0.5) / width_, (row + 0.5) / height_);
        r.mean_length = 1.0;
      }
      r.flux = k % 2 == 0 ? part[kWeight] : -part[kWeight];
    }
  }
  return out;
}

}  // namespace shbake::envmap
