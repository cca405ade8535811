// SPDX-License-Identifier: MIT
#include "sh/window.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/constants.h"
#include "core/error.h"
#include "sh/irradiance.h"
#include "sh/sphere_min.h"

namespace shbake::sh {
namespace {

constexpr int kCandidates = 32;  // intervals per search pass
constexpr int kPasses = 3;

double sinc(double x) { return x == 0.0 ? 1.0 : std::sin(x) / x; }

bool all_nonnegative(const std::vector<double>& mins) {
  return std::all_of(mins.begin(), mins.end(), [](double v) { return v >= 0.0; });
}

}  // namespace

const WordTable<WindowKind>& window_kinds() {
  static const WordTable<WindowKind> table{
      {"none", WindowKind::none},       {"hann", WindowKind::hann},
      {"lanczos", WindowKind::lanczos}, {"gaussian", WindowKind::gaussian},
      {"sinc4", WindowKind::sinc4},     {"nonnegative", WindowKind::nonnegative},
      {"nonnegative-fit", WindowKind::nonnegative_fit}};
  return table;
}

std::string_view window_name(WindowKind kind) noexcept { return word_of(window_kinds(), kind); }

double resolved_width(const WindowSpec& spec, int lmax) noexcept {
  return spec.width > 0.0 ? spec.width : static_cast<double>(lmax + 1);
}

double resolved_strength(const WindowSpec& spec, int lmax) noexcept {
  if (spec.strength >= 0.0) return spec.strength;
  return lmax == 0 ? 0.0 : 1.0 / (static_cast<double>(lmax) * static_cast<double>(lmax + 1));
}

std::vector<double> sinc4_weights(double s, int lmax) {
  std::vector<double> h(static_cast<std::size_t>(lmax) + 1, 1.0);
  for (int l = 1; l <= lmax; ++l) {
    const double x = l * s;  // l / w
    h[static_cast<std::size_t>(l)] = x < 1.0 ? std::pow(sinc(kPi * x), 4) : 0.0;
  }
  return h;
}

std::vector<double> window_weights(const WindowSpec& spec, int lmax) {
  if (spec.width < 0.0) throw Error(ErrorKind::invalid_argument, "window width must be > 0");
  std::vector<double> h(static_cast<std::size_t>(lmax) + 1, 1.0);
  const double w = resolved_width(spec, lmax);
  switch (spec.kind) {
    case WindowKind::none:
      break;
    case WindowKind::hann:
      for (int l = 1; l <= lmax; ++l) {
        h[static_cast<std::size_t>(l)] = l < w ? 0.5 * (1.0 + std::cos(kPi * l / w)) : 0.0;
      }
      break;
    case WindowKind::lanczos:
      for (int l = 1; l <= lmax; ++l) h[static_cast<std::size_t>(l)] = l < w ? sinc(kPi * l / w) : 0.0;
      break;
    case WindowKind::sinc4:
      h = sinc4_weights(1.0 / w, lmax);
      break;
    case WindowKind::gaussian: {
      const double t = resolved_strength(spec, lmax);
      for (int l = 1; l <= lmax; ++l) h[static_cast<std::size_t>(l)] = std::exp(-t * l * (l + 1.0));
      break;
    }
    case WindowKind::nonnegative:
      throw Error(ErrorKind::internal, "window_weights: nonnegative is a search, not a fixed window");
    case WindowKind::nonnegative_fit:
      throw Error(ErrorKind::internal, "window_weights: nonnegative-fit changes coefficients, not bands");
  }
  return h;
}

std::vector<double> window_rms_change(const ShCoeffs& f, const std::vector<double>& h) {
  std::vector<double> out(static_cast<std::size_t>(f.channels()), 0.0);
  for (int ch = 0; ch < f.channels(); ++ch) {
    double sum = 0.0;
    for (int l = 0; l <= f.lmax(); ++l) {
      const double d = 1.0 - h[static_cast<std::size_t>(l)];
      for (int m = -l; m <= l; ++m) {
        const double v = d * f(sh_index(l, m), ch);
        sum += v * v;
      }
    }
    out[static_cast<std::size_t>(ch)] = std::sqrt(sum / kFourPi);
  }
  return out;
}

NonNegativeWindow nonnegative_window(const ShCoeffs& f, const Exec& exec) {
  for (int ch = 0; ch < f.channels(); ++ch) {
    if (f(0, ch) < 0.0) {
      throw Error(ErrorKind::invalid_input,
                  "window nonnegative: channel " + std::to_string(ch) +
                      " has a negative mean, so no window can make it non-negative");
    }
  }
  const int lmax = f.lmax();
  auto confirmed = [&](double s) {
    ShCoeffs g = f;
    scale_bands(g, sinc4_weights(s, lmax));
    std::vector<double> mins;
    for (const auto& m : sphere_minimum(g, exec)) mins.push_back(m.value);
    return all_nonnegative(mins);
  };
  if (confirmed(0.0)) return {false, 0.0, sinc4_weights(0.0, lmax)};

  // Bracket [lo, hi]: lo fails (on the grid or after refinement), hi passes on the grid.
  double lo = 0.0, hi = 1.0;
  for (int pass = 0; pass < kPasses; ++pass) {
    std::vector<double> s_values;
    std::vector<std::vector<double>> weights;
    for (int k = 1; k <= kCandidates; ++k) {
      const double s = lo + (hi - lo) * k / kCandidates;
      s_values.push_back(s);
      weights.push_back(sinc4_weights(s, lmax));
    }
    const auto mins = grid_minima(f, weights, exec);
    double prev = lo;
    for (std::size_t k = 0; k < s_values.size(); ++k) {
      if (all_nonnegative(mins[k])) {
        lo = prev;
        hi = s_values[k];
        break;
      }
      prev = s_values[k];
    }
  }
  // Confirm with the refined minimum; step up while a dip the grid missed remains.
  double s = hi;
  double increment = 1.0 / (kCandidates * kCandidates * kCandidates);
  while (s < 1.0 && !confirmed(s)) {
    s = std::min(1.0, s + increment);
    increment *= 2.0;
  }
  return {true, s, sinc4_weights(s, lmax)};
}

}  // namespace shbake::sh
