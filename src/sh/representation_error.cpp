// SPDX-License-Identifier: MIT
#include "sh/representation_error.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"

namespace shbake::sh {

namespace {

double largest(const std::vector<double>& v) noexcept {
  return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
}

}  // namespace

const WordTable<ErrorMetric>& error_metrics() {
  static const WordTable<ErrorMetric> table{{"max-over-peak", ErrorMetric::max_over_peak},
                                            {"max-relative", ErrorMetric::max_relative},
                                            {"rms-relative", ErrorMetric::rms_relative}};
  return table;
}

std::string_view error_metric_name(ErrorMetric metric) noexcept { return word_of(error_metrics(), metric); }

double RepresentationError::worst() const noexcept { return largest(max_relative); }

double RepresentationError::worst_rms() const noexcept { return largest(rms_relative); }

double RepresentationError::worst(ErrorMetric metric) const noexcept {
  switch (metric) {
    case ErrorMetric::max_relative: return largest(max_relative);
    case ErrorMetric::rms_relative: return largest(rms_relative);
    case ErrorMetric::max_over_peak: return largest(max_over_peak);
  }
  return 0.0;
}

RepresentationError measure_error(const IrradianceRepresentation& rep, const SphereSamples& samples,
                                  std::span<const double> reference, double relative_floor, const Exec& exec) {
  const auto nc = static_cast<std::size_t>(rep.channels);
  if (reference.size() != samples.size() * nc) {
    throw Error(ErrorKind::invalid_argument, "measure_error: " + std::to_string(reference.size()) +
                                                 " reference values for " + std::to_string(samples.size()) +
                                                 " samples of " + std::to_string(nc) + " channel(s)");
  }
  std::vector<double> value(reference.size());
  parallel_for(exec, samples.size(), [&](std::size_t k) {
    evaluate(rep, samples.dirs[k], std::span(value).subspan(k * nc, nc));
  });
  RepresentationError out;
  out.peak.assign(nc, 0.0);
  for (std::size_t k = 0; k < samples.size(); ++k) {
    for (std::size_t c = 0; c < nc; ++c) out.peak[c] = std::max(out.peak[c], reference[k * nc + c]);
  }
  out.max_relative.assign(nc, 0.0);
  out.rms_relative.assign(nc, 0.0);
  out.max_over_peak.assign(nc, 0.0);
  out.minimum.assign(nc, 0.0);
  out.worst_direction.assign(nc, Vec3{});
  double weight = 0.0;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    weight += samples.weights[k];
    for (std::size_t c = 0; c < nc; ++c) {
      const double r = reference[k * nc + c], e = value[k * nc + c];
      const double denom = std::max(r, relative_floor * out.peak[c]);
      const double diff = std::fabs(e - r);
      const double rel = denom > 0.0 ? diff / denom : diff;
      if (k == 0 || rel > out.max_relative[c]) {
        out.max_relative[c] = rel;
        out.worst_direction[c] = samples.dirs[k];
      }
      out.rms_relative[c] += samples.weights[k] * rel * rel;
      if (out.peak[c] > 0.0) out.max_over_peak[c] = std::max(out.max_over_peak[c], diff / out.peak[c]);
      out.minimum[c] = k == 0 ? e : std::min(out.minimum[c], e);
    }
  }
  for (double& r : out.rms_relative) r = weight > 0.0 ? std::sqrt(r / weight) : 0.0;
  return out;
}

}  // namespace shbake::sh
