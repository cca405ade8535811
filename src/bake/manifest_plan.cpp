// SPDX-License-Identifier: MIT
// bake::make_plan runs the planning steps of bake/manifest_plan_steps.h in their order; the
// rotation tables' steps, the shared helpers and the plan's input and output lists are here.
#include "bake/manifest_plan.h"

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <utility>

#include "bake/manifest_plan_steps.h"
#include "bake/representation_targets.h"
#include "core/error.h"
#include "envmap/quality.h"
#include "io/bake_record.h"
#include "io/coeff_json.h"

namespace shbake::bake {

namespace plan_steps {

std::string number_text(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string joined(const std::vector<std::string>& v, const std::string& sep) {
  std::string s;
  for (const auto& e : v) s += (s.empty() ? "" : sep) + e;
  return s;
}

std::string join_path(const std::filesystem::path& base, const std::string& rel) {
  return (base / rel).lexically_normal().string();
}

}  // namespace plan_steps

namespace {

namespace fs = std::filesystem;
using namespace plan_steps;

// Step 1: the plan's manifest, output folder and quality (the command line's default when
// the manifest names none: envmap::kDefaultQuality), and what every environment shares.
Plan begin_plan(const Problems& p, const io::ManifestDocument& doc, const PlanContext& context,
                SceneSettings& scene) {
  scene.base = fs::path(context.manifest_path).parent_path();
  Plan plan;
  plan.manifest = context.manifest_path;
  plan.output_folder = join_path(scene.base, doc.output);
  plan.output_relative = fs::path(doc.output).lexically_normal().string();
  plan.allow_outside = context.allow_outside;
  plan.quality = doc.quality.value_or(std::string(envmap::quality_name(envmap::kDefaultQuality)));
  if (const std::string_view hint = envmap::removed_quality_hint(plan.quality); !hint.empty()) {
    p.fail("quality", "'" + plan.quality + "' " + std::string(hint) +
                          "; use 'auto' or 'reference' (the same bake), or max_resolution N for a coarser grid");
  }
  scene.quality = pick(p, "quality", plan.quality, envmap::qualities());
  if (doc.working_color_space) scene.color.working_space = *doc.working_color_space;
  if (doc.ocio_config) scene.color.config_file = join_path(scene.base, *doc.ocio_config);
  scene.color.config_env = context.ocio_env;
  scene.config_record = "built-in";
  if (doc.ocio_config) {
    scene.config_record = *doc.ocio_config;
  } else if (!context.ocio_env.empty()) {
    scene.config_record = "$OCIO " + io::portable_path(context.ocio_env);
  }
  for (std::size_t k = 0; k < doc.materials.size(); ++k) {
    if (!scene.material_index.emplace(doc.materials[k].name, k).second) {
      p.fail("materials[" + std::to_string(k) + "].name", "'" + doc.materials[k].name + "' names two materials");
    }
  }
  return plan;
}

// Step 5 for rotation_tables[k] (at `at`): its kind and, for frames, grid, resolution and
// storage; its precision. Fails for frames settings on x90 and a kind named twice.
PlannedTable table_spec(const Problems& p, const io::ManifestDocument& doc, std::size_t k, const std::string& at) {
  const io::ManifestRotationTable& t = doc.rotation_tables[k];
  PlannedTable table;
  WordTable<TableKind> kinds = table_kinds();  // not matrices: a manifest table names no rotations
  std::erase_if(kinds, [](const auto& w) { return w.second == TableKind::matrices; });
  table.kind = pick(p, at + ".kind", t.kind, kinds);
  if (table.kind != TableKind::frames && (t.grid || t.resolution || t.storage)) {
    p.fail(at, "grid, resolution and storage are only for kind frames");
  }
  if (t.precision) {
    table.precision = pick(p, at + ".precision", *t.precision, io::table_precisions());
  }
  table.grid = GridOptions{envmap::DirectionGrid::paraboloid, 32, FrameStorage::angles};
  if (t.grid) {
    table.grid.grid = pick(p, at + ".grid", *t.grid, envmap::direction_grids());
  }
  if (t.resolution) table.grid.resolution = *t.resolution;
  if (t.storage) {
    table.grid.storage = pick(p, at + ".storage", *t.storage, frame_storages());
  }
  for (std::size_t j = 0; j < k; ++j) {
    if (doc.rotation_tables[j].kind == t.kind) p.fail(at + ".kind", "a second table of kind " + t.kind);
  }
  return table;
}

// Step 5: the item of `table` (its lmax set), the manifest's table `t`, as plan.tables' next.
PlanItem table_item(const PlannedTable& table, const io::ManifestRotationTable& t, const Plan& plan) {
  const bool frames = table.kind == TableKind::frames;
  PlanItem item;
  item.kind = ItemKind::rotation_table;
  item.name = "rotation table " + t.kind;
  item.index = plan.tables.size();
  Lines l;
  l.add("item", "rotation table");
  l.add("kind", t.kind);
  l.add("lmax", std::to_string(table.lmax));
  l.add("precision", word_of(io::table_precisions(), table.precision));
  if (frames) {
    l.add("grid", word_of(envmap::direction_grids(), table.grid.grid));
    l.add("resolution", std::to_string(table.grid.resolution));
    l.add("storage", word_of(frame_storages(), table.grid.storage));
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
  return item;
}

// Step 5 for every table: each at `glossy_lmax`, the highest degree of the glossy
// materials; none (a note each) without one (glossy_lmax < 0).
void plan_tables(const Problems& p, const io::ManifestDocument& doc, int glossy_lmax, Plan& plan) {
  for (std::size_t k = 0; k < doc.rotation_tables.size(); ++k) {
    const io::ManifestRotationTable& t = doc.rotation_tables[k];
    PlannedTable table = table_spec(p, doc, k, "rotation_tables[" + std::to_string(k) + "]");
    if (glossy_lmax < 0) {
      plan.notes.push_back("rotation table " + t.kind + ": no glossy material needs rotated lighting; not written");
      continue;
    }
    table.lmax = glossy_lmax;
    PlanItem item = table_item(table, t, plan);
    plan.tables.push_back(table);
    plan.items.push_back(std::move(item));
  }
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

Plan make_plan(const io::ManifestDocument& doc, const PlanContext& context) {
  const Problems p(context.manifest_path);
  SceneSettings scene;
  Plan plan = begin_plan(p, doc, context, scene);

  std::vector<std::vector<std::string>> lit_by(doc.materials.size());
  std::vector<EnvDraft> drafts;
  for (std::size_t k = 0; k < doc.environments.size(); ++k) {
    drafts.push_back(plan_environment(p, doc, k, scene));
    for (const std::size_t m : drafts.back().materials) lit_by[m].push_back(doc.environments[k].name);
  }
  if (doc.defaults.error_metric &&
      std::none_of(drafts.begin(), drafts.end(), [](const EnvDraft& dr) { return dr.env.budget.has_value(); })) {
    p.fail("defaults.error_metric", "applies with max_irradiance_error, which no environment has");
  }

  std::vector<std::optional<std::size_t>> planned_material(doc.materials.size());
  for (std::size_t k = 0; k < doc.materials.size(); ++k) {
    if (std::optional<PlannedMaterial> pm = plan_material(p, doc, k, lit_by[k], context, plan)) {
      planned_material[k] = plan.materials.size();
      plan.materials.push_back(std::move(*pm));
    }
  }

  for (std::size_t k = 0; k < drafts.size(); ++k) finish_environment(p, doc, k, drafts[k], planned_material, plan);
  int glossy_lmax = -1;
  for (std::size_t k = 0; k < plan.materials.size(); ++k) {
    glossy_lmax = std::max(glossy_lmax, plan.materials[k].lmax);
    plan.items.push_back(material_item(plan.materials[k], k));
  }
  plan_tables(p, doc, glossy_lmax, plan);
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
