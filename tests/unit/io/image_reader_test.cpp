// SPDX-License-Identifier: MIT
// The strip reader against files the test writes (known values) and the real maps.
#include <catch2/catch.hpp>

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <tuple>

#include "core/error.h"
#include "io/image_reader.h"
#include "support/hdri.h"
#include "support/maps.h"
#include "support/read_rows.h"
#include "support/temp_dir.h"

namespace t_unit_io_image_reader_test {

using shbake::ErrorKind;
using shbake::RgbLayout;
using shbake::io::ImageReader;
using shbake::io::ReadOptions;
namespace t = shbake::test;
using shbake::test::read_all;

namespace {

// Values exactly representable in half: k/8 for small k.
std::vector<float> ramp(int w, int h, int nch) {
  std::vector<float> v(static_cast<std::size_t>(w * h * nch));
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<float>(i % 97) / 8.0f;
  return v;
}

// Planar rows (core/rgb_layout.h) put in interleaved order.
std::vector<float> interleave(const std::vector<float>& planar, int w) {
  const auto width = static_cast<std::size_t>(w);
  std::vector<float> out(planar.size());
  for (std::size_t y = 0; y < planar.size() / (3 * width); ++y) {
    for (std::size_t x = 0; x < width; ++x) {
      for (std::size_t c = 0; c < 3; ++c) out[3 * width * y + 3 * x + c] = planar[3 * width * y + c * width + x];
    }
  }
  return out;
}

auto kind_is(ErrorKind k) {
  return Catch::Predicate<shbake::Error>([k](const shbake::Error& e) { return e.kind() == k; },
                                         "error kind");
}

}  // namespace

TEST_CASE("reader maps channels by name and reads scanline and tiled files in strips",
          "[io][reader]") {
  t::TempDir dir;
  const int w = 70, h = 45;
  struct Case {
    std::vector<std::string> channels;
    std::array<int, 3> expect;  // source channel for R, G, B
    int tile;
    bool half;
  };
  const std::vector<Case> cases{
      {{"R", "G", "B"}, {0, 1, 2}, 0, false},
      {{"B", "G", "R"}, {2, 1, 0}, 0, true},
      {{"R", "G", "B", "A"}, {0, 1, 2}, 16, true},
      {{"Y"}, {0, 0, 0}, 32, false},
      {{"A", "B", "G", "R"}, {3, 2, 1}, 0, false},
  };
  int n = 0;
  for (const Case& c : cases) {
    const int nch = static_cast<int>(c.channels.size());
    const std::vector<float> data = ramp(w, h, nch);
    t::WriteOptions opt;
    opt.channels = c.channels;
    opt.tile = c.tile;
    opt.half = c.half;
    const std::string path = dir.file("img" + std::to_string(n++) + ".exr");
    t::write_image(path, w, h, data, opt);
    ImageReader reader(path, ReadOptions{});
    CHECK(reader.header().tiled == (c.tile > 0));
    if (c.tile > 0) CHECK((reader.strip_rows() % c.tile == 0 || reader.strip_rows() == h));
    const std::vector<float> rgb = read_all(reader);
    REQUIRE(rgb.size() == static_cast<std::size_t>(w * h * 3));
    bool all_equal = true;
    for (std::size_t p = 0; p < static_cast<std::size_t>(w * h); ++p) {
      for (std::size_t k = 0; k < 3; ++k) {
        all_equal &= rgb[3 * p + k] == data[p * static_cast<std::size_t>(nch) + static_cast<std::size_t>(c.expect[k])];
      }
    }
    INFO("channels " << reader.header().channel_mapping);
    CHECK(all_equal);
    // Planar rows: the same values, each row as R[w], G[w], B[w].
    const std::vector<float> planar = read_all(reader, RgbLayout::planar_rows);
    bool planar_equal = planar.size() == rgb.size();
    for (std::size_t p = 0; planar_equal && p < static_cast<std::size_t>(w * h); ++p) {
      const std::size_t row = p / static_cast<std::size_t>(w), x = p % static_cast<std::size_t>(w);
      for (std::size_t k = 0; k < 3; ++k) {
        planar_equal &= planar[3 * static_cast<std::size_t>(w) * row + k * static_cast<std::size_t>(w) + x] ==
                        data[p * static_cast<std::size_t>(nch) + static_cast<std::size_t>(c.expect[k])];
      }
    }
    CHECK(planar_equal);
  }
}

TEST_CASE("reader classifies bad files", "[io][reader]") {
  t::TempDir dir;
  CHECK_THROWS_MATCHES(ImageReader(dir.file("missing.exr"), {}), shbake::Error, kind_is(ErrorKind::io));
  CHECK_THROWS_WITH(ImageReader(dir.file("missing.exr"), {}), Catch::Contains("missing.exr"));
  CHECK_THROWS_MATCHES(ImageReader(dir.path().string(), {}), shbake::Error, kind_is(ErrorKind::io));

  t::write_bytes(dir.file("notes.exr"), "this is not an image\n");
  CHECK_THROWS_MATCHES(ImageReader(dir.file("notes.exr"), {}), shbake::Error,
                       kind_is(ErrorKind::invalid_input));
  t::write_bytes(dir.file("empty.hdr"), "");
  CHECK_THROWS_MATCHES(ImageReader(dir.file("empty.hdr"), {}), shbake::Error,
                       kind_is(ErrorKind::invalid_input));

  // A truncated EXR: the header parses, the pixels do not.
  const std::string whole = dir.file("whole.exr");
  t::write_image(whole, 256, 128, ramp(256, 128, 3));
  const std::string bytes = t::read_bytes(whole);
  t::write_bytes(dir.file("cut.exr"), bytes.substr(0, bytes.size() / 2));
  auto read_cut = [&] {
    ImageReader r(dir.file("cut.exr"), {});
    (void)read_all(r);
  };
  CHECK_THROWS_MATCHES(read_cut(), shbake::Error, kind_is(ErrorKind::invalid_input));
  CHECK_THROWS_WITH(read_cut(), Catch::Contains("cut.exr"));

  // A Radiance header claiming 1e6 x 1e6 pixels is refused before anything is allocated.
  t::write_bytes(dir.file("huge.hdr"), "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 1000000 +X 1000000\n");
  CHECK_THROWS_MATCHES(ImageReader(dir.file("huge.hdr"), {}), shbake::Error, kind_is(ErrorKind::limit));
  CHECK_THROWS_WITH(ImageReader(dir.file("huge.hdr"), {}), Catch::Contains("--max-pixels"));

  ReadOptions second;
  second.subimage = 1;
  CHECK_THROWS_WITH(ImageReader(whole, second), Catch::Contains("subimage 1 does not exist"));
}

TEST_CASE("reader opens every kind of real map", "[io][reader][hdri]") {
  // The first three are bundled; the others need ../shared/hdri.
  struct Expect {
    const char* file;
    int width, height;
    bool tiled;
    const char* mapping;
  };
  const std::vector<Expect> cases{
      {"blender-studiolights/city.exr", 1024, 512, false, "R,G,B"},           // float DWAB
      {"polyhaven-512-dwab-exr/sky.exr", 512, 256, false, "R,G,B"},           // half DWAB
      {"polyhaven-1k-hdr/sunrise.hdr", 1024, 512, false, "R,G,B"},            // RLE RGBE
      {"openexr-images/KernerEnvLatLong.exr", 1024, 512, true, "R,G,B"},      // tiled, mip, RGBA
      {"openexr-images/StageEnvLatLong.exr", 1000, 500, true, "R,G,B"},       // 1000x500
      {"probulator/uffizi.hdr", 256, 128, false, "R,G,B"},
  };
  for (const Expect& e : cases) {
    INFO(e.file);
    const auto path = t::real_map(e.file);
    if (!path) continue;
    ImageReader r(path->string(), {});
    CHECK(r.header().width == e.width);
    CHECK(r.header().height == e.height);
    CHECK(r.header().tiled == e.tiled);
    CHECK(r.header().channel_mapping == e.mapping);
    const std::vector<float> rgb = read_all(r);
    std::size_t bad = 0;
    double peak = 0;
    for (float v : rgb) {
      bad += std::isfinite(v) ? 0 : 1;
      peak = std::max(peak, static_cast<double>(v));
    }
    CHECK(bad == 0);
    CHECK(peak > 1.0);
    // Planar rows: the same values (the interleaved read is checked against OpenImageIO
    // in image_decoder_test.cpp), from the native decoder and from OpenImageIO.
    CHECK(interleave(read_all(r, RgbLayout::planar_rows), e.width) == rgb);
    ReadOptions through_oiio;
    through_oiio.decoder = shbake::io::Decoder::openimageio;
    ImageReader o(path->string(), through_oiio);
    CHECK(interleave(read_all(o, RgbLayout::planar_rows), e.width) == read_all(o));
  }
}

namespace {

// A two-part EXR written here: part "beauty" holds `a` in R, G, B, part "diffuse" holds `b`.
void write_two_parts(const std::string& path, int w, int h, float a, float b) {
  auto out = OIIO::ImageOutput::create(path);
  REQUIRE(out);
  OIIO::ImageSpec specs[2] = {OIIO::ImageSpec(w, h, 3, OIIO::TypeHalf), OIIO::ImageSpec(w, h, 3, OIIO::TypeHalf)};
  specs[0].attribute("oiio:subimagename", "beauty");
  specs[1].attribute("oiio:subimagename", "diffuse");
  REQUIRE(out->open(path, 2, specs));
  const std::vector<float> pa(static_cast<std::size_t>(w * h * 3), a), pb(static_cast<std::size_t>(w * h * 3), b);
  REQUIRE(out->write_image(OIIO::TypeFloat, pa.data()));
  REQUIRE(out->open(path, specs[1], OIIO::ImageOutput::AppendSubimage));
  REQUIRE(out->write_image(OIIO::TypeFloat, pb.data()));
  REQUIRE(out->close());
}

}  // namespace

TEST_CASE("reader selects an EXR part by name with layer", "[io][reader][layer]") {
  t::TempDir dir;
  const std::string path = dir.file("parts.exr");
  write_two_parts(path, 16, 8, 1.0f, 2.0f);
  for (auto [layer, value, part] : {std::tuple{"beauty", 1.0f, 0}, std::tuple{"diffuse", 2.0f, 1}}) {
    ReadOptions o;
    o.layer = layer;
    ImageReader r(path, o);
    CHECK(r.header().subimage == part);
    CHECK(r.header().subimage_count == 2);
    CHECK(r.header().subimage_name == layer);
    CHECK(r.header().layer == layer);
    const std::vector<float> rgb = read_all(r);
    CHECK(std::all_of(rgb.begin(), rgb.end(), [v = value](float x) { return x == v; }));
  }
  ReadOptions missing;
  missing.layer = "specular";
  CHECK_THROWS_MATCHES(ImageReader(path, missing), shbake::Error, kind_is(ErrorKind::invalid_input));
  CHECK_THROWS_WITH(ImageReader(path, missing),
                    Catch::Contains("no layer 'specular'") && Catch::Contains("parts: beauty, diffuse"));
  ReadOptions clash;
  clash.layer = "beauty";
  clash.subimage = 1;
  CHECK_THROWS_MATCHES(ImageReader(path, clash), shbake::Error, kind_is(ErrorKind::invalid_argument));
}

TEST_CASE("reader selects channel-prefix layers and refuses to guess between several",
          "[io][reader][layer]") {
  t::TempDir dir;
  const int w = 12, h = 6;
  // Channel k of texel p holds k + 1 (exact in half), so each layer is recognisable.
  const std::vector<std::string> names{"diffuse.R", "diffuse.G", "diffuse.B", "specular.R", "specular.G", "specular.B", "A"};
  std::vector<float> data(static_cast<std::size_t>(w * h) * names.size());
  for (std::size_t i = 0; i < data.size(); ++i) data[i] = static_cast<float>(i % names.size() + 1);
  t::WriteOptions opt;
  opt.channels = names;
  opt.half = true;
  const std::string path = dir.file("layers.exr");
  t::write_image(path, w, h, data, opt);

  CHECK_THROWS_MATCHES(ImageReader(path, {}), shbake::Error, kind_is(ErrorKind::invalid_input));
  CHECK_THROWS_WITH(ImageReader(path, {}), Catch::Contains("several layers (diffuse, specular)") &&
                                               Catch::Contains("--layer"));
  for (auto [layer, first] : {std::pair{"diffuse", 1.0f}, std::pair{"specular", 4.0f}}) {
    ReadOptions o;
    o.layer = layer;
    ImageReader r(path, o);
    CHECK(r.header().layer == layer);
    CHECK(r.header().channel_mapping == std::string(layer) + ".R," + layer + ".G," + layer + ".B");
    const std::vector<float> rgb = read_all(r);
    REQUIRE(rgb.size() == static_cast<std::size_t>(w * h * 3));
    bool ok = true;
    for (std::size_t p = 0; p < static_cast<std::size_t>(w * h); ++p) {
      for (std::size_t c = 0; c < 3; ++c) ok &= rgb[3 * p + c] == first + static_cast<float>(c);
    }
    CHECK(ok);
  }

  // A file whose only colour channels are one layer reads it, with a warning.
  const std::vector<std::string> one{"diffuse.R", "diffuse.G", "diffuse.B"};
  std::vector<float> d1(static_cast<std::size_t>(w * h) * 3);
  for (std::size_t i = 0; i < d1.size(); ++i) d1[i] = static_cast<float>(i % 3 + 1);
  opt.channels = one;
  t::write_image(dir.file("one.exr"), w, h, d1, opt);
  ImageReader r(dir.file("one.exr"), {});
  CHECK(r.header().layer == "diffuse");
  CHECK(r.header().warnings.size() == 1);
  CHECK(read_all(r) == d1);
}

}  // namespace t_unit_io_image_reader_test
