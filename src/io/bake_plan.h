// SPDX-License-Identifier: MIT
// What `shbake bake --dry-run` prints: the plan of a scene bake as text, or with --json as
// JSON (formats/bake-plan.schema.json): every item with its outputs and why each is needed,
// the lmax chosen for each environment and material and why, the estimated cost,
// whether the item is already up to date, and an environment's irradiance budget with the
// representation it chose (and the cheaper ones it rejected) when the last bake recorded it.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "io/bake_record.h"

namespace shbake::io {

inline constexpr const char* kBakePlanFormat = "shbake.bake-plan";
inline constexpr int kBakePlanSchemaVersion = 1;

struct PlanOutputRecord {
  std::string path;
  std::string why;
};

/// An environment's irradiance budget as the plan explains it: the budget, and the choice
/// when the last bake's record of the (up-to-date) irradiance output holds it; otherwise it
/// is made when the item is baked (it needs the map's texels).
struct PlanBudgetRecord {
  double max_error = 0;
  std::string metric;                     ///< sh::error_metric_name
  std::string candidates;                 ///< what is measured
  std::optional<RepresentationChoiceRecord> choice;  ///< the recorded choice, when up to date
};

struct PlanItemRecord {
  std::string name;                 ///< "environment studio", "material floor", ...
  std::string kind;                 ///< environment | material | rotation-table
  int lmax = 0;
  std::string lmax_reason;
  std::vector<std::string> inputs;  ///< files it reads
  std::vector<std::string> lit;     ///< environments: materials it lights; materials: lit by
  std::int64_t texels = 0;          ///< environments: of the map; else of the texture/grid
  double cost = 0;                  ///< estimated basis-function evaluations
  bool up_to_date = false;
  std::string state;                ///< "up to date" or why not
  std::vector<PlanOutputRecord> outputs;
  std::optional<PlanBudgetRecord> budget;  ///< environments with an irradiance budget
};

struct PlanRecord {
  std::string manifest;
  std::string output_folder;
  std::string quality;
  int lmax = 0;                     ///< the highest degree of the plan
  std::vector<PlanItemRecord> items;
  std::vector<std::string> notes;
};

std::string format_plan_json(const PlanRecord& plan);
std::string format_plan_text(const PlanRecord& plan);

}  // namespace shbake::io
