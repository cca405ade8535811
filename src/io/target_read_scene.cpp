// SPDX-License-Identifier: MIT
// The scene layouts of io/target_read.h: a three.js ObjectLoader scene and a glTF 2.0
// document, whose lights are found by walking their node trees.
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "core/error.h"
#include "core/mat3.h"
#include "io/json_input.h"
#include "io/json_limits.h"
#include "io/target_read_fields.h"

namespace shbake::io::target_fields {

using targets::Target;

namespace {

struct Affine {
  Mat3 linear;
  Vec3 t;
};

Affine compose(const Affine& parent, const Affine& local) {
  return {parent.linear * local.linear, parent.linear * local.t + parent.t};
}

// ObjectLoader's "matrix": 16 numbers, column-major (Matrix4.toArray).
Affine three_matrix(const Fields& f, const InputJson& obj, const std::string& where) {
  const InputJson* m = f.find(obj, "matrix");
  if (!m) return {};
  const auto e = f.numbers(*m, 16, where + ".matrix");
  Affine a;
  for (std::size_t i = 0; i < 3; ++i) {
    for (std::size_t j = 0; j < 3; ++j) a.linear.m[i][j] = e[j * 4 + i];
  }
  a.t = {e[12], e[13], e[14]};
  return a;
}

// Color.setHex (sRGB) or Color.setStyle "rgb(r%, g%, b%)" / "rgb(r, g, b)" (sRGB), as linear.
std::array<double, 3> three_color(const Fields& f, const InputJson& v, const std::string& field) {
  if (v.is_number_integer()) {
    const auto hex = v.get<std::int64_t>();
    if (hex < 0 || hex > 0xFFFFFF) bad(f.name(), field + " must be a colour 0 .. 0xFFFFFF");
    const auto byte = [hex](int shift) { return static_cast<double>((hex >> shift) & 255) / 255.0; };
    return srgb_decoded({byte(16), byte(8), byte(0)});
  }
  const std::string s = v.is_string() ? v.get<std::string>() : std::string();
  if (s.size() < 5 || s.compare(0, 4, "rgb(") != 0 || s.back() != ')') {
    unsupported(f.name(), field + " is " + v.dump() + "; verify reads a hex number or \"rgb(r%, g%, b%)\"");
  }
  std::array<double, 3> out{};
  std::size_t at = 4;
  for (std::size_t k = 0; k < 3; ++k) {
    while (at < s.size() && s[at] == ' ') ++at;
    double x = 0.0;
    const auto [end, ec] = std::from_chars(s.data() + at, s.data() + s.size(), x);
    if (ec != std::errc() || !std::isfinite(x)) bad(f.name(), field + " '" + s + "' is not a CSS rgb() colour");
    at = static_cast<std::size_t>(end - s.data());
    const bool percent = at < s.size() && s[at] == '%';
    if (percent) ++at;
    out[k] = percent ? x / 100.0 : x / 255.0;
    while (at < s.size() && s[at] == ' ') ++at;
    const char expected = k < 2 ? ',' : ')';
    if (at >= s.size() || s[at] != expected) bad(f.name(), field + " '" + s + "' is not a CSS rgb() colour");
    ++at;
  }
  return srgb_decoded(out);
}

struct ThreeScene {
  std::vector<std::pair<const InputJson*, Affine>> probes;
  std::vector<std::pair<const InputJson*, Affine>> lights;
  std::map<std::string, Vec3> positions;  // world position by uuid
};

void walk_three(const Fields& f, const InputJson& obj, const Affine& parent, const std::string& where,
                ThreeScene& scene) {
  if (!obj.is_object()) bad(f.name(), where + " must be an object");
  const Affine world = compose(parent, three_matrix(f, obj, where));
  const InputJson* type = f.find(obj, "type");
  const std::string t = type && type->is_string() ? type->get<std::string>() : std::string();
  if (t == "LightProbe") scene.probes.emplace_back(&obj, world);
  if (t == "DirectionalLight") scene.lights.emplace_back(&obj, world);
  if (t == "PointLight" || t == "SpotLight" || t == "RectAreaLight" || t == "HemisphereLight" ||
      t == "AmbientLight") {
    unsupported(f.name(), where + " is a " + t + "; verify compares a LightProbe and DirectionalLights");
  }
  if (const InputJson* uuid = f.find(obj, "uuid"); uuid && uuid->is_string()) {
    scene.positions[uuid->get<std::string>()] = world.t;
  }
  if (const InputJson* children = array_or_null(f, obj, "children", where)) {
    for (std::size_t i = 0; i < children->size(); ++i) {
      walk_three(f, (*children)[i], world, where + ".children[" + std::to_string(i) + "]", scene);
    }
  }
}

}  // namespace

void read_three(const Fields& f, const InputJson& j, TargetFile& out) {
  const InputJson& root = f.get(j, "object", "");
  ThreeScene scene;
  walk_three(f, root, {}, "object", scene);
  if (scene.probes.empty()) bad(f.name(), "the scene holds no LightProbe");
  if (scene.probes.size() > 1) {
    unsupported(f.name(), "the scene holds " + std::to_string(scene.probes.size()) + " LightProbes; verify reads one");
  }
  const InputJson& probe = *scene.probes.front().first;
  const double intensity = f.number_or(probe, "intensity", 1.0, "LightProbe");
  const auto sh = f.numbers(f.get(probe, "sh", "LightProbe"), 27, "LightProbe.sh");
  for (int i = 0; i < 9; ++i) {
    for (int ch = 0; ch < 3; ++ch) out.numbers(i, ch) = intensity * sh[static_cast<std::size_t>(3 * i + ch)];
  }
  for (const auto& [light, world] : scene.lights) {
    Vec3 target{};
    if (const InputJson* uuid = f.find(*light, "target"); uuid && uuid->is_string()) {
      if (const auto it = scene.positions.find(uuid->get<std::string>()); it != scene.positions.end()) {
        target = it->second;
      }
    }
    const Vec3 d = world.t - target;
    if (!(length(d) > 0.0)) bad(f.name(), "a DirectionalLight sits at its target: no direction");
    const InputJson* color = f.find(*light, "color");
    const std::array<double, 3> c = color ? three_color(f, *color, "DirectionalLight.color") : std::array{1.0, 1.0, 1.0};
    out.lights.push_back(light_of(normalize(d), c, f.number_or(*light, "intensity", 1.0, "DirectionalLight"), 0.0));
  }
  if (const InputJson* user = f.find(root, "userData")) {
    if (const InputJson* p = f.find(*user, "shbake")) {
      out.provenance = read_provenance(f, *p, Target::three, 2, "object.userData.shbake");
    }
  }
}

namespace {

// ---- glTF ----------------------------------------------------------------------------

Mat3 quaternion_matrix(const std::array<double, 4>& q) {
  const double x = q[0], y = q[1], z = q[2], w = q[3];
  return Mat3::from_rows({1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                         {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                         {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)});
}

std::array<double, 4> quaternion(const Fields& f, const InputJson& v, const std::string& field) {
  const auto q = f.numbers(v, 4, field);
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (!(std::fabs(n - 1.0) <= 1e-6)) bad(f.name(), field + " must be a unit quaternion");
  return {q[0] / n, q[1] / n, q[2] / n, q[3] / n};
}

// The node's linear part: matrix (column-major) or rotation (scale does not turn a light).
Mat3 gltf_node_linear(const Fields& f, const InputJson& node, const std::string& where) {
  if (const InputJson* m = f.find(node, "matrix")) {
    const auto e = f.numbers(*m, 16, where + ".matrix");
    Mat3 a;
    for (std::size_t i = 0; i < 3; ++i) {
      for (std::size_t j = 0; j < 3; ++j) a.m[i][j] = e[j * 4 + i];
    }
    return a;
  }
  if (const InputJson* r = f.find(node, "rotation")) return quaternion_matrix(quaternion(f, *r, where + ".rotation"));
  return Mat3::identity();
}

void walk_gltf(const Fields& f, const InputJson& nodes, const InputJson& punctual, std::size_t index,
               const Mat3& parent, int depth, TargetFile& out) {
  const std::string where = "nodes[" + std::to_string(index) + "]";
  if (index >= nodes.size() || depth > kJsonMaxDepth) bad(f.name(), where + " does not exist (or nodes form a cycle)");
  const InputJson& node = nodes[index];
  const Mat3 world = parent * gltf_node_linear(f, node, where);
  if (const InputJson* ext = f.find(node, "extensions")) {
    if (const InputJson* k = f.find(*ext, "KHR_lights_punctual")) {
      const InputJson& li = f.get(*k, "light", where + ".extensions.KHR_lights_punctual");
      if (!li.is_number_unsigned() || li.get<std::size_t>() >= punctual.size()) {
        bad(f.name(), where + " names a KHR_lights_punctual light that does not exist");
      }
      const std::string lw = "extensions.KHR_lights_punctual.lights[" + li.dump() + "]";
      const InputJson& light = punctual[li.get<std::size_t>()];
      const InputJson& type = f.get(light, "type", lw);
      if (type != "directional") {
        unsupported(f.name(), lw + " is a " + type.dump() + " light; verify compares directional lights");
      }
      const InputJson* color = f.find(light, "color");
      const auto c = color ? f.rgb(*color, lw + ".color") : std::array{1.0, 1.0, 1.0};
      const Vec3 z = world * Vec3{0.0, 0.0, 1.0};
      if (!(length(z) > 0.0)) bad(f.name(), where + " has a singular matrix");
      out.lights.push_back(light_of(normalize(z), c, f.number_or(light, "intensity", 1.0, lw), 0.0));
    }
  }
  if (const InputJson* children = array_or_null(f, node, "children", where)) {
    for (const InputJson& c : *children) {
      if (!c.is_number_unsigned()) bad(f.name(), where + ".children must hold node indices");
      walk_gltf(f, nodes, punctual, c.get<std::size_t>(), world, depth + 1, out);
    }
  }
}

}  // namespace

void read_gltf(const Fields& f, const InputJson& j, TargetFile& out) {
  const InputJson& scenes = f.get(j, "scenes", "");
  const std::size_t s = j.contains("scene") && j["scene"].is_number_unsigned() ? j["scene"].get<std::size_t>() : 0;
  if (!scenes.is_array() || s >= scenes.size()) bad(f.name(), "the document has no scene " + std::to_string(s));
  const InputJson& scene = scenes[s];
  const std::string sw = "scenes[" + std::to_string(s) + "]";
  const InputJson& ibl_ref = f.get(f.get(f.get(scene, "extensions", sw), "EXT_lights_image_based", sw + ".extensions"),
                                   "light", sw + ".extensions.EXT_lights_image_based");
  const InputJson& lights = f.get(f.get(f.get(j, "extensions", ""), "EXT_lights_image_based", "extensions"),
                                  "lights", "extensions.EXT_lights_image_based");
  if (!ibl_ref.is_number_unsigned() || !lights.is_array() || ibl_ref.get<std::size_t>() >= lights.size()) {
    bad(f.name(), sw + " names an EXT_lights_image_based light that does not exist");
  }
  const std::string lw = "extensions.EXT_lights_image_based.lights[" + ibl_ref.dump() + "]";
  const InputJson& ibl = lights[ibl_ref.get<std::size_t>()];
  if (const InputJson* r = f.find(ibl, "rotation")) {
    const auto q = quaternion(f, *r, lw + ".rotation");
    if (!(std::fabs(q[3]) >= 1.0 - 1e-12)) {
      unsupported(f.name(), lw + ".rotation is not the identity; verify reads unrotated image-based lights");
    }
  }
  const double intensity = f.number_or(ibl, "intensity", 1.0, lw);
  out.numbers = f.rows(f.get(ibl, "irradianceCoefficients", lw), 2, 3, lw + ".irradianceCoefficients");
  for (double& v : out.numbers.data()) v *= intensity;
  const InputJson* ext = f.find(j, "extensions");
  const InputJson* k = ext ? f.find(*ext, "KHR_lights_punctual") : nullptr;
  static const InputJson kNone = InputJson::array();
  const InputJson* punctual = k ? &f.get(*k, "lights", "extensions.KHR_lights_punctual") : &kNone;
  if (!punctual->is_array()) bad(f.name(), "extensions.KHR_lights_punctual.lights must be an array");
  if (const InputJson* roots = array_or_null(f, scene, "nodes", sw)) {
    const InputJson* nodes = f.find(j, "nodes");
    if (!nodes || !nodes->is_array()) bad(f.name(), sw + " names nodes but the document has none");
    for (const InputJson& r : *roots) {
      if (!r.is_number_unsigned()) bad(f.name(), sw + ".nodes must hold node indices");
      walk_gltf(f, *nodes, *punctual, r.get<std::size_t>(), Mat3::identity(), 0, out);
    }
  }
  if (const InputJson* extras = f.find(ibl, "extras")) {
    if (const InputJson* p = f.find(*extras, "shbake")) {
      out.provenance = read_provenance(f, *p, Target::gltf, 2, lw + ".extras.shbake");
    }
  }
}

}  // namespace shbake::io::target_fields
