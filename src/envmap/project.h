// SPDX-License-Identifier: MIT
// Projection of an environment map onto SH: L_lm = sum over texels of L(t) Y_lm(Q A d_t) dOmega_t,
// with d_t the texel-centre direction of the layout, A the --axes frame change, Q an optional
// rotation (identity by default; then no multiply is done) and dOmega_t the exact texel
// solid angle (envmap/layout.h), accumulated in double. Since Y_l(Q d) is a combination of
// the same band's Y_l(d), the result with Q equals D(Q) (sh/rotation.h) times the result
// without it, up to rounding.
//
// Determinism: rows are dealt to a fixed number of lanes (row y goes to lane y mod P, with P
// a function of lmax only, never of the thread count). Each lane sums every row into a
// per-row partial, then adds the partials in ascending y; the lanes are added in ascending
// order at the end. Threads only choose which lane runs where, so the result is identical
// byte for byte for any Exec.
//
// Streaming: rows arrive in strips (add_rows), so memory is one strip plus P lane
// accumulators, independent of the image height.
//
// Kernels: for a LatLongLayout at lmax <= 4 each row is projected by the exact separable
// kernel of envmap/latlong_rows.h (same lanes and row order; the frame change is applied
// once to the sum), which agrees with the per-texel sum to rounding; every other layout or
// lmax, or ProjectionMethod::per_texel, evaluates the basis at every texel (the reference).
// Either path takes strips in either texel layout (core/rgb_layout.h) with the same result;
// the row kernel reads planar rows fastest (preferred_layout()).
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "core/axes.h"
#include "core/mat3.h"
#include "core/parallel.h"
#include "core/rgb_layout.h"
#include "core/word_table.h"
#include "envmap/layout.h"
#include "sh/basis.h"
#include "sh/coeffs.h"

namespace shbake::envmap {

class LatLongRowKernel;

/// How a map is integrated (envmap/projection_method.h describes each): the one list the
/// command line, the outputs and every integrator use. The Projector below implements
/// per_texel and row_kernel; automatic and row_kernel give it the row kernel where it
/// applies (a lat-long layout, lmax <= kMaxRowKernelLmax), per_texel and separable never.
enum class ProjectionMethod { automatic, per_texel, separable, row_kernel };

/// Every method by name, in declaration order: "auto", "per-texel", "separable",
/// "row-kernel", as on the command line and in outputs.
const WordTable<ProjectionMethod>& projection_methods();
std::string_view projection_method_name(ProjectionMethod method) noexcept;

struct ProjectOptions {
  int lmax = 2;
  Axes axes;  ///< directions are re-expressed by this before the basis is evaluated
  Mat3 rotation;  ///< then by this orthogonal matrix (w' = rotation w)
  Exec exec;
  ProjectionMethod method = ProjectionMethod::automatic;
};

class Projector {
 public:
  /// Throws Error(invalid_argument) for lmax outside [0, sh::kMaxLmax].
  /// `layout` must outlive the projector.
  Projector(const Layout& layout, const ProjectOptions& options);
  ~Projector();
  Projector(const Projector&) = delete;
  Projector& operator=(const Projector&) = delete;

  /// Adds a strip (core/rgb_layout.h) of the layout's rows. Strips must arrive in
  /// ascending, contiguous order starting at row 0; they may differ in texel layout. The
  /// result does not depend on the texel layouts, byte for byte; planar rows are what the
  /// row kernel reads fastest (preferred_layout()). Preconditions: values are finite (see
  /// envmap/texel_policy.h); rgb.size() == 3 * width * rows. Throws Error(internal) on an
  /// out-of-order strip.
  void add_rows(const Strip& strip);

  /// The strip layout this projector reads fastest: planar rows for the row kernel,
  /// interleaved for the per-texel path.
  RgbLayout preferred_layout() const noexcept {
    return row_kernel_ ? RgbLayout::planar_rows : RgbLayout::interleaved;
  }

  /// True once every row of the layout has been added.
  bool complete() const noexcept;

  /// The coefficients (3 channels). Throws Error(internal) unless complete().
  sh::ShCoeffs result() const;

  /// Texels with non-zero solid angle seen so far, and the sum of their solid angles.
  std::int64_t texel_count() const noexcept;
  double solid_angle_sum() const noexcept;

  /// "latlong-rows (avx512)" etc. for the row kernel, or "per-texel".
  std::string kernel_name() const;
  /// Whether rows go through the lat-long row kernel (see above).
  bool uses_row_kernel() const noexcept { return row_kernel_ != nullptr; }

  /// Number of lanes P used for lmax (a function of lmax only).
  static int lane_count(int lmax) noexcept;

 private:
  struct Lane;
  // Lane `lane`'s rows of the strip [y0, end) from row `first` on (every lane_count_-th),
  // through the row kernel or texel by texel.
  void add_kernel_rows(Lane& lane, int first, int y0, int end, std::span<const float> rgb, RgbLayout layout) const;
  void add_texel_rows(Lane& lane, int first, int y0, int end, std::span<const float> rgb, RgbLayout layout) const;
  const Layout& layout_;
  ProjectOptions options_;
  sh::Basis basis_;
  bool rotate_;  // options_.rotation is not the identity
  std::unique_ptr<LatLongRowKernel> row_kernel_;  // set when the row kernel applies
  int next_row_ = 0;
  std::unique_ptr<Lane[]> lanes_;
  int lane_count_;
};

}  // namespace shbake::envmap
