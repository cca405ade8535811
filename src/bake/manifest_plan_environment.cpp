// SPDX-License-Identifier: MIT
// The planning steps of a manifest's environments (bake/manifest_plan_steps.h, steps 2
// and 4): from an `environments` entry and the `defaults` to a PlannedEnvironment, its
// options text and its item.
#include <algorithm>
#include <filesystem>

#include "bake/manifest_plan_steps.h"

namespace shbake::bake::plan_steps {
namespace {

namespace fs = std::filesystem;

std::string target_file(const std::string& env, const targets::TargetInfo& info) {
  return env + "." + std::string(info.name) + (info.text_output ? ".txt" : ".json");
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

// An environment's map input with the words of its settings, as its options text names them.
struct EnvironmentInput {
  MapInput input;
  std::string layout, cube, nonfinite, negative;
};

// The map input of `e` (at `at`, `d` the defaults): its paths joined to the manifest's
// folder, layout (checked against its files), cube convention, texel policies, read
// limits, the scene's quality and colour with its own input space.
EnvironmentInput environment_input(const Problems& p, const std::string& at, const io::ManifestEnvironment& e,
                                   const io::ManifestMapSettings& d, const SceneSettings& scene) {
  const io::ManifestMapSettings& s = e.settings;
  EnvironmentInput out;
  MapInput& in = out.input;
  in.path = join_path(scene.base, e.paths.front());
  if (e.paths.size() == 6) {
    for (const std::string& f : e.paths) in.face_paths.push_back(join_path(scene.base, f));
  }
  out.layout = setting(s.layout, d.layout).value_or("auto");
  in.layout = pick(p, at + ".layout", out.layout, layout_names());
  check_faces(p, at, in, out.layout);
  out.cube = setting(s.cube_convention, d.cube_convention).value_or("openexr");
  in.cube_convention = pick(p, at + ".cube_convention", out.cube, envmap::cube_conventions());
  out.nonfinite = setting(s.nonfinite, d.nonfinite).value_or("error");
  in.texels.nonfinite = pick(p, at + ".nonfinite", out.nonfinite, envmap::nonfinite_policies());
  out.negative = setting(s.negative, d.negative).value_or("keep");
  in.texels.negative = pick(p, at + ".negative", out.negative, envmap::negative_policies());
  if (const auto& mp = setting(s.max_pixels, d.max_pixels)) in.read.max_pixels = *mp;
  in.quality.quality = scene.quality;
  if (const auto& mr = setting(s.max_resolution, d.max_resolution)) in.quality.max_resolution = *mr;
  if (e.subimage) in.read.subimage = *e.subimage;
  if (e.layer) in.read.layer = *e.layer;
  in.color = scene.color;
  if (const auto& cs = setting(s.color_space, d.color_space)) in.color.input_space = *cs;
  return out;
}

// The rotations of `e`, in order.
std::vector<RotationSpec> environment_rotations(const Problems& p, const std::string& at,
                                                const io::ManifestEnvironment& e) {
  std::vector<RotationSpec> out;
  for (std::size_t r = 0; r < e.rotation.size(); ++r) {
    try {
      out.push_back(parse_rotation(e.rotation[r]));
    } catch (const Error& err) {
      p.fail(at + ".rotation[" + std::to_string(r) + "]", err.what());
    }
  }
  return out;
}

// The engine targets of an environment (its own list, else the defaults'), each once, in
// the order first named; native is refused (it is always written).
std::vector<targets::Target> environment_targets(const Problems& p, const std::string& at,
                                                 const io::ManifestMapSettings& s, const io::ManifestMapSettings& d) {
  std::vector<targets::Target> out;
  const auto& target_list = setting(s.targets, d.targets);
  if (!target_list) return out;
  for (std::size_t t = 0; t < target_list->size(); ++t) {
    const std::string& name = (*target_list)[t];
    const std::string where = at + ".targets[" + std::to_string(t) + "]";
    if (name == "native") p.fail(where, "native is NAME.irradiance.json, which is always written");
    const targets::Target target = pick(p, where, name, targets::engine_target_words());
    if (std::find(out.begin(), out.end(), target) == out.end()) out.push_back(target);
  }
  return out;
}

// The manifest's materials an environment lights (indices, each once): those its list
// (its own, else the defaults') names, else all.
std::vector<std::size_t> environment_materials(const Problems& p, const std::string& at,
                                               const io::ManifestMapSettings& s, const io::ManifestDocument& doc,
                                               const SceneSettings& scene) {
  std::vector<std::size_t> out;
  const auto& mats = setting(s.materials, doc.defaults.materials);
  if (!mats) {
    for (std::size_t m = 0; m < doc.materials.size(); ++m) out.push_back(m);
    return out;
  }
  for (std::size_t m = 0; m < mats->size(); ++m) {
    const auto it = scene.material_index.find((*mats)[m]);
    if (it == scene.material_index.end()) {
      p.fail(at + ".materials[" + std::to_string(m) + "]", "no material is named '" + (*mats)[m] + "'");
    }
    if (std::find(out.begin(), out.end(), it->second) == out.end()) out.push_back(it->second);
  }
  return out;
}

// The environment's irradiance budget (its own settings, else the defaults'), checked
// against what it cannot go with. Needs env.targets.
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
    b.metric = pick(p, s.error_metric ? at + ".error_metric" : "defaults.error_metric", *metric, sh::error_metrics());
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

// The options text of a planned environment but its lmax and quality (finish_environment).
Lines environment_lines(const io::ManifestEnvironment& e, const EnvironmentInput& words,
                        const PlannedEnvironment& env, const SceneSettings& scene) {
  const MapInput& in = env.input;
  Lines l;
  l.add("item", "environment");
  l.add("paths", joined(e.paths, " | "));
  l.add("layout", words.layout);
  l.add("cube_convention", words.cube);
  l.add("subimage", std::to_string(in.read.subimage));
  l.add("layer", in.read.layer);
  l.add("max_pixels", std::to_string(in.read.max_pixels));
  l.add("max_resolution", in.quality.max_resolution > 0 ? std::to_string(in.quality.max_resolution) : "none");
  l.add("nonfinite", words.nonfinite);
  l.add("negative", words.negative);
  l.add("input_colorspace", in.color.input_space.empty() ? "from the file" : in.color.input_space);
  l.add("working_colorspace", in.color.working_space.empty() ? io::kDefaultWorkingSpace : in.color.working_space);
  l.add("ocio_config", scene.config_record);
  l.add("rotation", joined(e.rotation, " | "));
  std::vector<std::string> target_names;
  for (const targets::Target t : env.targets) target_names.emplace_back(targets::target_info(t).name);
  l.add("targets", joined(target_names, ","));
  l.add("irradiance", env.budget ? budget_options(*env.budget) : "lmax 2, window none");
  return l;
}

// The degree of environments[k]: 2 (diffuse lighting, engine targets), its own lmax and
// its planned materials', the highest, with the reason; checked against its grid cap.
void environment_degree(const Problems& p, const io::ManifestDocument& doc, std::size_t k, const EnvDraft& draft,
                        const std::vector<std::optional<std::size_t>>& planned_material, const Plan& plan,
                        PlannedEnvironment& env) {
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
}

// The item of the planned environment `env` named `name`, as plan.environments' next: its
// options text (`lines` with the lmax and quality) and its outputs in plan.output_folder.
PlanItem environment_item(const PlannedEnvironment& env, const std::string& name, Lines lines, const Plan& plan) {
  PlanItem item;
  item.kind = ItemKind::environment;
  item.name = "environment " + name;
  item.index = plan.environments.size();
  lines.add("lmax", std::to_string(env.lmax));
  lines.add("quality", plan.quality);
  item.options = lines.text;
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
  return item;
}

}  // namespace

EnvDraft plan_environment(const Problems& p, const io::ManifestDocument& doc, std::size_t k,
                          const SceneSettings& scene) {
  const io::ManifestEnvironment& e = doc.environments[k];
  const std::string at = "environments[" + std::to_string(k) + "]";
  for (std::size_t j = 0; j < k; ++j) {
    if (doc.environments[j].name == e.name) p.fail(at + ".name", "'" + e.name + "' names two environments");
  }
  const io::ManifestMapSettings& d = doc.defaults;
  EnvDraft draft;
  PlannedEnvironment& env = draft.env;
  env.manifest_paths = e.paths;
  const EnvironmentInput input = environment_input(p, at, e, d, scene);
  env.input = input.input;
  env.rotations = environment_rotations(p, at, e);
  env.targets = environment_targets(p, at, e.settings, d);
  draft.materials = environment_materials(p, at, e.settings, doc, scene);
  for (const std::size_t m : draft.materials) env.materials.push_back(doc.materials[m].name);
  env.budget = environment_budget(p, at, e, d, env);
  draft.lines = environment_lines(e, input, env, scene);
  return draft;
}

void finish_environment(const Problems& p, const io::ManifestDocument& doc, std::size_t k, EnvDraft& draft,
                        const std::vector<std::optional<std::size_t>>& planned_material, Plan& plan) {
  PlannedEnvironment& env = draft.env;
  environment_degree(p, doc, k, draft, planned_material, plan, env);
  PlanItem item = environment_item(env, doc.environments[k].name, draft.lines, plan);
  plan.environments.push_back(std::move(env));
  plan.items.push_back(std::move(item));
}

}  // namespace shbake::bake::plan_steps
