// SPDX-License-Identifier: MIT
// `shbake project` colour management end to end: the real binary on files the tests write.
#include <catch2/catch.hpp>

#include <OpenImageIO/imageio.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <limits>

#include "cli/exit_codes.h"
#include "support/hdri.h"
#include "support/maps.h"
#include "support/run.h"
#include "support/schema.h"
#include "support/temp_dir.h"

namespace t_cli_color_cli_test {

namespace t = shbake::test;
using Json = nlohmann::json;
using shbake::cli::ExitCode;

namespace {

const double kSqrt4Pi = std::sqrt(4.0 * M_PI);

// For a constant map L, L00 = L sqrt(4 pi) exactly; the double sum of exact solid angles
// over a small map is 4 pi to ~1e-15 (formats/conventions.md), 1e-12 is ample.
constexpr double kConstantMapTolerance = 1e-12;

int code(ExitCode c) { return static_cast<int>(c); }

// IEC 61966-2-1:1999 section 5.2, encoded -> linear.
double srgb_decode(double v) {
  return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
}

// A constant 8-bit image; `color_space` is passed to the writer (the PNG writer stores
// "sRGB" as an sRGB chunk and "GammaX.Y" as gAMA).
void write_8bit(const std::string& path, int w, int h, std::array<unsigned char, 3> rgb,
                const std::string& color_space = "") {
  std::vector<unsigned char> px(static_cast<std::size_t>(w * h) * 3);
  for (std::size_t i = 0; i < px.size(); ++i) px[i] = rgb[i % 3];
  auto out = OIIO::ImageOutput::create(path);
  REQUIRE(out);
  OIIO::ImageSpec spec(w, h, 3, OIIO::TypeUInt8);
  if (!color_space.empty()) spec.attribute("oiio:ColorSpace", color_space);
  REQUIRE(out->open(path, spec));
  REQUIRE(out->write_image(OIIO::TypeUInt8, px.data()));
  REQUIRE(out->close());
}

void write_constant_exr(const std::string& path, int w, int h, std::array<float, 3> rgb) {
  std::vector<float> px(static_cast<std::size_t>(w * h) * 3);
  for (std::size_t i = 0; i < px.size(); ++i) px[i] = rgb[i % 3];
  t::write_image(path, w, h, px);
}

Json run_ok(const std::vector<std::string>& args) {
  const t::RunResult r = t::run_shbake(args);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  SHBAKE_CHECK_SCHEMA(r.out, "sh-coefficients.schema.json");
  return Json::parse(r.out);
}

double l00(const Json& j, int channel) { return j["coefficients"][0][channel].get<double>(); }

// Sets an environment variable for the children started in one scope.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) { ::setenv(name, value.c_str(), 1); }
  ~ScopedEnv() { ::setenv(name_, "", 1); }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
};

const char* kSmallConfig = R"(ocio_profile_version: 2
roles:
  default: lin_rec709
displays:
  sRGB:
    - !<View> {name: Raw, colorspace: lin_rec709}
colorspaces:
  - !<ColorSpace>
    name: lin_rec709
    encoding: scene-linear
  - !<ColorSpace>
    name: swapped
    encoding: scene-linear
    to_scene_reference: !<MatrixTransform> {matrix: [0, 0, 1, 0, 0, 2, 0, 0, 1, 0, 0, 0, 0, 0, 0, 1]}
)";

}  // namespace

TEST_CASE("an 8-bit sRGB PNG is linearised before projection", "[cli][project][color]") {
  t::TempDir dir;
  const std::string png = dir.file("srgb.png");
  const std::array<unsigned char, 3> codes{200, 100, 30};
  write_8bit(png, 16, 8, codes);
  const Json j = run_ok({"project", png, "-o", "-", "--lmax", "1"});
  CHECK(j["color_space"]["input"] == "srgb_texture");
  CHECK(j["color_space"]["input_source"] == "oiio:ColorSpace metadata");
  CHECK(j["color_space"]["file_color_space"] == "sRGB");
  CHECK(j["color_space"]["conversion"] == "ocio");
  for (int c = 0; c < 3; ++c) {
    // OCIO decodes in float (1e-6 relative, see unit/io/color_test.cpp); these codes lie
    // above the linear segment.
    CHECK(l00(j, c) == Approx(kSqrt4Pi * srgb_decode(codes[static_cast<std::size_t>(c)] / 255.0)).epsilon(1e-6));
  }
  // raw: the stored values as they are.
  const Json raw = run_ok({"project", png, "-o", "-", "--lmax", "0", "--input-colorspace", "raw"});
  CHECK(raw["color_space"]["conversion"] == "none");
  // OIIO hands 200/255 over as a float, within an ulp or two: 2e-7 relative.
  CHECK(l00(raw, 0) == Approx(kSqrt4Pi * 200 / 255.0).epsilon(2e-7));
}

TEST_CASE("info reports the resolved colour space and a working-space mean", "[cli][info][color]") {
  // The weighted mean is that of the map as project integrates it: L00 / (2 sqrt(pi)).
  t::TempDir dir;
  const std::string png = dir.file("srgb.png");
  write_8bit(png, 16, 8, {200, 100, 30});
  for (const std::vector<std::string>& extra :
       std::vector<std::vector<std::string>>{{}, {"--working-colorspace", "ACEScg"}}) {
    std::vector<std::string> info_args{"info", "--json", png};
    std::vector<std::string> project_args{"project", png, "-o", "-", "--lmax", "0"};
    info_args.insert(info_args.end(), extra.begin(), extra.end());
    project_args.insert(project_args.end(), extra.begin(), extra.end());
    const t::RunResult r = t::run_shbake(info_args);
    REQUIRE(r.exit_code == 0);
    SHBAKE_CHECK_SCHEMA(r.out, "info.schema.json");
    const Json info = Json::parse(r.out);
    const Json proj = run_ok(project_args);
    CHECK(info["color_space"]["name"] == "srgb_texture");
    CHECK(info["color_space"]["working"] == proj["color_space"]["working"]);
    CHECK(info["color_space"]["conversion"] == "ocio");
    for (int c = 0; c < 3; ++c) {
      CHECK(info["radiance"]["weighted_mean"][c].get<double>() == Approx(l00(proj, c) / kSqrt4Pi).epsilon(1e-12));
    }
  }
}

TEST_CASE("converted maps are byte-identical for any thread count", "[cli][project][color]") {
  // 256 x 128 texels: two conversion parts of 8192 texels in each 64-row strip.
  t::TempDir dir;
  const std::string png = dir.file("srgb.png");
  write_8bit(png, 256, 128, {180, 90, 20});
  for (const char* working : {"lin_rec709", "ACEScg"}) {
    INFO(working);
    std::string text[2];
    for (int i = 0; i < 2; ++i) {
      const t::RunResult r = t::run_shbake({"project", png, "-o", "-", "--lmax", "4", "--threads",
                                            std::to_string(i + 1), "--working-colorspace", working});
      REQUIRE(r.exit_code == 0);
      text[i] = r.out;
    }
    CHECK(text[0] == text[1]);
  }
}

TEST_CASE("8-bit files without colour metadata default to sRGB, gamma tags are honoured",
          "[cli][project][color]") {
  t::TempDir dir;
  const std::string tif = dir.file("plain.tif");  // OIIO's TIFF writer stores no colour space
  write_8bit(tif, 16, 8, {128, 128, 128});
  const Json j = run_ok({"project", tif, "-o", "-", "--lmax", "0"});
  CHECK(j["color_space"]["input"] == "srgb_texture");
  CHECK(j["color_space"]["input_source"] == "format default");
  CHECK(l00(j, 1) == Approx(kSqrt4Pi * srgb_decode(128 / 255.0)).epsilon(1e-6));

  const std::string gamma = dir.file("gamma.png");  // written with a gAMA chunk
  write_8bit(gamma, 16, 8, {128, 128, 128}, "Gamma2.2");
  const Json g = run_ok({"project", gamma, "-o", "-", "--lmax", "0"});
  CHECK(g["color_space"]["input"] == "gamma2.2_rec709");
  CHECK(l00(g, 1) == Approx(kSqrt4Pi * std::pow(128 / 255.0, 2.2)).epsilon(1e-6));
}

TEST_CASE("a working colour space applies its matrix to every coefficient", "[cli][project][color]") {
  // Projection is linear, so the coefficients in ACEScg are M times those in lin_rec709,
  // with M = lin_rec709 -> ACEScg. Each converted texel is rounded to float once (6e-8
  // relative), so the two agree to about 1e-7 of L00. (Exact integration: the reduced grids
  // of draft and balanced weight their centroids by the channel values, which a matrix changes.)
  const std::string map = t::source_dir() + "/data/sample/studio.exr";
  const Json base = run_ok({"project", map, "-o", "-", "--lmax", "2", "--quality", "reference"});
  const Json cg = run_ok({"project", map, "-o", "-", "--lmax", "2", "--quality", "reference",
                          "--working-colorspace", "ACEScg"});
  CHECK(cg["color_space"]["working"] == "ACEScg");
  CHECK(cg["color_space"]["input"] == "lin_rec709");
  const Json& m = cg["color_space"]["matrix"];
  REQUIRE(m.size() == 3);
  // The Rec.709 -> AP1 red row as widely published with 7 decimals (engines' ACES code):
  // 0.6130973, 0.3395229, 0.0473793; rounding <= 5e-8.
  CHECK(m[0][0].get<double>() == Approx(0.6130973).margin(1e-7));
  CHECK(m[0][1].get<double>() == Approx(0.3395229).margin(1e-7));
  CHECK(m[0][2].get<double>() == Approx(0.0473793).margin(1e-7));
  const double scale = std::fabs(l00(base, 1));
  for (std::size_t i = 0; i < 9; ++i) {
    for (std::size_t r = 0; r < 3; ++r) {
      double expected = 0;
      for (std::size_t k = 0; k < 3; ++k) {
        expected += m[r][k].get<double>() * base["coefficients"][i][k].get<double>();
      }
      CHECK(cg["coefficients"][i][r].get<double>() == Approx(expected).margin(2e-7 * scale));
    }
  }
}

TEST_CASE("values far above the half-float maximum survive the float paths",
          "[cli][project][color]") {
  t::TempDir dir;
  const std::string exr = dir.file("bright.exr");
  const float v = 3e38f;  // 5e33 x the half-float maximum, below FLT_MAX
  write_constant_exr(exr, 16, 8, {v, 1e5f, 65504.0f * 4});
  const Json j = run_ok({"project", exr, "-o", "-", "--lmax", "0"});
  CHECK(l00(j, 0) == Approx(kSqrt4Pi * v).epsilon(kConstantMapTolerance));
  CHECK(l00(j, 1) == Approx(kSqrt4Pi * 1e5).epsilon(kConstantMapTolerance));
  CHECK(l00(j, 2) == Approx(kSqrt4Pi * 65504.0 * 4).epsilon(kConstantMapTolerance));

  // Grey through a matrix: rows sum to 1, so grey 3e38 stays 3e38 (float rounding 6e-8).
  const std::string grey = dir.file("grey.exr");
  write_constant_exr(grey, 16, 8, {v, v, v});
  const Json m = run_ok({"project", grey, "-o", "-", "--lmax", "0", "--input-colorspace", "lin_rec2020"});
  for (int c = 0; c < 3; ++c) CHECK(l00(m, c) == Approx(kSqrt4Pi * v).epsilon(1e-7));

  // Saturated AP1 red at FLT_MAX is beyond the float range in Rec.709: saturated, said so.
  const std::string top = dir.file("top.exr");
  write_constant_exr(top, 16, 8, {std::numeric_limits<float>::max(), 0, 0});
  const t::RunResult r = t::run_shbake({"project", top, "-o", "-", "--lmax", "0", "--input-colorspace", "ACEScg"});
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.err, Catch::Contains("128 values beyond the float range"));
}

TEST_CASE("non-finite texels are judged on the file's values, negatives in the working space",
          "[cli][project][color]") {
  t::TempDir dir;
  // One NaN in G at pixel (5, 3): after an AP1 -> Rec.709 matrix it would be NaN in all
  // three channels; the report counts the file's single value.
  std::vector<float> px(16 * 8 * 3, 0.5f);
  px[(3 * 16 + 5) * 3 + 1] = std::numeric_limits<float>::quiet_NaN();
  const std::string nan = dir.file("nan.exr");
  t::write_image(nan, 16, 8, px);
  const std::string out = dir.file("nan.json");
  const t::RunResult r = t::run_shbake({"project", nan, "-o", out, "--input-colorspace", "ACEScg"});
  CHECK(r.exit_code == code(ExitCode::invalid_input));
  CHECK_THAT(r.err, Catch::Contains("1 NaN and 0 infinite values, the first at pixel (5, 3)"));
  CHECK_FALSE(std::filesystem::exists(out));
  const Json zero = run_ok({"project", nan, "-o", "-", "--lmax", "0", "--input-colorspace", "ACEScg", "--nonfinite", "zero"});
  CHECK(zero["projection"]["nonfinite_values"] == 1);

  // Pure AP1 green is inside ACEScg but outside Rec.709: red and blue become negative
  // (-0.622 and -0.129) only after the conversion, which is where --negative judges them.
  const std::string green = dir.file("green.exr");
  write_constant_exr(green, 16, 8, {0, 1, 0});
  const Json keep = run_ok({"project", green, "-o", "-", "--lmax", "0", "--input-colorspace", "ACEScg"});
  CHECK(keep["projection"]["negative_values"] == 2 * 16 * 8);
  const Json& m = keep["color_space"]["matrix"];
  CHECK(l00(keep, 0) == Approx(kSqrt4Pi * m[0][1].get<double>()).epsilon(1e-7));
  CHECK(l00(keep, 0) < 0);
  const Json clamp = run_ok({"project", green, "-o", "-", "--lmax", "0", "--input-colorspace", "ACEScg", "--negative", "clamp"});
  CHECK(l00(clamp, 0) == 0.0);
  CHECK(l00(clamp, 2) == 0.0);
  CHECK(l00(clamp, 1) == Approx(kSqrt4Pi * m[1][1].get<double>()).epsilon(1e-7));
}

TEST_CASE("the EXR chromaticities attribute decides a real map's input space",
          "[cli][project][color][hdri]") {
  const auto city = t::real_map("blender-studiolights/city.exr");  // bundled, as is studio.exr
  const auto studio = t::real_map("blender-studiolights/studio.exr");
  REQUIRE(city);
  REQUIRE(studio);
  const Json j = run_ok({"project", city->string(), "-o", "-", "--lmax", "1"});
  CHECK(j["color_space"]["input"] == "exr_chromaticities");
  CHECK(j["color_space"]["input_source"] == "chromaticities attribute");
  CHECK(j["color_space"]["chromaticities"]["white"][0].get<double>() == Approx(0.3457).margin(1e-4));
  const Json plain = run_ok({"project", studio->string(), "-o", "-", "--lmax", "0"});
  CHECK(plain["color_space"]["input"] == "lin_rec709");
  CHECK(plain["color_space"]["conversion"] == "none");
}

TEST_CASE("a user config comes from --ocio-config or $OCIO, the flag wins", "[cli][project][color]") {
  t::TempDir dir;
  const std::string config = dir.file("small.ocio");
  t::write_bytes(config, kSmallConfig);
  const std::string exr = dir.file("c.exr");
  write_constant_exr(exr, 16, 8, {1, 2, 3});
  const Json f = run_ok({"project", exr, "-o", "-", "--lmax", "0", "--ocio-config", config, "--input-colorspace", "swapped"});
  CHECK(f["color_space"]["config"] == "small.ocio");  // no machine path in the output
  CHECK(f["color_space"]["config_source"] == "--ocio-config");
  CHECK(l00(f, 0) == Approx(kSqrt4Pi * 3).epsilon(kConstantMapTolerance));
  CHECK(l00(f, 1) == Approx(kSqrt4Pi * 4).epsilon(kConstantMapTolerance));
  CHECK(l00(f, 2) == Approx(kSqrt4Pi * 1).epsilon(kConstantMapTolerance));
  {
    const ScopedEnv env("OCIO", config);
    const Json e = run_ok({"project", exr, "-o", "-", "--lmax", "0", "--input-colorspace", "swapped"});
    CHECK(e["color_space"]["config_source"] == "$OCIO");
    CHECK(l00(e, 0) == l00(f, 0));
  }
  {
    const ScopedEnv env("OCIO", dir.file("missing.ocio"));
    const std::string out = dir.file("o.json");
    const t::RunResult r = t::run_shbake({"project", exr, "-o", out});
    CHECK(r.exit_code == code(ExitCode::io));
    CHECK_THAT(r.err, Catch::Contains("missing.ocio") && Catch::Contains("$OCIO"));
    CHECK_FALSE(std::filesystem::exists(out));
    const Json flag = run_ok({"project", exr, "-o", "-", "--lmax", "0", "--ocio-config", config});
    CHECK(flag["color_space"]["config_source"] == "--ocio-config");
  }
  t::write_bytes(dir.file("bad.ocio"), "ocio_profile_version: 2\ncolorspaces: [this is not\n");
  const t::RunResult bad = t::run_shbake({"project", exr, "-o", "-", "--ocio-config", dir.file("bad.ocio")});
  CHECK(bad.exit_code == code(ExitCode::invalid_input));
  CHECK_THAT(bad.err, Catch::Contains("bad.ocio"));
}

TEST_CASE("bad colour-space names are usage errors that list the known spaces",
          "[cli][project][color]") {
  t::TempDir dir;
  const std::string exr = dir.file("c.exr");
  write_constant_exr(exr, 16, 8, {1, 1, 1});
  const std::string out = dir.file("o.json");
  for (const char* opt : {"--input-colorspace", "--working-colorspace"}) {
    INFO(opt);
    const t::RunResult r = t::run_shbake({"project", exr, "-o", out, opt, "ACEScgg"});
    CHECK(r.exit_code == code(ExitCode::usage));
    CHECK_THAT(r.err, Catch::Contains(std::string(opt) + " 'ACEScgg'") &&
                          Catch::Contains("known: cie_xyz_d65, lin_rec709, srgb_texture, ACEScg, "
                                          "ACES2065-1, lin_rec2020, lin_p3d65, raw"));
    CHECK_FALSE(std::filesystem::exists(out));
  }
  // Checked before the image is opened: the colour error comes first.
  const t::RunResult missing = t::run_shbake({"project", dir.file("none.exr"), "-o", out, "--working-colorspace", "sRGB"});
  CHECK(missing.exit_code == code(ExitCode::usage));
  CHECK_THAT(missing.err, Catch::Contains("scene-linear"));
}

}  // namespace t_cli_color_cli_test
