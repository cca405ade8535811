// SPDX-License-Identifier: MIT
// Brute-force irradiance of an environment map at any normal, cost-bounded and with a
// guaranteed error bound: the reference that `shbake verify` and `shbake preview` measure
// SH irradiance against.
//
// The quantity is the texel sum of the irradiance integral, per channel c,
//   E_c(n) = sum over texels t of L_c(t) max(0, n . d_t) dOmega_t,
// with d_t the texel-centre direction and dOmega_t its exact solid angle: what a direct
// loop over every texel computes (tests/support/sphere.h LatLongTexels::integrate). That
// loop costs O(texels) per normal; this class gets the same value to a bound it reports.
//
// Method. Texels are binned by direction into the cells of a lat-long grid about +z
// (polar angle theta = atan2(hypot(x, y), z), azimuth phi = atan2(y, x)), with
// 2^(k+1) x 2^k cells at level k = 0 .. leaf_level; a cell's four children are the 2 x 2
// cells below it. Each cell keeps, per channel, the flux F = sum L dOmega, the absolute flux
// A = sum |L| dOmega and the first moment V = sum L dOmega d, and the axis-aligned box of
// its texel directions. For a normal n the box gives an interval [lo, hi] holding every
// n . d_t of the cell. The clamped cosine k(x) = max(0, x) is linear on each side of 0, so
//  * hi <= 0: the cell contributes exactly 0;
//  * lo >= 0: it contributes exactly n . V (the sum of L dOmega (n . d_t));
//  * otherwise its children are visited, and a leaf that still straddles the horizon of n
//    is estimated from mu = n . V / F, the flux-weighted mean of n . d_t (in [lo, hi]).
//    When the cell's values have one sign (A = |F|), the mean of the convex k over
//    weights with mean mu on [lo, hi] lies between k(mu) (Jensen) and the chord
//    hi (mu - lo) / (hi - lo) (all weight at lo and hi): the leaf contributes F times the
//    middle of that interval, with half its width times A as the bound. Otherwise (mixed
//    signs) it contributes F k(mu) with the bound A max(k(hi) - k(mu), k(mu) - k(lo)).
// So the value differs from the texel sum by at most `bound` (plus rounding of double
// sums); only finest cells crossing the great circle n . d = 0 contribute to it. Measured:
// 1.3e-4 of E at level 8 on the 1024 x 512 studio sample (four texels a cell), 2.4e-5
// actual (tests/unit/envmap/irradiance_reference_test.cpp). The cost per normal is the number
// of cells met on the way down, O(2^leaf_level), not O(texels).
//
// Determinism: texels are added to cells in the order given (the map's row order); cell
// indices are computed on fixed parts in parallel, the sums on the calling thread; each
// normal's value is a fixed traversal. Results do not depend on the thread count.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "core/parallel.h"
#include "core/vec3.h"

namespace shbake::envmap {

/// Finest level accepted: 2^(k+1) x 2^k leaves. Memory is 235 bytes per leaf (176 per cell
/// of every level): k = 8 takes 31 MB, k = 9 123 MB.
inline constexpr int kMaxReferenceLevel = 9;

struct IrradianceEstimate {
  std::array<double, 3> value{};  ///< E_c(n), channels R, G, B
  std::array<double, 3> bound{};  ///< |value - texel sum| <= bound, per channel
};

class IrradianceReference {
 public:
  /// Leaves of 2^(leaf_level+1) x 2^leaf_level cells. Throws Error(invalid_argument) for
  /// leaf_level outside [0, kMaxReferenceLevel].
  explicit IrradianceReference(int leaf_level);

  /// The finest level worth using for a map of `texels` texels, at most max_level: the
  /// level whose leaf count first reaches the texel count (finer leaves would hold one
  /// texel or none).
  static int level_for(std::int64_t texels, int max_level) noexcept;

  /// Adds texels with unit directions dirs[i] (in the frame the normals will be given in),
  /// solid angles omega[i] and R, G, B values rgb[3 i ..]; texels with omega 0 are skipped.
  /// Preconditions: the three spans describe the same texels; values are finite; not
  /// finished.
  void add(std::span<const Vec3> dirs, std::span<const double> omega, std::span<const float> rgb,
           const Exec& exec = {});

  /// Builds the coarser levels. Call once, after the last add and before evaluate.
  void finish();

  /// The irradiance at unit normal n and its error bound. Precondition: finished.
  IrradianceEstimate evaluate(Vec3 n) const noexcept;

  /// evaluate() for every normal (out[i] for normals[i]), spread over exec's threads.
  /// Normals are visited in an order that keeps neighbours together, so that the cells
  /// near one normal's horizon are still in cache for the next; each value is the same as
  /// evaluate() gives. Precondition: out.size() == normals.size(); finished.
  void evaluate(std::span<const Vec3> normals, std::span<IrradianceEstimate> out, const Exec& exec) const;

  int leaf_level() const noexcept { return leaf_level_; }
  int leaf_columns() const noexcept { return 2 << leaf_level_; }
  int leaf_rows() const noexcept { return 1 << leaf_level_; }
  std::int64_t texel_count() const noexcept { return texels_; }
  /// Leaves holding at least one texel.
  std::int64_t occupied_leaves() const noexcept;

 private:
  // One cell. While texels are added, `a` and `b` hold the lower and upper corners of the
  // box of directions; finish() turns them into its centre and half extent.
  struct Node {
    Vec3 a{1e300, 1e300, 1e300};
    Vec3 b{-1e300, -1e300, -1e300};
    std::array<double, 3> flux{};
    std::array<double, 3> abs_flux{};
    std::array<Vec3, 3> moment{};  ///< per channel: sum L dOmega d
    bool occupied = false;
  };

  int cell_of(Vec3 d) const noexcept;
  void visit(int level, int row, int col, Vec3 n, IrradianceEstimate& out) const noexcept;

  int leaf_level_;
  std::vector<std::vector<Node>> levels_;  // levels_[k]: 2^k rows of 2^(k+1) cells
  std::vector<int> scratch_cells_;
  std::int64_t texels_ = 0;
  bool finished_ = false;
};

}  // namespace shbake::envmap
