// SPDX-License-Identifier: MIT
// Downsampling a map of any layout onto a reduced lat-long grid, for a grid height cap
// (envmap/quality.h, max_resolution).
//
// Every source texel t (direction d_t, exact solid angle dOmega_t, radiance L_t) with a
// non-zero solid angle goes, whole, to the cell of a W x H lat-long grid (W = 2 H, the
// lat-long convention of envmap/latlong.h) that holds its centre direction. A cell keeps its
// solid angle (the sum of dOmega_t, so the cells sum to the source's 4 pi) and, for each
// channel (R, G, B) on its own, two parts: its positive values and its negative ones. Each
// part keeps
//   flux        F = sum of L_t dOmega_t over the part's texels (exact, in double);
//   direction   d = m / |m|, m = sum of |L_t| dOmega_t d_t / sum of |L_t| dOmega_t: the
//               flux-weighted centroid of the part;
//   mean length |m| in (0, 1], how widely that flux spreads around d (1 for a point).
// envmap/project_reduced.h turns each part into the point contribution
// F |m|^(l(l+1)/2) Y_lm(d) to its channel. So the total flux is exact (F+ + F-); the
// flux-weighted direction of every part is kept, so a compact source (a sun of 1e6 times
// the sky) lands where its flux is, not at a cell centre, and moves only by the sky flux
// sharing its cell; band 1 is exact (each part's F |m| d is its first moment); and the
// spread within a part is accounted for to second order in the cell size.
// Per channel because colour varies within cells (an orange horizon under a blue sky): one
// centroid for all three channels leaves a first-order error in the channels that differ
// from it, ten times the rest on sunlit maps. Negative values apart because resampled maps
// ring around their suns (the pmndrs 512 EXRs reach -3894 next to a 1e5 sun): folded into
// the positive centroid, that lobe would move by up to a cell.
// formats/conventions.md, "Quality", has the measured errors.
//
// Which cell: for lat-long sources, exactly from the texel's integer position (column
// floor((2x+1) W / (2 w)), row floor((2y+1) H / (2 h)) for a w x h source); for other
// layouts from the centre direction through envmap::dir_to_latlong.
//
// Streaming and determinism: strips arrive in ascending order (as for envmap::Projector),
// and every cell sums its texels in ascending row, then column, order, whatever the strips:
// identical bytes for any thread count and any strip size.
//  * Lat-long sources: one grid. A strip is cut into tasks (grid row, column block), a
//    fixed kColumnBlocks blocks per grid row; each task owns its cells, so tasks run in
//    parallel without copies. Memory: one grid.
//  * Other layouts (a source row reaches any cell): rows are dealt to a fixed number of
//    lanes (row y to lane y mod P, P a function of the grid size only), each with its own
//    grid, added in ascending order at the end. Memory: P grids, at most
//    kLaneBudgetBytes (or one grid when a grid is larger).
// Either way memory is independent of the source's size; finish() adds the ReducedMap it
// returns (kReducedTexelBytes per cell).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/parallel.h"
#include "core/rgb_layout.h"
#include "core/vec3.h"
#include "envmap/layout.h"

namespace shbake::envmap {

/// One part of a cell: the positive or the negative values of one channel (see above).
struct ReducedPart {
  Vec3 dir;                  ///< unit flux-weighted centroid
  double mean_length = 1.0;  ///< |m| in (0, 1]: 1 for a point source
  double flux = 0.0;         ///< sum of L dOmega: >= 0 for a positive part, <= 0 for a negative one
};

struct ReducedTexel {
  double solid_angle = 0.0;  ///< sum of the source texels' solid angles (sr)
  /// Part 2 c + 0: the positive values of channel c (R, G, B); 2 c + 1: the negative ones.
  /// A part with no texel has flux 0.
  std::array<ReducedPart, 6> parts;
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
  /// Bytes of one cell's accumulators: solid angle, and per channel and sign the sum of
  /// |L| dOmega and its first moment.
  static constexpr std::size_t kCellBytes = 25 * sizeof(double);
  /// Bytes of one cell of the ReducedMap that finish() returns.
  static constexpr std::size_t kReducedTexelBytes = sizeof(ReducedTexel);
  /// Memory all lanes may use together (other layouts); one lane whatever a grid's size.
  static constexpr std::size_t kLaneBudgetBytes = std::size_t{32} << 20;
  static constexpr int kMaxLanes = 4;
  /// Column blocks per grid row (lat-long sources): the tasks a strip is cut into.
  static constexpr int kColumnBlocks = 8;

  /// Reduces `source` to a (2 rows) x rows lat-long grid. Throws Error(invalid_argument)
  /// unless rows >= 1. `source` must outlive the downsampler.
  Downsampler(const Layout& source, int rows, const Exec& exec = {});
  ~Downsampler();
  Downsampler(const Downsampler&) = delete;
  Downsampler& operator=(const Downsampler&) = delete;

  /// Adds a strip of interleaved source rows (core/rgb_layout.h); the preconditions and
  /// errors of envmap::Projector::add_rows, and Error(internal) for another texel layout.
  void add_rows(const Strip& strip);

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
  void add_latlong_rows(int y0, int rows, std::span<const float> rgb);
  void add_lane_rows(int y0, int rows, std::span<const float> rgb);

  const Layout& source_;
  Exec exec_;
  int width_;
  int height_;
  bool latlong_;  // the source is a lat-long: cells from integer positions
  int next_row_ = 0;
  // Lat-long sources: per source column its grid column and direction at the equator
  // (sin lon, 0, cos lon); block_begin_[b] is the first source column of column block b.
  std::vector<int> column_cell_;
  std::vector<double> sin_lon_, cos_lon_;
  std::vector<int> block_begin_;
  int blocks_ = 1;
  // Lanes: one for lat-long sources (its counters per task, grid row x block), P otherwise.
  std::vector<Lane> lanes_;
};

}  // namespace shbake::envmap
