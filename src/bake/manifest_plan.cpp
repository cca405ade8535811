// SPDX-License-Identifier: MIT
#include "bake/manifest_plan.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <utility>

#include "core/constants.h"
#include "core/error.h"
#include "bake/representation_targets.h"
#include "envmap/quality.h"
#include "io/bake_record.h"
#include "io/coeff_json.h"

namespace shbake::bake {
namespace {

namespace fs = std::filesystem;

std::string number_text(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// Errors about the manifest's meaning, in the form io::parse_manifest uses for its shape.
// The manifest is an input file: a value of it that the library refuses as an argument
// (invalid_argument, a usage error on the command line) is invalid input here.
class Problems {
 public:
  explicit Problems(std::string file) : file_(std::move(file)) {}
  [[noreturn]] void fail(const std::string& at, const std::string& what,
                         ErrorKind kind = ErrorKind::invalid_input) const {
    throw Error(kind == ErrorKind::invalid_argument ? ErrorKind::invalid_input : kind,
                file_ + ": reading the manifest: " + at + ": " + what);
  }
  const std::string& file() const noexcept { return file_; }

 private:
  std::string file_;
};

template <class T>
T pick(const Problems& p, const std::string& at, const std::string& value,
       const std::vector<std::pair<std::string, T>>& choices) {
  std::string list;
  for (const auto& [name, v] : choices) {
    if (name == value) return v;
    list += (list.empty() ? "" : ", ") + name;
  }
  p.fail(at, "'" + value + "' is not one of " + list);
}

// brdf_texture.containers: "exr" and/or "ktx2", each once, "exr" when absent. The texture
// job.output names comes first; with both, that is the EXR and the KTX2 array is the extra
// one (job.ktx2_output), in either order of the list.
std::vector<std::string> texture_containers(const Problems& p, const io::ManifestBrdfTexture& t) {
  if (!t.containers) return {"exr"};
  const std::vector<std::string>& c = *t.containers;
  if (c.empty()) p.fail("brdf_texture.containers", "expected at least one of exr, ktx2");
  for (std::size_t k = 0; k < c.size(); ++k) {
    const std::string at = "brdf_texture.containers[" + std::to_string(k) + "]";
    pick<int>(p, at, c[k], {{"exr", 0}, {"ktx2", 1}});
    if (std::find(c.begin(), c.begin() + static_cast<std::ptrdiff_t>(k), c[k]) != c.begin() + static_cast<std::ptrdiff_t>(k)) {
      p.fail(at, "'" + c[k] + "' is listed twice");
    }
  }
  if (c.size() == 2) return {"exr", "ktx2"};
  return c;
}

std::vector<std::pair<std::string, envmap::Quality>> quality_choices() {
  std::vector<std::pair<std::string, envmap::Quality>> out;
  for (const envmap::Quality q : {envmap::Quality::automatic, envmap::Quality::reference}) {
    out.emplace_back(envmap::quality_name(q), q);
  }
  return out;
}

std::vector<std::pair<std::string, LayoutChoice>> layout_choices() {
  std::vector<std::pair<std::string, LayoutChoice>> out;
  for (const LayoutName& n : layout_names()) out.emplace_back(std::string(n.name), n.choice);
  return out;
}

const std::vector<std::pair<std::string, brdf::ModelKind>> kModels{
    {"lambert", brdf::ModelKind::lambert},       {"phong", brdf::ModelKind::phong},
    {"blinn-phong", brdf::ModelKind::blinn_phong}, {"ggx", brdf::ModelKind::ggx},
    {"oren-nayar", brdf::ModelKind::oren_nayar}, {"measured", brdf::ModelKind::measured}};

// The environment's value of a setting: its own, else the manifest's default.
template <class T>
const std::optional<T>& setting(const std::optional<T>& own, const std::optional<T>& fallback) {
  return own ? own : fallback;
}

struct Lines {
  std::string text;
  void add(const std::string& key, const std::string& value) { text += key + " = " + value + "\n"; }
};

std::string joined(const std::vector<std::string>& v, const std::string& sep) {
  std::string s;
  for (const auto& e : v) s += (s.empty() ? "" : sep) + e;
  return s;
}

std::string join_path(const fs::path& base, const std::string& rel) {
  return (base / rel).lexically_normal().string();
}

// Checks which parameters apply to the model and builds the spec, as `shbake brdf` does.
MaterialSpec material_spec(const Problems& p, const std::string& at, const io::ManifestMaterial& m,
                           const fs::path& base) {
  using brdf::ModelKind;
  MaterialSpec s;
  s.model = pick(p, at + ".model", m.model, kModels);
  struct Param {
    const char* name;
    bool given;
    std::vector<ModelKind> models;
  };
  const std::vector<Param> params{
      {"albedo", m.albedo.has_value(), {ModelKind::lambert, ModelKind::phong, ModelKind::blinn_phong, ModelKind::oren_nayar}},
      {"exponent", m.exponent.has_value(), {ModelKind::phong, ModelKind::blinn_phong}},
      {"alpha", m.alpha.has_value(), {ModelKind::ggx}},
      {"roughness", m.roughness.has_value(), {ModelKind::ggx}},
      {"f0", m.f0.has_value(), {ModelKind::ggx}},
      {"sigma", m.sigma.has_value(), {ModelKind::oren_nayar}},
      {"merl", m.merl.has_value(), {ModelKind::measured}},
      {"merl_lookup", m.merl_lookup.has_value(), {ModelKind::measured}},
  };
  for (const Param& q : params) {
    if (q.given && std::find(q.models.begin(), q.models.end(), s.model) == q.models.end()) {
      p.fail(at + "." + q.name, "does not apply to model " + m.model);
    }
  }
  const auto need = [&](bool given, const char* what) {
    if (!given) p.fail(at, "model " + m.model + " needs " + what);
  };
  switch (s.model) {
    case ModelKind::phong:
    case ModelKind::blinn_phong: need(m.exponent.has_value(), "exponent"); break;
    case ModelKind::ggx:
      need(m.alpha.has_value() != m.roughness.has_value(),
           "exactly one of alpha (GGX alpha) and roughness (alpha = roughness^2)");
      break;
    case ModelKind::oren_nayar: need(m.sigma.has_value(), "sigma"); break;
    case ModelKind::measured: need(m.merl.has_value(), "merl (a MERL binary file)"); break;
    case ModelKind::lambert: break;
  }
  if (m.albedo) s.albedo = *m.albedo;
  if (m.exponent) s.exponent = *m.exponent;
  if (m.alpha) s.alpha = *m.alpha;
  if (m.roughness) s.roughness = *m.roughness;
  if (m.f0) s.f0 = *m.f0;
  if (m.sigma) s.sigma = *m.sigma;
  if (m.merl) s.merl_path = join_path(base, *m.merl);
  if (m.merl_lookup) {
    s.merl_lookup = pick<brdf::MerlLookup>(p, at + ".merl_lookup", *m.merl_lookup,
                                           {{"linear", brdf::MerlLookup::linear},
                                            {"reference", brdf::MerlLookup::reference}});
  }
  return s;
}

// Six face files need layout faces (or auto); layout faces needs six files or a {face} name.
// Checked here so that the message names the manifest's fields (bake::input_files names
// the command line's).
void check_faces(const Problems& p, const std::string& at, const MapInput& in, const std::string& layout) {
  if (!in.face_paths.empty() && in.layout != LayoutChoice::automatic && in.layout != LayoutChoice::faces) {
    p.fail(at + ".layout", "six face files need layout faces (or auto), not " + layout);
  }
  if (in.face_paths.empty() && in.layout == LayoutChoice::faces) {
    try {
      input_files(in);
    } catch (const Error&) {
      p.fail(at + ".path", "layout faces needs an array of six face files, or a file name holding "
                           "{face} (replaced by px, nx, py, ny, pz, nz)");
    }
  }
}

std::string material_description(const io::ManifestMaterial& m) {
  std::string d = m.model;
  const auto add = [&](const char* k, const std::optional<double>& v) {
    if (v) d += std::string(" ") + k + " " + number_text(*v);
  };
  add("albedo", m.albedo);
  add("exponent", m.exponent);
  add("alpha", m.alpha);
  add("roughness", m.roughness);
  add("f0", m.f0);
  add("sigma", m.sigma);
  if (m.merl) d += " merl " + *m.merl;
  return d;
}

std::string target_file(const std::string& env, const targets::TargetInfo& info) {
  return env + "." + std::string(info.name) + (info.text_output ? ".txt" : ".json");
}

std::vector<std::pair<std::string, sh::ErrorMetric>> metric_choices() {
  std::vector<std::pair<std::string, sh::ErrorMetric>> out;
  for (const sh::ErrorMetric m : {sh::ErrorMetric::max_over_peak, sh::ErrorMetric::max_relative,
                                  sh::ErrorMetric::rms_relative}) {
    out.emplace_back(std::string(sh::error_metric_name(m)), m);
  }
  return out;
}

// The environment's irradiance budget (its own settings, else the defaults'), checked
// against what it cannot go with.
std::optional<IrradianceBudget> environment_budget(const Problems& p, const std::string& at,
                                                   const io::ManifestEnvironment& e,
                                                   const io::ManifestMapSettings& d,
                                                   const PlannedEnvironment& env) {
  const io::ManifestMapSettings& s = e.settings;
  const std::optional<double>& max_error = setting(s.max_irradiance_error, d.max_irradiance_error);
  const std::string budget_key = s.max_irradiance_error ? at + ".max_irradiance_error" : "defaults.max_irradiance_error";
  if (!max_error) {
    if (s.error_metric) p.fail(at + ".error_metric", "applies with max_irradiance_error (here or in defaults)");
    return std::nullopt;
  }
  IrradianceBudget b;
  b.max_error = *max_error;
  if (const auto& metric = setting(s.error_metric, d.error_metric)) {
    b.metric = pick(p, s.error_metric ? at + ".error_metric" : "defaults.error_metric", *metric, metric_choices());
  }
  if (!e.rotation.empty()) {
    p.fail(at + ".rotation",
           "an irradiance budget (" + budget_key + ") measures the representations in the map's own frame; a rotated "
           "environment with max_irradiance_error is not supported",
           ErrorKind::unsupported);
  }
  b.candidate_lmax = std::clamp(e.lmax.value_or(2), 2, sh::kMaxRepresentationLmax);
  b.candidates = "l0 .. l" + std::to_string(b.candidate_lmax) + " and the other representations, each also +sun";
  if (e.lmax && *e.lmax > sh::kMaxRepresentationLmax) {
    b.candidates += " (l" + std::to_string(sh::kMaxRepresentationLmax) + " is the highest representation)";
  }
  b.targets = env.targets;
  if (!b.targets.empty()) {
    for (const targets::Target t : b.targets) b.candidate_lmax = std::min(b.candidate_lmax, targets::target_info(t).max_lmax);
    b.candidates = "the SH forms l0 .. l" + std::to_string(b.candidate_lmax) +
                   " every target holds, each also +sun, with nonneg or a window";
  }
  return b;
}

std::string budget_options(const IrradianceBudget& b) {
  return "representation within max_irradiance_error " + number_text(b.max_error) + " (" +
         std::string(sh::error_metric_name(b.metric)) + "), candidates up to l" + std::to_string(b.candidate_lmax) +
         " and +sun";
}

std::string material_options(const PlannedMaterial& pm, const std::string& quality) {
  Lines l;
  l.add("item", "material");
  l.add("material", pm.description);
  l.add("merl_lookup", pm.spec.model == brdf::ModelKind::measured
                           ? (pm.spec.merl_lookup == brdf::MerlLookup::linear ? "linear" : "reference")
                           : "");
  l.add("form", pm.job.form == io::TextureForm::paraboloid ? "paraboloid" : "isotropic");
  l.add("resolution", std::to_string(pm.job.resolution));
  l.add("pixel_type", pm.job.pixel_type == io::PixelType::float32 ? "float" : "half");
  l.add("containers", fs::path(pm.job.output).extension().string().substr(1) +
                          (pm.job.ktx2_output.empty() ? "" : ", ktx2"));
  if (pm.job.lmax) {
    l.add("lmax", std::to_string(*pm.job.lmax));
  } else {
    l.add("degree", "max_error " + number_text(pm.job.max_error) + ", max_error_angle " +
                        number_text(pm.job.max_error_angle) + ", max_lmax " + std::to_string(pm.job.max_lmax));
  }
  l.add("quadrature", "tolerance " + number_text(pm.job.quadrature.tolerance) + ", max_level " +
                          std::to_string(pm.job.quadrature.max_level));
  l.add("quality", quality);
  return l.text;
}

}  // namespace

std::vector<sh::RepresentationSpec> budget_candidates(const IrradianceBudget& budget) {
  std::vector<sh::RepresentationSpec> out = sh::default_representations(budget.candidate_lmax, true);
  std::erase_if(out, [&](const sh::RepresentationSpec& s) {
    return std::any_of(budget.targets.begin(), budget.targets.end(),
                       [&](targets::Target t) { return !target_holds(s, t); });
  });
  return out;
}

std::vector<std::string> known_qualities() {
  std::vector<std::string> out;
  for (const auto& [name, q] : quality_choices()) out.push_back(name);
  return out;
}

Plan make_plan(const io::ManifestDocument& doc, const PlanContext& context) {
  const Problems p(context.manifest_path);
  const fs::path base = fs::path(context.manifest_path).parent_path();
  Plan plan;
  plan.manifest = context.manifest_path;
  plan.output_folder = join_path(base, doc.output);
  plan.output_relative = fs::path(doc.output).lexically_normal().string();
  plan.allow_outside = context.allow_outside;
  // The command line's default when the manifest names none (envmap::kDefaultQuality).
  plan.quality = doc.quality.value_or(std::string(envmap::quality_name(envmap::kDefaultQuality)));
  if (const std::string_view hint = envmap::removed_quality_hint(plan.quality); !hint.empty()) {
    p.fail("quality", "'" + plan.quality + "' " + std::string(hint) +
                          "; use 'auto' or 'reference' (the same bake), or max_resolution N for a coarser grid");
  }
  const envmap::Quality quality = pick(p, "quality", plan.quality, quality_choices());

  io::ColorOptions color;
  if (doc.working_color_space) color.working_space = *doc.working_color_space;
  if (doc.ocio_config) color.config_file = join_path(base, *doc.ocio_config);
  color.config_env = context.ocio_env;
  std::string config_record = "built-in";
  if (doc.ocio_config) {
    config_record = *doc.ocio_config;
  } else if (!context.ocio_env.empty()) {
    config_record = "$OCIO " + io::portable_path(context.ocio_env);
  }

  // Materials: the spec and what it needs, by name.
  std::map<std::string, std::size_t> material_index;
  for (std::size_t k = 0; k < doc.materials.size(); ++k) {
    const std::string at = "materials[" + std::to_string(k) + "]";
    if (!material_index.emplace(doc.materials[k].name, k).second) {
      p.fail(at + ".name", "'" + doc.materials[k].name + "' names two materials");
    }
  }
  std::vector<std::vector<std::string>> lit_by(doc.materials.size());

  // Environments: settings, inputs, which materials they light.
  std::set<std::string> env_names;
  struct EnvDraft {
    PlannedEnvironment env;
    std::vector<std::size_t> materials;
    Lines lines;
  };
  std::vector<EnvDraft> drafts;
  for (std::size_t k = 0; k < doc.environments.size(); ++k) {
    const io::ManifestEnvironment& e = doc.environments[k];
    const std::string at = "environments[" + std::to_string(k) + "]";
    if (!env_names.insert(e.name).second) p.fail(at + ".name", "'" + e.name + "' names two environments");
    const io::ManifestMapSettings& d = doc.defaults;
    const io::ManifestMapSettings& s = e.settings;
    EnvDraft draft;
    PlannedEnvironment& env = draft.env;
    MapInput& in = env.input;
    env.manifest_paths = e.paths;
    in.path = join_path(base, e.paths.front());
    if (e.paths.size() == 6) {
      for (const std::string& f : e.paths) in.face_paths.push_back(join_path(base, f));
    }
    const std::string layout = setting(s.layout, d.layout).value_or("auto");
    in.layout = pick(p, at + ".layout", layout, layout_choices());
    check_faces(p, at, in, layout);
    const std::string cube = setting(s.cube_convention, d.cube_convention).value_or("openexr");
    in.cube_convention = pick<envmap::CubeConvention>(
        p, at + ".cube_convention", cube,
        {{"openexr", envmap::CubeConvention::openexr}, {"gl", envmap::CubeConvention::gl}});
    const std::string nonfinite = setting(s.nonfinite, d.nonfinite).value_or("error");
    in.texels.nonfinite = pick<envmap::NonFinitePolicy>(p, at + ".nonfinite", nonfinite,
                                                        {{"error", envmap::NonFinitePolicy::error},
                                                         {"zero", envmap::NonFinitePolicy::zero},
                                                         {"clamp", envmap::NonFinitePolicy::clamp}});
    const std::string negative = setting(s.negative, d.negative).value_or("keep");
    in.texels.negative = pick<envmap::NegativePolicy>(
        p, at + ".negative", negative,
        {{"keep", envmap::NegativePolicy::keep}, {"clamp", envmap::NegativePolicy::clamp}});
    if (const auto& mp = setting(s.max_pixels, d.max_pixels)) in.read.max_pixels = *mp;
    in.quality.quality = quality;
    if (const auto& mr = setting(s.max_resolution, d.max_resolution)) in.quality.max_resolution = *mr;
    if (e.subimage) in.read.subimage = *e.subimage;
    if (e.layer) in.read.layer = *e.layer;
    in.color = color;
    if (const auto& cs = setting(s.color_space, d.color_space)) in.color.input_space = *cs;
    for (std::size_t r = 0; r < e.rotation.size(); ++r) {
      try {
        env.rotations.push_back(parse_rotation(e.rotation[r]));
      } catch (const Error& err) {
        p.fail(at + ".rotation[" + std::to_string(r) + "]", err.what());
      }
    }
    std::vector<std::pair<std::string, targets::Target>> target_words;
    for (const auto& t : targets::all_targets()) {
      if (t.target != targets::Target::native) target_words.emplace_back(std::string(t.name), t.target);
    }
    const auto& target_list = setting(s.targets, d.targets);
    if (target_list) {
      for (std::size_t t = 0; t < target_list->size(); ++t) {
        const std::string& name = (*target_list)[t];
        const std::string where = at + ".targets[" + std::to_string(t) + "]";
        if (name == "native") p.fail(where, "native is NAME.irradiance.json, which is always written");
        const targets::Target target = pick(p, where, name, target_words);
        if (std::find(env.targets.begin(), env.targets.end(), target) == env.targets.end()) {
          env.targets.push_back(target);
        }
      }
    }
    if (const auto& mats = setting(s.materials, d.materials)) {
      for (std::size_t m = 0; m < mats->size(); ++m) {
        const auto it = material_index.find((*mats)[m]);
        if (it == material_index.end()) {
          p.fail(at + ".materials[" + std::to_string(m) + "]", "no material is named '" + (*mats)[m] + "'");
        }
        if (std::find(draft.materials.begin(), draft.materials.end(), it->second) == draft.materials.end()) {
          draft.materials.push_back(it->second);
        }
      }
    } else {
      for (std::size_t m = 0; m < doc.materials.size(); ++m) draft.materials.push_back(m);
    }
    for (const std::size_t m : draft.materials) {
      env.materials.push_back(doc.materials[m].name);
      lit_by[m].push_back(e.name);
    }
    Lines& l = draft.lines;
    l.add("item", "environment");
    l.add("paths", joined(e.paths, " | "));
    l.add("layout", layout);
    l.add("cube_convention", cube);
    l.add("subimage", std::to_string(in.read.subimage));
    l.add("layer", in.read.layer);
    l.add("max_pixels", std::to_string(in.read.max_pixels));
    l.add("max_resolution", in.quality.max_resolution > 0 ? std::to_string(in.quality.max_resolution) : "none");
    l.add("nonfinite", nonfinite);
    l.add("negative", negative);
    l.add("input_colorspace", in.color.input_space.empty() ? "from the file" : in.color.input_space);
    l.add("working_colorspace", in.color.working_space.empty() ? io::kDefaultWorkingSpace : in.color.working_space);
    l.add("ocio_config", config_record);
    l.add("rotation", joined(e.rotation, " | "));
    std::vector<std::string> target_names;
    for (const targets::Target t : env.targets) target_names.emplace_back(targets::target_info(t).name);
    l.add("targets", joined(target_names, ","));
    env.budget = environment_budget(p, at, e, d, env);
    l.add("irradiance", env.budget ? budget_options(*env.budget) : "lmax 2, window none");
    drafts.push_back(std::move(draft));
  }

  if (doc.defaults.error_metric &&
      std::none_of(drafts.begin(), drafts.end(), [](const EnvDraft& dr) { return dr.env.budget.has_value(); })) {
    p.fail("defaults.error_metric", "applies with max_irradiance_error, which no environment has");
  }

  // Glossy materials that some environment lights: their degree.
  const io::ManifestDegree& dd = doc.degree;
  std::vector<std::optional<std::size_t>> planned_material(doc.materials.size());
  for (std::size_t k = 0; k < doc.materials.size(); ++k) {
    const io::ManifestMaterial& m = doc.materials[k];
    const std::string at = "materials[" + std::to_string(k) + "]";
    PlannedMaterial pm;
    pm.spec = material_spec(p, at, m, base);
    pm.description = material_description(m);
    if (m.merl) pm.merl_manifest_path = *m.merl;
    if (pm.spec.model == brdf::ModelKind::lambert) {
      if (m.lmax || m.degree.max_error || m.degree.max_error_angle || m.degree.max_lmax) {
        p.fail(at, "a lambert material needs no BRDF texture (its shading is albedo x E / pi): "
                   "lmax and degree settings do not apply");
      }
      continue;
    }
    if (lit_by[k].empty()) {
      plan.notes.push_back("material " + m.name + ": lit by no environment; no BRDF texture");
      continue;
    }
    BrdfTextureJob& job = pm.job;
    const io::ManifestBrdfTexture& t = doc.brdf_texture;
    if (t.form) {
      job.form = pick<io::TextureForm>(p, "brdf_texture.form", *t.form,
                                       {{"paraboloid", io::TextureForm::paraboloid},
                                        {"isotropic", io::TextureForm::isotropic}});
    }
    if (t.resolution) job.resolution = *t.resolution;
    if (t.pixel_type) {
      job.pixel_type = pick<io::PixelType>(p, "brdf_texture.pixel_type", *t.pixel_type,
                                           {{"float", io::PixelType::float32}, {"half", io::PixelType::half}});
    }
    job.quadrature.tolerance = default_tolerance(pm.spec.model);
    job.max_error = m.degree.max_error.value_or(dd.max_error.value_or(job.max_error));
    job.max_error_angle = m.degree.max_error_angle.value_or(dd.max_error_angle.value_or(job.max_error_angle));
    job.max_lmax = m.degree.max_lmax.value_or(dd.max_lmax.value_or(job.max_lmax));
    // As `shbake brdf`: the default bound is a target, not a demand. With no degree setting
    // stated, a material that no lmax <= max_lmax brings within it (GGX at grazing views) is
    // baked at max_lmax and the plan says what it reaches; a stated bound fails instead.
    const bool stated = m.degree.max_error || m.degree.max_error_angle || m.degree.max_lmax || dd.max_error ||
                        dd.max_error_angle || dd.max_lmax;
    if (!stated) job.unreachable = brdf::Unreachable::use_max_lmax;
    job.exec = context.exec;
    const std::vector<std::string> containers = texture_containers(p, t);
    job.output = (fs::path(plan.output_folder) / (m.name + ".brdf." + containers[0])).string();
    if (containers.size() > 1) job.ktx2_output = (fs::path(plan.output_folder) / (m.name + ".brdf.ktx2")).string();
    job.sidecar = (fs::path(plan.output_folder) / (m.name + ".brdf.json")).string();
    if (m.lmax && (m.degree.max_error || m.degree.max_error_angle || m.degree.max_lmax)) {
      p.fail(at + ".lmax", "lmax fixes the degree; it cannot be combined with degree settings");
    }
    const brdf::Material material = [&] {
      try {
        return make_material(pm.spec);
      } catch (const Error& err) {
        p.fail(at, err.what(), err.kind());
      }
    }();
    if (m.lmax) job.lmax = *m.lmax;
    pm.options = material_options(pm, plan.quality);
    if (m.lmax) {
      pm.lmax = *m.lmax;
      pm.lmax_reason = "given by the manifest";
    } else {
      try {
        if (context.cached_choice) {
          std::vector<std::string> files, names;
          if (pm.spec.model == brdf::ModelKind::measured) {
            files.push_back(pm.spec.merl_path);
            names.push_back(*m.merl);
          }
          job.choice = context.cached_choice(job.output, pm.options, files, names);
          pm.choice_reused = job.choice.has_value();
        }
        if (!job.choice) job.choice = choose_texture_lmax(material, job);
      } catch (const Error& err) {
        p.fail(at + " (" + m.name + ")",
               std::string("choosing lmax: ") + err.what() +
                   (pm.spec.model == brdf::ModelKind::ggx && job.max_error_angle >= 90.0
                        ? "; GGX lobes at grazing views stay out of band at any degree: set "
                          "degree.max_error_angle (e.g. 60)"
                        : ""),
               err.kind());
      }
      // A recorded choice does not keep `met`; the bound tells it for both.
      job.choice->met = job.choice->out_of_band <= job.max_error;
      pm.lmax = job.choice->lmax;
      const double theta = std::acos(std::fmin(1.0, job.choice->worst_wo.z)) * 180.0 / kPi;
      char oob[32];
      std::snprintf(oob, sizeof oob, "%.3g", job.choice->out_of_band);
      pm.lmax_reason = "out-of-band energy " + std::string(oob) + (job.choice->met ? " <= " : " > ") +
                       "max_error " + number_text(job.max_error) + " at the worst texel (theta_o " +
                       number_text(std::round(theta * 10.0) / 10.0) + " deg) within " +
                       number_text(job.max_error_angle) + " deg of the normal" +
                       (job.choice->met ? "" : ", the least any lmax <= max_lmax reaches") +
                       (pm.choice_reused ? " (choice kept in the texture's record)" : "");
      if (!job.choice->met) {
        plan.notes.push_back("material " + m.name + ": no lmax <= " + std::to_string(job.max_lmax) +
                             " keeps the out-of-band energy within max_error " + number_text(job.max_error) +
                             " at every texel within " + number_text(job.max_error_angle) + " deg of the normal (" +
                             oob + " at lmax " + std::to_string(pm.lmax) +
                             "); baking at lmax " + std::to_string(pm.lmax) +
                             ". Set degree.max_error_angle (e.g. 60) for a lower degree, or a degree setting to require the bound");
      }
    }
    pm.lit_by = lit_by[k];
    planned_material[k] = plan.materials.size();
    plan.materials.push_back(std::move(pm));
  }

  // Each environment's degree: 2, its own lmax, its glossy materials'.
  for (std::size_t k = 0; k < drafts.size(); ++k) {
    EnvDraft& draft = drafts[k];
    PlannedEnvironment& env = draft.env;
    const io::ManifestEnvironment& e = doc.environments[k];
    env.lmax = 2;
    env.lmax_reason = "diffuse lighting (irradiance) and engine targets";
    if (e.lmax && *e.lmax > env.lmax) {
      env.lmax = *e.lmax;
      env.lmax_reason = "given by the manifest";
    }
    for (const std::size_t m : draft.materials) {
      if (!planned_material[m]) continue;
      const PlannedMaterial& pm = plan.materials[*planned_material[m]];
      if (pm.lmax > env.lmax) {
        env.lmax = pm.lmax;
        env.lmax_reason = "needed by material " + doc.materials[m].name + " (" + pm.description + ")";
      }
    }
    try {
      envmap::check_grid_cap(env.input.quality, env.lmax);
    } catch (const Error& err) {
      p.fail("environments[" + std::to_string(k) + "].max_resolution", err.what());
    }
    const std::string& name = e.name;
    PlanItem item;
    item.kind = ItemKind::environment;
    item.name = "environment " + name;
    item.index = plan.environments.size();
    draft.lines.add("lmax", std::to_string(env.lmax));
    draft.lines.add("quality", plan.quality);
    item.options = draft.lines.text;
    const auto out = [&](const std::string& file, const std::string& why) {
      item.outputs.push_back({(fs::path(plan.output_folder) / file).string(), file, why});
    };
    out(name + ".radiance.json", "radiance coefficients at the planned lmax " + std::to_string(env.lmax) +
                                     (env.materials.empty() ? "" : ", for " + joined(env.materials, ", ")));
    if (env.budget) {
      out(name + ".irradiance.json", "the irradiance representation with the fewest floats whose " +
                                         std::string(sh::error_metric_name(env.budget->metric)) + " error is <= " +
                                         number_text(env.budget->max_error) + ", chosen when baked");
    } else {
      out(name + ".irradiance.json", "irradiance (lmax 2) for diffuse shading");
    }
    for (const targets::Target t : env.targets) {
      const targets::TargetInfo& info = targets::target_info(t);
      out(target_file(name, info), "engine target " + std::string(info.name));
    }
    plan.environments.push_back(std::move(env));
    plan.items.push_back(std::move(item));
  }

  int glossy_lmax = -1;
  for (std::size_t k = 0; k < plan.materials.size(); ++k) {
    const PlannedMaterial& pm = plan.materials[k];
    glossy_lmax = std::max(glossy_lmax, pm.lmax);
    const std::string name = fs::path(pm.job.sidecar).stem().stem().string();
    PlanItem item;
    item.kind = ItemKind::material;
    item.name = "material " + name;
    item.index = k;
    item.options = pm.options;
    const double texels = static_cast<double>(pm.job.resolution) *
                          (pm.job.form == io::TextureForm::paraboloid ? pm.job.resolution : 1);
    item.cost = texels * (pm.lmax + 1.0) * (pm.lmax + 1.0) * kQuadraturePointsEstimate;
    const std::string why = "BRDF texture at lmax " + std::to_string(pm.lmax) + " for " + pm.description +
                            ", lit by " + joined(pm.lit_by, ", ");
    item.outputs.push_back({pm.job.output, fs::path(pm.job.output).filename().string(), why});
    if (!pm.job.ktx2_output.empty()) {
      item.outputs.push_back({pm.job.ktx2_output, name + ".brdf.ktx2", "the same layers as a KTX2 texture array"});
    }
    item.outputs.push_back({pm.job.sidecar, name + ".brdf.json", "its description (channels, degree, material)"});
    plan.items.push_back(std::move(item));
  }

  for (std::size_t k = 0; k < doc.rotation_tables.size(); ++k) {
    const io::ManifestRotationTable& t = doc.rotation_tables[k];
    const std::string at = "rotation_tables[" + std::to_string(k) + "]";
    PlannedTable table;
    table.kind = pick<TableKind>(p, at + ".kind", t.kind,
                                 {{"x90", TableKind::x90}, {"frames", TableKind::frames}});
    const bool frames = table.kind == TableKind::frames;
    if (!frames && (t.grid || t.resolution || t.storage)) {
      p.fail(at, "grid, resolution and storage are only for kind frames");
    }
    if (t.precision) {
      table.precision = pick<io::TablePrecision>(p, at + ".precision", *t.precision,
                                                 {{"float32", io::TablePrecision::float32},
                                                  {"float64", io::TablePrecision::float64}});
    }
    table.grid = GridOptions{envmap::DirectionGrid::paraboloid, 32, FrameStorage::angles};
    if (t.grid) {
      table.grid.grid = pick<envmap::DirectionGrid>(p, at + ".grid", *t.grid,
                                                    {{"paraboloid", envmap::DirectionGrid::paraboloid},
                                                     {"octahedral", envmap::DirectionGrid::octahedral},
                                                     {"cube", envmap::DirectionGrid::cube}});
    }
    if (t.resolution) table.grid.resolution = *t.resolution;
    if (t.storage) {
      table.grid.storage = pick<FrameStorage>(p, at + ".storage", *t.storage,
                                              {{"angles", FrameStorage::angles}, {"matrices", FrameStorage::matrices}});
    }
    for (std::size_t j = 0; j < k; ++j) {
      if (doc.rotation_tables[j].kind == t.kind) p.fail(at + ".kind", "a second table of kind " + t.kind);
    }
    if (glossy_lmax < 0) {
      plan.notes.push_back("rotation table " + t.kind + ": no glossy material needs rotated lighting; not written");
      continue;
    }
    table.lmax = glossy_lmax;
    PlanItem item;
    item.kind = ItemKind::rotation_table;
    item.name = "rotation table " + t.kind;
    item.index = plan.tables.size();
    Lines l;
    l.add("item", "rotation table");
    l.add("kind", t.kind);
    l.add("lmax", std::to_string(table.lmax));
    l.add("precision", table.precision == io::TablePrecision::float32 ? "float32" : "float64");
    if (frames) {
      l.add("grid", t.grid.value_or("paraboloid"));
      l.add("resolution", std::to_string(table.grid.resolution));
      l.add("storage", t.storage.value_or("angles"));
    }
    l.add("quality", plan.quality);
    item.options = l.text;
    double per_texel = 0;
    for (int b = 0; b <= table.lmax; ++b) per_texel += (2.0 * b + 1.0) * (2.0 * b + 1.0);
    const double texels = frames ? static_cast<double>(table.grid.resolution) * table.grid.resolution *
                                       (table.grid.grid == envmap::DirectionGrid::cube ? 6 : 1)
                                 : 1.0;
    item.cost = texels * per_texel;
    const std::string stem = "rotation-" + t.kind;
    const std::string why = "rotation table " + t.kind + " at lmax " + std::to_string(table.lmax) +
                            ", the highest degree of the glossy materials";
    item.outputs.push_back({(fs::path(plan.output_folder) / (stem + ".json")).string(), stem + ".json", why});
    item.outputs.push_back({(fs::path(plan.output_folder) / (stem + ".bin")).string(), stem + ".bin",
                            "its binary data"});
    plan.tables.push_back(table);
    plan.items.push_back(std::move(item));
  }
  return plan;
}

namespace {

// The input files of an item, with their roles.
std::vector<io::PathClaim> item_input_claims(const Plan& plan, const PlanItem& item) {
  std::vector<io::PathClaim> out;
  if (item.kind == ItemKind::environment) {
    const PlannedEnvironment& env = plan.environments[item.index];
    for (const std::string& f : input_files(env.input)) out.push_back({"a map of " + item.name, f});
    const std::string config = io::config_file_in_use(env.input.color);
    if (!config.empty()) out.push_back({"the OCIO config of " + item.name, config});
  } else if (item.kind == ItemKind::material) {
    const PlannedMaterial& m = plan.materials[item.index];
    if (m.spec.model == brdf::ModelKind::measured) out.push_back({"the MERL file of " + item.name, m.spec.merl_path});
  }
  return out;
}

}  // namespace

std::vector<std::string> item_inputs(const Plan& plan, const PlanItem& item) {
  std::vector<std::string> out;
  for (const io::PathClaim& c : item_input_claims(plan, item)) out.push_back(c.path);
  return out;
}

std::vector<io::PathClaim> plan_claims(const Plan& plan) {
  std::vector<io::PathClaim> claims;
  for (const PlanItem& item : plan.items) {
    for (const PlannedOutput& out : item.outputs) {
      claims.push_back({"the output of " + item.name, out.path, io::PathUse::output, io::PathSource::input_file});
      claims.push_back({"the record of " + item.name, io::record_path(out.path), io::PathUse::output,
                        io::PathSource::input_file});
    }
  }
  for (const PlanItem& item : plan.items) {
    const std::vector<io::PathClaim> inputs = item_input_claims(plan, item);
    claims.insert(claims.end(), inputs.begin(), inputs.end());
  }
  return claims;
}

std::vector<std::string> item_manifest_inputs(const Plan& plan, const PlanItem& item) {
  std::vector<std::string> files = item_inputs(plan, item);
  // Map and MERL files as the manifest writes them; the config as recorded in the options.
  const fs::path base = fs::path(plan.manifest).parent_path();
  for (std::string& f : files) {
    if (fs::path(f).is_absolute()) {
      f = io::portable_path(f);
    } else if (!base.empty()) {
      f = fs::path(f).lexically_relative(base).string();
    }
  }
  return files;
}

}  // namespace shbake::bake
