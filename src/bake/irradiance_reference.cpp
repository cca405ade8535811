// SPDX-License-Identifier: MIT
#include "bake/irradiance_reference.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/constants.h"
#include "core/error.h"

namespace shbake::bake {
namespace {

constexpr std::size_t kAddPart = 4096;  // texels per part of the parallel cell-index pass

double clamped(double x) noexcept { return x > 0.0 ? x : 0.0; }

}  // namespace

IrradianceReference::IrradianceReference(int leaf_level) : leaf_level_(leaf_level) {
  if (leaf_level < 0 || leaf_level > kMaxReferenceLevel) {
    throw Error(ErrorKind::invalid_argument, "brute-force irradiance: cell level " + std::to_string(leaf_level) +
                                                 " is outside 0.." + std::to_string(kMaxReferenceLevel));
  }
  leaves_.resize(static_cast<std::size_t>(leaf_columns()) * static_cast<std::size_t>(leaf_rows()));
}

int IrradianceReference::level_for(std::int64_t texels, int max_level) noexcept {
  int k = 0;
  while (k < max_level && (std::int64_t{2} << (2 * k)) < texels) ++k;
  return k;
}

int IrradianceReference::cell_of(Vec3 d) const noexcept {
  const int rows = leaf_rows(), cols = leaf_columns();
  const double theta = std::atan2(std::hypot(d.x, d.y), d.z);  // [0, pi]
  const double phi = std::atan2(d.y, d.x);                      // [-pi, pi]
  const int r = std::clamp(static_cast<int>(theta / kPi * rows), 0, rows - 1);
  const int c = std::clamp(static_cast<int>((phi + kPi) / kTwoPi * cols), 0, cols - 1);
  return r * cols + c;
}

void IrradianceReference::add(std::span<const Vec3> dirs, std::span<const double> omega,
                              std::span<const float> rgb, const Exec& exec) {
  if (finished_) throw Error(ErrorKind::internal, "IrradianceReference::add after finish");
  const std::size_t n = dirs.size();
  scratch_cells_.resize(n);
  parallel_for(exec, (n + kAddPart - 1) / kAddPart, [&](std::size_t part) {
    const std::size_t end = std::min(n, (part + 1) * kAddPart);
    for (std::size_t i = part * kAddPart; i < end; ++i) scratch_cells_[i] = cell_of(dirs[i]);
  });
  for (std::size_t i = 0; i < n; ++i) {
    const double w = omega[i];
    if (w == 0.0) continue;
    Cell& cell = leaves_[static_cast<std::size_t>(scratch_cells_[i])];
    const Vec3 d = dirs[i];
    for (int a = 0; a < 3; ++a) {
      const auto ua = static_cast<std::size_t>(a);
      cell.box_lo[ua] = std::min(cell.box_lo[ua], d[a]);
      cell.box_hi[ua] = std::max(cell.box_hi[ua], d[a]);
    }
    for (std::size_t c = 0; c < 3; ++c) {
      const double f = static_cast<double>(rgb[3 * i + c]) * w;
      cell.flux[c] += f;
      cell.abs_flux[c] += std::fabs(f);
      cell.moment[c] = cell.moment[c] + f * d;
    }
    ++cell.texels;
    ++texels_;
  }
}

void IrradianceReference::finish() {
  if (finished_) return;
  // Leaves, then each coarser level from the one below: boxes are unions, sums are sums.
  std::vector<Cell> cells = std::move(leaves_);
  leaves_.clear();
  levels_.assign(static_cast<std::size_t>(leaf_level_ + 1), {});
  for (int k = leaf_level_; k >= 0; --k) {
    const int rows = 1 << k, cols = 2 << k;
    if (k < leaf_level_) {
      std::vector<Cell> parents(static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols));
      const int child_cols = cols * 2;
      for (int r = 0; r < rows; ++r) {
        for (int c = 0; c < cols; ++c) {
          Cell& p = parents[static_cast<std::size_t>(r * cols + c)];
          for (int dr = 0; dr < 2; ++dr) {
            for (int dc = 0; dc < 2; ++dc) {
              const Cell& ch = cells[static_cast<std::size_t>((2 * r + dr) * child_cols + 2 * c + dc)];
              if (ch.texels == 0) continue;
              for (std::size_t a = 0; a < 3; ++a) {
                p.box_lo[a] = std::min(p.box_lo[a], ch.box_lo[a]);
                p.box_hi[a] = std::max(p.box_hi[a], ch.box_hi[a]);
                p.flux[a] += ch.flux[a];
                p.abs_flux[a] += ch.abs_flux[a];
                p.moment[a] = p.moment[a] + ch.moment[a];
              }
              p.texels += ch.texels;
            }
          }
        }
      }
      cells = std::move(parents);
    }
    std::vector<Node>& nodes = levels_[static_cast<std::size_t>(k)];
    nodes.resize(cells.size());
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const Cell& c = cells[i];
      Node& node = nodes[i];
      node.occupied = c.texels > 0;
      if (!node.occupied) continue;
      node.centre = {0.5 * (c.box_lo[0] + c.box_hi[0]), 0.5 * (c.box_lo[1] + c.box_hi[1]),
                     0.5 * (c.box_lo[2] + c.box_hi[2])};
      node.half = {0.5 * (c.box_hi[0] - c.box_lo[0]), 0.5 * (c.box_hi[1] - c.box_lo[1]),
                   0.5 * (c.box_hi[2] - c.box_lo[2])};
      node.flux = c.flux;
      node.abs_flux = c.abs_flux;
      node.moment = c.moment;
    }
  }
  scratch_cells_ = {};
  finished_ = true;
}

std::int64_t IrradianceReference::occupied_leaves() const noexcept {
  if (!finished_) {
    return std::count_if(leaves_.begin(), leaves_.end(), [](const Cell& c) { return c.texels > 0; });
  }
  const auto& leaves = levels_.back();
  return std::count_if(leaves.begin(), leaves.end(), [](const Node& c) { return c.occupied; });
}

void IrradianceReference::visit(int level, int row, int col, Vec3 n, IrradianceEstimate& out) const noexcept {
  const int cols = 2 << level;
  const Node& node = levels_[static_cast<std::size_t>(level)][static_cast<std::size_t>(row * cols + col)];
  if (!node.occupied) return;
  const double s = dot(n, node.centre);
  const double r = std::fabs(n.x) * node.half.x + std::fabs(n.y) * node.half.y + std::fabs(n.z) * node.half.z;
  const double lo = s - r, hi = s + r;
  if (hi <= 0.0) return;
  if (lo >= 0.0) {
    for (std::size_t c = 0; c < 3; ++c) out.value[c] += dot(n, node.moment[c]);
    return;
  }
  if (level < leaf_level_) {
    for (int dr = 0; dr < 2; ++dr) {
      for (int dc = 0; dc < 2; ++dc) visit(level + 1, 2 * row + dr, 2 * col + dc, n, out);
    }
    return;
  }
  // A leaf across the horizon: n . d_t lies in [lo, hi] with lo < 0 < hi for every texel.
  const double span = hi - lo;
  for (std::size_t c = 0; c < 3; ++c) {
    const double f = node.flux[c];
    const double a = node.abs_flux[c];
    const double mu = f != 0.0 ? std::clamp(dot(n, node.moment[c]) / f, lo, hi) : 0.0;
    if (a == std::fabs(f)) {
      // One sign (the sums of |w| and w then agree exactly): with the weights' mean mu of
      // n . d_t, the mean of the convex k over [lo, hi] lies between k(mu) (Jensen) and the
      // chord hi (mu - lo) / (hi - lo); take the middle.
      const double low = clamped(mu), high = hi * (mu - lo) / span;
      out.value[c] += f * 0.5 * (low + high);
      out.bound[c] += a * 0.5 * (high - low);
    } else {
      const double k = clamped(mu);
      out.value[c] += f * k;
      out.bound[c] += a * std::max(clamped(hi) - k, k - clamped(lo));
    }
  }
}

IrradianceEstimate IrradianceReference::evaluate(Vec3 n) const noexcept {
  IrradianceEstimate out;
  if (!finished_) return out;
  visit(0, 0, 0, n, out);
  visit(0, 0, 1, n, out);
  return out;
}

}  // namespace shbake::bake
