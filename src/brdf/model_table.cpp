// SPDX-License-Identifier: MIT
#include "brdf/model_table.h"

#include <algorithm>
#include <cstdio>

#include "core/error.h"
#include "core/text.h"

namespace shbake::brdf {
namespace {

using MK = ModelKind;
using P = Parameter;

std::string spelled(const ParameterSpelling& s, Parameter p) {
  return s.name ? s.name(p) : std::string(parameter_info(p).name);
}

bool given_has(std::span<const Parameter> given, Parameter p) {
  return std::find(given.begin(), given.end(), p) != given.end();
}

std::string model_list(const std::vector<ModelKind>& list) {
  std::string s;
  for (const ModelKind m : list) s += (s.empty() ? "" : ", ") + std::string(model_name(m));
  return s;
}

// "needs exactly one of alpha (GGX alpha) and roughness (...)", or "needs sigma (...)".
std::string needs_text(const std::vector<Parameter>& group, const ParameterSpelling& s) {
  std::string out = group.size() == 1 ? "needs " : "needs exactly one of ";
  for (std::size_t k = 0; k < group.size(); ++k) {
    if (k > 0) out += k + 1 == group.size() ? " and " : ", ";
    out += spelled(s, group[k]) + " (" + std::string(parameter_info(group[k]).meaning) + ")";
  }
  return out;
}

}  // namespace

const std::vector<ModelInfo>& models() {
  static const std::vector<ModelInfo> table{
      {MK::lambert, "lambert", {}},
      {MK::phong, "phong", {{P::exponent}}},
      {MK::blinn_phong, "blinn-phong", {{P::exponent}}},
      {MK::ggx, "ggx", {{P::alpha, P::roughness}}},
      {MK::oren_nayar, "oren-nayar", {{P::sigma}}},
      {MK::measured, "measured", {{P::merl}}},
  };
  return table;
}

const std::vector<ParameterInfo>& parameters() {
  static const std::vector<ParameterInfo> table{
      {P::albedo, "albedo", "directional albedo at normal incidence",
       {MK::lambert, MK::phong, MK::blinn_phong, MK::oren_nayar}, ParameterRange{0, 1}},
      {P::exponent, "exponent", "specular exponent n", {MK::phong, MK::blinn_phong}, ParameterRange{0, 1e6}},
      {P::alpha, "alpha", "GGX alpha", {MK::ggx}, ParameterRange{1e-3, 1}},
      {P::roughness, "roughness", "perceptual roughness, alpha = roughness^2", {MK::ggx},
       ParameterRange{0, 1, true, false}},
      {P::f0, "f0", "Fresnel reflectance at normal incidence", {MK::ggx}, ParameterRange{0, 1}},
      {P::sigma, "sigma", "facet slope standard deviation in radians", {MK::oren_nayar}, ParameterRange{0, 1.5}},
      {P::merl, "merl", "a MERL binary BRDF file", {MK::measured}, std::nullopt},
      {P::merl_lookup, "merl_lookup", "the measured table's lookup", {MK::measured}, std::nullopt},
  };
  return table;
}

const ModelInfo& model_info(ModelKind kind) { return models().at(static_cast<std::size_t>(kind)); }

std::string_view model_name(ModelKind kind) noexcept {
  const auto k = static_cast<std::size_t>(kind);
  return k < models().size() ? models()[k].name : std::string_view("unknown");
}

std::optional<ModelKind> model_from_name(std::string_view name) {
  for (const ModelInfo& m : models()) {
    if (m.name == name) return m.kind;
  }
  return std::nullopt;
}

const ParameterInfo& parameter_info(Parameter p) { return parameters().at(static_cast<std::size_t>(p)); }

std::optional<ParameterProblem> parameter_problem(ModelKind model, std::span<const Parameter> given,
                                                  const ParameterSpelling& spelling) {
  const std::string model_words = spelling.model + " " + std::string(model_name(model));
  for (const ParameterInfo& info : parameters()) {
    if (!given_has(given, info.parameter)) continue;
    if (std::find(info.models.begin(), info.models.end(), model) == info.models.end()) {
      return ParameterProblem{info.parameter, spelled(spelling, info.parameter),
                              "does not apply to " + model_words + " (it is for " + model_list(info.models) + ")"};
    }
  }
  for (const std::vector<Parameter>& group : model_info(model).required) {
    const auto count = std::count_if(group.begin(), group.end(), [&](Parameter p) { return given_has(given, p); });
    if (count != 1) return ParameterProblem{std::nullopt, "", model_words + " " + needs_text(group, spelling)};
  }
  return std::nullopt;
}

std::optional<std::string> range_problem(Parameter p, double v) {
  const ParameterRange& r = parameter_info(p).range.value();
  const bool above_lo = r.lo_open ? v > r.lo : v >= r.lo;
  const bool below_hi = r.hi_open ? v < r.hi : v <= r.hi;
  if (above_lo && below_hi) return std::nullopt;
  char value[32];
  std::snprintf(value, sizeof value, "%.15g", v);
  return std::string(value) + " is out of range (expected " + range_text(r.lo, r.hi, r.lo_open, r.hi_open) + ")";
}

void check_range(ModelKind model, Parameter p, double v) {
  if (const auto problem = range_problem(p, v)) {
    throw Error(ErrorKind::invalid_argument,
                std::string(model_name(model)) + ": " + std::string(parameter_info(p).name) + " " + *problem);
  }
}

}  // namespace shbake::brdf
