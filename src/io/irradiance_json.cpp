// SPDX-License-Identifier: MIT
#include "io/irradiance_json.h"

#include <string>

#include "core/error.h"
#include "io/json_text.h"
#include "io/records.h"

namespace shbake::io {
namespace {

Json number_array(const std::vector<double>& v, const std::string& what) {
  Json a = Json::array();
  for (double x : v) a.push_back(finite_number(x, what));
  return a;
}

Json rgb(const std::array<double, 3>& v, const std::string& what) {
  return number_array({v[0], v[1], v[2]}, what);
}

Json window_json(const WindowRecord& w) {
  Json j;
  j["name"] = w.name;
  if (!w.family.empty()) j["family"] = w.family;
  if (w.width) j["width"] = finite_number(*w.width, "window width");
  if (w.strength) j["strength"] = finite_number(*w.strength, "window strength");
  j["applied"] = w.applied;
  j["weights"] = number_array(w.weights, "window weight");
  if (!w.min_before.empty()) j["min_before"] = number_array(w.min_before, "minimum before the window");
  if (!w.min_after.empty()) j["min_after"] = number_array(w.min_after, "minimum after the window");
  j["rms_change"] = number_array(w.rms_change, "RMS change of the window");
  return j;
}

Json light_json(const LightRecord& l) {
  Json j;
  j["type"] = "distant";
  j["direction"] = number_array({l.direction.x, l.direction.y, l.direction.z}, "light direction");
  j["solid_angle"] = finite_number(l.solid_angle, "light solid angle");
  j["angular_radius"] = finite_number(l.angular_radius, "light angular radius");
  j["radiance"] = rgb(l.radiance, "light radiance");
  j["irradiance"] = rgb(l.irradiance, "light irradiance");
  j["texels"] = l.texels;
  j["flux_fraction"] = finite_number(l.flux_fraction, "light flux fraction");
  return j;
}

Json sun_json(const SunExtractionRecord& s) {
  Json j;
  j["threshold_ratio"] = finite_number(s.threshold_ratio, "sun threshold ratio");
  j["min_flux_fraction"] = finite_number(s.min_flux_fraction, "sun flux fraction");
  j["max_solid_angle_fraction"] = finite_number(s.max_solid_angle_fraction, "sun solid angle");
  j["luminance_weights"] = rgb(s.luminance_weights, "luminance weights");
  j["median_luminance"] = finite_number(s.median_luminance, "median luminance");
  j["threshold"] = finite_number(s.threshold, "sun threshold");
  j["total_flux"] = finite_number(s.total_flux, "total flux");
  j["candidate_texels"] = s.candidate_texels;
  j["components"] = s.components;
  j["removed"] = "texels of every light are set to zero; the light carries their flux";
  return j;
}

}  // namespace

std::string format_irradiance_json(const IrradianceDocument& doc) {
  const sh::ShCoeffs& c = doc.coeffs;
  if (static_cast<int>(doc.channels.size()) != c.channels()) {
    throw Error(ErrorKind::internal, "format_irradiance_json: channel names do not match data");
  }
  if (!doc.matrices.empty() && static_cast<int>(doc.matrices.size()) != c.channels()) {
    throw Error(ErrorKind::internal, "format_irradiance_json: one matrix per channel expected");
  }
  const bool over_pi = doc.kind == kKindIrradianceOverPi;
  Json j;
  j["format"] = kIrradianceFormat;
  j["schema_version"] = kIrradianceSchemaVersion;
  j["kind"] = doc.kind;
  j["lmax"] = c.lmax();
  j["num_coeffs"] = c.size();
  j["channels"] = doc.channels;
  j["color_space"] = color_space_json(doc.color_space);
  j["convention"] = convention_json(doc.axes, doc.frame_rotation);
  j["units"] = over_pi ? "E_lm / pi with E_lm = A_l L_lm: the radiance reflected by a Lambertian "
                         "surface of albedo 1, in the input's linear radiance units"
                       : "E_lm = A_l L_lm: irradiance, in the input's linear radiance units "
                         "times steradians";
  Json coeffs = Json::array();
  for (int i = 0; i < c.size(); ++i) {
    Json row = Json::array();
    for (int ch = 0; ch < c.channels(); ++ch) {
      row.push_back(finite_number(c(i, ch), "coefficient " + std::to_string(i)));
    }
    coeffs.push_back(std::move(row));
  }
  j["coefficients"] = std::move(coeffs);
  if (!doc.matrices.empty()) {
    j["matrix_form"] = "E_2(n) = n^T M n with n = (x, y, z, 1); rows listed top to bottom; the l <= 2 "
                "part of the function above (Ramamoorthi-Hanrahan eq. 12, exact constants)";
    Json m;
    for (int ch = 0; ch < c.channels(); ++ch) {
      Json rows = Json::array();
      for (const auto& r : doc.matrices[static_cast<std::size_t>(ch)]) {
        rows.push_back(number_array({r[0], r[1], r[2], r[3]}, "matrix entry"));
      }
      m[doc.channels[static_cast<std::size_t>(ch)]] = std::move(rows);
    }
    j["matrices"] = std::move(m);
  }
  j["window"] = window_json(doc.window);
  if (doc.sun_extraction) {
    j["sun_extraction"] = sun_json(*doc.sun_extraction);
    Json lights = Json::array();
    for (const auto& l : doc.lights) lights.push_back(light_json(l));
    j["lights"] = std::move(lights);
  }
  if (doc.source) j["source"] = source_json(*doc.source);
  if (doc.projection) j["projection"] = projection_json(*doc.projection);
  if (!doc.rotations.empty()) j["rotations"] = rotations_json(doc.rotations);
  if (doc.input) {
    Json in;
    in["path"] = portable_path(doc.input->path);
    in["sha256"] = doc.input->sha256;
    in["format"] = doc.input->format;
    in["kind"] = doc.input->kind;
    j["input"] = std::move(in);
  }
  j["tool"] = tool_json();
  return to_json_text(j);
}

}  // namespace shbake::io
