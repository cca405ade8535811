// SPDX-License-Identifier: MIT
// brdf/model_table.h: the one table of BRDF models and parameters. The expectations are the
// documented rules (man/shbake-brdf.1, formats/manifest.schema.json): which model takes
// which parameter, what each needs, each number's range; the library's messages name the
// parameter, a ParameterSpelling the caller's word for it.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "brdf/material.h"
#include "brdf/model_table.h"
#include "core/error.h"

namespace t_unit_brdf_model_table_test {

namespace b = shbake::brdf;
using b::ModelKind;
using b::Parameter;

namespace {

std::string problem_text(ModelKind model, const std::vector<Parameter>& given, const b::ParameterSpelling& s = {}) {
  const auto p = b::parameter_problem(model, given, s);
  return p ? p->text() : std::string();
}

}  // namespace

TEST_CASE("model names read back as their models, in ModelKind order", "[brdf][model-table]") {
  const std::vector<std::string> names{"lambert", "phong", "blinn-phong", "ggx", "oren-nayar", "measured"};
  REQUIRE(b::models().size() == names.size());
  for (std::size_t k = 0; k < names.size(); ++k) {
    const auto kind = static_cast<ModelKind>(k);
    CHECK(b::model_name(kind) == names[k]);
    CHECK(b::model_info(kind).kind == kind);
    CHECK(b::model_from_name(names[k]) == kind);
  }
  CHECK_FALSE(b::model_from_name("plastic").has_value());
  CHECK_FALSE(b::model_from_name("GGX").has_value());
  for (std::size_t k = 0; k < b::parameters().size(); ++k) {
    CHECK(b::parameters()[k].parameter == static_cast<Parameter>(k));
  }
}

TEST_CASE("parameter_problem: every model takes its own parameters and needs its required ones",
          "[brdf][model-table]") {
  // The documented sets that are complete and apply.
  CHECK_FALSE(b::parameter_problem(ModelKind::lambert, std::vector<Parameter>{}));
  CHECK_FALSE(b::parameter_problem(ModelKind::lambert, std::vector{Parameter::albedo}));
  CHECK_FALSE(b::parameter_problem(ModelKind::phong, std::vector{Parameter::exponent, Parameter::albedo}));
  CHECK_FALSE(b::parameter_problem(ModelKind::blinn_phong, std::vector{Parameter::exponent}));
  CHECK_FALSE(b::parameter_problem(ModelKind::ggx, std::vector{Parameter::alpha, Parameter::f0}));
  CHECK_FALSE(b::parameter_problem(ModelKind::ggx, std::vector{Parameter::roughness}));
  CHECK_FALSE(b::parameter_problem(ModelKind::oren_nayar, std::vector{Parameter::sigma, Parameter::albedo}));
  CHECK_FALSE(b::parameter_problem(ModelKind::measured, std::vector{Parameter::merl, Parameter::merl_lookup}));

  // The library's words: the parameter's name and "model".
  CHECK(problem_text(ModelKind::phong, {Parameter::exponent, Parameter::alpha}) ==
        "alpha does not apply to model phong (it is for ggx)");
  CHECK(problem_text(ModelKind::ggx, {Parameter::alpha, Parameter::albedo}) ==
        "albedo does not apply to model ggx (it is for lambert, phong, blinn-phong, oren-nayar)");
  CHECK(problem_text(ModelKind::phong, {}) == "model phong needs exponent (specular exponent n)");
  CHECK(problem_text(ModelKind::ggx, {Parameter::alpha, Parameter::roughness}) ==
        "model ggx needs exactly one of alpha (GGX alpha) and roughness (perceptual roughness, alpha = roughness^2)");
  CHECK(problem_text(ModelKind::ggx, {Parameter::f0}) == problem_text(ModelKind::ggx, {Parameter::alpha, Parameter::roughness}));
  CHECK(problem_text(ModelKind::measured, {Parameter::merl_lookup}) == "model measured needs merl (a MERL binary BRDF file)");

  // A parameter that does not apply comes first, and names the parameter for the caller.
  const auto p = b::parameter_problem(ModelKind::oren_nayar, std::vector{Parameter::merl_lookup});
  REQUIRE(p);
  CHECK(p->parameter == Parameter::merl_lookup);
  CHECK(p->subject == "merl_lookup");
  CHECK(p->detail == "does not apply to model oren-nayar (it is for measured)");

  // A caller's spelling.
  const b::ParameterSpelling flags{[](Parameter q) { return "--" + std::string(b::parameter_info(q).name); }, "--model"};
  CHECK(problem_text(ModelKind::oren_nayar, {}, flags) ==
        "--model oren-nayar needs --sigma (facet slope standard deviation in radians)");
  CHECK(problem_text(ModelKind::lambert, {Parameter::f0}, flags) == "--f0 does not apply to --model lambert (it is for ggx)");
}

TEST_CASE("check_range: the documented ranges, ends included or not, named by the parameter", "[brdf][model-table]") {
  const auto refused = [](ModelKind m, Parameter p, double v) {
    try {
      b::check_range(m, p, v);
    } catch (const shbake::Error& e) {
      CHECK(e.kind() == shbake::ErrorKind::invalid_argument);
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK(refused(ModelKind::ggx, Parameter::alpha, 1e-3).empty());
  CHECK(refused(ModelKind::ggx, Parameter::alpha, 1.0).empty());
  CHECK(refused(ModelKind::ggx, Parameter::alpha, 2) == "ggx: alpha 2 is out of range (expected 0.001 to 1)");
  CHECK(refused(ModelKind::ggx, Parameter::roughness, 1.0).empty());
  CHECK(refused(ModelKind::ggx, Parameter::roughness, 0) == "ggx: roughness 0 is out of range (expected (0, 1])");
  CHECK(refused(ModelKind::ggx, Parameter::roughness, 1.5) == "ggx: roughness 1.5 is out of range (expected (0, 1])");
  CHECK(refused(ModelKind::phong, Parameter::exponent, 1e6).empty());
  CHECK(refused(ModelKind::phong, Parameter::exponent, -1) == "phong: exponent -1 is out of range (expected 0 to 1000000)");
  CHECK(refused(ModelKind::oren_nayar, Parameter::sigma, 1.5).empty());
  CHECK_FALSE(refused(ModelKind::oren_nayar, Parameter::sigma, 1.6).empty());
  CHECK_FALSE(refused(ModelKind::lambert, Parameter::albedo, std::nan("")).empty());
  // brdf::Material checks with the same table.
  CHECK_THROWS_WITH(b::Material(b::GgxParams{0.5, 1.5}), "ggx: f0 1.5 is out of range (expected 0 to 1)");
}

}  // namespace t_unit_brdf_model_table_test
