// SPDX-License-Identifier: MIT
// The planning steps of a manifest's materials (bake/manifest_plan_steps.h, steps 3 and 4):
// from a `materials` entry, `degree` and `brdf_texture` to a PlannedMaterial with its BRDF
// texture job and degree, and its item.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "bake/manifest_plan_steps.h"
#include "brdf/model_table.h"
#include "core/constants.h"

namespace shbake::bake::plan_steps {
namespace {

namespace fs = std::filesystem;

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

// The parameters `m` gives, in Parameter order.
std::vector<brdf::Parameter> given_parameters(const io::ManifestMaterial& m) {
  using brdf::Parameter;
  const std::pair<Parameter, bool> fields[] = {
      {Parameter::albedo, m.albedo.has_value()}, {Parameter::exponent, m.exponent.has_value()},
      {Parameter::alpha, m.alpha.has_value()},   {Parameter::roughness, m.roughness.has_value()},
      {Parameter::f0, m.f0.has_value()},         {Parameter::sigma, m.sigma.has_value()},
      {Parameter::merl, m.merl.has_value()},     {Parameter::merl_lookup, m.merl_lookup.has_value()},
  };
  std::vector<Parameter> out;
  for (const auto& [p, given] : fields) {
    if (given) out.push_back(p);
  }
  return out;
}

// Checks which parameters apply to the model (brdf/model_table.h: the table `shbake brdf`
// checks its options with; a manifest key is the parameter's name) and builds the spec.
MaterialSpec material_spec(const Problems& p, const std::string& at, const io::ManifestMaterial& m,
                           const fs::path& base) {
  std::vector<std::pair<std::string, brdf::ModelKind>> model_words;
  for (const brdf::ModelInfo& info : brdf::models()) model_words.emplace_back(std::string(info.name), info.kind);
  MaterialSpec s;
  s.model = pick(p, at + ".model", m.model, model_words);
  if (const auto problem = brdf::parameter_problem(s.model, given_parameters(m))) {
    if (problem->parameter) p.fail(at + "." + problem->subject, problem->detail);
    p.fail(at, problem->detail);
  }
  if (m.albedo) s.albedo = *m.albedo;
  if (m.exponent) s.exponent = *m.exponent;
  if (m.alpha) s.alpha = *m.alpha;
  if (m.roughness) s.roughness = *m.roughness;
  if (m.f0) s.f0 = *m.f0;
  if (m.sigma) s.sigma = *m.sigma;
  if (m.merl) s.merl_path = join_path(base, *m.merl);
  if (m.merl_lookup) {
    s.merl_lookup = pick(p, at + ".merl_lookup", *m.merl_lookup, brdf::merl_lookups());
  }
  return s;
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

std::string material_options(const PlannedMaterial& pm, const std::string& quality) {
  Lines l;
  l.add("item", "material");
  l.add("material", pm.description);
  l.add("merl_lookup",
        pm.spec.model == brdf::ModelKind::measured ? word_of(brdf::merl_lookups(), pm.spec.merl_lookup) : "");
  l.add("form", word_of(io::texture_forms(), pm.job.form));
  l.add("resolution", std::to_string(pm.job.resolution));
  l.add("pixel_type", word_of(io::pixel_types(), pm.job.pixel_type));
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

// The texture job of material `m` (pm.spec set): the form, resolution and pixel type of
// `brdf_texture`, the quadrature tolerance of its model, the degree bound (its own, else
// `degree`'s, else shbake brdf's) and the output files in `output_folder`.
void texture_job(const Problems& p, const io::ManifestDocument& doc, const io::ManifestMaterial& m,
                 const PlanContext& context, const std::string& output_folder, PlannedMaterial& pm) {
  BrdfTextureJob& job = pm.job;
  const io::ManifestBrdfTexture& t = doc.brdf_texture;
  const io::ManifestDegree& dd = doc.degree;
  if (t.form) {
    job.form = pick(p, "brdf_texture.form", *t.form, io::texture_forms());
  }
  if (t.resolution) job.resolution = *t.resolution;
  if (t.pixel_type) {
    job.pixel_type = pick(p, "brdf_texture.pixel_type", *t.pixel_type, io::pixel_types());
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
  job.output = (fs::path(output_folder) / (m.name + ".brdf." + containers[0])).string();
  if (containers.size() > 1) job.ktx2_output = (fs::path(output_folder) / (m.name + ".brdf.ktx2")).string();
  job.sidecar = (fs::path(output_folder) / (m.name + ".brdf.json")).string();
}

// The degree of material `m` at `at` with no lmax given (pm.job and pm.options set): the
// choice recorded for these options (context.cached_choice), else the search; sets pm.lmax
// and its reason, and notes in `notes` a bound no lmax <= max_lmax meets.
void choose_degree(const Problems& p, const std::string& at, const io::ManifestMaterial& m,
                   const PlanContext& context, const brdf::Material& material, PlannedMaterial& pm,
                   std::vector<std::string>& notes) {
  BrdfTextureJob& job = pm.job;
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
    notes.push_back("material " + m.name + ": no lmax <= " + std::to_string(job.max_lmax) +
                    " keeps the out-of-band energy within max_error " + number_text(job.max_error) +
                    " at every texel within " + number_text(job.max_error_angle) + " deg of the normal (" +
                    oob + " at lmax " + std::to_string(pm.lmax) +
                    "); baking at lmax " + std::to_string(pm.lmax) +
                    ". Set degree.max_error_angle (e.g. 60) for a lower degree, or a degree setting to require the bound");
  }
}

}  // namespace

std::optional<PlannedMaterial> plan_material(const Problems& p, const io::ManifestDocument& doc, std::size_t k,
                                             const std::vector<std::string>& lit_by, const PlanContext& context,
                                             Plan& plan) {
  const io::ManifestMaterial& m = doc.materials[k];
  const std::string at = "materials[" + std::to_string(k) + "]";
  const bool degree_set = m.degree.max_error || m.degree.max_error_angle || m.degree.max_lmax;
  PlannedMaterial pm;
  pm.spec = material_spec(p, at, m, fs::path(context.manifest_path).parent_path());
  pm.description = material_description(m);
  if (m.merl) pm.merl_manifest_path = *m.merl;
  if (pm.spec.model == brdf::ModelKind::lambert) {
    if (m.lmax || degree_set) {
      p.fail(at, "a lambert material needs no BRDF texture (its shading is albedo x E / pi): "
                 "lmax and degree settings do not apply");
    }
    return std::nullopt;
  }
  if (lit_by.empty()) {
    plan.notes.push_back("material " + m.name + ": lit by no environment; no BRDF texture");
    return std::nullopt;
  }
  texture_job(p, doc, m, context, plan.output_folder, pm);
  if (m.lmax && degree_set) p.fail(at + ".lmax", "lmax fixes the degree; it cannot be combined with degree settings");
  const brdf::Material material = [&] {
    try {
      return make_material(pm.spec);
    } catch (const Error& err) {
      p.fail(at, err.what(), err.kind());
    }
  }();
  if (m.lmax) pm.job.lmax = *m.lmax;
  pm.options = material_options(pm, plan.quality);
  if (m.lmax) {
    pm.lmax = *m.lmax;
    pm.lmax_reason = "given by the manifest";
  } else {
    choose_degree(p, at, m, context, material, pm, plan.notes);
  }
  pm.lit_by = lit_by;
  return pm;
}

PlanItem material_item(const PlannedMaterial& pm, std::size_t k) {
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
  return item;
}

}  // namespace shbake::bake::plan_steps
