// SPDX-License-Identifier: MIT
// io::check_exr_attribute_sizes: accepts every real and generated OpenEXR file (single- and
// multi-part, scanline and tiled), refuses an attribute whose declared size exceeds the
// file (found by patching the size field of the standard "compression" attribute, located
// by its bytes, not by the scanner), and leaves other damage to OpenEXR. The fuzzing input
// that found the problem (an attribute declaring 1.6 GB in a 345-byte file) is refused
// before OpenEXR allocates anything, and so are later ones that a walk skipping every
// value by its declared size let through (the sizes OpenEXR allocated are asserted).
#include <catch2/catch.hpp>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfMultiPartOutputFile.h>
#include <ImfOutputPart.h>
#include <ImfPartType.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/error.h"
#include "io/exr_header_scan.h"
#include "io/image_reader.h"
#include "support/hdri.h"
#include "support/maps.h"
#include "support/run.h"  // source_dir
#include "support/temp_dir.h"

namespace t_unit_io_exr_header_scan_test {

namespace fs = std::filesystem;
namespace t = shbake::test;
using shbake::io::check_exr_attribute_sizes;

namespace {

// Two scanline parts of 2 x 1 float R texels, written with OpenEXR itself.
void write_two_parts(const std::string& path) {
  std::vector<Imf::Header> headers;
  for (const char* name : {"left", "right"}) {
    Imf::Header h(2, 1);
    h.channels().insert("R", Imf::Channel(Imf::FLOAT));
    h.setName(name);
    h.setType(Imf::SCANLINEIMAGE);
    headers.push_back(h);
  }
  Imf::MultiPartOutputFile file(path.c_str(), headers.data(), 2);
  for (int k = 0; k < 2; ++k) {
    std::vector<float> r{1.0f, 2.0f};
    Imf::FrameBuffer fb;
    fb.insert("R", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(r.data()), sizeof(float), 2 * sizeof(float)));
    Imf::OutputPart part(file, k);
    part.setFrameBuffer(fb);
    part.writePixels(1);
  }
}

// Offsets just past each "compression\0compression\0" (attribute name and type): where the
// attribute's 4-byte size field starts, once per header.
std::vector<std::size_t> compression_size_fields(const std::string& bytes) {
  const std::string key("compression\0compression\0", 24);
  std::vector<std::size_t> at;
  for (std::size_t p = bytes.find(key); p != std::string::npos; p = bytes.find(key, p + 1)) {
    at.push_back(p + key.size());
  }
  return at;
}

void patch_u32(std::string& bytes, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) bytes[at + static_cast<std::size_t>(i)] = static_cast<char>((v >> (8 * i)) & 0xFF);
}

std::string error_of(const std::string& path) {
  try {
    check_exr_attribute_sizes(path);
  } catch (const shbake::Error& e) {
    CHECK(e.kind() == shbake::ErrorKind::invalid_input);
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("the EXR attribute-size check accepts every real and generated OpenEXR file", "[io][exr]") {
  t::TempDir dir;
  t::write_image(dir.file("scan.exr"), 8, 4, std::vector<float>(8 * 4 * 3, 0.5f));
  t::WriteOptions tiled;
  tiled.tile = 4;
  t::write_image(dir.file("tiled.exr"), 8, 4, std::vector<float>(8 * 4 * 3, 0.5f), tiled);
  write_two_parts(dir.file("parts.exr"));
  for (const char* f : {"scan.exr", "tiled.exr", "parts.exr"}) {
    INFO(f);
    CHECK(error_of(dir.file(f)).empty());
  }
  int checked = 0;
  for (const t::RealMap& m : t::real_maps().maps) {
    if (m.path.extension() != ".exr") continue;
    INFO(m.path.string());
    CHECK(error_of(m.path.string()).empty());
    ++checked;
  }
  CHECK(checked > 0);
}

TEST_CASE("an EXR attribute declaring more bytes than the file holds is refused, naming it", "[io][exr]") {
  t::TempDir dir;
  write_two_parts(dir.file("parts.exr"));
  const std::string good = t::read_bytes(dir.file("parts.exr"));
  const std::vector<std::size_t> fields = compression_size_fields(good);
  REQUIRE(fields.size() == 2);  // one per header
  struct Case {
    std::size_t header;
    std::uint32_t size;
    std::string declared;
  };
  for (const Case& c : {Case{0, 0x7FFFFFFFu, "2147483647"}, Case{1, 0x7FFFFFFFu, "2147483647"},
                        Case{1, 0xFFFFFFFFu, "-1"}, Case{0, static_cast<std::uint32_t>(good.size()), std::to_string(good.size())}}) {
    INFO("header " << c.header << " size " << c.declared);
    std::string bad = good;
    patch_u32(bad, fields[c.header], c.size);
    t::write_bytes(dir.file("bad.exr"), bad);
    CHECK_THAT(error_of(dir.file("bad.exr")),
               Catch::StartsWith(dir.file("bad.exr") + ": reading header: not a readable OpenEXR file") &&
                   Catch::Contains("attribute 'compression' of header " + std::to_string(c.header) +
                                   " declares " + c.declared + " bytes"));
  }
  // A file cut inside a header is not this check's to refuse: OpenEXR reports it.
  t::write_bytes(dir.file("cut.exr"), good.substr(0, fields[1] - 5));
  CHECK(error_of(dir.file("cut.exr")).empty());
  CHECK_THROWS_AS(shbake::io::ImageReader(dir.file("cut.exr"), {}), shbake::Error);
}

TEST_CASE("the fuzzing input with a 1.6 GB attribute in 345 bytes is refused before OpenEXR reads it", "[io][exr]") {
  // fuzz/regressions/fuzz_image/: OpenEXR would allocate the declared size first (1.6 GB of
  // address space; seconds and 200 MB of shadow memory under AddressSanitizer), then fail
  // with "Early end of file"; the check's message shows that it refused the file first.
  const std::string path = t::source_dir() + "/fuzz/regressions/fuzz_image/exr-attribute-declares-1.6GB";
  REQUIRE(fs::file_size(path) == 345);
  try {
    shbake::io::ImageReader reader(path, {});
    FAIL("the file was accepted");
  } catch (const shbake::Error& e) {
    CHECK(e.kind() == shbake::ErrorKind::invalid_input);
    CHECK_THAT(std::string(e.what()), Catch::Contains("attribute 'Software' of header 0 declares 1634692198 bytes"));
  }
}

TEST_CASE("fuzzing inputs that made OpenEXR allocate up to 1.9 GB are refused at that very attribute", "[io][exr]") {
  // fuzz/regressions/fuzz_image/, found by fuzzing (the first by CI). The sizes are libFuzzer's:
  // its malloc limit caught OpenEXR allocating them for an opaque attribute. The scan skipped
  // every value by its declared size; OpenEXR reads a known type's value by the type (a
  // channel list to its empty name, a box2i as 16 bytes), so the two walks parted and
  // OpenEXR reached a size field the scan never saw. Finding the same field shows that the
  // scan now walks as OpenEXR does.
  struct Case {
    std::string file;
    std::string declared;
  };
  for (const Case& c : {Case{"exr-walk-declares-1.9GB", "1868759040"}, Case{"exr-walk-declares-1GB", "1006632960"},
                        Case{"exr-declares-402MB", "402718464"}, Case{"exr-declares-1.8GB", "1818361856"}}) {
    INFO(c.file);
    const std::string path = t::source_dir() + "/fuzz/regressions/fuzz_image/" + c.file;
    REQUIRE(fs::file_size(path) < 1024);
    try {
      shbake::io::ImageReader reader(path, {});
      FAIL("the file was accepted");
    } catch (const shbake::Error& e) {
      CHECK(e.kind() == shbake::ErrorKind::invalid_input);
      CHECK_THAT(std::string(e.what()), Catch::Contains("reading header: not a readable OpenEXR file") &&
                                            Catch::Contains("declares " + c.declared + " bytes"));
    }
  }
}

TEST_CASE("an EXR whose tiles exceed --max-pixels is refused before OpenEXR allocates a tile", "[io][exr]") {
  // fuzz/regressions/fuzz_image/exr-tile-1.6GB, found by fuzzing: a 2x2 image in tiles of
  // 16384 x 16384 (its tiledesc bytes read 9, 16384, 16384: size, x, y), for which OpenEXR
  // allocated 1.6 GB of tile buffers when the file was opened, before --max-pixels.
  const std::string path = t::source_dir() + "/fuzz/regressions/fuzz_image/exr-tile-1.6GB";
  shbake::io::ReadOptions options;
  options.max_pixels = 65536;
  try {
    shbake::io::ImageReader reader(path, options);
    FAIL("the file was accepted");
  } catch (const shbake::Error& e) {
    CHECK(e.kind() == shbake::ErrorKind::limit);
    CHECK_THAT(std::string(e.what()),
               Catch::Contains("tiles of 16384x16384 are 268435456 pixels each, more than --max-pixels 65536"));
  }
  // The same limit as the image's own: a file within it in both respects is not refused.
  CHECK_NOTHROW(check_exr_attribute_sizes(path, std::int64_t{1} << 28));
}

}  // namespace t_unit_io_exr_header_scan_test
