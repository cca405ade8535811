// SPDX-License-Identifier: MIT
// Band windows (ringing reduction) and the search for the smallest window that makes an SH
// reconstruction non-negative.
//
// A window multiplies every coefficient of band l by h_l, with h_0 = 1 [1, 2]:
//   hann      h_l = (1 + cos(pi l / w)) / 2            for l < w, else 0     [1]
//   lanczos   h_l = sinc(pi l / w)                     for l < w, else 0     [3]
//   sinc4     h_l = sinc(pi l / w)^4                   for l < w, else 0     [4]
//   gaussian  h_l = exp(-t l (l + 1))  (heat kernel of duration t on the sphere)
// with sinc(x) = sin(x) / x. Defaults: w = lmax + 1; t = 1 / (lmax (lmax + 1)), which makes
// h_lmax = 1/e (t = 0 for lmax 0).
//
// nonnegative: the sinc4 family parameterised by s = 1 / w in [0, 1]; s = 0 is no window and
// s = 1 keeps only band 0, which is non-negative whenever the mean is. The search finds the
// smallest s whose reconstruction is >= 0 in every channel: first on the dense grid of
// sh/sphere_min.h for 33 evenly spaced s, then twice more inside the bracketing interval
// (resolution 1/32^3), then the winner is confirmed with the refined minimum and, if the
// refinement finds a dip the grid missed, the next larger s is tried. This is a robust
// search in the spirit of Sloan's deringing [2] (which solves the l <= 2 case analytically)
// and of Filament's automatic sinc^4 window [4], for any lmax <= kMaxMinimumLmax. The minimum
// need not be monotonic in s; the result is the smallest s found with a non-negative
// reconstruction, which is confirmed, not necessarily the global smallest.
//
// nonnegative-fit is no window: it names the non-negative least-squares fit of
// sh/nonneg_fit.h as the same kind of option, which changes coefficients one by one, not
// by band weights (it has no h_l; bake/irradiance.h applies it).
//
// The RMS change a window causes is exact by Parseval:
//   sqrt( (1 / 4 pi) sum_lm (1 - h_l)^2 f_lm^2 ).
//
// References:
//   [1] P.-P. Sloan, "Stupid Spherical Harmonics (SH) Tricks", GDC 2008.
//   [2] P.-P. Sloan, "Deringing Spherical Harmonics", SIGGRAPH Asia 2017 technical brief.
//   [3] Y. Dobashi et al. (1995), as used by Patapom's GodComplex SH.cpp (sigma factors).
//   [4] google/filament libs/ibl/src/CubemapSH.cpp, sincWindow / windowSH.
#pragma once

#include <string_view>
#include <vector>

#include "core/parallel.h"
#include "core/word_table.h"
#include "sh/coeffs.h"

namespace shbake::sh {

enum class WindowKind { none, hann, lanczos, gaussian, sinc4, nonnegative, nonnegative_fit };

/// Every window by name, in declaration order ("nonnegative-fit" for nonnegative_fit):
/// --window and the records.
const WordTable<WindowKind>& window_kinds();
std::string_view window_name(WindowKind kind) noexcept;

struct WindowSpec {
  WindowKind kind = WindowKind::none;
  double width = 0.0;     ///< hann, lanczos, sinc4: w > 0; 0 selects lmax + 1
  double strength = -1.0; ///< gaussian: t >= 0; negative selects the default
};

/// The width or strength actually used for `spec` at lmax (defaults resolved).
double resolved_width(const WindowSpec& spec, int lmax) noexcept;
double resolved_strength(const WindowSpec& spec, int lmax) noexcept;

/// h_l for l = 0 .. lmax of a fixed window (not nonnegative or nonnegative_fit, which throw
/// Error(internal); none gives all ones).
/// Throws Error(invalid_argument) for a width <= 0 or a negative strength given explicitly.
std::vector<double> window_weights(const WindowSpec& spec, int lmax);

/// sinc4 weights for s = 1 / w in [0, 1] (s = 0: all ones).
std::vector<double> sinc4_weights(double s, int lmax);

/// Per channel, the RMS over the sphere of (windowed - original) for weights h.
std::vector<double> window_rms_change(const ShCoeffs& f, const std::vector<double>& h);

struct NonNegativeWindow {
  bool needed = false;          ///< false when f is already >= 0 everywhere
  double s = 0.0;               ///< 1 / width; 0 when not needed
  std::vector<double> weights;  ///< h_l
};

/// The smallest sinc4 window making every channel of f >= 0 (see the file comment).
/// Throws Error(invalid_input) if a channel's mean (f_00) is negative, since no window can
/// help then; Error(unsupported) for lmax > kMaxMinimumLmax.
NonNegativeWindow nonnegative_window(const ShCoeffs& f, const Exec& exec);

}  // namespace shbake::sh
