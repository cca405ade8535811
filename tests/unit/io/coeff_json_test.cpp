// SPDX-License-Identifier: MIT
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <atomic>
#include <bit>
#include <csignal>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <random>

#include "core/cancel.h"
#include "core/error.h"
#include "io/coeff_json.h"
#include "support/schema.h"

namespace t_unit_io_coeff_json_test {

using shbake::io::CoeffDocument;
using shbake::io::format_coeff_json;
using shbake::io::parse_coeff_json;

namespace {

CoeffDocument sample_document(int lmax) {
  CoeffDocument doc;
  doc.coeffs = shbake::sh::ShCoeffs(lmax, 3);
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-10, 10);
  for (double& v : doc.coeffs.data()) v = u(rng) * std::pow(10.0, static_cast<int>(u(rng)) * 3);
  doc.coeffs(0, 0) = 0.1;
  doc.coeffs(0, 1) = 1e-300;
  doc.coeffs(0, 2) = -0.0;
  doc.axes = "x,z,-y";
  doc.color_space.input = "Linear";
  doc.color_space.input_source = "oiio:ColorSpace metadata";
  shbake::io::SourceRecord src;
  src.path = "maps/sky.exr";
  src.sha256 = std::string(64, 'a');
  src.width = 64;
  src.height = 32;
  src.layout = "latlong";
  src.layout_source = "aspect ratio";
  src.channels = "R,G,B";
  doc.source = src;
  doc.projection = shbake::io::ProjectionRecord{2048, 12.566370614359172, 0, "keep", "error", 0, "per-texel"};
  return doc;
}

bool is_invalid_input(const shbake::Error& e) { return e.kind() == shbake::ErrorKind::invalid_input; }

}  // namespace

TEST_CASE("coefficient JSON round-trips every double exactly", "[io][json]") {
  for (int lmax : {0, 2, 9}) {
    const CoeffDocument doc = sample_document(lmax);
    const std::string text = format_coeff_json(doc);
    SHBAKE_CHECK_SCHEMA(text, "sh-coefficients.schema.json");
    const CoeffDocument back = parse_coeff_json(text, "mem.json");
    REQUIRE(back.coeffs.lmax() == lmax);
    CHECK(std::memcmp(back.coeffs.data().data(), doc.coeffs.data().data(),
                      doc.coeffs.data().size_bytes()) == 0);
    CHECK(back.axes == "x,z,-y");
    CHECK(back.channels == doc.channels);
    REQUIRE(back.projection);
    CHECK(back.projection->method == "per-texel");
    CHECK(format_coeff_json(doc) == text);  // deterministic
  }
}

TEST_CASE("coefficient JSON has a fixed key order and no absolute paths", "[io][json]") {
  CoeffDocument doc = sample_document(1);
  doc.source->path = "/some/where/sky.exr";
  const std::string text = format_coeff_json(doc);
  CHECK(text.find("/some/where") == std::string::npos);
  CHECK(text.find("\"path\": \"sky.exr\"") != std::string::npos);
  const char* keys[] = {"\"format\"", "\"schema_version\"", "\"kind\"", "\"lmax\"", "\"channels\"",
                        "\"color_space\"", "\"convention\"", "\"coefficients\"", "\"source\"",
                        "\"projection\"", "\"tool\""};
  std::size_t last = 0;
  for (const char* k : keys) {
    const std::size_t at = text.find(k);
    INFO(k);
    REQUIRE(at != std::string::npos);
    CHECK(at >= last);
    last = at;
  }
  // One line per coefficient.
  CHECK(text.find("[0.1, 1e-300, -0.0]") != std::string::npos);
}

TEST_CASE("coefficient JSON refuses non-finite coefficients", "[io][json]") {
  CoeffDocument doc = sample_document(1);
  doc.coeffs(2, 1) = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(format_coeff_json(doc), Catch::Contains("coefficients row 2 is not finite"));
}

TEST_CASE("malformed coefficient files are refused with the file and field named", "[io][json]") {
  const std::string good = format_coeff_json(sample_document(1));
  auto mutate = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    const auto at = t.find(from);
    REQUIRE(at != std::string::npos);
    return t.replace(at, from.size(), to);
  };
  const std::vector<std::pair<std::string, std::string>> cases{
      {"not json", "not valid JSON"},
      {"[1, 2]", "expected a JSON object"},
      {mutate("\"shbake.sh-coefficients\"", "\"other\""), "field 'format'"},
      {mutate("\"schema_version\": 1", "\"schema_version\": 99"), "schema_version"},
      {mutate("\"lmax\": 1", "\"lmax\": 2"), "(lmax+1)^2 = 9"},
      {mutate("\"lmax\": 1", "\"lmax\": -3"), "out of range"},
      {mutate("\"kind\"", "\"kin\""), "missing field 'kind'"},
      {mutate("\"condon_shortley_phase\": false", "\"condon_shortley_phase\": 1"),
       "convention.condon_shortley_phase must be true or false"},
      {mutate("\"axes\": \"x,z,-y\"", "\"axes\": \"x,x,y\""), "convention.frame.axes"},
  };
  for (const auto& [text, needle] : cases) {
    INFO(needle);
    CHECK_THROWS_MATCHES(parse_coeff_json(text, "bad.json"), shbake::Error,
                         Catch::Predicate<shbake::Error>(is_invalid_input));
    CHECK_THROWS_WITH(parse_coeff_json(text, "bad.json"),
                      Catch::Contains("bad.json") && Catch::Contains(needle));
  }
}

TEST_CASE("coefficient rows are checked as they are parsed: shape, numbers, nested namesakes",
          "[io][json]") {
  // The reader takes the rows out of the document while parsing (coeff_json.cpp); the
  // mutations are made on a tree of the file with plain nlohmann and written back.
  const CoeffDocument doc = sample_document(1);
  const nlohmann::json good = nlohmann::json::parse(format_coeff_json(doc));
  auto with = [&](const std::function<void(nlohmann::json&)>& change) {
    nlohmann::json j = good;
    change(j);
    return j.dump(1);
  };
  const std::vector<std::pair<std::string, std::string>> cases{
      {with([](auto& j) { j["coefficients"][2] = 5; }), "coefficient 2 must hold one number per channel"},
      {with([](auto& j) { j["coefficients"][1].erase(2); }), "coefficient 1 must hold one number per channel"},
      {with([](auto& j) { j["coefficients"][3] = {{"a", 1}, {"b", 2}, {"c", 3}}; }),
       "coefficient 3 must hold one number per channel"},
      {with([](auto& j) { j["coefficients"][0][1] = "0.5"; }), "coefficient 0 is not a number"},
      {with([](auto& j) { j["coefficients"][2][0] = nlohmann::json::array({1.0}); }), "coefficient 2 is not a number"},
      {with([](auto& j) { j["coefficients"][1][2] = nullptr; }), "coefficient 1 is not a number"},
      {with([](auto& j) { j["coefficients"] = {{"rows", 4}}; }), "(lmax+1)^2 = 4"},
      {with([](auto& j) { j["coefficients"].push_back({1.0, 2.0, 3.0}); }), "(lmax+1)^2 = 4"},
  };
  for (const auto& [text, needle] : cases) {
    INFO(needle);
    CHECK_THROWS_WITH(parse_coeff_json(text, "bad.json"), Catch::Contains("bad.json") && Catch::Contains(needle));
  }
  // A member named "coefficients" below the top level is an ordinary value; integers read
  // as the doubles they are.
  const std::string text = with([](auto& j) {
    j["tool"]["coefficients"] = {{9.0, 9.0, 9.0}};
    j["coefficients"][0] = {1, -2, 3};
  });
  const CoeffDocument back = parse_coeff_json(text, "ok.json");
  REQUIRE(back.coeffs.size() == doc.coeffs.size());
  CHECK(back.coeffs(0, 0) == 1.0);
  CHECK(back.coeffs(0, 1) == -2.0);
  CHECK(back.coeffs(0, 2) == 3.0);
  for (int i = 1; i < doc.coeffs.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      CHECK(std::bit_cast<std::uint64_t>(back.coeffs(i, c)) == std::bit_cast<std::uint64_t>(doc.coeffs(i, c)));
    }
  }
}

TEST_CASE("the colour record round-trips and the schema ties each conversion to its fields",
          "[io][json][color]") {
  CoeffDocument doc = sample_document(0);
  auto& cs = doc.color_space;
  cs.input = "exr_chromaticities";
  cs.input_source = "chromaticities attribute";
  cs.conversion = "matrix";
  cs.config = "/studio/configs/show.ocio";
  cs.config_source = "--ocio-config";
  cs.file_color_space = "Linear";
  cs.chromaticities = shbake::Primaries{{0.7, 0.3}, {0.2, 0.7}, {0.1, 0.05}, {0.3457, 0.3585}};
  cs.matrix = shbake::Mat3::from_rows({1.5, -0.25, -0.25}, {0, 1, 0}, {-1e-17, 0.125, 0.875});
  const std::string text = format_coeff_json(doc);
  SHBAKE_CHECK_SCHEMA(text, "sh-coefficients.schema.json");
  CHECK(text.find("/studio") == std::string::npos);  // config path reduced to its name
  const CoeffDocument back = parse_coeff_json(text, "mem.json");
  CHECK(back.color_space.input == cs.input);
  CHECK(back.color_space.input_source == cs.input_source);
  CHECK(back.color_space.config == "show.ocio");
  CHECK(back.color_space.config_source == "--ocio-config");
  CHECK(back.color_space.file_color_space == "Linear");
  REQUIRE(back.color_space.matrix);
  CHECK(*back.color_space.matrix == *cs.matrix);
  REQUIRE(back.color_space.chromaticities);
  CHECK(back.color_space.chromaticities->blue.y == 0.05);
  CHECK(back.color_space.chromaticities->white.x == 0.3457);

  // A matrix conversion without its matrix, or a chromaticities source without the
  // attribute's values, is not a valid file.
  CoeffDocument no_matrix = doc;
  no_matrix.color_space.matrix.reset();
  CHECK_FALSE(shbake::test::schema_violations(format_coeff_json(no_matrix),
                                              "sh-coefficients.schema.json").empty());
  CoeffDocument no_chroma = doc;
  no_chroma.color_space.chromaticities.reset();
  CHECK_FALSE(shbake::test::schema_violations(format_coeff_json(no_chroma),
                                              "sh-coefficients.schema.json").empty());
  CoeffDocument ocio = doc;
  ocio.color_space.conversion = "ocio";
  ocio.color_space.matrix.reset();
  ocio.color_space.ocio_ops = {"<ExponentWithLinearTransform direction=forward>"};
  SHBAKE_CHECK_SCHEMA(format_coeff_json(ocio), "sh-coefficients.schema.json");
  ocio.color_space.conversion = "none";
  CHECK_FALSE(shbake::test::schema_violations(format_coeff_json(ocio),
                                              "sh-coefficients.schema.json").empty());
}

TEST_CASE("reading and writing a coefficient file stop when asked", "[io][json][cancel]") {
  // lmax 40: 1681 rows of 3, more parse events and rows than one poll interval
  // (kCancelPollWork / 100 events, kCancelPollWork / 300 rows), so a set token is seen
  // before the end; clear, the same calls give the file.
  const CoeffDocument doc = sample_document(40);
  std::atomic<int> flag{SIGTERM};
  const shbake::CancelToken stop(flag);
  CHECK_THROWS_AS(format_coeff_json(doc, stop), shbake::Cancelled);
  const std::string text = format_coeff_json(doc);
  CHECK_THROWS_AS(parse_coeff_json(text, "mem.json", stop), shbake::Cancelled);
  flag = 0;
  CHECK(format_coeff_json(doc, stop) == text);
  CHECK(parse_coeff_json(text, "mem.json", stop).coeffs.size() == doc.coeffs.size());
}

}  // namespace t_unit_io_coeff_json_test
