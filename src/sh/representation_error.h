// SPDX-License-Identifier: MIT
// The irradiance error of a representation (sh/representation.h) against reference
// irradiance at the samples of sh/sphere_samples.h (docs/numerics.md#representation-error).
//
// Per channel c, with E the representation, R the reference at sample k (weight w_k) and
// peak_c = max_k R:
//   rel_k = |E(n_k) - R(n_k)| / max(R(n_k), floor peak_c)   (|E - R| when the denominator is 0)
//   max_relative = max_k rel_k,  rms_relative = sqrt(sum_k w_k rel_k^2 / sum_k w_k),
//   minimum = min_k E(n_k)  (negative where the representation gives negative irradiance),
//   max_over_peak = max_k |E - R| / peak_c.
// The floor (bake uses 1e-3, as `shbake verify` does) keeps directions darker than 10 stops
// below the peak from dominating the relative figures.
//
// Determinism: values are evaluated in parallel into per-sample slots and reduced in sample
// order; the result does not depend on the thread count.
#pragma once

#include <span>
#include <string_view>
#include <vector>

#include "core/parallel.h"
#include "core/vec3.h"
#include "core/word_table.h"
#include "sh/representation.h"
#include "sh/sphere_samples.h"

namespace shbake::sh {

/// What a budget is checked against: the worst channel's max_relative, rms_relative or
/// max_over_peak.
enum class ErrorMetric { max_relative, rms_relative, max_over_peak };

/// The metric of an irradiance budget when none is named: the worst error as a fraction of
/// the brightest irradiance. max_relative divides by max(E_ref, 1e-3 peak) and is met by no
/// representation on most real maps with dark floors (docs/performance.md#representations).
inline constexpr ErrorMetric kDefaultErrorMetric = ErrorMetric::max_over_peak;

/// Every metric by name, the default first: "max-over-peak", "max-relative", "rms-relative"
/// (--error-metric, a manifest's error_metric, the records).
const WordTable<ErrorMetric>& error_metrics();
std::string_view error_metric_name(ErrorMetric metric) noexcept;

struct RepresentationError {
  std::vector<double> max_relative;   ///< per channel
  std::vector<double> rms_relative;
  std::vector<double> max_over_peak;
  std::vector<double> minimum;        ///< per channel, min over the samples of E
  std::vector<double> peak;           ///< per channel, max of the reference
  std::vector<Vec3> worst_direction;  ///< per channel, where max_relative is reached

  /// The largest max_relative over the channels (what a budget is checked against).
  double worst() const noexcept;
  /// The largest rms_relative over the channels.
  double worst_rms() const noexcept;
  /// The largest value of `metric` over the channels.
  double worst(ErrorMetric metric) const noexcept;
};

/// Error of `rep` against reference[k * channels + c] at samples.dirs[k]. Throws
/// Error(invalid_argument) if the sizes disagree.
RepresentationError measure_error(const IrradianceRepresentation& rep, const SphereSamples& samples,
                                  std::span<const double> reference, double relative_floor, const Exec& exec);

}  // namespace shbake::sh
