// SPDX-License-Identifier: MIT
// The native decoders (OpenEXR through the OpenEXR library, Radiance RGBE by shbake's own
// reader) against OpenImageIO, which reads the same files as the reference: every header
// field ImageReader reports and every decoded float must be identical (bitwise), on every
// real map in the shared folder and on files this test writes to cover the variants
// (compressions, channel names and orders, parts, tiles, MIP levels, data windows,
// envmap attributes, chromaticities; RGBE run-length and flat scanlines, narrow images,
// header variants left to OpenImageIO).
#include <catch2/catch.hpp>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfMultiPartOutputFile.h>
#include <ImfOutputPart.h>
#include <ImfPartType.h>
#include <ImfStandardAttributes.h>
#include <ImfTiledOutputPart.h>
#include <half.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "core/error.h"
#include "io/image_reader.h"
#include "support/hdri.h"
#include "support/raw_images.h"
#include "support/read_rows.h"
#include "support/temp_dir.h"

namespace t_unit_io_image_decoder_test {

using shbake::io::Decoder;
using shbake::io::ImageHeader;
using shbake::io::ImageReader;
using shbake::io::ReadOptions;
using shbake::test::write_rgbe;
namespace fs = std::filesystem;
namespace t = shbake::test;
using shbake::test::read_all;

namespace {

void check_same_header(const ImageHeader& a, const ImageHeader& b) {
  CHECK(a.width == b.width);
  CHECK(a.height == b.height);
  CHECK(a.nchannels == b.nchannels);
  CHECK(a.channel_names == b.channel_names);
  CHECK(a.channel_types == b.channel_types);
  CHECK(a.format_name == b.format_name);
  CHECK(a.compression == b.compression);
  CHECK(a.subimage == b.subimage);
  CHECK(a.subimage_count == b.subimage_count);
  CHECK(a.subimage_name == b.subimage_name);
  CHECK(a.layer == b.layer);
  CHECK(a.layers == b.layers);
  CHECK(a.miplevel_count == b.miplevel_count);
  CHECK(a.tiled == b.tiled);
  CHECK(a.tile_width == b.tile_width);
  CHECK(a.tile_height == b.tile_height);
  CHECK(a.texture_format == b.texture_format);
  CHECK(a.color_space == b.color_space);
  CHECK(a.chromaticities == b.chromaticities);
  CHECK(a.channel_mapping == b.channel_mapping);
  CHECK(a.channel_model == b.channel_model);
  CHECK(a.integer_divisor == b.integer_divisor);
  CHECK(a.orientation == b.orientation);
  CHECK(a.linear_unstated_primaries == b.linear_unstated_primaries);
  CHECK(a.value_divisor == b.value_divisor);
  CHECK(a.chromaticities_source == b.chromaticities_source);
  CHECK(a.warnings == b.warnings);
  CHECK(a.notes == b.notes);
}

// Opens `path` with both decoders and requires identical headers, strip heights and bits.
// Returns the decoder the automatic choice used.
std::string check_decoders_agree(const std::string& path, const ReadOptions& base = {}) {
  INFO(path);
  ReadOptions native = base;
  native.decoder = Decoder::automatic;
  ReadOptions oiio = base;
  oiio.decoder = Decoder::openimageio;
  ImageReader a(path, native);
  ImageReader b(path, oiio);
  CHECK(b.header().decoder == "openimageio");
  check_same_header(a.header(), b.header());
  CHECK(a.strip_rows() == b.strip_rows());
  const std::vector<float> va = read_all(a);
  const std::vector<float> vb = read_all(b);
  REQUIRE(va.size() == vb.size());
  // Bitwise: the decoders must agree exactly, NaN payloads and signed zeros included.
  CHECK(std::memcmp(va.data(), vb.data(), va.size() * sizeof(float)) == 0);
  return a.header().decoder;
}

// Pseudo-random half-representable and general float values, including 0, negatives and
// large magnitudes, so that every compression sees varied data.
std::vector<float> test_values(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-4.0f, 60000.0f);
  std::vector<float> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = (i % 7 == 0) ? 0.0f : u(rng);
  return v;
}

struct ExrPart {
  std::string name;  // empty: no name attribute (single-part files only)
  int width = 37;
  int height = 29;
  int x0 = 0;  // data window origin
  int y0 = 0;
  std::vector<std::string> channels{"R", "G", "B"};
  Imf::PixelType type = Imf::HALF;
  Imf::Compression compression = Imf::ZIP_COMPRESSION;
  int tile = 0;  // 0: scanlines
  bool mipmap = false;
  int envmap = -1;  // -1: none, else Imf::Envmap
  bool chromaticities = false;
};

void write_exr(const std::string& path, const std::vector<ExrPart>& parts) {
  std::vector<Imf::Header> headers;
  for (const ExrPart& p : parts) {
    Imf::Header h(Imath::Box2i({p.x0, p.y0}, {p.x0 + p.width - 1, p.y0 + p.height - 1}),
                  Imath::Box2i({p.x0, p.y0}, {p.x0 + p.width - 1, p.y0 + p.height - 1}), 1.0f,
                  Imath::V2f(0, 0), 1.0f, Imf::INCREASING_Y, p.compression);
    for (const std::string& c : p.channels) h.channels().insert(c, Imf::Channel(p.type));
    if (!p.name.empty()) h.setName(p.name);
    h.setType(p.tile > 0 ? Imf::TILEDIMAGE : Imf::SCANLINEIMAGE);
    if (p.tile > 0) {
      h.setTileDescription(Imf::TileDescription(
          static_cast<unsigned>(p.tile), static_cast<unsigned>(p.tile),
          p.mipmap ? Imf::MIPMAP_LEVELS : Imf::ONE_LEVEL));
    }
    if (p.envmap >= 0) Imf::addEnvmap(h, static_cast<Imf::Envmap>(p.envmap));
    if (p.chromaticities) {
      Imf::addChromaticities(h, Imf::Chromaticities({0.7347f, 0.2653f}, {0.0f, 1.0f},
                                                    {0.0001f, -0.077f}, {0.32168f, 0.33767f}));
    }
    headers.push_back(h);
  }
  Imf::MultiPartOutputFile file(path.c_str(), headers.data(), static_cast<int>(headers.size()));
  for (std::size_t k = 0; k < parts.size(); ++k) {
    const ExrPart& p = parts[k];
    const std::size_t nch = p.channels.size();
    auto fill = [&](int w, int h, unsigned seed) {
      std::vector<float> v = test_values(static_cast<std::size_t>(w * h) * nch, seed);
      if (p.type == Imf::UINT) {
        for (float& x : v) x = std::max(0.0f, x);
      }
      return v;
    };
    // The pixels in the file's own type (OpenEXR writes no conversions).
    struct Pixels {
      std::vector<float> f;
      std::vector<half> hf;
      std::vector<std::uint32_t> u;
    };
    auto frame = [&](const std::vector<float>& v, Pixels& px, int w, int h) {
      Imf::FrameBuffer fb;
      char* base = nullptr;
      std::size_t size = 0;
      if (p.type == Imf::UINT) {
        for (const float x : v) px.u.push_back(static_cast<std::uint32_t>(x));
        base = reinterpret_cast<char*>(px.u.data());
        size = sizeof(std::uint32_t);
      } else if (p.type == Imf::HALF) {
        for (const float x : v) px.hf.push_back(half(x));
        base = reinterpret_cast<char*>(px.hf.data());
        size = sizeof(half);
      } else {
        px.f = v;
        base = reinterpret_cast<char*>(px.f.data());
        size = sizeof(float);
      }
      for (std::size_t c = 0; c < nch; ++c) {
        fb.insert(p.channels[c],
                  Imf::Slice::Make(p.type, base + c * size, Imath::V2i(p.x0, p.y0), w, h,
                                   nch * size, static_cast<std::size_t>(w) * nch * size));
      }
      return fb;
    };
    if (p.tile > 0) {
      Imf::TiledOutputPart out(file, static_cast<int>(k));
      for (int level = 0; level < out.numLevels(); ++level) {
        const int w = out.levelWidth(level), h = out.levelHeight(level);
        const std::vector<float> v = fill(w, h, static_cast<unsigned>(17 * k + level));
        Pixels px;
        out.setFrameBuffer(frame(v, px, w, h));
        out.writeTiles(0, out.numXTiles(level) - 1, 0, out.numYTiles(level) - 1, level);
      }
    } else {
      Imf::OutputPart out(file, static_cast<int>(k));
      const std::vector<float> v = fill(p.width, p.height, static_cast<unsigned>(17 * k));
      Pixels px;
      out.setFrameBuffer(frame(v, px, p.width, p.height));
      out.writePixels(p.height);
    }
  }
}

// Flat scanlines: 4 bytes per texel.
std::vector<std::uint8_t> flat_pixels(int w, int h, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<std::uint8_t> v(static_cast<std::size_t>(4 * w * h));
  for (std::size_t i = 0; i < v.size(); ++i) {
    v[i] = static_cast<std::uint8_t>(i % 4 == 3 ? 100 + rng() % 60 : rng() % 256);
    if (i % 4 == 3 && i % 11 == 3) v[i] = 0;  // exponent 0: black texels
  }
  return v;
}

// New-style run-length scanlines: each component as a run of `run` equal bytes followed by
// literals, so both packet kinds are exercised.
std::vector<std::uint8_t> rle_pixels(int w, int h, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<std::uint8_t> out;
  for (int y = 0; y < h; ++y) {
    out.insert(out.end(), {2, 2, static_cast<std::uint8_t>(w >> 8), static_cast<std::uint8_t>(w & 255)});
    for (int c = 0; c < 4; ++c) {
      int x = 0;
      while (x < w) {
        const int run = std::min(w - x, 3 + static_cast<int>(rng() % 60));
        const auto value = static_cast<std::uint8_t>(c == 3 ? 120 + rng() % 20 : rng() % 256);
        out.push_back(static_cast<std::uint8_t>(128 + std::min(run, 127)));
        out.push_back(value);
        x += std::min(run, 127);
        const int lit = std::min(w - x, 1 + static_cast<int>(rng() % 90));
        if (lit <= 0) continue;
        out.push_back(static_cast<std::uint8_t>(lit));
        for (int i = 0; i < lit; ++i) {
          out.push_back(static_cast<std::uint8_t>(c == 3 ? 110 + rng() % 40 : rng() % 256));
        }
        x += lit;
      }
    }
  }
  return out;
}

}  // namespace

TEST_CASE("native decoders agree with OpenImageIO on every real map", "[io][decoder][hdri]") {
  const t::RealMaps real = t::real_maps();
  for (const t::RealMap& m : real.maps) {
    const std::string ext = m.path.extension().string();
    // Every real map is one the native decoders handle themselves.
    INFO(m.name);
    CHECK(check_decoders_agree(m.path.string()) == (ext == ".exr" ? "openexr" : "rgbe"));
  }
  // The bundled set holds 5 maps (data/hdri/README.md), the shared folder 50 or more (see
  // its README); fewer means the walk went wrong, not that there was nothing to compare.
  CHECK(real.maps.size() >= (real.shared ? 50u : 5u));
}

TEST_CASE("native EXR decoder agrees with OpenImageIO on every compression and pixel type",
          "[io][decoder]") {
  t::TempDir dir;
  const std::vector<Imf::Compression> compressions{
      Imf::NO_COMPRESSION,  Imf::RLE_COMPRESSION, Imf::ZIPS_COMPRESSION, Imf::ZIP_COMPRESSION,
      Imf::PIZ_COMPRESSION, Imf::PXR24_COMPRESSION, Imf::B44_COMPRESSION, Imf::B44A_COMPRESSION,
      Imf::DWAA_COMPRESSION, Imf::DWAB_COMPRESSION};
  int n = 0;
  for (const Imf::Compression c : compressions) {
    for (const Imf::PixelType type : {Imf::HALF, Imf::FLOAT, Imf::UINT}) {
      ExrPart p;
      p.compression = c;
      p.type = type;
      p.height = 300;  // more than one DWAB chunk (256 rows) and several strips
      const std::string path = dir.file("c" + std::to_string(n++) + ".exr");
      write_exr(path, {p});
      // UINT channels are left to OpenImageIO (it normalises them).
      CHECK(check_decoders_agree(path) == (type == Imf::UINT ? "openimageio" : "openexr"));
    }
  }
}

TEST_CASE("native EXR decoder agrees with OpenImageIO on channels, parts, tiles and attributes",
          "[io][decoder]") {
  t::TempDir dir;
  std::vector<std::vector<ExrPart>> files;
  ExrPart p;
  p.channels = {"Z", "B", "diffuse.G", "A", "diffuse.R", "Y", "diffuse.B", "foo", "r", "alpha"};
  files.push_back({p});
  p = ExrPart{};
  p.channels = {"Y"};
  files.push_back({p});
  p.channels = {"Y", "RY", "BY"};
  files.push_back({p});
  p.channels = {"L", "M", "S"};  // no R, G, B: the first three colour channels, with a warning
  files.push_back({p});
  p.channels = {"a.R", "a.G", "a.B", "b.R", "b.G", "b.B"};  // several layers: refused by both
  files.push_back({p});
  p = ExrPart{};
  p.x0 = -5;
  p.y0 = 7;
  p.chromaticities = true;
  files.push_back({p});
  p = ExrPart{};
  p.tile = 16;
  files.push_back({p});
  p.mipmap = true;
  files.push_back({p});
  p.envmap = Imf::ENVMAP_LATLONG;
  p.width = 64;
  p.height = 32;
  files.push_back({p});
  p = ExrPart{};
  p.envmap = Imf::ENVMAP_CUBE;
  p.width = 16;
  p.height = 96;
  files.push_back({p});
  p.tile = 8;
  files.push_back({p});
  ExrPart q;
  q.name = "beauty";
  ExrPart r;
  r.name = "diffuse";
  r.tile = 8;
  r.channels = {"B", "G", "R"};
  files.push_back({q, r});

  for (std::size_t k = 0; k < files.size(); ++k) {
    const std::string path = dir.file("v" + std::to_string(k) + ".exr");
    write_exr(path, files[k]);
    INFO(path);
    bool native_threw = false, oiio_threw = false;
    try {
      const std::string decoder = check_decoders_agree(path);
      CHECK(decoder == "openexr");
    } catch (const shbake::Error& e) {
      // Both decoders must refuse the same files (e.g. the two-layer one).
      native_threw = true;
      ReadOptions o;
      o.decoder = Decoder::openimageio;
      try {
        ImageReader b(path, o);
      } catch (const shbake::Error& e2) {
        oiio_threw = true;
        CHECK(e.kind() == e2.kind());
        CHECK(std::string(e.what()) == std::string(e2.what()));
      }
    }
    CHECK(native_threw == oiio_threw);
  }
  // Parts chosen by index and by --layer name.
  const std::string two = dir.file("v" + std::to_string(files.size() - 1) + ".exr");
  ReadOptions by_index;
  by_index.subimage = 1;
  CHECK(check_decoders_agree(two, by_index) == "openexr");
  ReadOptions by_name;
  by_name.layer = "diffuse";
  CHECK(check_decoders_agree(two, by_name) == "openexr");
}

TEST_CASE("native RGBE decoder agrees with OpenImageIO on scanline encodings and headers",
          "[io][decoder]") {
  t::TempDir dir;
  struct Case {
    std::vector<std::string> header;
    int w, h;
    bool rle;
    std::string decoder;
  };
  const std::vector<Case> cases{
      {{"FORMAT=32-bit_rle_rgbe"}, 300, 20, true, "rgbe"},
      {{"FORMAT=32-bit_rle_rgbe"}, 300, 20, false, "rgbe"},  // flat rows of an RLE-able width
      {{"FORMAT=32-bit_rle_rgbe"}, 5, 9, false, "rgbe"},     // narrower than 8: always flat
      {{"# comment", "GAMMA=1", "PRIMARIES=0 0 0 0 0 0 0 0", "FORMAT=32-bit_rle_rgbe"}, 64, 8,
       true, "rgbe"},
      {{"FORMAT=32-bit_rle_rgbe", "EXPOSURE=          2.0000000000000"}, 9, 3, true, "rgbe"},
      // Left to OpenImageIO by the native reader (it reports a colour space "Gamma0.45").
      {{"FORMAT=32-bit_rle_rgbe", "GAMMA=2.2"}, 16, 4, true, "openimageio"},
  };
  int n = 0;
  for (const Case& c : cases) {
    const std::string path = dir.file("r" + std::to_string(n++) + ".hdr");
    write_rgbe(path, c.header, "-Y " + std::to_string(c.h) + " +X " + std::to_string(c.w),
               c.rle ? rle_pixels(c.w, c.h, 7u + static_cast<unsigned>(n))
                     : flat_pixels(c.w, c.h, 7u + static_cast<unsigned>(n)));
    CHECK(check_decoders_agree(path) == c.decoder);
  }
  // Other orientations (all 8: image_inputs_test.cpp): decoded natively, and both
  // decoders turn the rows the same way, run-length scanlines included.
  for (const char* resolution : {"+Y 4 +X 300", "+X 4 +Y 300", "-X 4 -Y 300"}) {
    const std::string path = dir.file(std::string("o") + std::to_string(n++) + ".hdr");
    write_rgbe(path, {"FORMAT=32-bit_rle_rgbe"}, resolution, rle_pixels(300, 4, 3));
    CHECK(check_decoders_agree(path) == "rgbe");
  }
}

TEST_CASE("Radiance EXPOSURE and COLORCORR lines are divided out by both decoders",
          "[io][decoder]") {
  // The same texels with and without the lines: the values read with them must be the
  // values read without, divided by the product (in double, rounded once to float). The
  // mantissa exponents of rle_pixels (120..139) keep every value a normal float, so a
  // division by a power of two is exact and the expectation v / 2 holds bit for bit.
  t::TempDir dir;
  struct Case {
    std::vector<std::string> lines;
    std::array<double, 3> divisor;
  };
  const std::vector<Case> cases{
      {{"EXPOSURE=2"}, {2, 2, 2}},
      {{"EXPOSURE= 2.0000000000000"}, {2, 2, 2}},
      {{"EXPOSURE=2", "EXPOSURE=4"}, {8, 8, 8}},  // cumulative: the product
      {{"COLORCORR=1 2 4"}, {1, 2, 4}},
      {{"EXPOSURE=0.5", "COLORCORR= 2 4 8"}, {1, 2, 4}},
      {{"EXPOSURE=3"}, {3, 3, 3}},  // not a power of two: rounded once from double
      {{"EXPOSURE=2", "EXPOSURE=0.5"}, {1, 1, 1}},  // a product of 1 changes nothing
  };
  int n = 0;
  for (const std::string gamma : {"", "GAMMA=2.2"}) {  // native, and left to OpenImageIO
    for (const Case& c : cases) {
      std::vector<std::string> plain{"FORMAT=32-bit_rle_rgbe"};
      if (!gamma.empty()) plain.push_back(gamma);
      std::vector<std::string> scaled = plain;
      scaled.insert(scaled.end(), c.lines.begin(), c.lines.end());
      const std::string a = dir.file("p" + std::to_string(n) + ".hdr");
      const std::string b = dir.file("s" + std::to_string(n++) + ".hdr");
      write_rgbe(a, plain, "-Y 6 +X 40", rle_pixels(40, 6, 11));
      write_rgbe(b, scaled, "-Y 6 +X 40", rle_pixels(40, 6, 11));
      INFO(b << " " << gamma << " " << c.lines.front());
      CHECK(check_decoders_agree(b) == (gamma.empty() ? "rgbe" : "openimageio"));
      for (const Decoder d : {Decoder::automatic, Decoder::openimageio}) {
        ReadOptions o;
        o.decoder = d;
        ImageReader ra(a, o);
        ImageReader rb(b, o);
        CHECK(rb.header().value_divisor == c.divisor);
        const bool one = c.divisor == std::array<double, 3>{1, 1, 1};
        CHECK(rb.header().notes.size() == ra.header().notes.size() + (one ? 0 : 1));
        if (!one) CHECK_THAT(rb.header().notes.back(), Catch::Contains("divided by"));
        const std::vector<float> va = read_all(ra);
        const std::vector<float> vb = read_all(rb);
        REQUIRE(va.size() == vb.size());
        std::size_t wrong = 0, halved = 0;
        for (std::size_t i = 0; i < va.size(); ++i) {
          const auto expected = static_cast<float>(double{va[i]} / c.divisor[i % 3]);
          if (std::memcmp(&vb[i], &expected, sizeof(float)) != 0) ++wrong;
          if (c.divisor[0] == 2 && c.divisor[2] == 2 && vb[i] != va[i] / 2) ++halved;
        }
        CHECK(wrong == 0);
        CHECK(halved == 0);
      }
    }
  }
}

TEST_CASE("native decoders fail on truncated files as OpenImageIO does", "[io][decoder]") {
  t::TempDir dir;
  const std::string exr = dir.file("full.exr");
  ExrPart p;
  p.height = 200;
  write_exr(exr, {p});
  const std::string hdr = dir.file("full.hdr");
  write_rgbe(hdr, {"FORMAT=32-bit_rle_rgbe"}, "-Y 50 +X 300", rle_pixels(300, 50, 5));
  for (const std::string& full : {exr, hdr}) {
    const auto size = fs::file_size(full);
    for (const double keep : {0.2, 0.6, 0.95}) {
      const std::string cut = full + ".cut" + std::to_string(static_cast<int>(keep * 100));
      fs::copy_file(full, cut);
      fs::resize_file(cut, static_cast<std::uintmax_t>(static_cast<double>(size) * keep));
      INFO(cut);
      for (const Decoder d : {Decoder::automatic, Decoder::openimageio}) {
        ReadOptions o;
        o.decoder = d;
        // Either the header or a strip of rows fails, always as invalid input.
        try {
          ImageReader r(cut, o);
          read_all(r);
          FAIL("a truncated file was read completely");
        } catch (const shbake::Error& e) {
          CHECK(e.kind() == shbake::ErrorKind::invalid_input);
          CHECK(std::string(e.what()).find(cut) == 0);
        }
      }
    }
  }
}

}  // namespace t_unit_io_image_decoder_test
