// SPDX-License-Identifier: MIT
#include "io/target_read.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string>

#include "core/axes.h"
#include "core/error.h"
#include "io/coeff_convention.h"
#include "io/coeff_rows.h"
#include "io/json_input.h"
#include "io/target_json.h"
#include "io/target_read_fields.h"

namespace shbake::io {
namespace target_fields {

using targets::EngineLight;
using targets::Target;

[[noreturn]] void bad(const std::string& name, const std::string& what) {
  throw Error(ErrorKind::invalid_input, name + ": " + kStage + ": " + what);
}

[[noreturn]] void unsupported(const std::string& name, const std::string& what) {
  throw Error(ErrorKind::unsupported, name + ": " + kStage + ": " + what);
}

void agree(const Fields& f, double written, double expected, double scale, const std::string& what) {
  if (!(std::fabs(written - expected) <= kAgreement * std::max(scale, 1e-300))) {
    bad(f.name(), what + " disagrees with the field the engine reads (" + std::to_string(written) + " against " +
                      std::to_string(expected) + "); the file was edited in one place only");
  }
}

void agree_vec(const Fields& f, Vec3 written, Vec3 expected, const std::string& what) {
  for (int k = 0; k < 3; ++k) agree(f, written[k], expected[k], 1.0, what);
}

std::array<double, 3> srgb_decoded(const std::array<double, 3>& c) {
  return {targets::srgb_decode(c[0]), targets::srgb_decode(c[1]), targets::srgb_decode(c[2])};
}

EngineLight light_of(Vec3 to_light, const std::array<double, 3>& color, double intensity, double radius) {
  EngineLight l;
  l.to_light = to_light;
  l.color = color;
  l.intensity = intensity;
  l.angular_radius = radius;
  return l;
}

const InputJson* array_or_null(const Fields& f, const InputJson& obj, const char* key, const std::string& where) {
  const InputJson* v = f.find(obj, key);
  if (v && !v->is_array()) bad(f.name(), Fields::path(where, key) + " must be an array");
  return v;
}

// ---- provenance ----------------------------------------------------------------------

TargetProvenance read_provenance(const Fields& f, const InputJson& p, Target structure, int numbers_lmax,
                                 const std::string& where) {
  const std::string& name = f.name();
  const InputJson& format = f.get(p, "format", where);
  if (!format.is_string() || format.get<std::string>() != kTargetFormat) {
    bad(name, where + ".format must be \"" + kTargetFormat + "\"");
  }
  const InputJson& version = f.get(p, "schema_version", where);
  if (!version.is_number_integer() || version.get<int>() != kTargetSchemaVersion) {
    bad(name, "unsupported " + where + ".schema_version (this tool reads version " +
                  std::to_string(kTargetSchemaVersion) + ")");
  }
  const InputJson& target = f.get(p, "target", where);
  const std::string structure_name(targets::target_info(structure).name);
  if (!target.is_string() || target.get<std::string>() != structure_name) {
    bad(name, where + ".target says " + target.dump() + " but the file is laid out as the " + structure_name +
                  " target");
  }
  if (const InputJson* lmax = f.find(p, "lmax"); lmax && *lmax != numbers_lmax) {
    bad(name, where + ".lmax is " + lmax->dump() + " but the file holds lmax " + std::to_string(numbers_lmax));
  }
  TargetProvenance out;
  const InputJson& frame = f.get(p, "frame", where);
  const InputJson& axes = f.get(frame, "axes", where + ".frame");
  if (!axes.is_string()) bad(name, where + ".frame.axes must be a string");
  try {
    out.axes = Axes::parse(axes.get<std::string>()).to_string();
  } catch (const Error& e) {
    bad(name, where + ".frame.axes: " + e.what());
  }
  if (const InputJson* r = f.find(frame, "environment_rotation")) {
    out.environment_rotation = read_stored_matrix(*r, name, where + ".frame.environment_rotation");
  }
  if (const InputJson* k = f.find(p, "kind")) {
    if (!k->is_string() || (*k != kKindIrradiance && *k != kKindIrradianceOverPi)) {
      bad(name, where + ".kind must be " + kKindIrradiance + " or " + kKindIrradianceOverPi);
    }
    out.kind = k->get<std::string>();
  }
  if (const InputJson* w = f.find(p, "window"); w && w->is_string()) out.window = w->get<std::string>();
  read_provenance_records(p, name, out.source, out.color_space);
  return out;
}

}  // namespace target_fields

// This file's public functions and the detection below use the readers' shared names.
using namespace target_fields;
using targets::Target;

namespace {

// ---- detection -----------------------------------------------------------------------

std::optional<Target> structure_of(const std::set<std::string>& keys) {
  const auto has = [&keys](const char* k) { return keys.count(k) > 0; };
  if (has("metadata") && has("object")) return Target::three;
  if (has("asset")) return Target::gltf;
  if (has("SphericalHarmonicsL2")) return Target::unity;
  if (has("FSHVectorRGB3")) return Target::unreal;
  if (has("sphericalHarmonics")) return Target::babylon;
  if (has("R") && has("G") && has("B")) return Target::directx;
  if (has("sh")) return Target::godot;
  return std::nullopt;
}

std::set<std::string> top_level_keys(const InputJson& j) {
  std::set<std::string> keys;
  if (j.is_object()) {
    for (const auto& [k, v] : j.items()) keys.insert(k);
  }
  return keys;
}

bool looks_like_json(std::string_view text) {
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  const std::size_t at = text.find_first_not_of(" \t\r\n");
  return at != std::string_view::npos && text[at] == '{';
}

}  // namespace

std::optional<Target> detect_target(std::string_view text) noexcept {
  try {
    if (!looks_like_json(text)) {
      const std::string name;
      TargetFile f;
      read_filament(text, name, f);
      return Target::filament;
    }
    // Only the top-level keys are kept: every value is discarded as it is parsed, and a
    // top-level "coefficients" (shbake's native files, which no engine layout has) ends
    // the parse at once (a coefficient file of lmax 2800 is 1 GB of text).
    std::set<std::string> keys;
    bool object = false;
    const auto keep = [&](int depth, InputJson::parse_event_t event, const InputJson& parsed) {
      if (depth == 0 && event == InputJson::parse_event_t::object_start) object = true;
      if (depth == 1 && event == InputJson::parse_event_t::key) {
        if (parsed == "coefficients") throw std::invalid_argument("native");
        keys.insert(parsed.get<std::string>());
      }
      return depth == 0;
    };
    parse_json_input(text, {"", kStage}, keep);
    return object ? structure_of(keys) : std::nullopt;
  } catch (...) {
    return std::nullopt;
  }
}

TargetFile parse_target_file(std::string_view text, const std::string& name, std::optional<Target> expected) {
  TargetFile out;
  const auto refuse_other = [&](Target found) {
    if (expected && *expected != found) {
      bad(name, "the file is laid out as the " + std::string(targets::target_info(found).name) + " target, not --target " +
                    std::string(targets::target_info(*expected).name));
    }
  };
  if (!looks_like_json(text)) {
    refuse_other(Target::filament);
    out.target = Target::filament;
    read_filament(text, name, out);
    return out;
  }
  const InputJson j = parse_json_input(text, {name, kStage});
  const std::optional<Target> t = structure_of(top_level_keys(j));
  if (!t) {
    bad(name, "not an engine-target file: none of the engine layouts (three, gltf, unity, unreal, babylon, "
              "directx, godot)");
  }
  refuse_other(*t);
  out.target = *t;
  const Fields f(name);
  try {
    switch (*t) {
      case Target::three: read_three(f, j, out); break;
      case Target::gltf: read_gltf(f, j, out); break;
      case Target::unity: read_unity(f, j, out); break;
      case Target::unreal: read_unreal(f, j, out); break;
      case Target::godot: read_godot(f, j, out); break;
      case Target::babylon: read_babylon(f, j, out); break;
      case Target::directx: read_directx(f, j, out); break;
      case Target::native:
      case Target::filament: break;
    }
    if (*t != Target::three && *t != Target::gltf) {
      if (const InputJson* p = f.find(j, "shbake")) out.provenance = read_provenance(f, *p, *t, out.numbers.lmax(), "shbake");
    }
  } catch (const nlohmann::json::exception& e) {
    bad(name, std::string("unexpected value (") + e.what() + ")");
  }
  if (out.provenance && out.provenance->kind) {
    const bool over_pi = *out.provenance->kind == kKindIrradianceOverPi;
    if (out.target == Target::directx) {
      if (out.over_pi && *out.over_pi != over_pi) bad(name, "the lights' scale disagrees with shbake.kind");
      out.over_pi = over_pi;
    } else if (over_pi != targets::target_info(out.target).evaluates_over_pi) {
      bad(name, "shbake.kind is " + *out.provenance->kind + ", which the " +
                    std::string(targets::target_info(out.target).name) + " target never holds");
    }
  }
  return out;
}

}  // namespace shbake::io
