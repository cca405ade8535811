// SPDX-License-Identifier: MIT
#include "envmap/irradiance_reference.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/constants.h"
#include "core/error.h"

namespace shbake::envmap {
namespace {

constexpr std::size_t kAddPart = 4096;  // texels per part of the parallel cell-index pass
constexpr std::size_t kNormalPart = 256;  // normals per part of the parallel evaluation
constexpr int kOrderRows = 64;            // the grid whose serpentine order sorts normals

double clamped(double x) noexcept { return x > 0.0 ? x : 0.0; }

}  // namespace

IrradianceReference::IrradianceReference(int leaf_level) : leaf_level_(leaf_level) {
  if (leaf_level < 0 || leaf_level > kMaxReferenceLevel) {
    throw Error(ErrorKind::invalid_argument, "brute-force irradiance: cell level " + std::to_string(leaf_level) +
                                                 " is outside 0.." + std::to_string(kMaxReferenceLevel));
  }
  levels_.resize(static_cast<std::size_t>(leaf_level + 1));
  levels_.back().resize(static_cast<std::size_t>(leaf_columns()) * static_cast<std::size_t>(leaf_rows()));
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
  std::vector<Node>& leaves = levels_.back();
  for (std::size_t i = 0; i < n; ++i) {
    const double w = omega[i];
    if (w == 0.0) continue;
    Node& cell = leaves[static_cast<std::size_t>(scratch_cells_[i])];
    const Vec3 d = dirs[i];
    cell.a = {std::min(cell.a.x, d.x), std::min(cell.a.y, d.y), std::min(cell.a.z, d.z)};
    cell.b = {std::max(cell.b.x, d.x), std::max(cell.b.y, d.y), std::max(cell.b.z, d.z)};
    for (std::size_t c = 0; c < 3; ++c) {
      const double f = static_cast<double>(rgb[3 * i + c]) * w;
      cell.flux[c] += f;
      cell.abs_flux[c] += std::fabs(f);
      cell.moment[c] = cell.moment[c] + f * d;
    }
    cell.occupied = true;
    ++texels_;
  }
}

void IrradianceReference::finish() {
  if (finished_) return;
  // From the leaves up: a parent's box is the union of its children's, its sums are sums.
  // Each level's boxes become centre and half extent once its parents are built.
  for (int k = leaf_level_; k >= 0; --k) {
    std::vector<Node>& cells = levels_[static_cast<std::size_t>(k)];
    if (k > 0) {
      std::vector<Node>& parents = levels_[static_cast<std::size_t>(k - 1)];
      const int rows = 1 << (k - 1), cols = 2 << (k - 1);
      parents.assign(static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols), Node{});
      for (int r = 0; r < rows; ++r) {
        for (int c = 0; c < cols; ++c) {
          Node& p = parents[static_cast<std::size_t>(r * cols + c)];
          for (int dr = 0; dr < 2; ++dr) {
            for (int dc = 0; dc < 2; ++dc) {
              const Node& ch = cells[static_cast<std::size_t>((2 * r + dr) * 2 * cols + 2 * c + dc)];
              if (!ch.occupied) continue;
              p.a = {std::min(p.a.x, ch.a.x), std::min(p.a.y, ch.a.y), std::min(p.a.z, ch.a.z)};
              p.b = {std::max(p.b.x, ch.b.x), std::max(p.b.y, ch.b.y), std::max(p.b.z, ch.b.z)};
              for (std::size_t a = 0; a < 3; ++a) {
                p.flux[a] += ch.flux[a];
                p.abs_flux[a] += ch.abs_flux[a];
                p.moment[a] = p.moment[a] + ch.moment[a];
              }
              p.occupied = true;
            }
          }
        }
      }
    }
    for (Node& node : cells) {
      if (!node.occupied) continue;
      const Vec3 lo = node.a, hi = node.b;
      node.a = 0.5 * (lo + hi);
      node.b = 0.5 * (hi - lo);
    }
  }
  scratch_cells_ = {};
  finished_ = true;
}

std::int64_t IrradianceReference::occupied_leaves() const noexcept {
  const auto& leaves = levels_.back();
  return std::count_if(leaves.begin(), leaves.end(), [](const Node& c) { return c.occupied; });
}

void IrradianceReference::visit(int level, int row, int col, Vec3 n, IrradianceEstimate& out) const noexcept {
  const int cols = 2 << level;
  const Node& node = levels_[static_cast<std::size_t>(level)][static_cast<std::size_t>(row * cols + col)];
  if (!node.occupied) return;
  const double s = dot(n, node.a);  // box centre and half extent
  const double r = std::fabs(n.x) * node.b.x + std::fabs(n.y) * node.b.y + std::fabs(n.z) * node.b.z;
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

void IrradianceReference::evaluate(std::span<const Vec3> normals, std::span<IrradianceEstimate> out,
                                   const Exec& exec) const {
  // Serpentine order over a kOrderRows x 2 kOrderRows lat-long grid: consecutive normals
  // are neighbours on the sphere.
  std::vector<std::pair<int, std::size_t>> order(normals.size());
  for (std::size_t i = 0; i < normals.size(); ++i) {
    const Vec3 n = normals[i];
    const double theta = std::atan2(std::hypot(n.x, n.y), n.z), phi = std::atan2(n.y, n.x);
    const int r = std::clamp(static_cast<int>(theta / kPi * kOrderRows), 0, kOrderRows - 1);
    int c = std::clamp(static_cast<int>((phi + kPi) / kTwoPi * 2 * kOrderRows), 0, 2 * kOrderRows - 1);
    if (r % 2 == 1) c = 2 * kOrderRows - 1 - c;
    order[i] = {r * 2 * kOrderRows + c, i};
  }
  std::sort(order.begin(), order.end());
  parallel_for(exec, (order.size() + kNormalPart - 1) / kNormalPart, [&](std::size_t part) {
    const std::size_t end = std::min(order.size(), (part + 1) * kNormalPart);
    for (std::size_t k = part * kNormalPart; k < end; ++k) out[order[k].second] = evaluate(normals[order[k].second]);
  });
}

}  // namespace shbake::envmap
