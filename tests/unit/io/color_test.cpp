// SPDX-License-Identifier: MIT
// Colour management (io/color.h): the built-in config against OpenColorIO's own built-in
// transforms and published matrices, the sRGB transfer function against its closed form,
// the input-space decision, the chromaticities path on written and real files, user
// configs, and the float-range behaviour of every conversion path.
#include <catch2/catch.hpp>

#include <OpenColorIO/OpenColorIO.h>
#include <OpenImageIO/imageio.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <limits>
#include <vector>

#include "core/error.h"
#include "io/color.h"
#include "io/image_reader.h"
#include "support/hdri.h"
#include "support/maps.h"
#include "support/raw_images.h"
#include "support/temp_dir.h"

namespace t_unit_io_color_test {

namespace OCIO = OCIO_NAMESPACE;
namespace t = shbake::test;
namespace pr = shbake::primaries;
using shbake::Error;
using shbake::ErrorKind;
using shbake::Mat3;
using shbake::Primaries;
using shbake::io::ColorContext;
using shbake::io::ColorConversion;
using shbake::io::ColorOptions;
using shbake::io::FileColor;

namespace {

// Both sides compute in double from the same published primaries; measured agreement is
// ~1e-15. 1e-12 leaves room for a different order of operations, and is far inside the
// 1e-6 the issue asks for.
constexpr double kOcioTolerance = 1e-12;

double max_diff(const Mat3& a, const Mat3& b) {
  double worst = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) worst = std::fmax(worst, std::fabs(a(i, j) - b(i, j)));
  return worst;
}

// The matrices of an OCIO built-in transform, composed (the first `count` transforms).
Mat3 builtin_matrix(const char* style, int count = 1) {
  auto b = OCIO::BuiltinTransform::Create();
  b->setStyle(style);
  const auto group = OCIO::Config::CreateRaw()->getProcessor(b)->createGroupTransform();
  Mat3 total = Mat3::identity();
  for (int i = 0; i < count; ++i) {
    auto m = OCIO::DynamicPtrCast<const OCIO::MatrixTransform>(group->getTransform(i));
    REQUIRE(m);
    double v[16];
    m->getMatrix(v);
    total = Mat3::from_rows({v[0], v[1], v[2]}, {v[4], v[5], v[6]}, {v[8], v[9], v[10]}) * total;
  }
  return total;
}

ColorConversion convert_flagged(const std::string& input, const std::string& working = "") {
  ColorOptions o;
  o.input_space = input;
  o.working_space = working;
  return ColorContext(o).conversion(FileColor{}, "test");
}

ColorConversion convert_file(const FileColor& file, const ColorOptions& o = {}) {
  return ColorContext(o).conversion(file, "map.exr");
}

bool kind_is(const Error& e, ErrorKind k) { return e.kind() == k; }
auto has_kind(ErrorKind k) {
  return Catch::Predicate<Error>([k](const Error& e) { return kind_is(e, k); });
}

// IEC 61966-2-1:1999 section 5.2, encoded -> linear, for v >= 0.
double srgb_decode(double v) {
  return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
}

void write_exr_with_chromaticities(const std::string& path, const float chroma[8],
                                   const std::vector<float>& rgb, int w, int h) {
  auto out = OIIO::ImageOutput::create(path);
  REQUIRE(out);
  OIIO::ImageSpec spec(w, h, 3, OIIO::TypeFloat);
  spec.attribute("chromaticities", OIIO::TypeDesc(OIIO::TypeDesc::FLOAT, 8), chroma);
  REQUIRE(out->open(path, spec));
  REQUIRE(out->write_image(OIIO::TypeFloat, rgb.data()));
  REQUIRE(out->close());
}

FileColor file_color_of(const std::string& path) {
  shbake::io::ImageReader reader(path, {});
  return shbake::io::file_color(reader.header());
}

}  // namespace

TEST_CASE("the built-in config is valid OCIO and knows the names users expect", "[io][color]") {
  const std::string yaml = shbake::io::builtin_config_yaml();
  std::istringstream in(yaml);
  const auto config = OCIO::Config::CreateFromStream(in);
  CHECK_NOTHROW(config->validate());
  const ColorContext ctx{ColorOptions{}};
  CHECK(ctx.working_space() == "lin_rec709");
  const std::vector<std::string> expected{"cie_xyz_d65", "lin_rec709", "srgb_texture", "ACEScg",
                                          "ACES2065-1",  "lin_rec2020", "lin_p3d65",   "raw"};
  CHECK(ctx.color_space_names() == expected);
  const std::vector<std::pair<std::string, std::string>> aliases{
      {"lin_srgb", "lin_rec709"},         {"Linear Rec.709 (sRGB)", "lin_rec709"},
      {"scene_linear", "lin_rec709"},     {"sRGB", "srgb_texture"},
      {"SRGB", "srgb_texture"},           {"sRGB - Texture", "srgb_texture"},
      {"lin_ap1", "ACEScg"},              {"acescg", "ACEScg"},
      {"aces2065_1", "ACES2065-1"},       {"aces_interchange", "ACES2065-1"},
      {"Linear Rec.2020", "lin_rec2020"}, {"lin_displayp3", "lin_p3d65"},
      {"Non-Color", "raw"},               {"data", "raw"}};
  for (const auto& [alias, name] : aliases) {
    INFO(alias);
    CHECK(convert_flagged(alias).record().input == name);
  }
  ColorOptions o;
  o.working_space = "lin_ap1";
  CHECK(ColorContext(o).working_space() == "ACEScg");
}

TEST_CASE("built-in matrices match OpenColorIO's own ACES and display transforms",
          "[io][color]") {
  // ACEScg -> lin_rec709, Bradford from the ACES white to D65.
  const ColorConversion ap1 = convert_flagged("ACEScg");
  REQUIRE(ap1.kind() == ColorConversion::Kind::matrix);
  CHECK(max_diff(ap1.matrix(), builtin_matrix("UTILITY - ACES-AP1_to_LINEAR-REC709_BFD")) <
        kOcioTolerance);
  // The AP1 -> Rec.709 matrix as widely published with 7 decimals (the inverse of the
  // sRGB_2_AP1 matrix of engines' ACES code): rounding <= 5e-8, so 1e-7 accepts it.
  const Mat3 published = Mat3::from_rows({1.7050510, -0.6217921, -0.0832589},
                                         {-0.1302564, 1.1408047, -0.0105483},
                                         {-0.0240033, -0.1289690, 1.1529723});
  CHECK(max_diff(ap1.matrix(), published) <= 1e-7);
  // ACES2065-1 -> CIE XYZ D65, and ACEScg -> ACES2065-1 (same white: no adaptation).
  CHECK(max_diff(convert_flagged("ACES2065-1", "cie_xyz_d65").matrix(),
                 builtin_matrix("UTILITY - ACES-AP0_to_CIE-XYZ-D65_BFD")) < kOcioTolerance);
  CHECK(max_diff(convert_flagged("ACEScg", "ACES2065-1").matrix(),
                 builtin_matrix("ACEScg_to_ACES2065-1")) < kOcioTolerance);
  // Rec.2020 and P3-D65 -> Rec.709: OCIO's display transforms start with XYZ -> RGB of
  // their primaries, so RGB_a -> RGB_709 = (XYZ -> 709) (XYZ -> a)^-1.
  const Mat3 xyz_to_709 = builtin_matrix("DISPLAY - CIE-XYZ-D65_to_sRGB");
  const Mat3 xyz_to_2020 = builtin_matrix("DISPLAY - CIE-XYZ-D65_to_REC.1886-REC.2020");
  const Mat3 xyz_to_p3 = builtin_matrix("DISPLAY - CIE-XYZ-D65_to_G2.6-P3-D65");
  CHECK(max_diff(convert_flagged("lin_rec2020").matrix(), xyz_to_709 * shbake::inverse(xyz_to_2020)) <
        kOcioTolerance);
  CHECK(max_diff(convert_flagged("lin_p3d65").matrix(), xyz_to_709 * shbake::inverse(xyz_to_p3)) <
        kOcioTolerance);
  CHECK(max_diff(convert_flagged("lin_rec709", "cie_xyz_d65").matrix(), shbake::inverse(xyz_to_709)) <
        kOcioTolerance);
  // The record carries the matrix applied.
  REQUIRE(ap1.record().matrix);
  CHECK(*ap1.record().matrix == ap1.matrix());
  CHECK(ap1.record().conversion == "matrix");
}

TEST_CASE("the sRGB decode matches the IEC 61966-2-1 closed form", "[io][color]") {
  // The C1-continuous linear segment of a (g, o) curve ((x + o) / (1 + o))^g: it meets the
  // power curve at x_b = o / (g - 1) with the same slope, 1 / s = f'(x_b).
  const double g = 2.4, o = 0.055;
  const double kBreak = o / (g - 1);
  const double kSlope = 1.0 / (g / (1 + o) * std::pow((kBreak + o) / (1 + o), g - 1));
  const ColorConversion c = convert_flagged("srgb_texture");
  REQUIRE(c.kind() == ColorConversion::Kind::ocio);
  CHECK_FALSE(c.record().ocio_ops.empty());
  std::vector<float> v;
  for (int code = 0; code <= 255; ++code) v.push_back(static_cast<float>(code / 255.0));
  for (float extra : {1.5f, 4.0f, 100.0f, -0.02f, -0.5f}) v.push_back(extra);
  while (v.size() % 3) v.push_back(0.0f);
  std::vector<float> out = v;
  CHECK(c.apply(out) == 0);
  for (std::size_t i = 0; i < v.size(); ++i) {
    INFO("encoded " << v[i]);
    const double expected = srgb_decode(v[i]);
    if (v[i] < 0) {
      // IEC defines [0, 1] only; negative values continue the linear segment (OCIO's
      // default negative style): kept, not clamped or mirrored.
      CHECK(out[i] == Approx(v[i] / kSlope).epsilon(1e-6));
    } else if (v[i] > 0.04045) {
      // The same power function; OCIO evaluates it in float: a few ulp, 1e-6 relative.
      CHECK(out[i] == Approx(expected).epsilon(1e-6));
    } else {
      // OCIO derives the linear segment from (2.4, 0.055) so that value and slope are
      // continuous: break at o / (g - 1) = 0.0392857, slope 12.923; IEC rounds these to
      // 0.04045 and 12.92. The two differ by 2.5e-4 relative in the toe, at most 7.6e-7
      // in linear value (at the break): 1/400 of the smallest 8-bit step (1/255/12.92).
      CHECK(out[i] == Approx(expected).margin(7.6e-7));
      if (std::fabs(v[i]) < kBreak) CHECK(out[i] == Approx(v[i] / kSlope).epsilon(1e-6));
    }
  }
}

TEST_CASE("the input space is decided by flag, metadata, chromaticities, then format",
          "[io][color]") {
  const Primaries rec2020 = pr::kRec2020;
  struct Case {
    FileColor file;
    std::string input, source;
  };
  const std::vector<Case> cases{
      {{"", std::nullopt, true}, "srgb_texture", "format default"},
      {{"", std::nullopt, false}, "lin_rec709", "format default"},
      {{"Linear", std::nullopt, false}, "lin_rec709", "oiio:ColorSpace metadata"},
      {{"linear", std::nullopt, true}, "lin_rec709", "oiio:ColorSpace metadata"},
      {{"sRGB", std::nullopt, true}, "srgb_texture", "oiio:ColorSpace metadata"},
      {{"ACEScg", rec2020, false}, "ACEScg", "oiio:ColorSpace metadata"},
      {{"Linear", rec2020, false}, "lin_rec2020", "chromaticities attribute"},
      {{"", rec2020, false}, "lin_rec2020", "chromaticities attribute"},
      {{"Gamma2.2", std::nullopt, true}, "gamma2.2_rec709", "oiio:ColorSpace metadata"},
      {{"g18_rec709", std::nullopt, true}, "gamma1.8_rec709", "oiio:ColorSpace metadata"},
  };
  for (const Case& c : cases) {
    INFO(c.file.metadata << " -> " << c.input);
    const ColorConversion conv = convert_file(c.file);
    CHECK(conv.record().input == c.input);
    CHECK(conv.record().input_source == c.source);
    CHECK(conv.record().file_color_space == c.file.metadata);
    CHECK(conv.record().chromaticities.has_value() == (c.source == "chromaticities attribute"));
  }
  ColorOptions flag;
  flag.input_space = "lin_p3d65";
  const ColorConversion f = convert_file({"sRGB", rec2020, true}, flag);
  CHECK(f.record().input == "lin_p3d65");
  CHECK(f.record().input_source == "flag");
}

TEST_CASE("power-law names decode with their exponent and keep negatives", "[io][color]") {
  for (const char* name : {"Gamma2.2", "g22_rec709"}) {
    const ColorConversion c = convert_file({name, std::nullopt, true});
    REQUIRE(c.kind() == ColorConversion::Kind::ocio);
    std::vector<float> v{0.5f, 0.25f, -0.5f};
    c.apply(v);
    // OCIO's float pow: 1e-6 relative.
    CHECK(v[0] == Approx(std::pow(0.5, 2.2)).epsilon(1e-6));
    CHECK(v[1] == Approx(std::pow(0.25, 2.2)).epsilon(1e-6));
    CHECK(v[2] == Approx(-std::pow(0.5, 2.2)).epsilon(1e-6));  // mirrored, not clamped
  }
}

TEST_CASE("unknown colour-space names are refused, naming the space and the known ones",
          "[io][color]") {
  ColorOptions o;
  o.input_space = "lin_rec7O9";
  CHECK_THROWS_MATCHES(ColorContext{o}, Error, has_kind(ErrorKind::invalid_argument));
  CHECK_THROWS_WITH(ColorContext{o}, Catch::Contains("--input-colorspace 'lin_rec7O9'") &&
                                         Catch::Contains("lin_rec709, srgb_texture, ACEScg"));
  o = {};
  o.working_space = "acescc";
  CHECK_THROWS_MATCHES(ColorContext{o}, Error, has_kind(ErrorKind::invalid_argument));
  CHECK_THROWS_WITH(ColorContext{o}, Catch::Contains("--working-colorspace 'acescc'") &&
                                         Catch::Contains("known: cie_xyz_d65"));
  for (const char* encoded : {"sRGB", "raw"}) {
    o.working_space = encoded;
    CHECK_THROWS_MATCHES(ColorContext{o}, Error, has_kind(ErrorKind::invalid_argument));
    CHECK_THROWS_WITH(ColorContext{o}, Catch::Contains("scene-linear"));
  }
  // A file's metadata naming a space the config lacks: the map is refused, not guessed.
  CHECK_THROWS_MATCHES(convert_file({"Rec709", std::nullopt, true}), Error,
                       has_kind(ErrorKind::unsupported));
  CHECK_THROWS_WITH(convert_file({"Rec709", std::nullopt, true}),
                    Catch::Contains("map.exr") && Catch::Contains("'Rec709'") &&
                        Catch::Contains("--input-colorspace"));
  // Near misses of the power-law names are not power laws.
  for (const char* name : {"Gamma", "Gamma2.", "Gamma.5", "Gamma2.2x", "Gamma-2", "Gamma99",
                           "g2_rec709", "g22_rec2020"}) {
    INFO(name);
    CHECK_THROWS_MATCHES(convert_file({name, std::nullopt, true}), Error,
                         has_kind(ErrorKind::unsupported));
  }
}

TEST_CASE("identity conversions leave every float value untouched", "[io][color]") {
  const float big = std::numeric_limits<float>::max();
  const float denormal = std::numeric_limits<float>::denorm_min();
  const std::vector<float> values{65504.0f, 65520.0f, 1e10f, 3e38f, big, -big, -1e30f,
                                  denormal,  -0.0f,    -2.5f};
  std::vector<float> padded = values;
  while (padded.size() % 3) padded.push_back(1.0f);
  for (const auto& [in, working] : std::vector<std::pair<std::string, std::string>>{
           {"lin_rec709", ""}, {"lin_srgb", "lin_rec709"}, {"raw", ""}, {"ACEScg", "ACEScg"}}) {
    INFO(in << " -> " << working);
    const ColorConversion c = convert_flagged(in, working);
    CHECK(c.kind() == ColorConversion::Kind::none);
    CHECK(c.record().conversion == "none");
    std::vector<float> v = padded;
    CHECK(c.apply(v) == 0);
    CHECK(std::memcmp(v.data(), padded.data(), v.size() * sizeof(float)) == 0);
  }
}

TEST_CASE("matrix conversions keep large and negative values and saturate only past FLT_MAX",
          "[io][color]") {
  const ColorConversion c = convert_flagged("ACEScg");
  const Mat3& m = c.matrix();
  const float big = std::numeric_limits<float>::max();
  // Grey stays grey (rows sum to 1), far above the half-float maximum.
  std::vector<float> v{3e38f, 3e38f, 3e38f, 1e5f, 1e5f, 1e5f, 65504.0f, 0.0f, -2.0f};
  const std::vector<float> in = v;
  CHECK(c.apply(v) == 0);
  for (std::size_t t = 0; t < 3; ++t) {
    const shbake::Vec3 x{in[3 * t], in[3 * t + 1], in[3 * t + 2]};
    const shbake::Vec3 y = m * x;
    for (int k = 0; k < 3; ++k) {
      // Computed in double and rounded once: exactly the double product rounded to float.
      CHECK(v[3 * t + static_cast<std::size_t>(k)] == static_cast<float>(y[k]));
    }
  }
  CHECK(v[0] == Approx(3e38).epsilon(1e-7));
  CHECK(v[8] < 0);  // negative values pass through (the texel policy judges them later)
  // Saturated AP1 red is 1.705 FLT_MAX in Rec.709 red: saturated and counted; the other
  // channels (-0.130 and -0.024 FLT_MAX) are in range.
  std::vector<float> s{big, 0.0f, 0.0f};
  CHECK(c.apply(s) == 1);
  CHECK(s[0] == big);
  CHECK(s[1] == static_cast<float>(m(1, 0) * double{big}));
  CHECK(s[2] == static_cast<float>(m(2, 0) * double{big}));
}

TEST_CASE("the EXR chromaticities attribute is converted through XYZ", "[io][color]") {
  t::TempDir dir;
  const std::vector<float> rgb(4 * 2 * 3, 0.5f);
  SECTION("standard primaries use the named space") {
    const float c[8] = {0.708f, 0.292f, 0.170f, 0.797f, 0.131f, 0.046f, 0.3127f, 0.3290f};
    write_exr_with_chromaticities(dir.file("rec2020.exr"), c, rgb, 4, 2);
    const FileColor f = file_color_of(dir.file("rec2020.exr"));
    REQUIRE(f.chromaticities);
    CHECK(f.chromaticities->green.y == 0.797);  // the decimals as written, not 0.79699999
    const ColorConversion conv = convert_file(f);
    CHECK(conv.record().input == "lin_rec2020");
    CHECK(conv.record().input_source == "chromaticities attribute");
    CHECK(conv.matrix() == convert_flagged("lin_rec2020").matrix());
  }
  SECTION("other primaries: file RGB -> XYZ -> Bradford to D65 -> working") {
    // ROMM / ProPhoto RGB (ISO 22028-2), D50 white: exercises the adaptation.
    const float c[8] = {0.7347f, 0.2653f, 0.1596f, 0.8404f, 0.0366f, 0.0001f, 0.3457f, 0.3585f};
    write_exr_with_chromaticities(dir.file("romm.exr"), c, rgb, 4, 2);
    const ColorConversion conv = convert_file(file_color_of(dir.file("romm.exr")));
    CHECK(conv.record().input == "exr_chromaticities");
    REQUIRE(conv.kind() == ColorConversion::Kind::matrix);
    const Primaries romm{{0.7347, 0.2653}, {0.1596, 0.8404}, {0.0366, 0.0001}, {0.3457, 0.3585}};
    // OCIO's XYZ -> Rec.709 after our (separately tested) RGB -> XYZ and Bradford.
    const Mat3 expected = builtin_matrix("DISPLAY - CIE-XYZ-D65_to_sRGB") *
                          shbake::bradford_adaptation(romm.white, pr::kD65) * shbake::rgb_to_xyz(romm);
    CHECK(max_diff(conv.matrix(), expected) < kOcioTolerance);
    // The detour through the ACES2065-1 anchor costs only rounding.
    CHECK(max_diff(conv.matrix(), shbake::rgb_conversion(romm, pr::kRec709)) < kOcioTolerance);
  }
  SECTION("Adobe RGB (1998) against its published RGB-to-XYZ matrix") {
    // Adobe RGB (1998) Color Image Encoding, section 4.3.4.3 (normalised primary matrix,
    // D65), to 10 decimals as tabulated by Lindbloom: rounding <= 5e-11 per entry, times
    // |XYZ->709| <= 3.3 per row.
    const float c[8] = {0.64f, 0.33f, 0.21f, 0.71f, 0.15f, 0.06f, 0.3127f, 0.3290f};
    write_exr_with_chromaticities(dir.file("adobe.exr"), c, rgb, 4, 2);
    const ColorConversion conv = convert_file(file_color_of(dir.file("adobe.exr")));
    const Mat3 adobe_to_xyz = Mat3::from_rows({0.5766690429, 0.1855582379, 0.1882286462},
                                              {0.2973449753, 0.6273635663, 0.0752914585},
                                              {0.0270313614, 0.0706888525, 0.9913375368});
    const Mat3 expected = builtin_matrix("DISPLAY - CIE-XYZ-D65_to_sRGB") * adobe_to_xyz;
    CHECK(max_diff(conv.matrix(), expected) < 1e-9);
  }
  SECTION("degenerate chromaticities are refused") {
    const float c[8] = {0.64f, 0.33f, 0.395f, 0.195f, 0.15f, 0.06f, 0.3127f, 0.3290f};
    write_exr_with_chromaticities(dir.file("bad.exr"), c, rgb, 4, 2);
    const FileColor f = file_color_of(dir.file("bad.exr"));
    CHECK_THROWS_MATCHES(convert_file(f), Error, has_kind(ErrorKind::invalid_input));
    CHECK_THROWS_WITH(convert_file(f), Catch::Contains("chromaticities") && Catch::Contains("collinear"));
  }
}

// A Radiance file of 4 x 2 flat texels (R, G, B mantissas 128, exponent 129: 0.5 each)
// with `lines` before its FORMAT line; the header is read by both decoders alike.
std::string write_hdr_with(const t::TempDir& dir, const std::string& name,
                           const std::vector<std::string>& lines) {
  std::vector<std::string> header = lines;
  header.emplace_back("FORMAT=32-bit_rle_rgbe");
  std::vector<std::uint8_t> px;
  for (int i = 0; i < 8; ++i) px.insert(px.end(), {128, 128, 128, 129});
  const std::string path = dir.file(name);
  t::write_rgbe(path, header, "-Y 2 +X 4", px);
  return path;
}

TEST_CASE("a Radiance PRIMARIES line decides the input space as the EXR attribute does",
          "[io][color]") {
  t::TempDir dir;
  const std::vector<float> rgb(4 * 2 * 3, 0.5f);
  SECTION("Rec.709 primaries, as printed with 3-4 decimals, are the assumed space: no conversion") {
    // 0.313 0.329 lies 3e-4 and 1e-4 from D65's 0.3127 0.3290: inside the 5e-4 tolerance
    // for printed decimals (kRadiancePrimariesTolerance), far below the 1e-2 between sets.
    for (const char* line : {"PRIMARIES=0.640 0.330 0.300 0.600 0.150 0.060 0.3127 0.3290",
                             "PRIMARIES= 0.64 0.33 0.3 0.6 0.15 0.06 0.313 0.329"}) {
      const FileColor f = file_color_of(write_hdr_with(dir, "709.hdr", {line}));
      REQUIRE(f.chromaticities);
      const ColorConversion conv = convert_file(f);
      CHECK(conv.record().input == "lin_rec709");
      CHECK(conv.record().input_source == "PRIMARIES header line");
      CHECK(conv.kind() == ColorConversion::Kind::none);  // every value untouched
    }
  }
  SECTION("other primaries: the EXR attribute's path and matrix for the same decimals") {
    struct Case {
      const char* line;
      float c[8];
      const char* input;      // from the PRIMARIES line
      const char* exr_input;  // from the EXR attribute
    };
    const Case cases[] = {
        {"PRIMARIES=0.708 0.292 0.170 0.797 0.131 0.046 0.3127 0.3290",
         {0.708f, 0.292f, 0.170f, 0.797f, 0.131f, 0.046f, 0.3127f, 0.3290f}, "lin_rec2020",
         "lin_rec2020"},
        // Radiance's own default set: no built-in space, converted through XYZ.
        {"PRIMARIES=0.640 0.330 0.290 0.600 0.150 0.060 0.333 0.333",
         {0.640f, 0.330f, 0.290f, 0.600f, 0.150f, 0.060f, 0.333f, 0.333f}, "hdr_primaries",
         "exr_chromaticities"},
    };
    for (const Case& k : cases) {
      INFO(k.line);
      const ColorConversion conv = convert_file(file_color_of(write_hdr_with(dir, "p.hdr", {k.line})));
      write_exr_with_chromaticities(dir.file("p.exr"), k.c, rgb, 4, 2);
      const ColorConversion exr = convert_file(file_color_of(dir.file("p.exr")));
      CHECK(conv.record().input == k.input);
      CHECK(exr.record().input == k.exr_input);
      CHECK(conv.record().input_source == "PRIMARIES header line");
      REQUIRE(conv.kind() == ColorConversion::Kind::matrix);
      // The same decimals reach the same double chromaticities, hence the same matrix.
      CHECK(conv.matrix() == exr.matrix());
      CHECK(conv.record().chromaticities->green.x == std::stod(k.line + 22));  // 0.17, 0.29
    }
  }
  SECTION("an explicit input space wins and is recorded") {
    const FileColor f = file_color_of(write_hdr_with(
        dir, "flag.hdr", {"PRIMARIES=0.708 0.292 0.170 0.797 0.131 0.046 0.3127 0.3290"}));
    ColorOptions o;
    o.input_space = "lin_rec709";
    const ColorConversion conv = convert_file(f, o);
    CHECK(conv.record().input == "lin_rec709");
    CHECK(conv.record().input_source == "flag");
    CHECK(conv.kind() == ColorConversion::Kind::none);
  }
  SECTION("XYZE files are CIE XYZ whatever PRIMARIES says") {
    const std::string path = dir.file("xyz.hdr");
    std::vector<std::uint8_t> px;
    for (int i = 0; i < 8; ++i) px.insert(px.end(), {128, 128, 128, 129});
    t::write_rgbe(path, {"PRIMARIES=0.708 0.292 0.170 0.797 0.131 0.046 0.3127 0.3290",
                         "FORMAT=32-bit_rle_xyze"}, "-Y 2 +X 4", px);
    const FileColor f = file_color_of(path);
    CHECK_FALSE(f.chromaticities);
    CHECK(f.metadata == "XYZ");
  }
  SECTION("a gamma (Rec.709 primaries) with other PRIMARIES is refused, not half-honoured") {
    const FileColor f = file_color_of(write_hdr_with(
        dir, "gamma.hdr", {"GAMMA=2.2", "PRIMARIES=0.708 0.292 0.170 0.797 0.131 0.046 0.3127 0.3290"}));
    CHECK_THROWS_MATCHES(convert_file(f), Error, has_kind(ErrorKind::unsupported));
    CHECK_THROWS_WITH(convert_file(f), Catch::Contains("PRIMARIES header line states red (0.708, 0.292)") &&
                                           Catch::Contains("--input-colorspace"));
  }
  SECTION("eight zeros (what Adobe Photoshop writes) state nothing: read as a file without the line") {
    const FileColor f = file_color_of(write_hdr_with(dir, "zero.hdr", {"PRIMARIES=0 0 0 0 0 0 0 0"}));
    const FileColor plain = file_color_of(write_hdr_with(dir, "plain.hdr", {}));
    CHECK_FALSE(f.chromaticities);
    CHECK(f.metadata == plain.metadata);
  }
  SECTION("degenerate PRIMARIES are refused naming the line's kind") {
    const FileColor f = file_color_of(write_hdr_with(dir, "flat.hdr", {"PRIMARIES=0.64 0 0.3 0.6 0.15 0.06 0.3127 0.329"}));
    CHECK_THROWS_MATCHES(convert_file(f), Error, has_kind(ErrorKind::invalid_input));
    CHECK_THROWS_WITH(convert_file(f), Catch::Contains("reading the PRIMARIES header line"));
  }
}

TEST_CASE("city.exr's chromaticities are Rec.709 adapted to D50 with Bradford", "[io][color][hdri]") {
  // The Blender studio light city.exr stores ICC-style primaries: sRGB's, adapted to the
  // D50 white with Bradford. Converting them back with Bradford must give the identity up
  // to the file's rounding of the chromaticities (7 significant digits, and a D50 white
  // that differs from 0.3457, 0.3585 by 1e-5), so within 2e-4 of the identity; CAT02 (the
  // other common choice) would leave errors above 1e-3.
  const auto city = t::real_map("blender-studiolights/city.exr");  // bundled
  REQUIRE(city);
  const FileColor f = file_color_of(city->string());
  REQUIRE(f.chromaticities);
  const ColorConversion c = convert_file(f);
  CHECK(c.record().input == "exr_chromaticities");
  CHECK(c.record().input_source == "chromaticities attribute");
  CHECK(c.record().file_color_space == "Linear");
  REQUIRE(c.kind() == ColorConversion::Kind::matrix);
  CHECK(max_diff(c.matrix(), Mat3::identity()) < 2e-4);

  const Mat3 cat02 = Mat3::from_rows({0.7328, 0.4296, -0.1624}, {-0.7036, 1.6975, 0.0061},
                                     {0.0030, 0.0136, 0.9834});
  const shbake::Vec3 s = cat02 * shbake::xyz_of(f.chromaticities->white);
  const shbake::Vec3 d = cat02 * shbake::xyz_of(pr::kD65);
  const Mat3 scale = Mat3::from_rows({d.x / s.x, 0, 0}, {0, d.y / s.y, 0}, {0, 0, d.z / s.z});
  const Mat3 with_cat02 = shbake::inverse(shbake::rgb_to_xyz(pr::kRec709)) * shbake::inverse(cat02) *
                          scale * cat02 * shbake::rgb_to_xyz(*f.chromaticities);
  CHECK(max_diff(with_cat02, Mat3::identity()) > 1e-3);
}

TEST_CASE("user configs come from --ocio-config, else $OCIO", "[io][color]") {
  t::TempDir dir;
  const std::string config = dir.file("small.ocio");
  t::write_bytes(config, R"(ocio_profile_version: 2

roles:
  scene_linear: lin_rec709
  default: lin_rec709

file_rules:
  - !<Rule> {name: Default, colorspace: default}

displays:
  sRGB:
    - !<View> {name: Raw, colorspace: lin_rec709}

colorspaces:
  - !<ColorSpace>
    name: lin_rec709
    encoding: scene-linear
  - !<ColorSpace>
    name: swapped
    description: red and blue exchanged, green doubled
    encoding: scene-linear
    to_scene_reference: !<MatrixTransform> {matrix: [0, 0, 1, 0, 0, 2, 0, 0, 1, 0, 0, 0, 0, 0, 0, 1]}
  - !<ColorSpace>
    name: squared
    to_scene_reference: !<ExponentTransform> {value: [2, 2, 2, 1], style: mirror}
)");
  ColorOptions o;
  o.config_file = config;
  o.input_space = "swapped";
  const ColorConversion c = ColorContext(o).conversion(FileColor{}, "x");
  CHECK(c.record().config == config);
  CHECK(c.record().config_source == "--ocio-config");
  CHECK(c.matrix() == Mat3::from_rows({0, 0, 1}, {0, 2, 0}, {1, 0, 0}));

  ColorOptions env;
  env.config_env = config;
  env.input_space = "squared";
  const ColorConversion e = ColorContext(env).conversion(FileColor{}, "x");
  CHECK(e.record().config_source == "$OCIO");
  REQUIRE(e.kind() == ColorConversion::Kind::ocio);
  std::vector<float> v{0.5f, 3.0f, -2.0f};
  e.apply(v);
  CHECK(v == std::vector<float>{0.25f, 9.0f, -4.0f});

  // The flag wins over $OCIO, even when $OCIO names a missing file.
  o.config_env = dir.file("missing.ocio");
  CHECK(ColorContext(o).conversion(FileColor{}, "x").record().config_source == "--ocio-config");
  // Unknown names list the user config's spaces.
  o.input_space = "ACEScg";
  CHECK_THROWS_WITH(ColorContext{o}, Catch::Contains("small.ocio") &&
                                         Catch::Contains("known: lin_rec709, swapped, squared"));
  // This config has no aces_interchange role: the chromaticities path cannot be placed.
  ColorOptions plain;
  plain.config_file = config;
  const FileColor romm{"", Primaries{{0.7347, 0.2653}, {0.1596, 0.8404}, {0.0366, 0.0001}, {0.3457, 0.3585}}, false};
  CHECK_THROWS_MATCHES(ColorContext(plain).conversion(romm, "map.exr"), Error,
                       has_kind(ErrorKind::unsupported));
  CHECK_THROWS_WITH(ColorContext(plain).conversion(romm, "map.exr"), Catch::Contains("aces_interchange"));
}

TEST_CASE("missing and malformed configs are refused with the file named", "[io][color]") {
  t::TempDir dir;
  ColorOptions o;
  o.config_env = dir.file("nope.ocio");
  CHECK_THROWS_MATCHES(ColorContext{o}, Error, has_kind(ErrorKind::io));
  CHECK_THROWS_WITH(ColorContext{o}, Catch::Contains("nope.ocio") && Catch::Contains("$OCIO") &&
                                         Catch::Contains("no such file"));
  t::write_bytes(dir.file("bad.ocio"), "ocio_profile_version: 2\ncolorspaces: [this is not\n");
  o.config_env.clear();
  o.config_file = dir.file("bad.ocio");
  CHECK_THROWS_MATCHES(ColorContext{o}, Error, has_kind(ErrorKind::invalid_input));
  CHECK_THROWS_WITH(ColorContext{o}, Catch::Contains("bad.ocio") && Catch::Contains("--ocio-config"));
  // A config without lin_rec709 needs --working-colorspace.
  t::write_bytes(dir.file("aces.ocio"), R"(ocio_profile_version: 2
roles:
  default: ACEScg
displays:
  sRGB:
    - !<View> {name: Raw, colorspace: ACEScg}
colorspaces:
  - !<ColorSpace>
    name: ACEScg
)");
  o.config_file = dir.file("aces.ocio");
  CHECK_THROWS_WITH(ColorContext{o}, Catch::Contains("--working-colorspace 'lin_rec709'"));
  o.working_space = "ACEScg";
  CHECK(ColorContext{o}.working_space() == "ACEScg");
}

TEST_CASE("the built-in config read back from its YAML gives the same conversions", "[io][color]") {
  t::TempDir dir;
  t::write_bytes(dir.file("builtin.ocio"), shbake::io::builtin_config_yaml());
  for (const char* space : {"ACEScg", "ACES2065-1", "lin_rec2020", "lin_p3d65"}) {
    ColorOptions o;
    o.config_file = dir.file("builtin.ocio");
    o.input_space = space;
    const ColorConversion from_file = ColorContext(o).conversion(FileColor{}, "x");
    // OCIO writes matrix entries with 16 significant digits: 1e-15 relative.
    CHECK(max_diff(from_file.matrix(), convert_flagged(space).matrix()) < 1e-14);
  }
}

TEST_CASE("planar rows convert to the same values as interleaved texels", "[io][color]") {
  // The independent expectation is the interleaved path (checked against closed forms
  // above): every conversion kind, on widths that make the row parts (about 8192 texels
  // each) hold one row, several rows or a partial last part, with values that saturate.
  const float big = std::numeric_limits<float>::max();
  for (const char* space : {"ACEScg", "Gamma2.2", "srgb_texture", "lin_rec709"}) {
    const ColorConversion c = std::string(space) == "Gamma2.2"
                                  ? convert_file({space, std::nullopt, true})
                                  : convert_flagged(space);
    for (int w : {1, 5, 8192, 9000}) {
      const int h = 3;
      const auto width = static_cast<std::size_t>(w);
      std::vector<float> interleaved(3 * width * h);
      for (std::size_t i = 0; i < interleaved.size(); ++i) {
        interleaved[i] = static_cast<float>(std::fmod(0.37 * static_cast<double>(i), 3.0) - 0.5);
      }
      interleaved[4] = big;  // texel 1's G: saturates under ACEScg
      interleaved[3 * width] = 1e30f;
      std::vector<float> planar(interleaved.size());
      for (std::size_t y = 0; y < static_cast<std::size_t>(h); ++y) {
        for (std::size_t x = 0; x < width; ++x) {
          for (std::size_t ch = 0; ch < 3; ++ch) {
            planar[3 * width * y + ch * width + x] = interleaved[3 * width * y + 3 * x + ch];
          }
        }
      }
      INFO(space << ", width " << w);
      const std::int64_t saturated = c.apply(interleaved, shbake::Exec{2});
      CHECK(c.apply(planar, w, shbake::RgbLayout::planar_rows, shbake::Exec{2}) == saturated);
      bool same = true;
      for (std::size_t y = 0; y < static_cast<std::size_t>(h); ++y) {
        for (std::size_t x = 0; x < width; ++x) {
          for (std::size_t ch = 0; ch < 3; ++ch) {
            same = same && std::memcmp(&planar[3 * width * y + ch * width + x],
                                       &interleaved[3 * width * y + 3 * x + ch], sizeof(float)) == 0;
          }
        }
      }
      CHECK(same);
    }
  }
}

}  // namespace t_unit_io_color_test
