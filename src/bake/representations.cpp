// SPDX-License-Identifier: MIT
#include "bake/representations.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "bake/irradiance.h"
#include "bake/verify.h"
#include "core/error.h"
#include "io/files.h"
#include "sh/sphere_samples.h"

namespace shbake::bake {
namespace {

int highest_lmax(const std::vector<sh::RepresentationSpec>& candidates) {
  int lmax = 2;
  for (const auto& s : candidates) {
    if (s.basis == sh::RepresentationBasis::sh) lmax = std::max(lmax, s.lmax);
  }
  return lmax;
}

struct SunPart {
  sh::ShCoeffs residual{0, 3};
  std::vector<sh::DistantLight> lights;
  std::vector<io::LightRecord> records;
  std::optional<io::SunExtractionRecord> extraction;
};

SunPart extract_sun(const MapInput& input, int lmax, const RepresentationsOptions& options) {
  IrradianceOptions o;
  o.lmax = lmax;
  o.axes = options.axes;
  o.exec = options.exec;
  o.sun = options.sun;
  IrradianceBake bake = irradiance_from_map(input, o);
  SunPart out;
  out.residual = bake.radiance;
  out.records = bake.document.lights;
  out.extraction = bake.document.sun_extraction;
  for (const io::LightRecord& l : out.records) {
    out.lights.push_back({l.direction, {l.irradiance[0], l.irradiance[1], l.irradiance[2]}});
  }
  return out;
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

}  // namespace

io::RepresentationsReport measure_representations(const MapInput& input, const std::vector<sh::RepresentationSpec>& candidates,
                                              const RepresentationsOptions& options) {
  if (candidates.empty()) throw Error(ErrorKind::invalid_argument, "representations: no candidate given");
  if (!(options.relative_floor > 0.0 && options.relative_floor < 1.0)) {
    throw Error(ErrorKind::invalid_argument, "representations: the relative floor must be in (0, 1)");
  }
  const int lmax = highest_lmax(candidates);
  ShFile frame;
  frame.axes = options.axes.to_string();
  MapPass pass = read_map_in_frame(input, lmax, &frame, options.max_level, options.exec);

  io::RepresentationsReport report;
  const sh::SphereSamples samples = sh::sphere_samples(options.sample_rows);
  report.sample_rows = samples.rows;
  report.normals = samples.size();
  report.relative_floor = options.relative_floor;
  report.reference_columns = pass.reference.leaf_columns();
  report.reference_rows = pass.reference.leaf_rows();
  std::vector<envmap::IrradianceEstimate> est(samples.size());
  pass.reference.evaluate(samples.dirs, est, options.exec);
  std::vector<double> reference(samples.size() * 3);
  std::array<double, 3> peak{};
  for (std::size_t k = 0; k < samples.size(); ++k) {
    for (std::size_t c = 0; c < 3; ++c) {
      reference[3 * k + c] = est[k].value[c];
      peak[c] = std::max(peak[c], est[k].value[c]);
    }
  }
  for (std::size_t k = 0; k < samples.size(); ++k) {
    for (std::size_t c = 0; c < 3; ++c) {
      const double denom = std::max(est[k].value[c], options.relative_floor * peak[c]);
      if (denom > 0.0) report.reference_bound = std::max(report.reference_bound, est[k].bound[c] / denom);
    }
  }

  std::optional<SunPart> sun;
  std::vector<double> residual_reference;
  if (std::any_of(candidates.begin(), candidates.end(), [](const auto& s) { return s.sun; })) {
    sun = extract_sun(input, lmax, options);
    report.lights = sun->records;
    report.sun_extraction = sun->extraction;
    residual_reference = reference;
    for (std::size_t k = 0; k < samples.size(); ++k) {
      for (const sh::DistantLight& l : sun->lights) {
        const double cosine = std::max(0.0, dot(samples.dirs[k], l.direction));
        for (std::size_t c = 0; c < 3; ++c) residual_reference[3 * k + c] -= l.irradiance[c] * cosine;
      }
    }
    if (sun->lights.empty()) report.notes.push_back("no compact source found: the +sun candidates are left out");
  }

  sh::RepresentationInput in;
  in.luminance_weights.assign(options.sun.luminance_weights.begin(), options.sun.luminance_weights.end());
  in.samples = &samples;
  in.exec = options.exec;
  for (const sh::RepresentationSpec& spec : candidates) {
    if (spec.sun && sun->lights.empty()) continue;
    in.radiance = spec.sun ? &sun->residual : &pass.projected.document.coeffs;
    in.irradiance = spec.sun ? residual_reference : reference;
    in.lights = spec.sun ? sun->lights : std::vector<sh::DistantLight>{};
    io::MeasuredRepresentation row;
    row.representation = sh::build_representation(spec, in);
    row.error = sh::measure_error(row.representation, samples, reference, options.relative_floor, options.exec);
    row.name = sh::representation_name(spec);
    report.rows.push_back(std::move(row));
  }
  report.warnings = pass.projected.warnings;
  if (pass.projected.texels.negative > 0) {
    report.warnings.push_back(pass.projected.negative_file + ": " + std::to_string(pass.projected.texels.negative) +
                              " negative texel values (policy " +
                              std::string(envmap::policy_name(input.texels.negative)) + ")");
  }
  report.map = std::move(pass.projected.document);
  return report;
}

RepresentationChoice choose_representation(const io::RepresentationsReport& report, double budget,
                                           sh::ErrorMetric metric) noexcept {
  RepresentationChoice best;
  bool any = false;
  for (std::size_t i = 0; i < report.rows.size(); ++i) {
    const auto& r = report.rows[i];
    const double e = r.error.worst(metric);
    if (!(e <= budget)) continue;
    const auto& b = report.rows[best.index];
    if (!any || r.representation.floats() < b.representation.floats() ||
        (r.representation.floats() == b.representation.floats() && e < b.error.worst(metric))) {
      best.index = i;
      any = true;
    }
  }
  if (any) {
    best.met = true;
    return best;
  }
  for (std::size_t i = 1; i < report.rows.size(); ++i) {
    if (report.rows[i].error.worst(metric) < report.rows[best.index].error.worst(metric)) best.index = i;
  }
  return best;
}

std::size_t require_budget(const io::RepresentationsReport& report, double budget, sh::ErrorMetric metric) {
  if (!(budget > 0.0 && std::isfinite(budget))) {
    throw Error(ErrorKind::invalid_argument, "the irradiance error budget must be a positive number, not " + num(budget));
  }
  const RepresentationChoice c = choose_representation(report, budget, metric);
  if (!c.met) {
    const io::MeasuredRepresentation& best = report.rows[c.index];
    const auto& source = report.map.source;
    throw Error(ErrorKind::limit, (source ? io::portable_path(source->path) + ": " : std::string()) +
                                      "no representation meets the irradiance error budget " + num(budget) +
                                      " (" + std::string(sh::error_metric_name(metric)) + "); the best reached is " +
                                      num(best.error.worst(metric)) +
                                      ", by " + best.name);
  }
  return c.index;
}

}  // namespace shbake::bake
