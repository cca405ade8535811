// SPDX-License-Identifier: MIT
// Private to bake/manifest_plan*.cpp: the planning steps bake::make_plan runs, in its order
// (bake/manifest_plan.h says what a plan holds and why):
//   1. the scene settings (quality, colour) and the material names;
//   2. each environment's map input, rotations, targets, materials, budget and option text
//      (bake/manifest_plan_environment.cpp);
//   3. each glossy material's texture job and degree (bake/manifest_plan_material.cpp);
//   4. each environment's degree and item, each material's item;
//   5. each rotation table's spec and item (bake/manifest_plan.cpp).
// Every step throws through Problems, whose messages name the manifest and the field, so
// the order of the steps is the order in which a manifest's mistakes are reported.
#pragma once

#include <cstddef>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bake/manifest_plan.h"
#include "core/error.h"
#include "envmap/quality.h"
#include "io/color.h"
#include "io/manifest_json.h"

namespace shbake::bake::plan_steps {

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

// The value `value` names among `choices`; else fails at `at` listing the names.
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

// The environment's value of a setting: its own, else the manifest's default.
template <class T>
const std::optional<T>& setting(const std::optional<T>& own, const std::optional<T>& fallback) {
  return own ? own : fallback;
}

// An item's canonical options text (PlanItem::options), one "key = value" line each.
struct Lines {
  std::string text;
  void add(const std::string& key, const std::string& value) { text += key + " = " + value + "\n"; }
};

// The shortest text that reads back as `v` (std::to_chars).
std::string number_text(double v);
std::string joined(const std::vector<std::string>& v, const std::string& sep);
// `rel` under `base`, lexically normalised.
std::string join_path(const std::filesystem::path& base, const std::string& rel);

// What every environment shares (step 1).
struct SceneSettings {
  std::filesystem::path base;       ///< the manifest's folder
  envmap::Quality quality = envmap::kDefaultQuality;
  io::ColorOptions color;           ///< working space, config file, $OCIO
  std::string config_record;        ///< the config as the options text names it
  std::map<std::string, std::size_t> material_index;  ///< material name -> index in the manifest
};

// An environment planned up to its degree, which needs its materials' (steps 2 and 4).
struct EnvDraft {
  PlannedEnvironment env;
  std::vector<std::size_t> materials;  ///< indices of the manifest's materials it lights
  Lines lines;                         ///< its options text but lmax and quality
};

// Step 2 for environments[k]: its input, settings (its own, else the defaults'), rotations,
// targets, materials and budget, and its options text. Throws through `p` for a name used
// twice, an unknown word or material, a bad rotation, a misplaced error_metric or budget.
EnvDraft plan_environment(const Problems& p, const io::ManifestDocument& doc, std::size_t k,
                          const SceneSettings& scene);

// Step 4 for environments[k], once its materials are planned (`planned_material[m]`: the
// index in plan.materials of manifest material m, if it got a texture): its degree, the
// highest of 2, its own lmax and its materials', checked against its grid cap; appends the
// environment and its item to `plan`.
void finish_environment(const Problems& p, const io::ManifestDocument& doc, std::size_t k, EnvDraft& draft,
                        const std::vector<std::optional<std::size_t>>& planned_material, Plan& plan);

// Step 3 for materials[k], lit by the environments `lit_by` (manifest order): its spec and,
// for a glossy material some environment lights, its texture job and degree (looked up
// through context.cached_choice, else chosen); nullopt for a lambert or unlit material,
// with a note in plan.notes for the unlit. Needs plan.output_folder and plan.quality.
std::optional<PlannedMaterial> plan_material(const Problems& p, const io::ManifestDocument& doc, std::size_t k,
                                             const std::vector<std::string>& lit_by, const PlanContext& context,
                                             Plan& plan);

// Step 4 for plan.materials[k]: its item, with the texture's outputs and cost.
PlanItem material_item(const PlannedMaterial& pm, std::size_t k);

}  // namespace shbake::bake::plan_steps
