// SPDX-License-Identifier: MIT
// Fast exact projection of lat-long maps at lmax <= 4, in any frame: the kernel that
// envmap::Projector uses for LatLongLayout input at low lmax (project.h).
//
// Method (the separable transform, as in envmap/latlong_transform.h, with the per-texel
// work cut down for small lmax). In the grid frame g = G d = (d_z, d_x, d_y) the texel
// directions of row y (envmap/latlong.h) have polar angle theta_y and azimuth
//   lon_x = pi (W - 2x - 1) / W,
// so Y_l,+-m(g) = sqrt(2) P̄_lm(cos theta_y) {cos, sin}(m lon_x) (Y_l0 = P̄_l0) and
//   C^grid_l,+-m += dOmega_y sqrt(2) P̄_lm(cos theta_y) S^{cos,sin}_m,c,
//   S^cos_m,c = sum_x L_c(x) cos(m lon_x),  S^sin_m,c = sum_x L_c(x) sin(m lon_x).
// The row's factors come from sh::Basis::eval at azimuth 0, so the basis is the one of the
// per-texel path. Once all rows are in, to_frame() maps the grid-frame coefficients to the
// target frame F (Projector's --axes then rotation): the environment seen in coordinates
// w = F d = (F G^T) g has coefficients D(F G^T) C^grid (sh/rotation.h; Ivanic-Ruedenberg,
// orthogonal to 1e-15 at lmax 4; mirrors included), skipped when F G^T is the identity.
//
// The only per-texel work is the 3 (2 lmax + 1) sums S. Symmetries of the longitudes
// shrink it: for even W, unit u holds texels a = u, b = W-1-u, c = W/2-1-u, d = W/2+u with
// longitudes phi, -phi, pi - phi, phi - pi, so with
//   P1 = a + b, P2 = c + d, D1 = a - b, D2 = d - c,
// the unit adds (P1 + P2) cos(m phi) + (D1 + D2) sin(m phi) for even m and
// (P1 - P2) cos(m phi) + (D1 - D2) sin(m phi) for odd m: 6 products per unit and channel
// at lmax 4 instead of 36 for its four texels. Odd W uses pairs (a, b) only. cos(m phi)
// and sin(m phi) are per-unit tables formed once from the exact angle
// pi ((m (W - 2u - 1)) mod 2W) / W, so no recurrence error grows with m or u.
//
// Arithmetic: double throughout; each float texel is converted once (exactly); sums and
// products are IEEE double operations in a fixed order: units are summed into 8
// interleaved partial sums (unit u into partial u mod 8, in increasing u), added in a
// fixed tree at the end of each row. Each table product is added to its partial sum by an
// explicit fused multiply-add (one rounding; std::fma in the baseline build, so every
// build gives the same bits); the compiler fuses nothing on its own (-ffp-contract=off).
//
// SIMD: the unit loop (latlong_rows_units.inc) is written with GCC vector extensions and
// compiled three times: AVX-512F+VL (vectors of 8 doubles), AVX2+FMA (4) and the x86-64
// baseline (SSE2, 2), the widest the CPU supports picked at run time. Each build handles
// the 8 partial sums in slices of its width, one channel at a time, with the same
// operations on each partial sum in the same order, so the results are identical byte
// for byte (tests/unit/envmap/latlong_rows_test.cpp checks the baseline against the
// others). Rows come in either texel layout (core/rgb_layout.h), with the same result:
// from planar rows a channel's 8 texels are one vector load (plus a permute for the two
// descending streams); from interleaved rows each is picked out of 24 floats by a
// two-source permute. bake/project_map decodes planar strips for this kernel. The memory access pattern and why the next row is prefetched are described in
// latlong_rows_units.inc.
#pragma once

#include <span>
#include <string_view>
#include <vector>

#include "core/buffer.h"
#include "core/mat3.h"
#include "core/rgb_layout.h"
#include "sh/basis.h"
#include "sh/rotation.h"

namespace shbake::envmap {

namespace detail {
struct RowUnitArgs;
}

/// Highest lmax the row kernel serves.
inline constexpr int kMaxRowKernelLmax = 4;

/// Which build of the SIMD unit loop to run.
enum class RowIsa {
  best,      ///< the widest the CPU supports (default)
  avx2,      ///< the AVX2 build if the CPU has AVX2 and FMA, else the baseline
  baseline,  ///< the portable build (SSE2 on x86-64)
};

class LatLongRowKernel {
 public:
  /// Scratch space for one thread; reusable across rows.
  struct Scratch {
    Buffer<double> stage;          // unit combinations of one block of units
    Buffer<double> sums;           // 8 partial sums per (Fourier term, channel), 2 rows
    std::vector<double> legendre;  // the row's basis values at azimuth 0
  };

  /// `frame` maps layout directions to target directions (w = frame d; orthogonal, e.g.
  /// Projector's rotation times its axes matrix). Throws Error(invalid_argument) unless
  /// 0 <= lmax <= kMaxRowKernelLmax and width, height >= 1.
  LatLongRowKernel(int width, int height, int lmax, const Mat3& frame,
                   RowIsa isa = RowIsa::best);

  int lmax() const noexcept { return lmax_; }
  int width() const noexcept { return width_; }

  /// "avx512", "avx2" or "baseline": the build of the unit loop in use.
  std::string_view isa_name() const noexcept;

  /// Exact solid angle of every texel of row y (envmap/latlong.h).
  double row_solid_angle(int y) const noexcept;

  /// Adds row y's grid-frame coefficients dOmega_y sum_x L_c(x) Y_i(G d_x) to
  /// out[3 i + c]. Preconditions: 0 <= y < height; rgb.size() == 3 * width (float R, G, B,
  /// finite, in `layout`: core/rgb_layout.h); out.size() == 3 * (lmax + 1)^2. `next`, when
  /// not empty, is the row the caller adds after this one (3 * width floats): it is
  /// prefetched into the cache while this row runs and does not change the result. Both
  /// layouts give the same result byte for byte; planar rows are faster (each channel's
  /// texels are loaded as whole vectors, with no picking out of R, G, B triples).
  void add_row(int y, std::span<const float> rgb, std::span<double> out, Scratch& scratch,
               std::span<const float> next = {},
               RgbLayout layout = RgbLayout::interleaved) const;

  /// One row of add_rows: add_row's arguments.
  struct Row {
    int y;
    std::span<const float> rgb;
    std::span<double> out;
    std::span<const float> next = {};
  };

  /// add_row for each of `rows` (all in `layout`) in turn, with the same result byte for
  /// byte. At lmax <= 2 the AVX-512 build takes the rows in pairs through one pass over
  /// the cos/sin tables, loading each table vector once for both rows
  /// (latlong_rows_units.inc).
  void add_rows(std::span<const Row> rows, Scratch& scratch,
                RgbLayout layout = RgbLayout::interleaved) const;

  /// out = the coefficients of `grid` (a sum of add_row results) in the target frame.
  /// grid and out hold 3 * (lmax + 1)^2 values and do not overlap.
  void to_frame(std::span<const double> grid, std::span<double> out) const;

  /// The unit loop of one instruction set (internal).
  using UnitLoop = void (*)(const detail::RowUnitArgs&);

 private:
  // Adds row y's coefficients, from its 8 partial sums per (term, channel), to out.
  void finish_row(int y, std::span<const double> sums, std::span<double> out,
                  Scratch& scratch) const;

  int width_;
  int height_;
  int lmax_;
  sh::Basis basis_;
  sh::BandMatrices to_frame_;  // D(frame G^T)
  bool identity_frame_ = false;
  UnitLoop loop_;
  int isa_;                     // index into the names of isa_name()
  // cos(m phi), sin(m phi) for m = 1..lmax, per unit; cache-line aligned, as the unit loop
  // reads them in whole 64-byte vectors (core/buffer.h).
  Buffer<double> tables_;
};

}  // namespace shbake::envmap
