// SPDX-License-Identifier: MIT
// The BRDF models and their parameters, in one table that every layer reads: the model
// names (`shbake brdf --model`, a manifest material's `model`), which parameters each model
// takes and needs, and each number's range. The library's messages name parameters by
// their names here ("roughness"); a caller that spells them otherwise (a command line's
// option names) passes a ParameterSpelling.
#pragma once

#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace shbake::brdf {

enum class ModelKind { lambert, phong, blinn_phong, ggx, oren_nayar, measured };

/// The parameters a model may take.
enum class Parameter { albedo, exponent, alpha, roughness, f0, sigma, merl, merl_lookup };

/// A closed or half-open interval of allowed values.
struct ParameterRange {
  double lo = 0;
  double hi = 0;
  bool lo_open = false;
  bool hi_open = false;
};

struct ParameterInfo {
  Parameter parameter = Parameter::albedo;
  std::string_view name;     ///< "albedo", ..., "merl_lookup" (a manifest material's key)
  std::string_view meaning;  ///< what it is, for messages: "GGX alpha"
  std::vector<ModelKind> models;         ///< the models that take it
  std::optional<ParameterRange> range;   ///< numbers only
};

struct ModelInfo {
  ModelKind kind = ModelKind::lambert;
  std::string_view name;  ///< "lambert", "phong", "blinn-phong", "ggx", "oren-nayar", "measured"
  /// Groups of parameters of which exactly one must be given (a group of one: required).
  std::vector<std::vector<Parameter>> required;
};

/// Every model, in ModelKind order.
const std::vector<ModelInfo>& models();
const ModelInfo& model_info(ModelKind kind);
/// "lambert", "phong", "blinn-phong", "ggx", "oren-nayar", "measured".
std::string_view model_name(ModelKind kind) noexcept;
/// The model named `name`, if any.
std::optional<ModelKind> model_from_name(std::string_view name);

/// Every parameter, in Parameter order.
const std::vector<ParameterInfo>& parameters();
const ParameterInfo& parameter_info(Parameter p);

/// How a caller names parameters and the model in messages. The defaults are the library's:
/// the parameter's name and the word "model".
struct ParameterSpelling {
  std::function<std::string(Parameter)> name;  ///< empty: ParameterInfo::name
  std::string model = "model";
};

/// What is wrong with a set of given parameters for a model.
struct ParameterProblem {
  /// The given parameter that does not apply to the model; nullopt when a required group
  /// has none or more than one given.
  std::optional<Parameter> parameter;
  std::string subject;  ///< the spelled parameter (with `parameter`), else empty
  std::string detail;   ///< e.g. "does not apply to model phong (it is for ggx)"
  /// subject and detail, e.g. "alpha does not apply to model phong (it is for ggx)" or
  /// "model ggx needs exactly one of alpha (GGX alpha) and roughness (...)".
  std::string text() const { return subject.empty() ? detail : subject + " " + detail; }
};

/// The first problem of giving `given` to `model`: a parameter that does not apply to it
/// (in Parameter order), else a required group without exactly one given (in table order);
/// nullopt when there is none.
std::optional<ParameterProblem> parameter_problem(ModelKind model, std::span<const Parameter> given,
                                                  const ParameterSpelling& spelling = {});

/// "V is out of range (expected RANGE)" when the number `v` of parameter `p` (which has a
/// range) is outside it, else nullopt. RANGE reads "0.001 to 1" or "(0, 1]".
std::optional<std::string> range_problem(Parameter p, double v);

/// Throws Error(invalid_argument, "MODEL: NAME " + range_problem) when there is one.
void check_range(ModelKind model, Parameter p, double v);

}  // namespace shbake::brdf
