// SPDX-License-Identifier: MIT
#include "io/irradiance_json.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <string>

#include "core/error.h"
#include "io/coeff_rows.h"
#include "io/json_input.h"
#include "io/json_text.h"
#include "io/records.h"

namespace shbake::io {
namespace {

Json window_json(const WindowRecord& w) {
  Json j;
  j["name"] = w.name;
  if (!w.family.empty()) j["family"] = w.family;
  if (w.width) j["width"] = finite_number(*w.width, "window width");
  if (w.strength) j["strength"] = finite_number(*w.strength, "window strength");
  j["applied"] = w.applied;
  if (!w.weights.empty()) j["weights"] = finite_numbers(w.weights, "window weight");
  if (!w.min_before.empty()) j["min_before"] = finite_numbers(w.min_before, "minimum before the window");
  if (!w.min_after.empty()) j["min_after"] = finite_numbers(w.min_after, "minimum after the window");
  j["rms_change"] = finite_numbers(w.rms_change, "RMS change of the window");
  return j;
}

Json light_json(const LightRecord& l) {
  Json j;
  j["type"] = "distant";
  j["direction"] = finite_numbers({l.direction.x, l.direction.y, l.direction.z}, "light direction");
  j["solid_angle"] = finite_number(l.solid_angle, "light solid angle");
  j["angular_radius"] = finite_number(l.angular_radius, "light angular radius");
  j["radiance"] = rgb_json(l.radiance, "light radiance");
  j["irradiance"] = rgb_json(l.irradiance, "light irradiance");
  j["texels"] = l.texels;
  j["flux_fraction"] = finite_number(l.flux_fraction, "light flux fraction");
  return j;
}

Json sun_json(const SunExtractionRecord& s) {
  Json j;
  j["threshold_ratio"] = finite_number(s.threshold_ratio, "sun threshold ratio");
  j["min_flux_fraction"] = finite_number(s.min_flux_fraction, "sun flux fraction");
  j["max_solid_angle_fraction"] = finite_number(s.max_solid_angle_fraction, "sun solid angle");
  j["luminance_weights"] = rgb_json(s.luminance_weights, "luminance weights");
  j["median_luminance"] = finite_number(s.median_luminance, "median luminance");
  j["threshold"] = finite_number(s.threshold, "sun threshold");
  j["total_flux"] = finite_number(s.total_flux, "total flux");
  j["candidate_texels"] = s.candidate_texels;
  j["components"] = s.components;
  j["removed"] = "texels of every light are set to zero; the light carries their flux";
  return j;
}

}  // namespace

std::string format_irradiance_json(const IrradianceDocument& doc, const CancelToken& cancel) {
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
  j["coefficients"] = nullptr;  // written row by row, finite (json_text.h)
  if (!doc.matrices.empty()) {
    j["matrix_form"] = "E_2(n) = n^T M n with n = (x, y, z, 1); rows listed top to bottom; the l <= 2 "
                "part of the function above (Ramamoorthi-Hanrahan eq. 12, exact constants)";
    Json m;
    for (int ch = 0; ch < c.channels(); ++ch) {
      Json rows = Json::array();
      for (const auto& r : doc.matrices[static_cast<std::size_t>(ch)]) {
        rows.push_back(finite_numbers({r[0], r[1], r[2], r[3]}, "matrix entry"));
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
  if (doc.error_estimate) j["error_estimate"] = error_estimate_json(*doc.error_estimate);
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
  const NumberRows rows{static_cast<std::size_t>(c.size()), static_cast<std::size_t>(c.channels()),
                        [&c](std::size_t i, std::size_t ch) { return c(static_cast<int>(i), static_cast<int>(ch)); }};
  return to_json_text(j, "coefficients", rows, cancel);
}

}  // namespace shbake::io

namespace shbake::io {
namespace {

[[noreturn]] void bad_irradiance(const std::string& name, const std::string& what) {
  throw Error(ErrorKind::invalid_input, name + ": reading irradiance: " + what);
}

std::array<double, 3> three_numbers(const InputJson& v, const std::string& name, const std::string& field) {
  if (!v.is_array() || v.size() != 3) bad_irradiance(name, field + " must hold 3 numbers");
  std::array<double, 3> out{};
  for (std::size_t k = 0; k < 3; ++k) {
    if (!v[k].is_number()) bad_irradiance(name, field + " must hold 3 numbers");
    out[k] = v[k].get<double>();
  }
  return out;
}

double number_field(const InputJson& obj, const char* key, const std::string& name, const std::string& where) {
  const auto it = obj.find(key);
  if (it == obj.end() || !it->is_number()) bad_irradiance(name, where + "." + key + " must be a number");
  return it->get<double>();
}

IrradianceDocument parse_irradiance_checked(std::string_view text, const std::string& name,
                                            const CancelToken& cancel) {
  CoeffRows rows;
  rows.poll = CancelPoll(cancel, kJsonEventWork);
  const InputJson j = parse_taking_rows(text, {name, "reading irradiance"}, rows);
  if (!j.is_object()) bad_irradiance(name, "expected a JSON object");
  const auto format = j.find("format");
  if (format == j.end() || !format->is_string()) bad_irradiance(name, "missing field 'format'");
  if (format->get<std::string>() != kIrradianceFormat) {
    bad_irradiance(name, "format is '" + format->get<std::string>() + "', expected " + kIrradianceFormat +
                             " (engine target files hold another convention; use the native file)");
  }
  const auto version = j.find("schema_version");
  if (version == j.end() || int64_value(*version) != kIrradianceSchemaVersion) {
    bad_irradiance(name, "unsupported schema_version (this tool reads version " +
                             std::to_string(kIrradianceSchemaVersion) + ")");
  }
  const auto kind = j.find("kind");
  if (kind == j.end() || !kind->is_string() ||
      (*kind != kKindIrradiance && *kind != kKindIrradianceOverPi)) {
    bad_irradiance(name, std::string("field 'kind' must be ") + kKindIrradiance + " or " + kKindIrradianceOverPi);
  }
  // The fields both files share are checked by the coefficient-file parser itself.
  InputJson common;
  common["format"] = kCoeffFormat;
  common["schema_version"] = kCoeffSchemaVersion;
  for (const char* key : {"kind", "lmax", "channels", "coefficients", "convention", "color_space", "source",
                          "projection", "rotations"}) {
    if (const auto it = j.find(key); it != j.end()) common[key] = *it;
  }
  const ReadCoeffs read = coeff_document(common, rows, name);
  const CoeffDocument& c = read.doc;
  IrradianceDocument doc;
  doc.kind = c.kind;
  doc.channels = c.channels;
  doc.coeffs = c.coeffs;
  doc.axes = c.axes;
  doc.frame_rotation = c.frame_rotation;
  doc.rotations = c.rotations;
  doc.color_space = c.color_space;
  doc.source = c.source;
  doc.projection = c.projection;
  if (const auto w = j.find("window"); w != j.end() && w->is_object()) {
    doc.window.name = w->value("name", std::string("none"));
    doc.window.applied = w->value("applied", false);
  }
  if (const auto lights = j.find("lights"); lights != j.end()) {
    if (!lights->is_array()) bad_irradiance(name, "field 'lights' must be an array");
    for (const InputJson& l : *lights) {
      if (!l.is_object()) bad_irradiance(name, "field 'lights' must hold objects");
      LightRecord rec;
      const auto d = three_numbers(l.value("direction", InputJson()), name, "lights[].direction");
      rec.direction = read.basis_frame * Vec3{d[0], d[1], d[2]};
      const double len = length(rec.direction);
      // Written to 17 digits as a unit vector; anything else was edited or damaged.
      if (!(std::fabs(len - 1.0) <= 1e-9)) bad_irradiance(name, "lights[].direction is not a unit vector");
      rec.solid_angle = number_field(l, "solid_angle", name, "lights[]");
      rec.angular_radius = number_field(l, "angular_radius", name, "lights[]");
      rec.radiance = three_numbers(l.value("radiance", InputJson()), name, "lights[].radiance");
      rec.irradiance = three_numbers(l.value("irradiance", InputJson()), name, "lights[].irradiance");
      const auto texels = l.find("texels");
      if (texels == l.end() || !int64_value(*texels)) {
        bad_irradiance(name, "lights[].texels must be an integer of at most 2^63 - 1");
      }
      rec.texels = *int64_value(*texels);
      rec.flux_fraction = number_field(l, "flux_fraction", name, "lights[]");
      doc.lights.push_back(rec);
    }
  }
  return doc;
}

}  // namespace

IrradianceDocument parse_irradiance_json(std::string_view text, const std::string& name,
                                         const CancelToken& cancel) {
  try {
    return parse_irradiance_checked(text, name, cancel);
  } catch (const nlohmann::json::exception& e) {
    bad_irradiance(name, std::string("unexpected value (") + e.what() + ")");
  }
}

bool is_irradiance_json(std::string_view text) noexcept {
  try {
    // Only the top-level "format" is kept: every other value is discarded as it is parsed
    // (a coefficient file of lmax 2800 as a tree is 1.6 GB).
    bool format_key = false;
    const auto keep = [&format_key](int depth, InputJson::parse_event_t event, const InputJson& parsed) {
      if (depth == 1 && event == InputJson::parse_event_t::key) format_key = parsed == "format";
      return depth == 0 || (depth == 1 && (event == InputJson::parse_event_t::key || format_key));
    };
    const InputJson j = parse_json_input(text, {"", "sniffing"}, keep);
    const auto f = j.is_object() ? j.find("format") : j.end();
    return j.is_object() && f != j.end() && f->is_string() && *f == kIrradianceFormat;
  } catch (...) {
    return false;
  }
}

}  // namespace shbake::io
