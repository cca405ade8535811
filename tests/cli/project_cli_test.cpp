// SPDX-License-Identifier: MIT
// `shbake project` end to end: the real binary on real and synthetic files.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>

#include "cli/exit_codes.h"
#include "support/hdri.h"
#include "support/maps.h"
#include "support/run.h"
#include "support/schema.h"
#include "support/temp_dir.h"

namespace t_cli_project_cli_test {

namespace t = shbake::test;

namespace {

std::string sample_map() { return t::source_dir() + "/data/sample/studio.exr"; }

}  // namespace

TEST_CASE("project writes schema-valid JSON, identical for --threads 1 and 2", "[cli][project]") {
  t::TempDir dir;
  const std::string one = dir.file("one.json"), two = dir.file("two.json");
  for (const auto& [out, threads] : std::vector<std::pair<std::string, std::string>>{{one, "1"}, {two, "2"}}) {
    const t::RunResult r = t::run_shbake({"project", sample_map(), "-o", out, "--lmax", "8", "--threads", threads});
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(r.out.empty());  // diagnostics only on stderr, nothing on stdout
  }
  const std::string text = t::read_bytes(one);
  CHECK(text == t::read_bytes(two));
  SHBAKE_CHECK_SCHEMA(text, "sh-coefficients.schema.json");
  const auto j = nlohmann::json::parse(text);
  CHECK(j["lmax"] == 8);
  CHECK(j["coefficients"].size() == 81);
  CHECK(j["source"]["layout"] == "latlong");
  CHECK(j["source"]["sha256"].get<std::string>().size() == 64);
  CHECK(std::fabs(j["projection"]["solid_angle_sum"].get<double>() - 4 * M_PI) < 1e-12);
  CHECK(dir.entries().size() == 2);
}

TEST_CASE("project -o - writes the JSON to stdout", "[cli][project]") {
  const t::RunResult r = t::run_shbake({"project", sample_map(), "-o", "-", "--lmax", "1"});
  REQUIRE(r.exit_code == 0);
  SHBAKE_CHECK_SCHEMA(r.out, "sh-coefficients.schema.json");
  CHECK(nlohmann::json::parse(r.out)["num_coeffs"] == 4);
}

TEST_CASE("project --axes records the frame and permutes the coefficients", "[cli][project]") {
  // For a half-turn about z (-x,-y,z), Y_1,-1 ~ y and Y_1,1 ~ x change sign, Y_1,0 does not.
  const t::RunResult plain = t::run_shbake({"project", sample_map(), "-o", "-", "--lmax", "1"});
  const t::RunResult turned = t::run_shbake({"project", sample_map(), "-o", "-", "--lmax", "1", "--axes=-x,-y,z"});
  REQUIRE(plain.exit_code == 0);
  REQUIRE(turned.exit_code == 0);
  SHBAKE_CHECK_SCHEMA(turned.out, "sh-coefficients.schema.json");
  const auto a = nlohmann::json::parse(plain.out), b = nlohmann::json::parse(turned.out);
  CHECK(b["convention"]["frame"]["axes"] == "-x,-y,z");
  for (int c = 0; c < 3; ++c) {
    CHECK(b["coefficients"][0][c].get<double>() == a["coefficients"][0][c].get<double>());
    CHECK(b["coefficients"][1][c].get<double>() == Approx(-a["coefficients"][1][c].get<double>()).epsilon(1e-12));
    CHECK(b["coefficients"][2][c].get<double>() == Approx(a["coefficients"][2][c].get<double>()).epsilon(1e-12));
    CHECK(b["coefficients"][3][c].get<double>() == Approx(-a["coefficients"][3][c].get<double>()).epsilon(1e-12));
  }
}

TEST_CASE("project agrees with an independent brute-force projection of a real map",
          "[cli][project][hdri]") {
  // Second algorithm: a plain long-double loop over texels with the closed-form l <= 1
  // basis and the band solid angle in difference form, reading pixels through OIIO
  // directly. The two differ only by rounding: 1e-12 relative to L00.
  const auto sunrise = t::real_map("polyhaven-1k-hdr/sunrise.hdr");  // bundled, with a 2e5 sun
  REQUIRE(sunrise);
  const std::string map = sunrise->string();
  const t::RunResult r = t::run_shbake({"project", map, "-o", "-", "--lmax", "1", "--quality", "reference"});
  REQUIRE(r.exit_code == 0);
  SHBAKE_CHECK_SCHEMA(r.out, "sh-coefficients.schema.json");
  const auto j = nlohmann::json::parse(r.out);

  int w = 0, h = 0;
  const std::vector<float> rgb = t::read_image_rgb(map, w, h);
  using LD = long double;
  const LD pi = 3.141592653589793238462643383279502884L;
  LD sums[4][3] = {};
  for (int y = 0; y < h; ++y) {
    const LD band = (2 * pi / w) * (std::cos(pi * y / h) - std::cos(pi * (y + 1) / h));
    for (int x = 0; x < w; ++x) {
      const shbake::Vec3 d = t::latlong_texel_dir(x, y, w, h);
      const LD basis[4] = {1 / (2 * std::sqrt(pi)), std::sqrt(3 / (4 * pi)) * d.y,
                           std::sqrt(3 / (4 * pi)) * d.z, std::sqrt(3 / (4 * pi)) * d.x};
      for (int i = 0; i < 4; ++i) {
        for (int c = 0; c < 3; ++c) sums[i][c] += rgb[static_cast<std::size_t>((y * w + x) * 3 + c)] * basis[i] * band;
      }
    }
  }
  const double l00 = j["coefficients"][0][0].get<double>();
  for (int i = 0; i < 4; ++i) {
    for (int c = 0; c < 3; ++c) {
      INFO("coefficient " << i << " channel " << c);
      CHECK(std::fabs(j["coefficients"][i][c].get<double>() - static_cast<double>(sums[i][c])) <= 1e-12 * l00);
    }
  }
}

}  // namespace t_cli_project_cli_test
