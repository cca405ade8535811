// SPDX-License-Identifier: MIT
// How ImageReader interprets unusual but valid inputs, against expectations the test
// computes itself: stray EXR tile descriptions (ignored, as OpenEXR and OpenImageIO do),
// stored row orders (all 8 Radiance resolution lines and TIFF EXIF orientations give the
// picture they describe), channel models (luminance, luminance-chroma against OpenEXR's own
// YCA conversion, CIE XYZ, 32-bit UINT), what is refused as unsupported (deep data,
// subsampled channels), names from files escaped in messages, and the PFM colour flag.
#include <catch2/catch.hpp>

#include <ImfChannelList.h>
#include <ImfDeepFrameBuffer.h>
#include <ImfDeepScanLineOutputFile.h>
#include <ImfHeader.h>
#include <ImfPartType.h>
#include <ImfRgbaFile.h>
#include <ImfRgbaYca.h>
#include <OpenImageIO/imageio.h>

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "core/cancel.h"
#include "core/error.h"
#include "io/channel_choice.h"
#include "io/image_reader.h"
#include "support/raw_images.h"
#include "support/read_rows.h"
#include "support/temp_dir.h"

namespace t_unit_io_image_inputs_test {

using shbake::ErrorKind;
using shbake::io::Decoder;
using shbake::io::ImageReader;
using shbake::io::ReadOptions;
namespace t = shbake::test;
using shbake::test::read_all;

namespace {

std::vector<float> read_file(const std::string& path, Decoder decoder = Decoder::automatic,
                             std::int64_t max_pixels = std::int64_t{1} << 28) {
  ReadOptions o;
  o.decoder = decoder;
  o.max_pixels = max_pixels;
  ImageReader r(path, o);
  return read_all(r);
}

shbake::Error error_of(const std::string& path, Decoder decoder = Decoder::automatic) {
  ReadOptions o;
  o.decoder = decoder;
  try {
    ImageReader r(path, o);
    read_all(r);
  } catch (const shbake::Error& e) {
    return e;
  }
  FAIL("no error for " << path);
  return shbake::Error(ErrorKind::internal, "");
}

bool contains(const std::vector<std::string>& lines, const std::string& text) {
  for (const std::string& l : lines) {
    if (l.find(text) != std::string::npos) return true;
  }
  return false;
}

// A width x height RGBE picture: flat texels whose first byte is never 2 (so that no
// scanline starts like a run-length one) and whose exponents vary.
std::vector<std::uint8_t> rgbe_picture(int width, int height) {
  std::mt19937 rng(11);
  std::vector<std::uint8_t> v(static_cast<std::size_t>(4 * width * height));
  for (std::size_t i = 0; i < v.size(); ++i) {
    v[i] = static_cast<std::uint8_t>(i % 4 == 3 ? 120 + rng() % 20 : 10 + rng() % 240);
  }
  return v;
}

// RGBE bytes to float by Ward's definition (m * 2^(e - 136)), written out here.
std::vector<float> rgbe_values(const std::vector<std::uint8_t>& bytes) {
  std::vector<float> out;
  for (std::size_t i = 0; i < bytes.size(); i += 4) {
    for (std::size_t c = 0; c < 3; ++c) {
      out.push_back(static_cast<float>(bytes[i + c] * std::ldexp(1.0, bytes[i + 3] - 136)));
    }
  }
  return out;
}

}  // namespace

TEST_CASE("a scan-line EXR's stray tiles attribute is ignored, as OpenEXR and OpenImageIO ignore it",
          "[io][reader][tiles]") {
  t::TempDir dir;
  const std::string plain = dir.file("plain.exr");
  t::RawExr exr;
  exr.width = 9;
  exr.height = 70;  // more than one 64-row strip
  exr.value = [](int x, int y, int c) { return 0.125 * (x + 3 * y + 7 * c); };
  t::write_raw_exr(plain, exr);
  const std::vector<float> expected = read_file(plain, Decoder::openimageio);
  // Height 0 divided the strip sizing by zero (SIGFPE); 3x3 made the reader read tiles of
  // a scan-line part; huge ones were checked against --max-pixels or allocated by.
  const std::vector<std::array<std::uint32_t, 2>> tiles{
      {16, 0}, {0, 16}, {3, 3}, {65536, 65536}, {1, 0x80000000u}, {0xffffffffu, 0xffffffffu}};
  for (const auto& [tw, th] : tiles) {
    const std::string path = dir.file("tiles" + std::to_string(tw) + "x" + std::to_string(th) + ".exr");
    t::RawExr stray = exr;
    stray.extra.push_back({"tiles", "tiledesc", t::tiledesc_value(tw, th)});
    t::write_raw_exr(path, stray);
    INFO(path);
    for (const Decoder d : {Decoder::automatic, Decoder::openimageio}) {
      ReadOptions o;
      o.decoder = d;
      ImageReader r(path, o);
      CHECK_FALSE(r.header().tiled);
      CHECK(r.strip_rows() == 64);
      CHECK(read_all(r) == expected);
      // Raising the limit changes nothing: the attribute sizes no buffer.
      CHECK(read_file(path, d, std::int64_t{1} << 40) == expected);
    }
  }
}

TEST_CASE("every Radiance orientation gives the picture it describes, with either decoder",
          "[io][reader][orientation]") {
  t::TempDir dir;
  // 13 x 7: no symmetry hides a flip, and widths under 8 keep every stored scanline flat.
  const int w = 13, h = 7;
  const std::vector<std::uint8_t> picture = rgbe_picture(w, h);
  const std::vector<float> expected = rgbe_values(picture);
  int k = 0;
  for (const auto& [major, minor] : t::exif_axes()) {
    ++k;
    const std::string path = dir.file("o" + std::to_string(k) + ".hdr");
    const std::string resolution = t::resolution_line(w, h, major, minor);
    t::write_rgbe(path, {"FORMAT=32-bit_rle_rgbe"}, resolution,
                  t::store_oriented(picture, w, h, 4, major, minor));
    INFO(resolution);
    for (const Decoder d : {Decoder::automatic, Decoder::openimageio}) {
      ReadOptions o;
      o.decoder = d;
      ImageReader r(path, o);
      CHECK(r.header().width == w);
      CHECK(r.header().height == h);
      CHECK(r.header().orientation == k);
      CHECK(read_all(r) == expected);
      CHECK(contains(r.header().notes, "Orientation " + std::to_string(k)) == (k != 1));
    }
  }
}

TEST_CASE("a file decoded whole for its orientation stops when asked", "[io][reader][orientation][cancel]") {
  // Orientations 3..8 decode every stored row on the first read (seconds for a large map,
  // inside one strip of the caller's loop): the reader checks the stop request between
  // the strips it decodes. Cleared, the same reader options give the picture.
  t::TempDir dir;
  const int w = 13, h = 70;  // more than one 64-row strip
  const std::vector<std::uint8_t> picture = rgbe_picture(w, h);
  const std::vector<float> expected = rgbe_values(picture);
  std::atomic<int> flag{0};
  int k = 0;
  for (const auto& [major, minor] : t::exif_axes()) {
    ++k;
    if (k < 3) continue;  // 1 and 2 stream strip by strip, checked by the caller
    const std::string path = dir.file("o" + std::to_string(k) + ".hdr");
    t::write_rgbe(path, {"FORMAT=32-bit_rle_rgbe"}, t::resolution_line(w, h, major, minor),
                  t::store_oriented(picture, w, h, 4, major, minor));
    INFO("orientation " << k);
    ReadOptions o;
    o.cancel = shbake::CancelToken(flag);
    flag = SIGTERM;
    ImageReader stopped(path, o);
    std::vector<float> strip(3 * static_cast<std::size_t>(w) * static_cast<std::size_t>(stopped.strip_rows()));
    CHECK_THROWS_AS(stopped.read_rgb_rows(0, stopped.strip_rows(), strip), shbake::Cancelled);
    flag = 0;
    ImageReader r(path, o);
    CHECK(read_all(r) == expected);
  }
}

TEST_CASE("TIFF EXIF and EXR Orientation metadata are applied, and an invalid one is used as stored",
          "[io][reader][orientation]") {
  t::TempDir dir;
  const int w = 5, h = 3;
  std::vector<float> picture(static_cast<std::size_t>(3 * w * h));
  for (std::size_t i = 0; i < picture.size(); ++i) picture[i] = static_cast<float>(i) / 4.0f;
  int k = 0;
  for (const auto& [major, minor] : t::exif_axes()) {
    ++k;
    const bool transposed = major[1] == 'X';
    const int sw = transposed ? h : w, sh = transposed ? w : h;
    const std::vector<float> stored = t::store_oriented(picture, w, h, 3, major, minor);
    const std::string tiff = dir.file("o" + std::to_string(k) + ".tif");
    {
      auto out = OIIO::ImageOutput::create(tiff);
      REQUIRE(out);
      OIIO::ImageSpec spec(sw, sh, 3, OIIO::TypeFloat);
      spec.attribute("Orientation", k);
      REQUIRE(out->open(tiff, spec));
      REQUIRE(out->write_image(OIIO::TypeFloat, stored.data()));
      REQUIRE(out->close());
    }
    // OpenImageIO's "Orientation" kept in an EXR as an int attribute (R, G, B sorted).
    const std::string exr = dir.file("o" + std::to_string(k) + ".exr");
    t::RawExr raw;
    raw.width = sw;
    raw.height = sh;
    raw.value = [&](int x, int y, int c) {
      return stored[static_cast<std::size_t>(3 * (y * sw + x) + (2 - c))];
    };
    std::string value(4, '\0');
    value[0] = static_cast<char>(k);
    raw.extra.push_back({"Orientation", "int", value});
    t::write_raw_exr(exr, raw);
    for (const std::string& path : {tiff, exr}) {
      for (const Decoder d : {Decoder::automatic, Decoder::openimageio}) {
        INFO(path << (d == Decoder::openimageio ? " (OpenImageIO)" : ""));
        ReadOptions o;
        o.decoder = d;
        ImageReader r(path, o);
        CHECK(r.header().orientation == k);
        CHECK(r.header().width == w);
        CHECK(read_all(r) == picture);
      }
    }
  }
  const std::string bad = dir.file("o9.exr");
  t::RawExr raw;
  raw.extra.push_back({"Orientation", "int", std::string("\x09\0\0\0", 4)});
  t::write_raw_exr(bad, raw);
  for (const Decoder d : {Decoder::automatic, Decoder::openimageio}) {
    ReadOptions o;
    o.decoder = d;
    ImageReader r(bad, o);
    CHECK(r.header().orientation == 1);
    CHECK(contains(r.header().warnings, "Orientation 9 is not one of the 8 EXIF orientations"));
    CHECK(read_all(r) == read_file(bad, Decoder::openimageio));
  }
}

TEST_CASE("luminance-only files are read as grey and say so", "[io][reader][channels]") {
  t::TempDir dir;
  const std::string path = dir.file("y.exr");
  t::RawExr exr;
  exr.channels = {{"Y"}};
  exr.value = [](int x, int y, int) { return 0.5 * x + y; };
  t::write_raw_exr(path, exr);
  for (const Decoder d : {Decoder::automatic, Decoder::openimageio}) {
    ReadOptions o;
    o.decoder = d;
    ImageReader r(path, o);
    CHECK(r.header().channel_model == "grey");
    CHECK(r.header().channel_mapping == "Y,Y,Y");
    CHECK(contains(r.header().notes, "luminance channel 'Y': read as grey"));
    const std::vector<float> v = read_all(r);
    for (std::size_t c = 0; c < 3; ++c) CHECK(v[3 * 9 + c] == 1.5f);  // texel (1, 1): 0.5 + 1
  }
}

TEST_CASE("luminance-chroma channels are converted to RGB as OpenEXR's RGBA interface does",
          "[io][reader][channels]") {
  t::TempDir dir;
  const int w = 6, h = 4;
  // RGB -> YCA by OpenEXR itself (Rec.709 luminance weights), then the file stores Y, RY,
  // BY at full resolution; OpenEXR's inverse, YCAtoRGBA, is the expectation.
  const Imath::V3f yw = Imf::RgbaYca::computeYw(Imf::Chromaticities());
  std::vector<Imf::Rgba> rgba(static_cast<std::size_t>(w * h)), yca(rgba.size()), back(rgba.size());
  for (std::size_t i = 0; i < rgba.size(); ++i) {
    rgba[i] = Imf::Rgba(0.1f + 0.3f * static_cast<float>(i % 5), 0.7f - 0.1f * static_cast<float>(i % 3),
                        0.05f * static_cast<float>(i % 7), 1.0f);
  }
  rgba[3] = Imf::Rgba(0.5f, 0.5f, 0.5f, 1.0f);  // neutral: RY = BY = 0, R = G = B = Y
  Imf::RgbaYca::RGBAtoYCA(yw, w * h, false, rgba.data(), yca.data());
  Imf::RgbaYca::YCAtoRGBA(yw, w * h, yca.data(), back.data());
  // Half values of Y, RY, BY stored as float (sorted: BY, RY, Y).
  t::RawExr exr;
  exr.width = w;
  exr.height = h;
  exr.channels = {{"BY"}, {"RY"}, {"Y"}};
  exr.value = [&](int x, int y, int c) {
    const Imf::Rgba& p = yca[static_cast<std::size_t>(y * w + x)];
    return static_cast<double>(c == 0 ? float(p.b) : c == 1 ? float(p.r) : float(p.g));
  };
  const std::string path = dir.file("yc.exr");
  t::write_raw_exr(path, exr);
  ImageReader r(path, {});
  CHECK(r.header().channel_model == "luminance-chroma");
  CHECK(r.header().channel_mapping == "RY,Y,BY");
  const std::vector<float> v = read_all(r);
  for (std::size_t i = 0; i < back.size(); ++i) {
    INFO("texel " << i);
    // OpenEXR computes in float and rounds to half (relative 2^-11); shbake in double,
    // rounding to float: they agree to the half rounding, 2^-10 relative with margin.
    const float want[3] = {back[i].r, back[i].g, back[i].b};
    for (std::size_t c = 0; c < 3; ++c) {
      CHECK(v[3 * i + c] == Approx(want[c]).epsilon(0x1p-10).margin(1e-6));
    }
  }
  CHECK(v[9] == v[10]);  // the neutral texel is exactly Y in R, G and B
  CHECK(v[10] == v[11]);
  // Planar rows (core/rgb_layout.h) hold the same values.
  ImageReader planar(path, {});
  const std::vector<float> p = read_all(planar, shbake::RgbLayout::planar_rows);
  const auto width = static_cast<std::size_t>(w);
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::size_t row = i / (3 * width), x = i % (3 * width) / 3, c = i % 3;
    CHECK(p[3 * width * row + c * width + x] == v[i]);
  }
  // The weights are OpenEXR's for Rec.709 (float there: 1e-7).
  const shbake::Vec3 ours = shbake::io::luminance_weights({});
  CHECK(ours.x == Approx(yw.x).margin(1e-7));
  CHECK(ours.y == Approx(yw.y).margin(1e-7));
  CHECK(ours.z == Approx(yw.z).margin(1e-7));
}

TEST_CASE("X, Y, Z channels are read as CIE XYZ, and Radiance XYZE files too",
          "[io][reader][channels]") {
  t::TempDir dir;
  const std::string exr = dir.file("xyz.exr");
  t::RawExr raw;
  raw.channels = {{"X"}, {"Y"}, {"Z"}};
  t::write_raw_exr(exr, raw);
  const std::string hdr = dir.file("xyz.hdr");
  t::write_rgbe(hdr, {"FORMAT=32-bit_rle_xyze"}, "-Y 2 +X 3", rgbe_picture(3, 2));
  for (const std::string& path : {exr, hdr}) {
    ImageReader r(path, {});
    CHECK(r.header().channel_model == "xyz");
    CHECK(r.header().channel_mapping == "X,Y,Z");
    CHECK(r.header().color_space == "XYZ");
  }
  ImageReader r(hdr, {});
  CHECK(r.header().decoder == "rgbe");
  CHECK(read_all(r) == rgbe_values(rgbe_picture(3, 2)));
}

TEST_CASE("32-bit UINT channels are normalised as OpenImageIO does, with a warning",
          "[io][reader][channels]") {
  t::TempDir dir;
  const std::string path = dir.file("uint.exr");
  t::RawExr raw;
  for (auto& c : raw.channels) c.type = 0;
  raw.value = [](int x, int, int c) { return 1000.0 * x + c; };
  t::write_raw_exr(path, raw);
  ImageReader r(path, {});
  CHECK(r.header().integer_divisor == 4294967295u);
  CHECK(contains(r.header().warnings, "32-bit unsigned integers"));
  const std::vector<float> v = read_all(r);
  CHECK(v[3 * 2 + 1] == Approx(2001.0 / 4294967295.0).epsilon(1e-6));  // texel (2, 0), G
}

TEST_CASE("deep parts and subsampled channels are refused as unsupported by both decoders",
          "[io][reader][unsupported]") {
  t::TempDir dir;
  const std::string deep = dir.file("deep.exr");
  {
    const int w = 4, h = 2;
    Imf::Header header(w, h);
    for (const char* c : {"A", "B", "G", "R", "Z"}) header.channels().insert(c, Imf::Channel(Imf::FLOAT));
    header.setType(Imf::DEEPSCANLINE);
    header.compression() = Imf::ZIPS_COMPRESSION;
    Imf::DeepScanLineOutputFile file(deep.c_str(), header);
    std::vector<unsigned> counts(w * h, 1);
    std::vector<float> samples(w * h, 0.5f);
    std::vector<float*> pointers(w * h);
    for (std::size_t i = 0; i < pointers.size(); ++i) pointers[i] = &samples[i];
    Imf::DeepFrameBuffer fb;
    fb.insertSampleCountSlice(Imf::Slice(Imf::UINT, reinterpret_cast<char*>(counts.data()),
                                         sizeof(unsigned), sizeof(unsigned) * w));
    for (const char* c : {"A", "B", "G", "R", "Z"}) {
      fb.insert(c, Imf::DeepSlice(Imf::FLOAT, reinterpret_cast<char*>(pointers.data()),
                                  sizeof(float*), sizeof(float*) * w, sizeof(float)));
    }
    file.setFrameBuffer(fb);
    file.writePixels(h);
  }
  const std::string yc = dir.file("yc.exr");
  {
    // OpenEXR's own luminance-chroma writer: Y full resolution, RY and BY 2x2.
    const int w = 8, h = 4;
    std::vector<Imf::Rgba> px(w * h, Imf::Rgba(0.4f, 0.3f, 0.2f, 1.0f));
    Imf::RgbaOutputFile out(yc.c_str(), w, h, Imf::WRITE_YC);
    out.setFrameBuffer(px.data(), 1, w);
    out.writePixels(h);
  }
  for (const Decoder d : {Decoder::automatic, Decoder::openimageio}) {
    const shbake::Error e = error_of(deep, d);
    CHECK(e.kind() == ErrorKind::unsupported);
    CHECK_THAT(e.what(), Catch::Contains("deep data") && Catch::Contains("--flatten"));
    const shbake::Error s = error_of(yc, d);
    CHECK(s.kind() == ErrorKind::unsupported);
    CHECK_THAT(s.what(), Catch::Contains("channel 'BY' of part 0 is subsampled (2x2)"));
  }
}

TEST_CASE("names from the file are escaped in messages: no line is split or forged",
          "[io][reader][escape]") {
  t::TempDir dir;
  // Two layers, one named so that a raw message would print a second, forged line.
  const std::string layers = dir.file("layers.exr");
  t::RawExr raw;
  raw.channels = {{"a\nnote: forged.B"}, {"a\nnote: forged.G"}, {"a\nnote: forged.R"},
                  {"b.B"}, {"b.G"}, {"b.R"}};
  t::write_raw_exr(layers, raw);
  const shbake::Error e = error_of(layers);
  CHECK(e.kind() == ErrorKind::invalid_input);
  CHECK(std::string(e.what()).find('\n') == std::string::npos);
  CHECK_THAT(e.what(), Catch::Contains("a\\nnote: forged, b"));
  // An attribute declaring more bytes than the file holds, named with control characters.
  const std::string attr = dir.file("attr.exr");
  t::RawExr big;
  big.extra.push_back({"x\n\x1b[31m", "string", "abc"});
  t::write_raw_exr(attr, big);
  std::string bytes;
  {
    std::ifstream f(attr, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(f), {});
  }
  const std::string key("x\n\x1b[31m\0string\0", 15);
  const auto at = bytes.find(key);
  REQUIRE(at != std::string::npos);
  bytes[at + key.size() + 3] = 0x10;  // the size field's high byte: 256 MiB declared
  std::ofstream(attr, std::ios::binary | std::ios::trunc) << bytes;
  const shbake::Error a = error_of(attr);
  CHECK(a.kind() == ErrorKind::invalid_input);
  CHECK(std::string(a.what()).find_first_of("\n\x1b") == std::string::npos);
  CHECK_THAT(a.what(), Catch::Contains("attribute 'x\\n\\x1b[31m'"));
}

TEST_CASE("PFM files are linear with unstated primaries", "[io][reader][pfm]") {
  t::TempDir dir;
  const std::string path = dir.file("c.pfm");
  {
    std::ofstream f(path, std::ios::binary);
    f << "PF\n4 2\n-1.0\n";
    for (int i = 0; i < 8; ++i) {
      const float rgb[3] = {0.5f, 0.25f, 0.125f};
      f.write(reinterpret_cast<const char*>(rgb), sizeof rgb);
    }
  }
  ImageReader r(path, {});
  CHECK(r.header().format_name == "pnm");
  CHECK(r.header().linear_unstated_primaries);
  CHECK(r.header().color_space.empty());
}

}  // namespace t_unit_io_image_inputs_test
