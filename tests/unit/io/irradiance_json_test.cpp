// SPDX-License-Identifier: MIT
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>
#include <random>

#include "core/error.h"
#include "io/irradiance_json.h"
#include "support/schema.h"

namespace t_unit_io_irradiance_json_test {

using shbake::io::IrradianceDocument;
using shbake::io::format_irradiance_json;

namespace {

IrradianceDocument full_document() {
  IrradianceDocument doc;
  doc.kind = shbake::io::kKindIrradianceOverPi;
  doc.coeffs = shbake::sh::ShCoeffs(2, 3);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-2, 2);
  for (double& v : doc.coeffs.data()) v = u(rng);
  for (int c = 0; c < 3; ++c) doc.matrices.push_back(shbake::sh::irradiance_matrix(doc.coeffs, c));
  doc.axes = "z,y,-x";
  doc.color_space.input = "Linear";
  doc.color_space.input_source = "oiio:ColorSpace metadata";
  shbake::io::SourceRecord src;
  src.path = "/abs/where/sky.exr";
  src.sha256 = std::string(64, 'b');
  src.width = 64;
  src.height = 32;
  src.layout = "latlong";
  src.layout_source = "aspect ratio";
  src.channels = "R,G,B";
  doc.source = src;
  doc.projection = shbake::io::ProjectionRecord{2048, 12.566370614359172, 0, "keep", "error", 0, "separable"};
  doc.window.name = "nonnegative";
  doc.window.family = "sinc4";
  doc.window.width = 7.5;
  doc.window.applied = true;
  doc.window.weights = {1, 0.9, 0.6};
  doc.window.min_before = {-0.1, 0.2, 0.3};
  doc.window.min_after = {0.0, 0.2, 0.3};
  doc.window.rms_change = {0.01, 0.02, 0.03};
  shbake::io::SunExtractionRecord sun;
  sun.threshold_ratio = 1000;
  sun.min_flux_fraction = 0.05;
  sun.max_solid_angle_fraction = 0.001;
  sun.luminance_weights = {0.2126, 0.7152, 0.0722};
  sun.median_luminance = 1.5;
  sun.threshold = 1500;
  sun.total_flux = 20;
  sun.candidate_texels = 12;
  sun.components = 1;
  doc.sun_extraction = sun;
  shbake::io::LightRecord light;
  light.direction = {0, 0.6, 0.8};
  light.solid_angle = 6.8e-5;
  light.angular_radius = 0.00465;
  light.radiance = {1e5, 9e4, 8e4};
  light.irradiance = {6.8, 6.1, 5.4};
  light.texels = 12;
  light.flux_fraction = 0.7;
  doc.lights.push_back(light);
  return doc;
}

}  // namespace

TEST_CASE("irradiance JSON is schema-valid, deterministic and path-free", "[io][json][irradiance]") {
  const IrradianceDocument doc = full_document();
  const std::string text = format_irradiance_json(doc);
  SHBAKE_CHECK_SCHEMA(text, "irradiance.schema.json");
  CHECK(format_irradiance_json(doc) == text);
  CHECK(text.find("/abs/where") == std::string::npos);
  const auto j = nlohmann::json::parse(text);
  CHECK(j["kind"] == "irradiance_over_pi");
  CHECK(j["matrices"]["G"][3][3].get<double>() == doc.matrices[1][3][3]);
  CHECK(j["coefficients"][4][2].get<double>() == doc.coeffs(4, 2));  // round trip exact
  const char* keys[] = {"\"format\"", "\"kind\"", "\"coefficients\"", "\"matrices\"", "\"window\"",
                        "\"sun_extraction\"", "\"lights\"", "\"source\"", "\"projection\"", "\"tool\""};
  std::size_t last = 0;
  for (const char* k : keys) {
    const std::size_t at = text.find(k);
    INFO(k);
    REQUIRE(at != std::string::npos);
    CHECK(at >= last);
    last = at;
  }
}

TEST_CASE("irradiance JSON without optional parts is schema-valid", "[io][json][irradiance]") {
  IrradianceDocument doc;
  doc.color_space.input = "lin_rec709";
  doc.color_space.input_source = "format default";
  doc.coeffs = shbake::sh::ShCoeffs(1, 3);
  doc.window.weights = {1, 1};
  doc.window.rms_change = {0, 0, 0};
  const std::string text = format_irradiance_json(doc);
  SHBAKE_CHECK_SCHEMA(text, "irradiance.schema.json");
  CHECK(text.find("matrices") == std::string::npos);
}

TEST_CASE("irradiance JSON refuses non-finite numbers", "[io][json][irradiance]") {
  IrradianceDocument doc = full_document();
  doc.coeffs(3, 1) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(format_irradiance_json(doc), shbake::Error);
  doc = full_document();
  doc.lights[0].radiance[0] = std::numeric_limits<double>::infinity();
  CHECK_THROWS_AS(format_irradiance_json(doc), shbake::Error);
}

}  // namespace t_unit_io_irradiance_json_test
