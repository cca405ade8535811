// SPDX-License-Identifier: MIT
// The Legendre half of the separable lat-long transform (envmap/latlong_transform.h): for
// a chunk of ring pairs and a range of orders m, the sums
//   A_l,m += sum_r P̄_lm(z_r) G_r,   G = S (l + m even) or D (l + m odd),   l = m .. lmax,
// where ring pair r holds the north ring at z_r = cos theta_r >= 0 and its mirror image
// at -z_r, S = F_north + F_south and D = F_north - F_south are the sum and difference of
// their weighted Fourier coefficients (3 channels, real and imaginary part), and
// P̄_lm(-z) = (-1)^(l+m) P̄_lm(z) lets one recurrence serve both rings. A ring without a
// mirror (the equator of an odd height) is a pair with F_south = 0.
//
// P̄_lm is the fully normalised associated Legendre function of sh/basis.h, by the same
// recurrence with sectoral seeds (Holmes and Featherstone 2002; docs/numerics.md,
// "basis recurrence"), never a factorial:
//   P̄_mm = P̄_m-1,m-1 sqrt((2m+1)/(2m)) s,   P̄_m+1,m = sqrt(2m+3) z P̄_mm,
//   P̄_lm = a_lm (z P̄_l-1,m - b_lm P̄_l-2,m),
// with s = sin theta. The kernel runs it scaled: Q_lm = P̄_lm / d_lm with d_mm = d_m+1,m = 1
// and d_lm = a_lm b_lm d_l-2,m, so that
//   Q_lm = alpha_lm z Q_l-1,m - Q_l-2,m,   alpha_lm = a_lm d_l-1,m / d_lm,
// one multiply and one fused multiply-add a step instead of four operations (ducc0 and
// libsharp rescale theirs to the same end); the sums are of Q, and the caller multiplies A_lm by d_lm
// (LegendreTables::scale). d stays within [0.2, 1.13] up to lmax 2048. Each rounded d or
// alpha perturbs only its own step's coefficient (d_lm Q_lm satisfies P̄'s recurrence with
// b_lm off by one rounding), so the error is that of the unscaled recurrence. z p is
// formed as p - u p from u = 1 - z = s^2 / (1 + z) in blocks that hold a ring with z > 1/2
// (near the poles z has only absolute precision; sh/basis.h).
// Each ring carries a binary exponent e (0 or a negative multiple of 600): a seed falling
// below 2^-60 is scaled up by 2^600, the recurrence runs on scaled values and is scaled
// back once it exceeds 2^540 (tested every degree). A ring contributes while e = 0, so
// values below 2^-60 of the unit normalisation, deep in the evanescent region m > l sin
// theta where P̄_lm decays exponentially, are dropped: they change no coefficient by more
// than 2^-60 sum |G| (8.7e-19, far below the rounding of the sums), and the blocks whose
// rings are all below it cost only the recurrence (as ducc0's 2^-60 tolerance). From the
// order ring_live_until gives for a block's outermost ring on, where the whole block stays
// below 2^-60 at every degree up to lmax, the block is skipped altogether.
//
// Vectorisation: rings in blocks of kRingLanes, the loop over blocks innermost, so every
// operation of the recurrence and the sums acts on kRingLanes rings at once (GCC vector
// extensions, compiled for AVX-512, AVX2 + FMA and the baseline, the widest the CPU has
// chosen at run time; core/isa.h). Lane j of the block sums receives rings j, j + 8, ...
// in ascending order, each by a fused multiply-add (rounded once in every build: the FMA
// instruction, std::fma in the baseline), and the lanes are added in a fixed tree: every
// build gives the same bits, and the result does not depend on how orders m are split
// between threads as long as the split (the ranges [m0, m1)) is the same.
#pragma once

#include <cstddef>
#include <functional>
#include <span>
#include <vector>

#include "core/buffer.h"
#include "core/isa.h"
#include "core/parallel.h"

namespace shbake::envmap {

/// Rings per vector block.
inline constexpr int kRingLanes = 8;

/// The recurrence factors of one lmax: alpha_lm and d_lm (m-major), the seed factors and
/// sqrt(2m+3). 2 (lmax + 1) (lmax + 2) / 2 doubles, built once (a_lm and b_lm are
/// recomputed where needed, by the same expressions).
class LegendreTables {
 public:
  /// Precondition: 0 <= lmax <= sh::kMaxLmax. The orders are filled on exec's threads
  /// (each by the same expressions, so the tables do not depend on the thread count).
  explicit LegendreTables(int lmax, const Exec& exec = {});
  int lmax() const noexcept { return lmax_; }
  /// alpha_lm for l = m + 2 .. lmax, at [l - m - 2].
  const double* alpha(int m) const noexcept { return alpha_.data() + offset_[static_cast<std::size_t>(m)]; }
  /// d_lm for l = m .. lmax, at [l - m]: the sums of order m times these are those of P̄.
  const double* scale(int m) const noexcept { return scale_.data() + sums_[static_cast<std::size_t>(m)] / 6; }
  /// sqrt((2m+1)/(2m)) (m >= 1), and P̄_mm / s^m = K_m as a plain double (it grows as m^(1/4)).
  double seed(int m) const noexcept { return seed_[static_cast<std::size_t>(m)]; }
  double sectoral(int m) const noexcept { return sectoral_[static_cast<std::size_t>(m)]; }
  double first(int m) const noexcept { return first_[static_cast<std::size_t>(m)]; }
  /// Where order m's sums start in the m-major sums array (accumulate_ring_legendre), and
  /// that array's size: 6 (lmax + 1) (lmax + 2) / 2.
  std::size_t sums_offset(int m) const noexcept { return sums_[static_cast<std::size_t>(m)]; }
  std::size_t sums_size() const noexcept { return sums_.back(); }

 private:
  int lmax_;
  std::vector<std::size_t> offset_, sums_;
  RawBuffer<double> alpha_, scale_;
  std::vector<double> seed_, sectoral_, first_;
};

/// One chunk of ring pairs in structure-of-arrays form. `rings` is a multiple of
/// kRingLanes (padding rings have zero data and any finite z, u, s).
struct RingChunk {
  int rings = 0;
  const double* z = nullptr;  ///< cos theta of the north ring, >= 0
  const double* u = nullptr;  ///< 1 - z, accurate
  const double* s = nullptr;  ///< sin theta
  /// Writes frequency bin k's data into `out` (12 rings values): 12 arrays of `rings`
  /// values, S re, S im, D re, D im, each for channels 0, 1, 2 (so S re of channel c starts
  /// at out + c rings). Called by the kernel once per order, just before that order's sums
  /// (the data of one bin stays in the first-level cache, and no chunk-wide copy of every
  /// bin is held); concurrent calls must be safe.
  std::function<void(int bin, std::span<double> out)> fill_bin;
  /// Per block of kRingLanes rings: the block is skipped for orders m >= live_until[k]
  /// (ring_live_until of its ring with the largest s; 0 for a block of padding rings).
  const int* live_until = nullptr;
};

/// The lowest order m from which the ring (z, s) stays below 2^-60 at every degree up to
/// lmax, or lmax + 1. Searched only where the ring is evanescent at lmax (m > (lmax + 1) s,
/// where P̄_lm grows monotonically with l and falls with m), so skipping those orders drops
/// only values the sums drop anyway; rings nearer the equator than the given one (larger s)
/// reach higher orders. Cost O(lmax log lmax).
int ring_live_until(const LegendreTables& tables, double z, double s);

/// Adds to `sums` the sums above, of Q_lm = P̄_lm / d_lm (multiply by tables.scale(m)[l - m]
/// for those of P̄), for every m in [m0, m1) and l in [m, lmax], m-major:
/// order m's degree l at sums[tables.sums_offset(m) + 6 (l - m) + i], i = 0..5 the real
/// parts of channels 0..2, then the imaginary parts (order m's sums are contiguous, so a
/// task streams through its own part). Order m reads bin bin_of_m[m]. The m-ranges of
/// concurrent calls must not overlap. Seeds of m0 are formed directly, later ones by the
/// recurrence, so the result depends on m0 (callers fix their split).
void accumulate_ring_legendre(const LegendreTables& tables, const RingChunk& chunk, int m0,
                              int m1, std::span<const int> bin_of_m, std::span<double> sums,
                              IsaChoice isa = IsaChoice::best);

}  // namespace shbake::envmap
