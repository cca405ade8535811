// SPDX-License-Identifier: MIT
// --layout auto and the checks of an explicit --layout, from image headers built here.
#include <catch2/catch.hpp>

#include "bake/layout_choice.h"
#include "core/error.h"

namespace t_unit_bake_layout_choice_test {

using namespace shbake;
using bake::LayoutChoice;
using bake::LayoutRequest;

namespace {

io::ImageHeader header(int w, int h, std::string texture_format = "") {
  io::ImageHeader hd;
  hd.width = w;
  hd.height = h;
  hd.texture_format = std::move(texture_format);
  return hd;
}

bake::ChosenLayout choose(const io::ImageHeader& h, LayoutRequest r, std::vector<std::string>* warnings = nullptr) {
  std::vector<std::string> w;
  bake::ChosenLayout c = bake::choose_layout("map.exr", r, h, warnings ? *warnings : w);
  return c;
}

auto kind_is(ErrorKind k) {
  return Catch::Predicate<Error>([k](const Error& e) { return e.kind() == k; }, "error kind");
}

}  // namespace

TEST_CASE("auto picks the layout from the aspect ratio", "[bake][layout]") {
  struct Case {
    int w, h;
    const char* layout;
    const char* reason;
  };
  for (const Case& c : std::vector<Case>{{1024, 512, "latlong", "aspect ratio 2:1"},
                                        {2, 1, "latlong", "aspect ratio 2:1"},
                                        {256, 1536, "strip-v", "aspect ratio 1:6"},
                                        {1536, 256, "strip-h", "aspect ratio 6:1"},
                                        {400, 300, "cross-h", "aspect ratio 4:3"},
                                        {300, 400, "cross-v", "aspect ratio 3:4"},
                                        {6, 1, "strip-h", "aspect ratio 6:1"}}) {
    INFO(c.w << "x" << c.h);
    const bake::ChosenLayout got = choose(header(c.w, c.h), {});
    CHECK(got.layout->name() == c.layout);
    CHECK(got.source == "aspect ratio");
    CHECK(got.reason == c.reason);
    CHECK(got.layout->width() == c.w);
    CHECK(got.layout->height() == c.h);
  }
}

TEST_CASE("auto refuses shapes that fit no layout or several, listing them", "[bake][layout]") {
  CHECK_THROWS_MATCHES(choose(header(96, 32), {}), Error, kind_is(ErrorKind::invalid_input));
  CHECK_THROWS_WITH(choose(header(96, 32), {}),
                    Catch::Contains("map.exr: choosing the layout: cannot tell the layout of a 96x32 image") &&
                        Catch::Contains("no layout has a 3:1 shape"));
  for (int n : {1, 512}) {
    CHECK_THROWS_MATCHES(choose(header(n, n), {}), Error, kind_is(ErrorKind::invalid_input));
    CHECK_THROWS_WITH(choose(header(n, n), {}), Catch::Contains("fits angular or mirrorball"));
  }
  // 4:3 but faces not square: 402 = 4 x 100.5.
  CHECK_THROWS_WITH(choose(header(402, 300), {}), Catch::Contains("no layout has a 67:50 shape"));
}

TEST_CASE("the EXR envmap attribute comes before the shape", "[bake][layout]") {
  const bake::ChosenLayout cube = choose(header(256, 1536, "CubeFace Environment"), {});
  CHECK(cube.layout->name() == "strip-v");
  CHECK(cube.source == "envmap attribute");
  CHECK(cube.reason == "EXR envmap attribute 'CubeFace Environment'");
  CHECK(cube.cube_convention == "openexr");
  const bake::ChosenLayout ll = choose(header(1000, 500, "LatLong Environment"), {});
  CHECK(ll.layout->name() == "latlong");
  CHECK(ll.source == "envmap attribute");
  // A lat-long attribute on a square image is believed, with a warning.
  std::vector<std::string> warnings;
  CHECK(choose(header(64, 64, "LatLong Environment"), {}, &warnings).layout->name() == "latlong");
  CHECK(warnings.size() == 1);
  CHECK_THROWS_MATCHES(choose(header(256, 256, "CubeFace Environment"), {}), Error,
                       kind_is(ErrorKind::invalid_input));
  CHECK_THROWS_WITH(choose(header(256, 256, "CubeFace Environment"), {}),
                    Catch::Contains("not an OpenEXR cube"));
}

TEST_CASE("an explicit --layout wins but must fit the image", "[bake][layout]") {
  LayoutRequest r;
  r.choice = LayoutChoice::angular;
  const bake::ChosenLayout a = choose(header(512, 512), r);
  CHECK(a.layout->name() == "angular");
  CHECK(a.source == "flag");
  CHECK(a.cube_convention.empty());
  r.choice = LayoutChoice::strip_v;
  CHECK_THROWS_MATCHES(choose(header(100, 100), r), Error, kind_is(ErrorKind::invalid_input));
  CHECK_THROWS_WITH(choose(header(100, 100), r), Catch::Contains("a 100x100 image is not a strip-v layout"));
  r.choice = LayoutChoice::cross_h;
  CHECK_THROWS_WITH(choose(header(300, 400), r), Catch::Contains("4:3 with square faces"));
  r.choice = LayoutChoice::mirrorball;
  CHECK_THROWS(choose(header(512, 256), r));
  // A flag against the file's attribute: the flag, with a warning.
  std::vector<std::string> warnings;
  r.choice = LayoutChoice::strip_h;
  CHECK(choose(header(1536, 256, "CubeFace Environment"), r, &warnings).layout->name() == "strip-h");
  REQUIRE(warnings.size() == 1);
  CHECK(warnings[0].find("envmap attribute says strip-v") != std::string::npos);
  // A lat-long of any shape is possible (texels not square in angle): a warning.
  warnings.clear();
  r.choice = LayoutChoice::latlong;
  CHECK(choose(header(300, 100), r, &warnings).layout->name() == "latlong");
  CHECK(warnings.size() == 1);
  // The cube convention is recorded where it applies.
  r.choice = LayoutChoice::strip_h;
  r.cube_convention = envmap::CubeConvention::gl;
  CHECK(choose(header(600, 100), r).cube_convention == "gl");
  r.choice = LayoutChoice::cross_h;
  CHECK(choose(header(400, 300), r).cube_convention.empty());
}

TEST_CASE("six files are the faces layout", "[bake][layout]") {
  LayoutRequest r;
  r.six_files = true;
  const bake::ChosenLayout f = choose(header(64, 64), r);
  CHECK(f.layout->name() == "faces");
  CHECK(f.layout->width() == 64);
  CHECK(f.layout->height() == 6 * 64);
  CHECK(f.source == "input files");
  r.choice = LayoutChoice::faces;
  CHECK(choose(header(64, 64), r).source == "flag");
  CHECK_THROWS_MATCHES(choose(header(64, 32), r), Error, kind_is(ErrorKind::invalid_input));
  r.choice = LayoutChoice::latlong;
  CHECK_THROWS_MATCHES(choose(header(64, 64), r), Error, kind_is(ErrorKind::invalid_argument));
}

TEST_CASE("face patterns expand {face} in file order", "[bake][layout]") {
  const std::vector<std::string> expect{"sky_px.exr", "sky_nx.exr", "sky_py.exr",
                                        "sky_ny.exr", "sky_pz.exr", "sky_nz.exr"};
  CHECK(bake::expand_face_pattern("sky_{face}.exr") == expect);
  CHECK(bake::expand_face_pattern("{face}/{face}.hdr")[3] == "ny/ny.hdr");
  CHECK(bake::expand_face_pattern("sky.exr").empty());
  CHECK(bake::layout_names().front().first == "auto");
}

}  // namespace t_unit_bake_layout_choice_test
