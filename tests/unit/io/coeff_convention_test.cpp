// SPDX-License-Identifier: MIT
// Coefficient and irradiance files declaring another convention (io/coeff_convention.h):
// what can be converted reads back to the native coefficients of the same function, the
// rest is refused naming the field, the value and what is read.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "core/axes.h"
#include "core/error.h"
#include "core/rotation.h"
#include "io/coeff_json.h"
#include "io/irradiance_json.h"
#include "sh/basis.h"

namespace t_unit_io_coeff_convention_test {

namespace io = shbake::io;
using shbake::Error;
using shbake::ErrorKind;
using shbake::Mat3;
using shbake::Vec3;
using shbake::sh::sh_index;
using Json = nlohmann::json;

namespace {

// Known native coefficients of lmax 3, one channel.
io::CoeffDocument native_document() {
  io::CoeffDocument doc;
  doc.channels = {"Y"};
  doc.coeffs = shbake::sh::ShCoeffs(3, 1);
  for (int i = 0; i < doc.coeffs.size(); ++i) doc.coeffs(i, 0) = 0.5 - 0.125 * i;
  return doc;
}

// The file of `doc` with its convention block changed by `edit` and each coefficient
// (l, m) multiplied by `scale(l, m)`.
std::string foreign_file(const io::CoeffDocument& doc, const std::function<void(Json&)>& edit,
                         const std::function<double(int, int)>& scale = {}) {
  Json j = Json::parse(io::format_coeff_json(doc));
  edit(j["convention"]);
  if (scale) {
    for (int l = 0; l <= doc.coeffs.lmax(); ++l) {
      for (int m = -l; m <= l; ++m) {
        for (auto& v : j["coefficients"][static_cast<std::size_t>(sh_index(l, m))]) {
          v = v.get<double>() * scale(l, m);
        }
      }
    }
  }
  return j.dump();
}

// k_lm of the unnormalised basis, closed form for l <= 3: sqrt(4 pi / (2l + 1) *
// (l + m)! / (l - m)! / (2 - delta_m0)).
double unnormalized_factor(int l, int m) {
  static const double fact[] = {1, 1, 2, 6, 24, 120, 720};
  const int a = std::abs(m);
  return std::sqrt(4 * std::numbers::pi / (2 * l + 1) * fact[l + a] / fact[l - a] / (a == 0 ? 1 : 2));
}

void check_close(const shbake::sh::ShCoeffs& got, const shbake::sh::ShCoeffs& expected) {
  REQUIRE(got.size() == expected.size());
  for (int i = 0; i < got.size(); ++i) {
    INFO("coefficient " << i);
    // Written by the test as c / k and read as (c / k) k: two roundings of a few units
    // each, plus the 17-digit decimal round trip (exact): 1e-15 relative.
    CHECK(got(i, 0) == Approx(expected(i, 0)).epsilon(1e-15).margin(1e-300));
  }
}

struct Refused {
  std::string what;
  std::function<void(Json&)> edit;
  ErrorKind kind;
  std::string message;
};

}  // namespace

TEST_CASE("coefficients written in another normalisation or phase read back as the native ones",
          "[io][json][convention]") {
  const io::CoeffDocument doc = native_document();
  struct Case {
    std::string normalization;
    bool cs;
    std::function<double(int, int)> k;  // Y'_lm = k_lm Y_lm
  };
  const double four_pi = std::sqrt(4 * std::numbers::pi);
  const std::vector<Case> cases{
      {"4pi", false, [&](int, int) { return four_pi; }},
      {"schmidt", false, [](int l, int) { return std::sqrt(4 * std::numbers::pi / (2 * l + 1)); }},
      {"unnormalized", false, unnormalized_factor},
      {"orthonormal", true, [](int, int m) { return m % 2 != 0 ? -1.0 : 1.0; }},
      {"4pi", true, [&](int, int m) { return m % 2 != 0 ? -four_pi : four_pi; }},
  };
  for (const Case& c : cases) {
    INFO(c.normalization << (c.cs ? " with the Condon-Shortley phase" : ""));
    // f = sum c_lm Y_lm = sum (c_lm / k_lm) Y'_lm: the file holds c / k.
    const std::string text = foreign_file(
        doc,
        [&](Json& conv) {
          conv["normalization"] = c.normalization;
          conv["condon_shortley_phase"] = c.cs;
        },
        [&](int l, int m) { return 1.0 / c.k(l, m); });
    const io::CoeffDocument back = io::parse_coeff_json(text, "foreign.json");
    check_close(back.coeffs, doc.coeffs);
    CHECK(back.axes == "x,y,z");
    CHECK(!back.frame_rotation);
    // What is written again is the native convention with the converted numbers.
    const Json again = Json::parse(io::format_coeff_json(back));
    CHECK(again["convention"]["normalization"] == "orthonormal");
    CHECK(again["convention"]["condon_shortley_phase"] == false);
  }
}

TEST_CASE("another polar axis is folded into the frame, exactly", "[io][json][convention]") {
  // Polar axis +y with azimuth atan2(x, z): Y'_1,-1 ~ x, Y'_1,0 ~ y, Y'_1,1 ~ z. A file
  // holding only Y'_1,-1 is a lobe along +x: f(w) = sqrt(3 / (4 pi)) w.x.
  io::CoeffDocument doc = native_document();
  doc.coeffs = shbake::sh::ShCoeffs(1, 1);
  doc.coeffs(sh_index(1, -1), 0) = 1.0;
  const std::string text = foreign_file(doc, [](Json& conv) {
    conv["polar_axis"] = "+y";
    conv["azimuth"] = "atan2(x, z)";
  });
  const io::CoeffDocument back = io::parse_coeff_json(text, "y-up.json");
  CHECK(back.coeffs == doc.coeffs);  // the numbers are untouched
  CHECK(back.axes == "z,x,y");
  const Mat3 frame = shbake::axes_matrix(shbake::Axes::parse(back.axes));
  const shbake::sh::Basis basis(1);
  const double c1 = std::sqrt(3 / (4 * std::numbers::pi));
  for (const Vec3 w : {Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}, Vec3{-1, 0, 0}}) {
    double y[4];
    basis.eval(frame * w, y);
    double f = 0;
    for (int i = 0; i < 4; ++i) f += back.coeffs(i, 0) * y[i];
    CHECK(f == Approx(c1 * w.x).margin(1e-15));  // eval rounding only
  }
  // With a frame rotation Q the basis frame P joins it: P Q, the axes unchanged.
  Json j = Json::parse(text);
  const Mat3 q{{{{0.6, -0.8, 0}, {0.8, 0.6, 0}, {0, 0, 1}}}};
  j["convention"]["frame"]["rotation"] = {0.6, -0.8, 0, 0.8, 0.6, 0, 0, 0, 1};
  const io::CoeffDocument rotated = io::parse_coeff_json(j.dump(), "y-up.json");
  CHECK(rotated.axes == "x,y,z");
  REQUIRE(rotated.frame_rotation);
  CHECK(*rotated.frame_rotation == frame * q);  // entries are products with 0 and +-1: exact
}

TEST_CASE("irradiance files: conventions convert, light directions follow the basis frame",
          "[io][json][convention]") {
  io::IrradianceDocument doc;
  doc.coeffs = shbake::sh::ShCoeffs(1, 3);
  for (int i = 0; i < doc.coeffs.size(); ++i) doc.coeffs(i, 1) = 1.0 + i;
  doc.window.weights = {1, 1};
  doc.window.rms_change = {0, 0, 0};
  doc.sun_extraction = io::SunExtractionRecord{};
  io::LightRecord light;
  light.direction = {0, 0.6, 0.8};
  doc.lights.push_back(light);
  Json j = Json::parse(io::format_irradiance_json(doc));
  j["convention"]["normalization"] = "4pi";
  j["convention"]["polar_axis"] = "+y";
  j["convention"]["azimuth"] = "atan2(x, z)";
  const double four_pi = std::sqrt(4 * std::numbers::pi);
  for (auto& row : j["coefficients"]) {
    for (auto& v : row) v = v.get<double>() / four_pi;
  }
  const io::IrradianceDocument back = io::parse_irradiance_json(j.dump(), "e.json");
  for (int i = 0; i < doc.coeffs.size(); ++i) CHECK(back.coeffs(i, 1) == Approx(doc.coeffs(i, 1)).epsilon(1e-15));
  CHECK(back.axes == "z,x,y");
  REQUIRE(back.lights.size() == 1);
  // In the new frame (z, x, y) the direction (0, 0.6, 0.8) is (0.8, 0, 0.6).
  CHECK(back.lights[0].direction.x == 0.8);
  CHECK(back.lights[0].direction.y == 0.0);
  CHECK(back.lights[0].direction.z == 0.6);
}

TEST_CASE("conventions that cannot be converted are refused, naming the field, the value and what is read",
          "[io][json][convention]") {
  const std::vector<Refused> cases{
      {"another basis", [](Json& c) { c["basis"] = "complex spherical harmonics"; }, ErrorKind::unsupported,
       "convention.basis 'complex spherical harmonics', which this version cannot convert exactly; it reads "
       "real spherical harmonics"},
      {"another index", [](Json& c) { c["index"] = "m-major"; }, ErrorKind::unsupported,
       "convention.index 'm-major', which this version cannot convert exactly; it reads l*(l+1)+m"},
      {"another normalisation", [](Json& c) { c["normalization"] = "sqrt(4pi)"; }, ErrorKind::unsupported,
       "convention.normalization 'sqrt(4pi)', which this version cannot convert exactly; it reads orthonormal, "
       "4pi, schmidt and unnormalized"},
      {"a polar axis whose azimuth still names it", [](Json& c) { c["polar_axis"] = "+y"; }, ErrorKind::unsupported,
       "convention.polar_axis '+y' with convention.azimuth 'atan2(y, x)', which this version cannot convert"},
      {"a polar axis that is no axis", [](Json& c) { c["polar_axis"] = "up"; }, ErrorKind::unsupported,
       "convention.polar_axis 'up'"},
      {"an azimuth of another form", [](Json& c) { c["azimuth"] = "atan(y/x)"; }, ErrorKind::unsupported,
       "convention.azimuth 'atan(y/x)'"},
      {"a handedness the frame does not give", [](Json& c) { c["frame"]["handedness"] = "left"; },
       ErrorKind::unsupported,
       "convention.frame.handedness 'left', which this version cannot convert exactly; it reads the handedness "
       "that frame.axes and frame.rotation give ('right' here"},
      {"another base frame", [](Json& c) { c["frame"]["base"] = "opengl"; }, ErrorKind::unsupported,
       "convention.frame.base 'opengl', which this version cannot convert exactly; it reads openexr-envmap"},
      {"an unknown convention key", [](Json& c) { c["prescale"] = "pi"; }, ErrorKind::unsupported,
       "convention.prescale is not a convention field this version knows"},
      {"an unknown frame key", [](Json& c) { c["frame"]["up"] = "+y"; }, ErrorKind::unsupported,
       "convention.frame.up is not a convention field this version knows"},
      {"a phase that is not a boolean", [](Json& c) { c["condon_shortley_phase"] = "yes"; },
       ErrorKind::invalid_input, "convention.condon_shortley_phase must be true or false"},
      {"a normalisation that is not a string", [](Json& c) { c["normalization"] = 1; }, ErrorKind::invalid_input,
       "convention.normalization must be a string"},
      {"a convention that is not an object", [](Json& c) { c = "native"; }, ErrorKind::invalid_input,
       "field 'convention' must be an object"},
  };
  const io::CoeffDocument doc = native_document();
  for (const Refused& r : cases) {
    INFO(r.what);
    try {
      io::parse_coeff_json(foreign_file(doc, r.edit), "odd.json");
      FAIL("accepted");
    } catch (const Error& e) {
      CHECK(e.kind() == r.kind);
      CHECK_THAT(e.what(), Catch::StartsWith("odd.json: reading SH coefficients: ") && Catch::Contains(r.message));
    }
  }
}

TEST_CASE("a coefficient file of another kind is refused as invalid input", "[io][json][convention]") {
  // The schema's only kind is radiance: another value is no coefficient file (exit 3), not
  // a convention to convert.
  Json j = Json::parse(io::format_coeff_json(native_document()));
  for (const char* kind : {"bogus", "irradiance"}) {
    j["kind"] = kind;
    try {
      io::parse_coeff_json(j.dump(), "k.json");
      FAIL("accepted");
    } catch (const Error& e) {
      CHECK(e.kind() == ErrorKind::invalid_input);
      CHECK(std::string(e.what()) == std::string("k.json: reading SH coefficients: field 'kind' is '") + kind +
                                         "', expected radiance (irradiance files have format shbake.irradiance)");
    }
  }
  j["kind"] = "radiance";
  j["num_coeffs"] = 15;
  CHECK_THROWS_WITH(io::parse_coeff_json(j.dump(), "k.json"),
                    "k.json: reading SH coefficients: field 'num_coeffs' must be (lmax+1)^2 = 16");
}

}  // namespace t_unit_io_coeff_convention_test
