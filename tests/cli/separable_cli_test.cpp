// SPDX-License-Identifier: MIT
// `shbake project --method`: the separable and per-texel methods on the real binary, the
// method record, determinism for any --threads (with the reader thread on or off), and
// the refusals.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "envmap/projection_method.h"
#include "cli/exit_codes.h"
#include "support/maps.h"
#include "support/run.h"
#include "support/schema.h"
#include "support/temp_dir.h"

namespace t_cli_separable_cli_test {

using shbake::cli::ExitCode;
using json = nlohmann::json;
namespace t = shbake::test;

namespace {

std::string sample_map() { return t::source_dir() + "/data/sample/studio.exr"; }

json project(const std::vector<std::string>& extra) {
  std::vector<std::string> args{"project", sample_map(), "-o", "-"};
  args.insert(args.end(), extra.begin(), extra.end());
  const t::RunResult r = t::run_shbake(args);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  SHBAKE_CHECK_SCHEMA(r.out, "sh-coefficients.schema.json");
  return json::parse(r.out);
}

// max |a - b| / max |b| over every coefficient and channel.
double relative_difference(const json& a, const json& b) {
  double worst = 0.0, scale = 0.0;
  for (std::size_t i = 0; i < b["coefficients"].size(); ++i) {
    for (std::size_t c = 0; c < 3; ++c) {
      const double x = a["coefficients"][i][c].get<double>(), y = b["coefficients"][i][c].get<double>();
      worst = std::max(worst, std::fabs(x - y));
      scale = std::max(scale, std::fabs(y));
    }
  }
  return worst / scale;
}

}  // namespace

TEST_CASE("project --method separable agrees with per-texel and records the method",
          "[cli][project][separable]") {
  // Same quadrature, two summations and a coefficient rotation: rounding only (a few 1e-15
  // measured, tests/unit/bake/projection_method_test.cpp); the requirement is 1e-10.
  constexpr double kAgreement = 1e-13;
  for (const std::vector<std::string>& frame :
       {std::vector<std::string>{}, {"--axes=x,-z,y"}, {"--rotation", "zyz-deg:10,20,30"}}) {
    std::vector<std::string> slow{"--lmax", "10", "--method", "per-texel"}, fast{"--lmax", "10", "--method", "separable"};
    slow.insert(slow.end(), frame.begin(), frame.end());
    fast.insert(fast.end(), frame.begin(), frame.end());
    const json a = project(slow), b = project(fast);
    CHECK(a["projection"]["method"] == "per-texel");
    CHECK(b["projection"]["method"] == "separable");
    CHECK(relative_difference(b, a) <= kAgreement);
    CHECK(a["convention"]["frame"] == b["convention"]["frame"]);
    CHECK(a["projection"]["texels"] == b["projection"]["texels"]);
    CHECK(std::fabs(b["projection"]["solid_angle_sum"].get<double>() - 4 * M_PI) <= 1e-12);
    if (!frame.empty() && frame[0] == "--rotation") {
      CHECK(a["rotations"][0]["method"] == "texel directions");
      CHECK(b["rotations"][0]["method"] == "zxzxz");
    }
  }
  // auto: separable for a lat-long map from the crossover on, the row kernel below it.
  const int cross = shbake::envmap::kSeparableMinLmax;
  CHECK(project({"--lmax", std::to_string(cross)})["projection"]["method"] == "separable");
  const json rows = project({"--lmax", std::to_string(cross - 1), "--rotation", "zyz-deg:10,20,30"});
  CHECK(rows["projection"]["method"] == "row-kernel");
  CHECK(rows["rotations"][0]["method"] == "ivanic-ruedenberg");
  const json reference =
      project({"--lmax", std::to_string(cross - 1), "--rotation", "zyz-deg:10,20,30", "--method", "per-texel"});
  CHECK(relative_difference(rows, reference) <= kAgreement);
}

TEST_CASE("project output is byte-identical for any --threads with either method",
          "[cli][project][separable]") {
  // --threads 1 decodes on the calling thread, more overlap decoding with projection.
  for (const std::vector<std::string>& options :
       {std::vector<std::string>{"--lmax", "2", "--method", "per-texel"},
        {"--lmax", "3", "--method", "row-kernel", "--axes=-x,z,y"},
        {"--lmax", "12", "--method", "separable", "--rotation", "quat:0.9,0.1,0.3,0.2"},
        {"--lmax", "12", "--method", "separable", "--axes=x,-z,y"}}) {
    std::string first;
    for (const char* threads : {"1", "2", "3"}) {
      std::vector<std::string> args{"project", sample_map(), "-o", "-", "--threads", threads};
      args.insert(args.end(), options.begin(), options.end());
      const t::RunResult r = t::run_shbake(args);
      REQUIRE(r.exit_code == 0);
      if (first.empty()) {
        first = r.out;
      } else {
        CHECK(r.out == first);
      }
    }
  }
}

TEST_CASE("project --method separable refuses maps that are not lat-long", "[cli][project][separable]") {
  t::TempDir dir;
  const std::string cube = dir.file("cube.exr"), out = dir.file("out.json");
  t::write_image(cube, 8, 48, std::vector<float>(8 * 48 * 3, 1.0f));
  const t::RunResult r = t::run_shbake({"project", cube, "-o", out, "--method", "separable"});
  CHECK(r.exit_code == static_cast<int>(ExitCode::usage));
  CHECK(r.err.find("cube.exr: --method separable needs a lat-long map, the layout is strip-v") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(out));
  const t::RunResult bad = t::run_shbake({"project", cube, "-o", out, "--method", "fft"});
  CHECK(bad.exit_code == static_cast<int>(ExitCode::usage));
  CHECK(bad.err.find("'fft' is not one of auto|per-texel|separable|row-kernel") != std::string::npos);
}

}  // namespace t_cli_separable_cli_test
