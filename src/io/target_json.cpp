// SPDX-License-Identifier: MIT
#include "io/target_json.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <string_view>

#include "core/error.h"
#include "core/version.h"
#include "io/json_text.h"
#include "io/records.h"
#include "io/representation_records.h"
#include "io/target_lights.h"
#include "targets/frame.h"

namespace shbake::io {
namespace {

// Every engine loads these numbers as 32-bit floats (formats/targets.md, "Layout"), where a
// value beyond FLT_MAX becomes infinity: such a value is refused as invalid input, as
// io::format_shader refuses one it cannot write as a float literal.
class EngineNumbers {
 public:
  explicit EngineNumbers(targets::Target t) : target_(targets::target_info(t).name) {}

  /// v as a JSON number; throws Error(invalid_input) naming `what` if |v| > FLT_MAX.
  Json number(double v, const std::string& what) const {
    if (std::fabs(v) <= static_cast<double>(std::numeric_limits<float>::max())) return Json(v);
    char buf[48];
    if (std::isfinite(v)) {
      std::snprintf(buf, sizeof buf, "%.3g", v);
    } else {
      std::snprintf(buf, sizeof buf, "beyond the double range");
    }
    throw Error(ErrorKind::invalid_input,
                "writing the " + std::string(target_) + " target: " + what + " is " + buf +
                    ", outside the float32 range the engine stores (+-3.4e38); scale the map down");
  }
  /// Coefficient i, channel ch of c.
  Json coefficient(const sh::ShCoeffs& c, int i, int ch) const {
    const int l = sh::degree_of_index(i);
    return number(c(i, ch), "coefficient " + std::to_string(i) + " (l " + std::to_string(l) + ", m " +
                                std::to_string(i - l * (l + 1)) + ") of channel " + "RGB"[ch]);
  }

 private:
  std::string_view target_;
};

Json rgb_rows(const EngineNumbers& n, const sh::ShCoeffs& c) {
  Json rows = Json::array();
  for (int i = 0; i < c.size(); ++i) {
    Json row = Json::array();
    for (int ch = 0; ch < c.channels(); ++ch) row.push_back(n.coefficient(c, i, ch));
    rows.push_back(std::move(row));
  }
  return rows;
}

Json channel_array(const EngineNumbers& n, const sh::ShCoeffs& c, int ch) {
  Json a = Json::array();
  for (int i = 0; i < c.size(); ++i) a.push_back(n.coefficient(c, i, ch));
  return a;
}

Json float4(const EngineNumbers& n, const std::array<double, 4>& v, const std::string& name) {
  Json row = Json::array();
  for (std::size_t k = 0; k < 4; ++k) row.push_back(n.number(v[k], name + "[" + std::to_string(k) + "]"));
  return row;
}

Json float4x7(const EngineNumbers& n, const targets::Float4x7& v, const std::string& name) {
  Json rows = Json::array();
  for (std::size_t r = 0; r < v.size(); ++r) rows.push_back(float4(n, v[r], name + "[" + std::to_string(r) + "]"));
  return rows;
}

Json light_json(const EngineNumbers& n, const LightRecord& l) {
  Json j;
  j["direction"] = Json::array({finite_number(l.direction.x, "light"), finite_number(l.direction.y, "light"),
                                finite_number(l.direction.z, "light")});
  j["solid_angle"] = finite_number(l.solid_angle, "light");
  j["angular_radius"] = finite_number(l.angular_radius, "light");
  Json radiance = Json::array(), irradiance = Json::array();
  for (std::size_t c = 0; c < 3; ++c) {
    radiance.push_back(n.number(l.radiance[c], "the light's radiance"));
    irradiance.push_back(n.number(l.irradiance[c], "the light's irradiance"));
  }
  j["radiance"] = std::move(radiance);
  j["irradiance"] = std::move(irradiance);
  return j;
}

Json provenance(const targets::EngineData& data, const IrradianceDocument& doc,
                const TargetRepresentation& representation) {
  const targets::TargetInfo& info = targets::target_info(data.target);
  Json j;
  j["format"] = kTargetFormat;
  j["schema_version"] = kTargetSchemaVersion;
  j["target"] = std::string(info.name);
  j["quantity"] = std::string(info.quantity);
  j["evaluates_to"] = std::string(info.evaluates_to);
  j["kind"] = data.scale == 1.0 ? kKindIrradiance : kKindIrradianceOverPi;
  j["lmax"] = data.coeffs.lmax();
  Json basis;
  basis["basis"] = "real spherical harmonics";
  basis["normalization"] = "orthonormal";
  basis["condon_shortley_phase"] = info.condon_shortley;
  basis["index"] = "l*(l+1)+m";
  j["basis"] = basis;
  Json frame;
  frame["from"] = "openexr-envmap";
  frame["axes"] = data.frame_axes;
  // A rotation recorded by `rotate` or `project --rotation` (Q, after the input's --axes A)
  // happened to the environment before the engine frame change: in shbake's base frame it
  // is R = A^T Q A, and engine directions are axes(frame.axes) R w. A mirror among them
  // flips the handedness.
  double handedness = data.handedness;
  if (doc.frame_rotation) {
    const Mat3 a = targets::axes_matrix(Axes::parse(doc.axes));
    const Mat3 r = transpose(a) * *doc.frame_rotation * a;
    frame["environment_rotation"] = matrix_json(r);
    if (determinant(r) < 0) handedness = -handedness;
  }
  frame["handedness"] = handedness > 0 ? "right" : "left";
  frame["description"] = std::string(info.frame);
  j["frame"] = frame;
  j["color_space"] = color_space_json(doc.color_space);
  j["window"] = doc.window.name;
  if (representation.report) {
    j["representation"] = representation_summary_json(*representation.report, representation.index,
                                                      representation.budget, representation.metric);
  }
  if (doc.sun_extraction) {
    Json lights = Json::array();
    const EngineNumbers n(data.target);
    for (const auto& l : data.lights) lights.push_back(light_json(n, l));
    j["lights"] = std::move(lights);
  }
  if (doc.error_estimate) j["error_estimate"] = error_estimate_json(*doc.error_estimate);
  if (doc.source) j["source"] = source_json(*doc.source);
  if (doc.input) {
    Json in;
    in["path"] = portable_path(doc.input->path);
    in["sha256"] = doc.input->sha256;
    j["input"] = std::move(in);
  }
  j["tool"] = tool_json();
  return j;
}

// A complete glTF 2.0 document: the image-based light (EXT_lights_image_based) referenced
// by the scene, and per extracted light a KHR_lights_punctual directional light on a node
// of that scene.
Json gltf_document(const targets::EngineData& data, const IrradianceDocument& doc, const std::string& name,
                   const TargetRepresentation& representation) {
  Json j;
  j["asset"]["version"] = "2.0";
  j["asset"]["generator"] = std::string("shbake ") + kToolVersion;
  j["extensionsUsed"] = Json::array({"EXT_lights_image_based"});
  if (!data.lights.empty()) j["extensionsUsed"].push_back("KHR_lights_punctual");
  j["scene"] = 0;
  Json scene;
  scene["name"] = name;
  if (!data.lights.empty()) {
    Json nodes = Json::array();
    for (std::size_t i = 0; i < data.lights.size(); ++i) nodes.push_back(i);
    scene["nodes"] = std::move(nodes);
  }
  scene["extensions"]["EXT_lights_image_based"]["light"] = 0;
  j["scenes"] = Json::array({std::move(scene)});
  if (!data.lights.empty()) j["nodes"] = gltf_light_nodes(data, name);
  Json light;
  light["name"] = name;
  light["intensity"] = 1.0;
  light["rotation"] = Json::array({0.0, 0.0, 0.0, 1.0});
  light["irradianceCoefficients"] = rgb_rows(EngineNumbers(data.target), data.coeffs);
  Json extras;
  extras["shbake"] = provenance(data, doc, representation);
  light["extras"] = std::move(extras);
  j["extensions"]["EXT_lights_image_based"]["lights"] = Json::array({std::move(light)});
  if (!data.lights.empty()) j["extensions"]["KHR_lights_punctual"]["lights"] = gltf_punctual_lights(data, name);
  return j;
}

std::string format_filament(const targets::EngineData& data) {
  std::string out;
  const sh::ShCoeffs& c = data.coeffs;
  const EngineNumbers n(data.target);
  for (int l = 0; l <= c.lmax(); ++l) {
    for (int m = -l; m <= l; ++m) {
      const int i = sh::sh_index(l, m);
      out += "(";
      for (int ch = 0; ch < 3; ++ch) {
        if (ch) out += ", ";
        out += n.coefficient(c, i, ch).dump();
      }
      out += "); // L" + std::to_string(l) + std::to_string(m) + ", irradiance, pre-scaled base\n";
    }
  }
  return out + filament_sun_lines(data);
}

// three.js: an ObjectLoader scene of a LightProbe (in a Group with the lights, if any).
Json three_document(const targets::EngineData& data, const IrradianceDocument& doc, const std::string& name,
                   const TargetRepresentation& representation) {
  const sh::ShCoeffs& c = data.coeffs;
  const EngineNumbers n(data.target);
  Json j;
  Json meta;
  meta["version"] = 4.6;
  meta["type"] = "Object";
  meta["generator"] = "shbake";
  Json flat = Json::array();
  for (int i = 0; i < c.size(); ++i) {
    for (int ch = 0; ch < 3; ++ch) flat.push_back(n.coefficient(c, i, ch));
  }
  Json probe = three_object("LightProbe", name);
  probe["color"] = 16777215;
  probe["intensity"] = 1;
  probe["sh"] = std::move(flat);
  // With lights the root is a Group of the probe and the DirectionalLights (and their
  // targets); the provenance is on the root either way.
  Json root = std::move(probe);
  if (!data.lights.empty()) {
    Json group = three_object("Group", name);
    group["children"] = Json::array({std::move(root)});
    for (auto& o : three_light_objects(data, name)) group["children"].push_back(std::move(o));
    root = std::move(group);
  }
  Json user;
  user["shbake"] = provenance(data, doc, representation);
  root["userData"] = std::move(user);
  j["metadata"] = std::move(meta);
  j["object"] = std::move(root);
  return j;
}

Json unity_document(const targets::EngineData& data, const IrradianceDocument& doc,
                    const TargetRepresentation& representation) {
  const sh::ShCoeffs& c = data.coeffs;
  const EngineNumbers n(data.target);
  Json j;
  j["shbake"] = provenance(data, doc, representation);
  Json sh2;
  sh2["layout"] = "sh[rgb, coefficient] stored at rgb * 9 + coefficient";
  Json flat = Json::array();
  for (int ch = 0; ch < 3; ++ch) {
    for (int i = 0; i < c.size(); ++i) flat.push_back(n.coefficient(c, i, ch));
  }
  sh2["coefficients"] = std::move(flat);
  j["SphericalHarmonicsL2"] = std::move(sh2);
  const auto k = targets::unity_shader_constants(c);
  const char* names[7] = {"unity_SHAr", "unity_SHAg", "unity_SHAb", "unity_SHBr",
                          "unity_SHBg", "unity_SHBb", "unity_SHC"};
  Json consts;
  for (std::size_t i = 0; i < 7; ++i) consts[names[i]] = float4(n, k[i], names[i]);
  j["shader_constants"] = std::move(consts);
  if (!data.lights.empty()) j["lights"] = unity_lights(data);
  return j;
}

Json unreal_document(const targets::EngineData& data, const IrradianceDocument& doc,
                    const TargetRepresentation& representation) {
  const sh::ShCoeffs& c = data.coeffs;
  const EngineNumbers n(data.target);
  Json j;
  j["shbake"] = provenance(data, doc, representation);
  Json v;
  v["R"] = channel_array(n, c, 0);
  v["G"] = channel_array(n, c, 1);
  v["B"] = channel_array(n, c, 2);
  j["FSHVectorRGB3"] = std::move(v);
  j["SkyIrradianceEnvironmentMap"] =
      float4x7(n, targets::unreal_sky_irradiance_constants(c), "SkyIrradianceEnvironmentMap");
  if (!data.lights.empty()) j["lights"] = unreal_lights(data);
  return j;
}

}  // namespace

std::string format_target(const targets::EngineData& data, const IrradianceDocument& doc,
                          const std::string& name, const TargetRepresentation& representation) {
  if (data.coeffs.channels() != 3) {
    throw Error(ErrorKind::internal, "format_target: engine targets hold R, G, B");
  }
  const sh::ShCoeffs& c = data.coeffs;
  const EngineNumbers n(data.target);
  Json j;
  switch (data.target) {
    case targets::Target::native:
      throw Error(ErrorKind::internal, "format_target: native is the irradiance file");
    case targets::Target::filament:
      return format_filament(data);
    case targets::Target::three:
      j = three_document(data, doc, name, representation);
      break;
    case targets::Target::unity:
      j = unity_document(data, doc, representation);
      break;
    case targets::Target::unreal:
      j = unreal_document(data, doc, representation);
      break;
    case targets::Target::godot: {
      j["shbake"] = provenance(data, doc, representation);
      Json colors = Json::array();
      for (int i = 0; i < c.size(); ++i) {
        colors.push_back(Json::array({n.coefficient(c, i, 0), n.coefficient(c, i, 1), n.coefficient(c, i, 2), 1.0}));
      }
      j["sh"] = std::move(colors);
      if (!data.lights.empty()) j["lights"] = godot_lights(data);
      break;
    }
    case targets::Target::babylon:
      j["shbake"] = provenance(data, doc, representation);
      j["sphericalHarmonics"] = rgb_rows(n, c);
      if (!data.lights.empty()) j["lights"] = babylon_lights(data, name);
      break;
    case targets::Target::gltf:
      j = gltf_document(data, doc, name, representation);
      break;
    case targets::Target::directx: {
      j["shbake"] = provenance(data, doc, representation);
      j["order"] = c.lmax() + 1;
      j["R"] = channel_array(n, c, 0);
      j["G"] = channel_array(n, c, 1);
      j["B"] = channel_array(n, c, 2);
      if (!data.lights.empty()) j["lights"] = directx_lights(data);
      break;
    }
  }
  return to_json_text(j);
}

}  // namespace shbake::io
