// SPDX-License-Identifier: MIT
// Downsampling a map of any layout onto a reduced lat-long grid, for the draft and balanced
// qualities (envmap/quality.h).
//
// Every source texel t (direction d_t, exact solid angle dOmega_t, radiance L_t) with a
// non-zero solid angle goes, whole, to the cell of a W x H lat-long grid (W = 2 H, the
// lat-long convention of envmap/latlong.h) that holds its centre direction. A cell c keeps
//   flux        F_c = sum over its texels of L_t dOmega_t, per channel (exact, in double);
//   solid angle Omega_c = sum of dOmega_t (so the cells sum to the source's 4 pi);
//   direction   d_c = normalize(sum of w_t d_t), w_t = dOmega_t (max(R,0) + max(G,0) + max(B,0)),
// the flux-weighted centroid of its texels (the cell's centre when no texel has positive
// flux). Projected as a point, F_c Y(d_c) (envmap/project_reduced.h), it keeps the total
// flux exactly and the flux-weighted direction of every cell: a compact source (a sun of
// 1e6 times the sky) lands where its flux is, not at a cell centre, and moves only by the
// sky flux sharing its cell. Smooth content sees the second-order error of integrating a
// cell by one point; formats/conventions.md, "Quality", has the measured errors.
//
// Which cell: for lat-long sources, exactly from the texel's integer position (column
// floor((2x+1) W / (2 w)), row floor((2y+1) H / (2 h)) for a w x h source); for other
// layouts from the centre direction through envmap::dir_to_latlong.
//
// Streaming and determinism: strips arrive in ascending order (as for envmap::Projector).
// Source rows are dealt to a fixed number of lanes (row y to lane y mod P, P a function of
// the grid size only), each lane keeps its own grid and sums its rows in ascending order,
// and the lanes are added in ascending order at the end: identical bytes for any thread
// count and any strip size. Memory is P grids (at most kLaneBudgetBytes, or one grid when
// a grid is larger), independent of the source's size.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/parallel.h"
#include "core/vec3.h"
#include "envmap/layout.h"

namespace shbake::envmap {

struct ReducedTexel {
  Vec3 dir;                    ///< unit flux-weighted centroid (see above)
  double solid_angle = 0.0;    ///< sum of the source texels' solid angles (sr)
  std::array<double, 3> flux{};  ///< sum of L dOmega per channel
};

/// A reduced lat-long grid, row-major; cells no source texel fell in have solid angle 0.
struct ReducedMap {
  int width = 0;
  int height = 0;
  std::vector<ReducedTexel> texels;
  std::int64_t source_texels = 0;   ///< source texels with non-zero solid angle
  double source_solid_angle = 0.0;  ///< the sum of their solid angles
};

class Downsampler {
 public:
  /// Bytes of one cell's accumulators (flux, solid angle, weighted direction).
  static constexpr std::size_t kCellBytes = 7 * sizeof(double);
  /// Memory all lanes may use together; one lane is used whatever a grid's size.
  static constexpr std::size_t kLaneBudgetBytes = std::size_t{64} << 20;
  static constexpr int kMaxLanes = 8;

  /// Reduces `source` to a (2 rows) x rows lat-long grid. Throws Error(invalid_argument)
  /// unless rows >= 1. `source` must outlive the downsampler.
  Downsampler(const Layout& source, int rows, const Exec& exec = {});
  ~Downsampler();
  Downsampler(const Downsampler&) = delete;
  Downsampler& operator=(const Downsampler&) = delete;

  /// Adds source rows [y0, y0 + rows) as float R, G, B (3 per texel, row-major); the
  /// preconditions and errors of envmap::Projector::add_rows.
  void add_rows(int y0, int rows, std::span<const float> rgb);

  bool complete() const noexcept;

  /// The reduced grid. Throws Error(internal) unless complete().
  ReducedMap finish() const;

  /// Source texels with non-zero solid angle seen so far, and the sum of their solid angles.
  std::int64_t texel_count() const noexcept;
  double solid_angle_sum() const noexcept;

  int width() const noexcept { return width_; }
  int height() const noexcept { return height_; }

  /// Number of lanes P for a grid of `cells` cells (a function of the grid size only).
  static int lane_count(std::size_t cells) noexcept;

 private:
  struct Lane;
  void add_row(Lane& lane, int y, std::span<const float> px, std::span<Vec3> dirs,
               std::span<double> omega, std::span<int> cell) const;

  const Layout& source_;
  Exec exec_;
  int width_;
  int height_;
  bool latlong_;  // the source is a lat-long: cells from integer positions
  std::vector<int> column_cell_;  // lat-long sources: the grid column of each source column
  int next_row_ = 0;
  int lane_count_;
  std::vector<Lane> lanes_;
};

}  // namespace shbake::envmap
