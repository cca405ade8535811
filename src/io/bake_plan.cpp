// SPDX-License-Identifier: MIT
#include "io/bake_plan.h"

#include <cstdio>

#include "io/json_text.h"
#include "io/records.h"

namespace shbake::io {
namespace {

std::string cost_text(double cost) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2g", cost);
  return buf;
}

std::string error_text(double e) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", e);
  return buf;
}

Json candidate_json(const RepresentationCandidateRecord& c) {
  Json e;
  e["representation"] = c.name;
  e["floats"] = c.floats;
  e["error"] = finite_number(c.error, "error");
  return e;
}

Json budget_json(const PlanBudgetRecord& b) {
  Json j;
  j["max_irradiance_error"] = finite_number(b.max_error, "max_irradiance_error");
  j["error_metric"] = b.metric;
  j["candidates"] = b.candidates;
  if (!b.choice) {
    j["choice"] = "made when the environment is baked: it measures every candidate on the map";
    return j;
  }
  j["choice"] = "recorded by the bake of the up-to-date irradiance output";
  j["representation"] = b.choice->chosen;
  j["floats"] = b.choice->floats;
  j["error"] = finite_number(b.choice->error, "error");
  j["rejected"] = Json::array();
  for (const RepresentationCandidateRecord& c : cheaper_rejected(*b.choice)) j["rejected"].push_back(candidate_json(c));
  return j;
}

std::string budget_text(const PlanBudgetRecord& b) {
  const std::string s = "  irradiance budget: " + b.metric + " error <= " + error_text(b.max_error) + " over " +
                        b.candidates + "; ";
  if (!b.choice) return s + "chosen when baked (the map is measured then)\n";
  return s + "the last bake chose " + explain_choice(*b.choice) + "\n";
}

}  // namespace

std::string format_plan_json(const PlanRecord& plan) {
  Json j;
  j["format"] = kBakePlanFormat;
  j["schema_version"] = kBakePlanSchemaVersion;
  j["tool"] = tool_json();
  j["manifest"] = plan.manifest;
  j["output_folder"] = plan.output_folder;
  j["quality"] = plan.quality;
  j["lmax"] = plan.lmax;
  j["items"] = Json::array();
  for (const PlanItemRecord& item : plan.items) {
    Json i;
    i["name"] = item.name;
    i["kind"] = item.kind;
    i["lmax"] = item.lmax;
    i["lmax_reason"] = item.lmax_reason;
    i["inputs"] = item.inputs;
    i[item.kind == "material" ? "lit_by" : "materials"] = item.lit;
    if (item.kind == "rotation-table") i.erase("materials");
    i["texels"] = item.texels;
    i["cost"] = finite_number(item.cost, "cost");
    i["up_to_date"] = item.up_to_date;
    i["state"] = item.state;
    i["outputs"] = Json::array();
    for (const PlanOutputRecord& o : item.outputs) {
      Json e;
      e["path"] = o.path;
      e["why"] = o.why;
      i["outputs"].push_back(e);
    }
    if (item.budget) i["irradiance_budget"] = budget_json(*item.budget);
    j["items"].push_back(i);
  }
  j["notes"] = plan.notes;
  return to_json_text(j);
}

std::string format_plan_text(const PlanRecord& plan) {
  std::string s = "plan for " + plan.manifest + " (quality " + plan.quality + ", output folder " +
                  plan.output_folder + ", highest lmax " + std::to_string(plan.lmax) + ")\n";
  for (const PlanItemRecord& item : plan.items) {
    s += item.name + ": lmax " + std::to_string(item.lmax) + " (" + item.lmax_reason + ")";
    if (item.kind == "environment" && item.texels > 0) s += ", " + std::to_string(item.texels) + " texels";
    s += ", cost ~" + cost_text(item.cost) + " basis evaluations, " +
         (item.up_to_date ? std::string("up to date") : "to bake: " + item.state) + "\n";
    for (const PlanOutputRecord& o : item.outputs) s += "  " + o.path + "  " + o.why + "\n";
    if (item.budget) s += budget_text(*item.budget);
  }
  for (const std::string& n : plan.notes) s += "note: " + n + "\n";
  return s;
}

}  // namespace shbake::io
