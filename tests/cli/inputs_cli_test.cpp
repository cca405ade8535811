// SPDX-License-Identifier: MIT
// Unusual image inputs end to end: what the commands do with them, what they say on
// stderr, and what the coefficient file records. Expectations are independent: the same
// picture stored another way (coefficients identical to the bit), closed forms (a constant
// map's L00 = sqrt(4 pi) L; CIE XYZ to Rec.709 from the published primaries), and the
// documented exit codes.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "support/raw_images.h"
#include "support/run.h"
#include "support/schema.h"
#include "support/temp_dir.h"

namespace t_cli_inputs_cli_test {

namespace t = shbake::test;
using Json = nlohmann::json;

namespace {

constexpr double kSqrt4Pi = 3.5449077018110318;  // sqrt(4 pi)

Json project(const std::string& map, const std::string& out,
             const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args{"project", map, "-o", out, "--lmax", "2"};
  args.insert(args.end(), extra.begin(), extra.end());
  const t::RunResult r = t::run_shbake(args);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  std::ifstream f(out);
  std::stringstream text;
  text << f.rdbuf();
  SHBAKE_CHECK_SCHEMA(text.str(), "sh-coefficients.schema.json");
  Json j = Json::parse(text.str());
  j["stderr"] = r.err;
  return j;
}

// The lines of stderr that start a diagnostic ("shbake VERB: ...").
int diagnostic_lines(const std::string& err) {
  int n = 0;
  std::istringstream in(err);
  for (std::string line; std::getline(in, line);) n += line.rfind("shbake ", 0) == 0 ? 1 : 0;
  return n;
}

std::vector<std::uint8_t> rgbe_picture(int width, int height) {
  std::vector<std::uint8_t> v;
  for (int i = 0; i < width * height; ++i) {
    v.insert(v.end(), {static_cast<std::uint8_t>(10 + (37 * i) % 240),
                       static_cast<std::uint8_t>(10 + (91 * i) % 240),
                       static_cast<std::uint8_t>(10 + (53 * i) % 240),
                       static_cast<std::uint8_t>(125 + i % 9)});
  }
  return v;
}

// XYZ -> RGB of the Rec.709 primaries and D65 white (ITU-R BT.709-6 item 1.3), by the
// normalised primary matrix of SMPTE RP 177 written out here: the columns are the XYZ of
// the primaries, scaled so that RGB (1, 1, 1) is the white at Y = 1; then inverted.
std::array<std::array<double, 3>, 3> xyz_to_rec709() {
  const double xy[4][2] = {{0.640, 0.330}, {0.300, 0.600}, {0.150, 0.060}, {0.3127, 0.3290}};
  double p[3][3];
  for (int c = 0; c < 3; ++c) {
    p[0][c] = xy[c][0] / xy[c][1];
    p[1][c] = 1.0;
    p[2][c] = (1.0 - xy[c][0] - xy[c][1]) / xy[c][1];
  }
  const double white[3] = {xy[3][0] / xy[3][1], 1.0, (1.0 - xy[3][0] - xy[3][1]) / xy[3][1]};
  auto inverse = [](const double m[3][3], double out[3][3]) {
    const double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                       m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                       m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) {
        const int r1 = (c + 1) % 3, r2 = (c + 2) % 3, c1 = (r + 1) % 3, c2 = (r + 2) % 3;
        out[r][c] = (m[r1][c1] * m[r2][c2] - m[r1][c2] * m[r2][c1]) / det;
      }
    }
  };
  double pinv[3][3];
  inverse(p, pinv);
  double npm[3][3];
  for (int c = 0; c < 3; ++c) {
    const double s = pinv[c][0] * white[0] + pinv[c][1] * white[1] + pinv[c][2] * white[2];
    for (int r = 0; r < 3; ++r) npm[r][c] = p[r][c] * s;
  }
  double m[3][3];
  inverse(npm, m);
  std::array<std::array<double, 3>, 3> out{};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out[r][c] = m[r][c];
  }
  return out;
}

// A 16 x 8 (lat-long) raw EXR with `channels`.
t::RawExr latlong_exr(std::vector<t::RawExrChannel> channels = {{"B"}, {"G"}, {"R"}}) {
  t::RawExr exr;
  exr.width = 16;
  exr.height = 8;
  exr.channels = std::move(channels);
  return exr;
}

}  // namespace

TEST_CASE("a scan-line EXR with a stray tiles attribute of height 0 is read like the file without it",
          "[cli][inputs][tiles]") {
  t::TempDir dir;
  t::RawExr exr = latlong_exr();
  exr.value = [](int x, int y, int c) { return 0.25 + 0.125 * ((x + y + c) % 5); };
  const std::string plain = dir.file("plain.exr");
  t::write_raw_exr(plain, exr);
  exr.extra.push_back({"tiles", "tiledesc", t::tiledesc_value(16, 0)});
  const std::string stray = dir.file("stray.exr");
  t::write_raw_exr(stray, exr);
  // This divided by zero (SIGFPE, exit 136) in every command that reads a map.
  const Json a = project(plain, dir.file("a.json"));
  const Json b = project(stray, dir.file("b.json"));
  CHECK(a["coefficients"] == b["coefficients"]);
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"info", stray, "--json"},
        std::vector<std::string>{"irradiance", stray, "-o", dir.file("i.json")}}) {
    const t::RunResult r = t::run_shbake(args);
    INFO(args.front() << ": " << r.err);
    CHECK(r.exit_code == 0);
  }
}

TEST_CASE("the same picture stored in any of the 8 Radiance orientations gives the same coefficients",
          "[cli][inputs][orientation]") {
  t::TempDir dir;
  const int w = 16, h = 8;  // lat-long; transposed files store 16 rows of 8
  const std::vector<std::uint8_t> picture = rgbe_picture(w, h);
  Json standard;
  int k = 0;
  for (const auto& [major, minor] : t::exif_axes()) {
    ++k;
    const std::string map = dir.file("o" + std::to_string(k) + ".hdr");
    t::write_rgbe(map, {"FORMAT=32-bit_rle_rgbe"}, t::resolution_line(w, h, major, minor),
                  t::store_oriented(picture, w, h, 4, major, minor));
    const Json j = project(map, dir.file("o" + std::to_string(k) + ".json"));
    INFO(t::resolution_line(w, h, major, minor));
    if (k == 1) {
      standard = j;
      CHECK_FALSE(j["source"].contains("orientation"));
      continue;
    }
    // Bit for bit: the same texels reach the projection in the same order.
    CHECK(j["coefficients"] == standard["coefficients"]);
    CHECK(j["source"]["orientation"] == k);
    CHECK(j["source"]["width"] == w);
    CHECK_THAT(j["stderr"].get<std::string>(), Catch::Contains("Orientation " + std::to_string(k)));
  }
}

TEST_CASE("a Radiance XYZE map is CIE XYZ converted to the working space", "[cli][inputs][xyz]") {
  t::TempDir dir;
  // Every texel (128, 64, 32, 129): X, Y, Z = 1, 0.5, 0.25 exactly (m 2^(e - 136)).
  std::vector<std::uint8_t> px;
  for (int i = 0; i < 16 * 8; ++i) px.insert(px.end(), {128, 64, 32, 129});
  const std::string map = dir.file("xyz.hdr");
  t::write_rgbe(map, {"FORMAT=32-bit_rle_xyze"}, "-Y 8 +X 16", px);
  const Json j = project(map, dir.file("xyz.json"));
  CHECK(j["color_space"]["input"] == "cie_xyz_d65");
  CHECK(j["color_space"]["working"] == "lin_rec709");
  CHECK(j["source"]["channel_model"] == "xyz");
  const auto m = xyz_to_rec709();
  const double xyz[3] = {1.0, 0.5, 0.25};
  for (int c = 0; c < 3; ++c) {
    const double rgb = m[c][0] * xyz[0] + m[c][1] * xyz[1] + m[c][2] * xyz[2];
    // A constant map: L00 = sqrt(4 pi) L. The texels are converted in double and rounded
    // to float once (relative 6e-8); exact solid angles sum to 4 pi to 1e-12.
    CHECK(j["coefficients"][0][c].get<double>() == Approx(kSqrt4Pi * rgb).epsilon(2e-7));
  }
}

TEST_CASE("PFM maps are taken to be in the working space, with a note", "[cli][inputs][pfm]") {
  t::TempDir dir;
  const std::string map = dir.file("c.pfm");
  {
    std::ofstream f(map, std::ios::binary);
    f << "PF\n16 8\n-1.0\n";
    for (int i = 0; i < 16 * 8; ++i) {
      const float rgb[3] = {0.5f, 0.25f, 0.125f};
      f.write(reinterpret_cast<const char*>(rgb), sizeof rgb);
    }
  }
  for (const std::string working : {"lin_rec709", "ACEScg"}) {
    // Refused before (OpenImageIO's "Rec709" label is not a colour space): exit 4.
    const Json j = project(map, dir.file(working + ".json"), {"--working-colorspace", working});
    CHECK(j["color_space"]["input"] == working);
    CHECK(j["color_space"]["input_source"] == "format default");
    CHECK(j["color_space"]["conversion"] == "none");
    CHECK_THAT(j["stderr"].get<std::string>(),
               Catch::Contains("note: ") && Catch::Contains("no stated primaries (PFM)"));
    CHECK(j["coefficients"][0][0].get<double>() == Approx(kSqrt4Pi * 0.5).epsilon(1e-12));
  }
  // A colour space given explicitly still wins.
  const Json given = project(map, dir.file("given.json"), {"--input-colorspace", "ACEScg"});
  CHECK(given["color_space"]["input"] == "ACEScg");
  CHECK(given["color_space"]["input_source"] == "flag");
}

TEST_CASE("grey and integer inputs are said on stderr and recorded", "[cli][inputs][channels]") {
  t::TempDir dir;
  const std::string grey = dir.file("y.exr");
  t::write_raw_exr(grey, latlong_exr({{"Y"}}));
  const Json g = project(grey, dir.file("y.json"));
  CHECK(g["source"]["channel_model"] == "grey");
  CHECK(g["source"]["channels"] == "Y,Y,Y");
  CHECK_THAT(g["stderr"].get<std::string>(), Catch::Contains("note: ") && Catch::Contains("read as grey"));

  const std::string uint_map = dir.file("u.exr");
  t::write_raw_exr(uint_map, latlong_exr({{"B", 0}, {"G", 0}, {"R", 0}}));
  const Json i = project(uint_map, dir.file("u.json"));
  CHECK(i["source"]["channel_model"] == "rgb");
  CHECK(i["source"]["integer_divisor"] == 4294967295u);
  CHECK_THAT(i["stderr"].get<std::string>(),
             Catch::Contains("warning: ") && Catch::Contains("32-bit unsigned integers"));
  CHECK_FALSE(g["source"].contains("integer_divisor"));  // float data
}

TEST_CASE("subsampled EXR files are refused as unsupported (exit 4) on one line",
          "[cli][inputs][unsupported]") {
  t::TempDir dir;
  const std::string map = dir.file("sub.exr");
  t::write_raw_exr(map, latlong_exr({{"BY", 2, 2, 2}, {"RY", 2, 2, 2}, {"Y"}}));
  const t::RunResult r = t::run_shbake({"project", map, "-o", dir.file("c.json")});
  CHECK(r.exit_code == 4);
  CHECK_THAT(r.err, Catch::Contains("is subsampled (2x2); only full-resolution channels are read"));
  CHECK(diagnostic_lines(r.err) == 1);
}

TEST_CASE("a newline in a channel name cannot forge a line of the error", "[cli][inputs][escape]") {
  t::TempDir dir;
  const std::string map = dir.file("forge.exr");
  t::write_raw_exr(map, latlong_exr({{"a\nshbake project: note: forged.B"},
                                     {"a\nshbake project: note: forged.G"},
                                     {"a\nshbake project: note: forged.R"},
                                     {"b.B"}, {"b.G"}, {"b.R"}}));
  const t::RunResult r = t::run_shbake({"project", map, "-o", dir.file("c.json")});
  CHECK(r.exit_code == 3);
  CHECK(diagnostic_lines(r.err) == 1);
  CHECK(r.err.find("\nshbake project: note: forged") == std::string::npos);
}

TEST_CASE("Radiance EXPOSURE and COLORCORR lines are undone, said and recorded",
          "[cli][inputs][radiance]") {
  // Projection is linear and every texel value is halved exactly (mantissa / 2 of a normal
  // float), so every coefficient of the EXPOSURE=2 file is exactly half; COLORCORR divides
  // each channel's coefficients by its own factor, again exactly for powers of two.
  t::TempDir dir;
  const std::vector<std::uint8_t> px = rgbe_picture(16, 8);
  t::write_rgbe(dir.file("plain.hdr"), {"FORMAT=32-bit_rle_rgbe"}, "-Y 8 +X 16", px);
  t::write_rgbe(dir.file("exp.hdr"), {"EXPOSURE=2", "FORMAT=32-bit_rle_rgbe"}, "-Y 8 +X 16", px);
  t::write_rgbe(dir.file("cc.hdr"), {"EXPOSURE=4", "FORMAT=32-bit_rle_rgbe", "COLORCORR=0.5 1 2"},
                "-Y 8 +X 16", px);
  const Json plain = project(dir.file("plain.hdr"), dir.file("plain.json"));
  const Json exp = project(dir.file("exp.hdr"), dir.file("exp.json"));
  const Json cc = project(dir.file("cc.hdr"), dir.file("cc.json"));
  const double divisor[3] = {2, 4, 8};
  for (std::size_t k = 0; k < plain["coefficients"].size(); ++k) {
    for (std::size_t c = 0; c < 3; ++c) {
      const double v = plain["coefficients"][k][c].get<double>();
      CHECK(exp["coefficients"][k][c].get<double>() == v / 2);
      CHECK(cc["coefficients"][k][c].get<double>() == v / divisor[c]);
    }
  }
  CHECK_FALSE(plain["source"].contains("value_divisor"));
  CHECK(exp["source"]["value_divisor"] == Json::array({2.0, 2.0, 2.0}));
  CHECK(cc["source"]["value_divisor"] == Json::array({2.0, 4.0, 8.0}));
  CHECK_THAT(exp["stderr"].get<std::string>(),
             Catch::Contains("note: " + dir.file("exp.hdr") + ": stored values divided by 2 ") &&
                 Catch::Contains("'EXPOSURE=2'"));
  const t::RunResult info = t::run_shbake({"info", dir.file("cc.hdr"), "--json"});
  REQUIRE(info.exit_code == 0);
  SHBAKE_CHECK_SCHEMA(info.out, "info.schema.json");
  CHECK(Json::parse(info.out)["image"]["value_divisor"] == Json::array({2.0, 4.0, 8.0}));
  const t::RunResult text = t::run_shbake({"info", dir.file("cc.hdr")});
  CHECK_THAT(text.out, Catch::Contains("divided by:     2, 4, 8 (R, G, B"));
}

TEST_CASE("malformed Radiance EXPOSURE, COLORCORR and PRIMARIES lines are invalid input (exit 3)",
          "[cli][inputs][radiance]") {
  t::TempDir dir;
  const std::vector<std::uint8_t> px = rgbe_picture(16, 8);
  const std::vector<std::pair<std::string, std::string>> cases{
      {"EXPOSURE=0", "one positive finite number"},
      {"EXPOSURE=-2", "one positive finite number"},
      {"EXPOSURE=two", "one positive finite number"},
      {"EXPOSURE=inf", "one positive finite number"},
      {"EXPOSURE=1e200", "product"},  // with the second 1e200 line: beyond double
      {"COLORCORR=1 2", "three positive finite numbers"},
      {"COLORCORR=1 0 1", "three positive finite numbers"},
      {"PRIMARIES=0.64 0.33 0.3 0.6", "eight finite numbers"},
      {"PRIMARIES=0.64 0.33 0.3 0.6 0.15 0.06 0.3127 nan", "eight finite numbers"},
  };
  int n = 0;
  for (const auto& [line, expected] : cases) {
    const std::string map = dir.file("bad" + std::to_string(n++) + ".hdr");
    std::vector<std::string> header{"FORMAT=32-bit_rle_rgbe", line};
    if (line == "EXPOSURE=1e200") header.push_back(line);
    t::write_rgbe(map, header, "-Y 8 +X 16", px);
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{"project", map, "-o", dir.file("out.json")},
          std::vector<std::string>{"info", map}, std::vector<std::string>{"project", map, "-o",
                                                                           dir.file("out.json"),
                                                                           "--decoder", "oiio"}}) {
      const t::RunResult r = t::run_shbake(args);
      INFO(line << " " << args.front() << "\n" << r.err);
      CHECK(r.exit_code == 3);
      CHECK(diagnostic_lines(r.err) == 1);
      CHECK_THAT(r.err, Catch::Contains(map + ": reading the Radiance header: line '") &&
                            Catch::Contains("expected") && Catch::Contains(expected));
    }
    CHECK_FALSE(std::ifstream(dir.file("out.json")).good());
  }
}

TEST_CASE("a Radiance PRIMARIES line is the input colour space, or refused with a gamma",
          "[cli][inputs][radiance]") {
  t::TempDir dir;
  const std::vector<std::uint8_t> px = rgbe_picture(16, 8);
  const std::string rec2020 = "PRIMARIES= 0.708 0.292 0.170 0.797 0.131 0.046 0.3127 0.3290";
  t::write_rgbe(dir.file("plain.hdr"), {"FORMAT=32-bit_rle_rgbe"}, "-Y 8 +X 16", px);
  t::write_rgbe(dir.file("709.hdr"),
                {"PRIMARIES=0.640 0.330 0.300 0.600 0.150 0.060 0.3127 0.3290", "FORMAT=32-bit_rle_rgbe"},
                "-Y 8 +X 16", px);
  t::write_rgbe(dir.file("2020.hdr"), {rec2020, "FORMAT=32-bit_rle_rgbe"}, "-Y 8 +X 16", px);
  t::write_rgbe(dir.file("gamma.hdr"), {"GAMMA=2.2", rec2020, "FORMAT=32-bit_rle_rgbe"}, "-Y 8 +X 16", px);
  const Json plain = project(dir.file("plain.hdr"), dir.file("plain.json"));
  // The assumed primaries, stated: the same coefficients, to the bit.
  const Json same = project(dir.file("709.hdr"), dir.file("709.json"));
  CHECK(same["coefficients"] == plain["coefficients"]);
  CHECK(same["color_space"]["conversion"] == "none");
  CHECK(same["color_space"]["input_source"] == "PRIMARIES header line");
  // Rec.2020 primaries: exactly what --input-colorspace lin_rec2020 gives the plain file.
  const Json wide = project(dir.file("2020.hdr"), dir.file("2020.json"));
  const Json flagged = project(dir.file("plain.hdr"), dir.file("flagged.json"),
                               {"--input-colorspace", "lin_rec2020"});
  CHECK(wide["coefficients"] == flagged["coefficients"]);
  CHECK(wide["coefficients"] != plain["coefficients"]);
  CHECK(wide["color_space"]["input"] == "lin_rec2020");
  CHECK(wide["color_space"]["input_source"] == "PRIMARIES header line");
  // An explicit input space wins and is recorded.
  const Json overridden = project(dir.file("2020.hdr"), dir.file("over.json"),
                                  {"--input-colorspace", "lin_rec709"});
  CHECK(overridden["coefficients"] == plain["coefficients"]);
  CHECK(overridden["color_space"]["input_source"] == "flag");
  // A gamma is a power law on Rec.709 primaries: other primaries are refused, not dropped.
  const t::RunResult r = t::run_shbake({"project", dir.file("gamma.hdr"), "-o", dir.file("g.json")});
  CHECK(r.exit_code == 4);
  CHECK(diagnostic_lines(r.err) == 1);
  CHECK_THAT(r.err, Catch::Contains("PRIMARIES header line states red (0.708, 0.292)") &&
                        Catch::Contains("--input-colorspace"));
}

}  // namespace t_cli_inputs_cli_test
