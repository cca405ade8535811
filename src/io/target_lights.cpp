// SPDX-License-Identifier: MIT
#include "io/target_lights.h"

#include <cstdio>
#include <string>

#include "core/constants.h"
#include "io/records.h"
#include "targets/lights.h"

namespace shbake::io {
namespace {

using targets::EngineLight;

constexpr double kDegrees = 180.0 / kPi;

std::vector<EngineLight> lights_of(const targets::EngineData& data) {
  std::vector<EngineLight> out;
  for (const auto& l : data.lights) out.push_back(targets::engine_light(data.target, data.scale, l));
  return out;
}

Json vec_json(Vec3 v, const char* what) {
  return Json::array({finite_number(v.x, what), finite_number(v.y, what), finite_number(v.z, what)});
}

std::array<double, 3> srgb(const std::array<double, 3>& linear) {
  return {targets::srgb_encode(linear[0]), targets::srgb_encode(linear[1]), targets::srgb_encode(linear[2])};
}

Json degrees_json(const std::array<double, 3>& v) { return rgb_json(v, "light rotation"); }

// "rgb(r%, g%, b%)" with twelve decimals: three.js Color.setStyle reads it as sRGB and
// converts it to linear (ColorManagement), without the 8-bit rounding of a hex colour.
std::string css_percent_rgb(const std::array<double, 3>& linear) {
  const auto e = srgb(linear);
  char buf[128];
  std::snprintf(buf, sizeof buf, "rgb(%.12f%%, %.12f%%, %.12f%%)", 100.0 * e[0], 100.0 * e[1], 100.0 * e[2]);
  return buf;
}

std::string light_name(const std::string& name, std::size_t i) { return name + " sun " + std::to_string(i); }

}  // namespace

Json three_object(const std::string& type, const std::string& name) {
  Json j;
  j["type"] = type;
  j["name"] = name;
  j["layers"] = 1;
  j["matrix"] = Json::array({1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1});
  j["up"] = Json::array({0, 1, 0});
  return j;
}

Json three_light_objects(const targets::EngineData& data, const std::string& name) {
  Json objects = Json::array();
  const auto lights = lights_of(data);
  for (std::size_t i = 0; i < lights.size(); ++i) {
    const EngineLight& l = lights[i];
    const std::string target_uuid = "shbake-sun-" + std::to_string(i) + "-target";
    Json light = three_object("DirectionalLight", light_name(name, i));
    light["uuid"] = "shbake-sun-" + std::to_string(i);
    light["matrix"][12] = finite_number(l.to_light.x, "light");
    light["matrix"][13] = finite_number(l.to_light.y, "light");
    light["matrix"][14] = finite_number(l.to_light.z, "light");
    light["color"] = css_percent_rgb(l.color);
    light["intensity"] = finite_number(l.intensity, "light intensity");
    light["target"] = target_uuid;
    objects.push_back(std::move(light));
    Json target = three_object("Object3D", light_name(name, i) + " target");
    target["uuid"] = target_uuid;
    objects.push_back(std::move(target));
  }
  return objects;
}

Json babylon_lights(const targets::EngineData& data, const std::string& name) {
  Json out = Json::array();
  const auto lights = lights_of(data);
  for (std::size_t i = 0; i < lights.size(); ++i) {
    const EngineLight& l = lights[i];
    Json j;
    j["name"] = light_name(name, i);
    j["id"] = "shbake-sun-" + std::to_string(i);
    j["type"] = 1;
    j["direction"] = vec_json(-1.0 * l.to_light, "light");
    j["diffuse"] = rgb_json(l.color, "light colour");
    j["specular"] = rgb_json(l.color, "light colour");
    j["intensity"] = finite_number(l.intensity, "light intensity");
    j["radius"] = finite_number(l.angular_radius, "light");
    out.push_back(std::move(j));
  }
  return out;
}

Json gltf_punctual_lights(const targets::EngineData& data, const std::string& name) {
  Json out = Json::array();
  const auto lights = lights_of(data);
  for (std::size_t i = 0; i < lights.size(); ++i) {
    Json j;
    j["name"] = light_name(name, i);
    j["type"] = "directional";
    j["color"] = rgb_json(lights[i].color, "light colour");
    j["intensity"] = finite_number(lights[i].intensity, "light intensity");
    out.push_back(std::move(j));
  }
  return out;
}

Json gltf_light_nodes(const targets::EngineData& data, const std::string& name) {
  Json out = Json::array();
  const auto lights = lights_of(data);
  for (std::size_t i = 0; i < lights.size(); ++i) {
    const auto q = targets::rotation_from_z(lights[i].to_light);
    Json j;
    j["name"] = light_name(name, i);
    j["rotation"] = Json::array({finite_number(q[0], "rotation"), finite_number(q[1], "rotation"),
                                 finite_number(q[2], "rotation"), finite_number(q[3], "rotation")});
    j["extensions"]["KHR_lights_punctual"]["light"] = i;
    out.push_back(std::move(j));
  }
  return out;
}

Json unity_lights(const targets::EngineData& data) {
  Json out = Json::array();
  for (const EngineLight& l : lights_of(data)) {
    Json j;
    j["type"] = "Directional";
    j["color"] = rgb_json(srgb(l.color), "light colour");
    j["color_linear"] = rgb_json(l.color, "light colour");
    j["intensity"] = finite_number(l.intensity, "light intensity");
    j["forward"] = vec_json(-1.0 * l.to_light, "light");
    j["eulerAngles"] = degrees_json(targets::unity_euler_degrees(l.to_light));
    j["angular_diameter"] = finite_number(2.0 * l.angular_radius * kDegrees, "light");
    out.push_back(std::move(j));
  }
  return out;
}

Json unreal_lights(const targets::EngineData& data) {
  Json out = Json::array();
  for (const EngineLight& l : lights_of(data)) {
    const auto r = targets::unreal_rotator_degrees(l.to_light);
    Json j;
    j["class"] = "DirectionalLight";
    j["Intensity"] = finite_number(l.intensity, "light intensity");
    j["LightColor"] = rgb_json(l.color, "light colour");
    j["Rotation"] = {{"Pitch", finite_number(r[0], "rotation")}, {"Yaw", finite_number(r[1], "rotation")},
                     {"Roll", finite_number(r[2], "rotation")}};
    j["forward"] = vec_json(-1.0 * l.to_light, "light");
    j["LightSourceAngle"] = finite_number(2.0 * l.angular_radius * kDegrees, "light");
    out.push_back(std::move(j));
  }
  return out;
}

Json godot_lights(const targets::EngineData& data) {
  Json out = Json::array();
  for (const EngineLight& l : lights_of(data)) {
    const auto c = srgb(l.color);
    Json j;
    j["class"] = "DirectionalLight3D";
    j["light_color"] = Json::array({finite_number(c[0], "light colour"), finite_number(c[1], "light colour"),
                                    finite_number(c[2], "light colour"), 1.0});
    j["light_energy"] = finite_number(l.intensity, "light intensity");
    j["rotation_degrees"] = degrees_json(targets::godot_euler_degrees(l.to_light));
    j["basis_z"] = vec_json(l.to_light, "light");
    j["light_angular_distance"] = finite_number(2.0 * l.angular_radius * kDegrees, "light");
    out.push_back(std::move(j));
  }
  return out;
}

Json directx_lights(const targets::EngineData& data) {
  Json out = Json::array();
  for (const auto& l : data.lights) {
    std::array<double, 3> e{};
    for (std::size_t c = 0; c < 3; ++c) e[c] = data.scale * l.irradiance[c];
    Json j;
    j["direction"] = vec_json(l.direction, "light");
    j[data.scale == 1.0 ? "irradiance" : "irradiance_over_pi"] = rgb_json(e, "light");
    j["angular_radius"] = finite_number(l.angular_radius, "light");
    out.push_back(std::move(j));
  }
  return out;
}

std::string filament_sun_lines(const targets::EngineData& data) {
  std::string out;
  const auto lights = lights_of(data);
  const auto triple = [](double a, double b, double c) {
    return "(" + finite_number(a, "light").dump() + ", " + finite_number(b, "light").dump() + ", " +
           finite_number(c, "light").dump() + ");";
  };
  for (std::size_t i = 0; i < lights.size(); ++i) {
    const EngineLight& l = lights[i];
    const std::string label = " // sun " + std::to_string(i) + ", ";
    const Vec3 d = -1.0 * l.to_light;
    out += triple(d.x, d.y, d.z) + label + "LightManager::Builder::direction (the way the light travels)\n";
    out += triple(l.color[0], l.color[1], l.color[2]) + label + "color, linear\n";
    out += "(" + finite_number(l.intensity, "light intensity").dump() + ");" + label +
           "intensity, lux at IndirectLight intensity 1\n";
    out += "(" + finite_number(l.angular_radius * kDegrees, "light").dump() + ");" + label +
           "sunAngularRadius, degrees\n";
  }
  return out;
}

}  // namespace shbake::io
