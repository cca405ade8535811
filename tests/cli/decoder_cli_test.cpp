// SPDX-License-Identifier: MIT
// Which libraries a run loads: OpenImageIO (and its ~260 dependencies) only when a file
// needs it. Observed through the dynamic loader itself (LD_DEBUG=libs prints every library
// it loads to stderr), so the check is independent of shbake's own bookkeeping. Also:
// --decoder oiio gives the same coefficients as the native decoders.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "support/maps.h"
#include "support/run.h"
#include "support/temp_dir.h"

namespace t_cli_decoder_cli_test {

namespace t = shbake::test;
using nlohmann::json;

namespace {

// Runs shbake with the loader's library trace on; returns the result (trace in err).
t::RunResult traced(const std::vector<std::string>& args) {
  std::vector<std::string> full{"LD_DEBUG=libs", t::shbake_exe()};
  full.insert(full.end(), args.begin(), args.end());
  return t::run_program("/usr/bin/env", full);
}

bool loaded(const t::RunResult& r, const std::string& library) {
  return r.err.find("calling init: ") != std::string::npos &&
         r.err.find(library) != std::string::npos;
}

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace

TEST_CASE("OpenImageIO is loaded only for files the native decoders leave to it",
          "[cli][decoder]") {
  t::TempDir dir;
  const int w = 64, h = 32;
  const std::vector<float> px = t::render_latlong(w, h, [](shbake::Vec3 d) {
    return t::Rgb{1.0 + d.x, 2.0 + d.y, 3.0 + 0.5 * d.z};
  });
  const std::string exr = dir.file("map.exr");
  const std::string hdr = dir.file("map.hdr");
  const std::string tif = dir.file("map.tif");
  t::write_image(exr, w, h, px);
  t::write_image(hdr, w, h, px);
  t::write_image(tif, w, h, px);

  const t::RunResult version = traced({"--version"});
  REQUIRE(version.exit_code == 0);
  // The trace must work at all, or the negative checks below would prove nothing.
  REQUIRE(loaded(version, "libOpenEXR"));
  CHECK_FALSE(loaded(version, "libOpenImageIO"));

  for (const std::string& native : {exr, hdr}) {
    INFO(native);
    const t::RunResult r = traced({"project", native, "-o", native + ".json"});
    REQUIRE(r.exit_code == 0);
    CHECK_FALSE(loaded(r, "libOpenImageIO"));
    CHECK_FALSE(loaded(r, "libshbake-oiio"));

    const t::RunResult forced =
        traced({"project", native, "-o", native + ".oiio.json", "--decoder", "oiio"});
    REQUIRE(forced.exit_code == 0);
    CHECK(loaded(forced, "libshbake-oiio"));
    CHECK(loaded(forced, "libOpenImageIO"));
    // Same pixels, so the same document byte for byte.
    CHECK(slurp(native + ".json") == slurp(native + ".oiio.json"));
  }

  const t::RunResult other = traced({"project", tif, "-o", tif + ".json"});
  REQUIRE(other.exit_code == 0);
  CHECK(loaded(other, "libshbake-oiio"));
  CHECK(loaded(other, "libOpenImageIO"));
  CHECK(json::parse(slurp(tif + ".json"))["coefficients"] ==
        json::parse(slurp(exr + ".json"))["coefficients"]);
}

TEST_CASE("info names the decoder", "[cli][decoder]") {
  t::TempDir dir;
  const std::string exr = dir.file("m.exr");
  t::write_image(exr, 16, 8, std::vector<float>(16 * 8 * 3, 0.5f));
  const t::RunResult native = t::run_shbake({"info", "--json", exr});
  REQUIRE(native.exit_code == 0);
  CHECK(json::parse(native.out)["image"]["decoder"] == "openexr");
  const t::RunResult oiio = t::run_shbake({"info", "--json", "--decoder", "oiio", exr});
  REQUIRE(oiio.exit_code == 0);
  CHECK(json::parse(oiio.out)["image"]["decoder"] == "openimageio");
}

TEST_CASE("project with --decoder native never loads OpenImageIO and refuses other files with exit 4",
          "[cli][decoder]") {
  t::TempDir dir;
  const std::vector<float> px(32 * 16 * 3, 0.25f);
  const std::string exr = dir.file("m.exr");
  const std::string tif = dir.file("m.tif");
  t::write_image(exr, 32, 16, px);
  t::write_image(tif, 32, 16, px);
  const t::RunResult ok = traced({"project", "--decoder", "native", exr, "-o", dir.file("m.json")});
  CHECK(ok.exit_code == 0);
  const t::RunResult refused =
      traced({"project", "--decoder", "native", tif, "-o", dir.file("t.json")});
  CHECK(refused.exit_code == 4);  // unsupported (man shbake, EXIT STATUS)
  CHECK(refused.err.find(tif + ": reading header: not a file the native decoders read") !=
        std::string::npos);
  CHECK_FALSE(loaded(refused, "libOpenImageIO"));
  CHECK_FALSE(std::filesystem::exists(dir.file("t.json")));
}

}  // namespace t_cli_decoder_cli_test
