// SPDX-License-Identifier: MIT
#include "io/manifest_json.h"

#include <filesystem>
#include <limits>
#include <set>

#include "brdf/model_table.h"
#include "core/error.h"
#include "core/text.h"
#include "io/json_input.h"

namespace shbake::io {
namespace {

struct NumberRange {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;
  std::string text() const { return range_text(lo, hi, lo_open, hi_open); }
};

// The ranges formats/manifest.schema.json states (the materials' numbers: material_range).
const NumberRange kMaxError{0.0, 1.0, true, true};
const NumberRange kMaxErrorAngle{0.0, 90.0, true, false};
const NumberRange kIrradianceBudget{0.0, 1e6, true, true};  // as --max-irradiance-error

// A material number's range: the BRDF table's (brdf/model_table.h), as shbake brdf checks it.
NumberRange material_range(brdf::Parameter p) {
  const brdf::ParameterRange r = brdf::parameter_info(p).range.value();
  return NumberRange{r.lo, r.hi, r.lo_open, r.hi_open};
}

// Reads the fields of one JSON object, remembering which keys were used so that unknown
// ones (most often typos) are refused rather than ignored.
class Fields {
 public:
  Fields(const InputJson& object, std::string where, const std::string& file)
      : object_(object), where_(std::move(where)), file_(file) {
    if (!object_.is_object()) fail(where_, "expected a JSON object");
  }

  [[noreturn]] void fail(const std::string& at, const std::string& what) const {
    throw Error(ErrorKind::invalid_input,
                file_ + ": reading the manifest: " + (at.empty() ? "" : at + ": ") + what);
  }

  std::string at(const std::string& key) const { return where_.empty() ? key : where_ + "." + key; }

  const InputJson* find(const std::string& key) {
    used_.insert(key);
    const auto it = object_.find(key);
    return it == object_.end() ? nullptr : &*it;
  }

  std::optional<std::string> string(const std::string& key) {
    const InputJson* v = find(key);
    if (v == nullptr) return std::nullopt;
    return text(*v, at(key));
  }

  // A non-empty string without NUL (which no file name, and no setting, can hold: the
  // operating system would read the name only up to it).
  std::string text(const InputJson& v, const std::string& where) const {
    if (!v.is_string() || v.get<std::string>().empty()) fail(where, "expected a non-empty string");
    const std::string s = v.get<std::string>();
    if (s.find('\0') != std::string::npos) {
      // Made printable here: an exception's what() would end at the NUL.
      fail(where, "'" + printable(s) + "' holds a NUL character (\\u0000), which no file name or setting may hold");
    }
    return s;
  }

  std::string required_string(const std::string& key) {
    std::optional<std::string> s = string(key);
    if (!s) fail(at(key), "missing (required)");
    return *s;
  }

  // A number within `range` (the schema's minimum, maximum and their exclusive forms).
  std::optional<double> number(const std::string& key, const NumberRange& range) {
    const InputJson* v = find(key);
    if (v == nullptr) return std::nullopt;
    if (!v->is_number()) fail(at(key), "expected a number");
    const double x = v->get<double>();
    const bool above = range.lo_open ? x > range.lo : x >= range.lo;
    const bool below = range.hi_open ? x < range.hi : x <= range.hi;
    if (!above || !below) fail(at(key), v->dump() + " is out of range (expected " + range.text() + ")");
    return x;
  }

  // Messages print the number as the manifest writes it: 2^63 is 9223372036854775808 (an
  // unsigned JSON integer), not the -9223372036854775808 of a signed conversion.
  std::optional<std::int64_t> integer(const std::string& key, std::int64_t lo, std::int64_t hi) {
    const InputJson* v = find(key);
    if (v == nullptr) return std::nullopt;
    if (!v->is_number_integer()) fail(at(key), "expected an integer");
    const std::optional<std::int64_t> n = int64_value(*v);
    if (!n || *n < lo || *n > hi) {
      fail(at(key), v->dump() + " is out of range (expected " + std::to_string(lo) + ".." +
                        std::to_string(hi) + ")");
    }
    return *n;
  }

  std::optional<int> small_integer(const std::string& key, int lo, int hi) {
    const std::optional<std::int64_t> n = integer(key, lo, hi);
    if (!n) return std::nullopt;
    return static_cast<int>(*n);
  }

  std::optional<std::vector<std::string>> strings(const std::string& key) {
    const InputJson* v = find(key);
    if (v == nullptr) return std::nullopt;
    if (!v->is_array()) fail(at(key), "expected an array of strings");
    std::vector<std::string> out;
    for (std::size_t k = 0; k < v->size(); ++k) out.push_back(text((*v)[k], at(key) + "[" + std::to_string(k) + "]"));
    return out;
  }

  // Refuses keys that were never asked for. Call after reading every field.
  void finish() const {
    for (auto it = object_.begin(); it != object_.end(); ++it) {
      if (used_.count(it.key()) == 0) fail(at(it.key()), "unknown field");
    }
  }

 private:
  const InputJson& object_;
  std::string where_;
  const std::string& file_;
  std::set<std::string> used_;
};

// A path inside the manifest's folder: relative, without `..` (the rule of the schema's
// relative_path and output), unless the manifest may reach outside its folder
// (ManifestParseOptions::allow_outside). `what` is "input paths" or "the output folder".
void check_inside(const Fields& f, const std::string& at, const std::string& path, bool allow_outside,
                  const std::string& what) {
  if (allow_outside) return;
  const std::filesystem::path p(path);
  if (p.is_absolute()) {
    f.fail(at, "'" + path + "' is an absolute path; " + what + " must lie inside the manifest's folder "
                            "(--allow-outside permits it)");
  }
  for (const auto& part : p) {
    if (part == "..") {
      f.fail(at, "'" + path + "' leaves the manifest's folder ('..'); " + what + " must lie inside it "
                              "(--allow-outside permits it)");
    }
  }
}

void check_input_path(const Fields& f, const std::string& at, const std::string& path, bool allow_outside) {
  check_inside(f, at, path, allow_outside, "input paths");
}

void read_settings(Fields& f, ManifestMapSettings& s) {
  s.layout = f.string("layout");
  s.cube_convention = f.string("cube_convention");
  s.color_space = f.string("color_space");
  s.nonfinite = f.string("nonfinite");
  s.negative = f.string("negative");
  s.max_pixels = f.integer("max_pixels", 1, std::numeric_limits<std::int64_t>::max());
  s.max_resolution = f.small_integer("max_resolution", 1, 1 << 20);
  s.targets = f.strings("targets");
  s.materials = f.strings("materials");
  s.max_irradiance_error = f.number("max_irradiance_error", kIrradianceBudget);
  s.error_metric = f.string("error_metric");
}

void read_degree(Fields& f, ManifestDegree& d) {
  d.max_error = f.number("max_error", kMaxError);
  d.max_error_angle = f.number("max_error_angle", kMaxErrorAngle);
  d.max_lmax = f.small_integer("max_lmax", 0, 64);
}

std::string item_name(Fields& f) {
  const std::string name = f.required_string("name");
  if (!valid_item_name(name)) {
    f.fail(f.at("name"), "'" + name + "' is not a plain name ([A-Za-z0-9][A-Za-z0-9._-]*, at most "
                         "100 characters): it names files in the output folder");
  }
  return name;
}

ManifestMaterial read_material(const InputJson& j, const std::string& where, const std::string& file,
                               const ManifestParseOptions& options) {
  Fields f(j, where, file);
  ManifestMaterial m;
  m.name = item_name(f);
  m.model = f.required_string("model");
  m.albedo = f.number("albedo", material_range(brdf::Parameter::albedo));
  m.exponent = f.number("exponent", material_range(brdf::Parameter::exponent));
  m.alpha = f.number("alpha", material_range(brdf::Parameter::alpha));
  m.roughness = f.number("roughness", material_range(brdf::Parameter::roughness));
  m.f0 = f.number("f0", material_range(brdf::Parameter::f0));
  m.sigma = f.number("sigma", material_range(brdf::Parameter::sigma));
  m.merl = f.string("merl");
  if (m.merl) check_input_path(f, f.at("merl"), *m.merl, options.allow_outside);
  m.merl_lookup = f.string("merl_lookup");
  m.lmax = f.small_integer("lmax", 0, 64);
  read_degree(f, m.degree);
  f.finish();
  return m;
}

ManifestEnvironment read_environment(const InputJson& j, const std::string& where, const std::string& file,
                                     const ManifestParseOptions& options) {
  Fields f(j, where, file);
  ManifestEnvironment e;
  e.name = item_name(f);
  const InputJson* path = f.find("path");
  if (path == nullptr) f.fail(f.at("path"), "missing (required)");
  if (path->is_string()) {
    e.paths = {f.text(*path, f.at("path"))};
  } else if (path->is_array() && path->size() == 6) {
    e.paths = *f.strings("path");
  } else {
    f.fail(f.at("path"), "expected a file name, or an array of six face files (+X, -X, +Y, -Y, +Z, -Z)");
  }
  for (std::size_t k = 0; k < e.paths.size(); ++k) {
    check_input_path(f, f.at("path") + (e.paths.size() > 1 ? "[" + std::to_string(k) + "]" : ""), e.paths[k],
                     options.allow_outside);
  }
  if (auto r = f.strings("rotation")) e.rotation = *r;
  e.subimage = f.small_integer("subimage", 0, std::numeric_limits<int>::max());
  e.layer = f.string("layer");
  e.lmax = f.small_integer("lmax", 0, 64);
  read_settings(f, e.settings);
  f.finish();
  return e;
}

ManifestRotationTable read_table(const InputJson& j, const std::string& where, const std::string& file) {
  Fields f(j, where, file);
  ManifestRotationTable t;
  t.kind = f.required_string("kind");
  t.precision = f.string("precision");
  t.grid = f.string("grid");
  t.resolution = f.small_integer("resolution", 1, 4096);
  t.storage = f.string("storage");
  f.finish();
  return t;
}

}  // namespace

bool valid_item_name(std::string_view name) noexcept {
  if (name.empty() || name.size() > 100) return false;
  for (std::size_t k = 0; k < name.size(); ++k) {
    const char c = name[k];
    const bool alnum = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
    if (!alnum && (k == 0 || (c != '.' && c != '_' && c != '-'))) return false;
  }
  return true;
}

ManifestDocument parse_manifest(std::string_view text, const std::string& name,
                                const ManifestParseOptions& options) {
  const InputJson j = parse_json_input(text, {name, "reading the manifest"});
  Fields f(j, "", name);
  const std::optional<std::string> format = f.string("format");
  if (format != std::string(kManifestFormat)) {
    f.fail("format", std::string("expected \"") + kManifestFormat + "\"");
  }
  const InputJson* version = f.find("schema_version");
  if (version == nullptr || int64_value(*version) != kManifestSchemaVersion) {
    f.fail("schema_version", "expected 1 (this tool reads manifest schema version 1)");
  }
  ManifestDocument doc;
  doc.output = f.required_string("output");
  check_inside(f, "output", doc.output, options.allow_outside, "the output folder");
  doc.quality = f.string("quality");
  doc.working_color_space = f.string("working_color_space");
  doc.ocio_config = f.string("ocio_config");
  if (doc.ocio_config) check_input_path(f, "ocio_config", *doc.ocio_config, options.allow_outside);
  if (const InputJson* d = f.find("defaults")) {
    Fields df(*d, "defaults", name);
    read_settings(df, doc.defaults);
    df.finish();
  }
  if (const InputJson* d = f.find("degree")) {
    Fields df(*d, "degree", name);
    read_degree(df, doc.degree);
    df.finish();
  }
  if (const InputJson* b = f.find("brdf_texture")) {
    Fields bf(*b, "brdf_texture", name);
    doc.brdf_texture.form = bf.string("form");
    doc.brdf_texture.resolution = bf.small_integer("resolution", 1, 65536);
    doc.brdf_texture.pixel_type = bf.string("pixel_type");
    doc.brdf_texture.containers = bf.strings("containers");
    bf.finish();
  }
  if (const InputJson* t = f.find("rotation_tables")) {
    if (!t->is_array()) f.fail("rotation_tables", "expected an array");
    for (std::size_t k = 0; k < t->size(); ++k) {
      doc.rotation_tables.push_back(read_table((*t)[k], "rotation_tables[" + std::to_string(k) + "]", name));
    }
  }
  if (const InputJson* m = f.find("materials")) {
    if (!m->is_array()) f.fail("materials", "expected an array");
    for (std::size_t k = 0; k < m->size(); ++k) {
      doc.materials.push_back(read_material((*m)[k], "materials[" + std::to_string(k) + "]", name, options));
    }
  }
  const InputJson* envs = f.find("environments");
  if (envs == nullptr || !envs->is_array() || envs->empty()) {
    f.fail("environments", "expected a non-empty array");
  }
  for (std::size_t k = 0; k < envs->size(); ++k) {
    doc.environments.push_back(
        read_environment((*envs)[k], "environments[" + std::to_string(k) + "]", name, options));
  }
  f.finish();
  return doc;
}

}  // namespace shbake::io
