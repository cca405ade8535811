// SPDX-License-Identifier: MIT
// Rotation records in coefficient files and the rotation-table encoding (src/io).
#include <catch2/catch.hpp>

#include <atomic>
#include <csignal>
#include <cstring>

#include "core/cancel.h"
#include "core/error.h"
#include "core/rotation.h"
#include "io/coeff_json.h"
#include "io/rotation_table_io.h"
#include "support/schema.h"

namespace t_unit_io_rotation_io_test {

using namespace shbake;

namespace {

std::uint64_t le(const std::string& bytes, std::size_t at, int n) {
  std::uint64_t v = 0;
  for (int b = n - 1; b >= 0; --b) v = (v << 8) | static_cast<unsigned char>(bytes[at + static_cast<std::size_t>(b)]);
  return v;
}

}  // namespace

TEST_CASE("coefficient files keep frame rotations, the rotation history and the records",
          "[io][json][rotation]") {
  io::CoeffDocument doc;
  doc.coeffs = sh::ShCoeffs(2, 2);
  doc.channels = {"R", "Y"};
  for (int i = 0; i < doc.coeffs.size(); ++i) {
    doc.coeffs(i, 0) = 0.1 * i;
    doc.coeffs(i, 1) = -0.3 * i;
  }
  doc.axes = "x,z,-y";
  const Mat3 q = matrix_from_zyz({0.1, 0.2, 0.3});
  doc.frame_rotation = q * axes_matrix(Axes::parse("-x,y,z"));  // a mirror: left-handed
  doc.rotations.push_back({"zyz-rad:0.1,0.2,0.3", q, "rotate", "zxzxz"});
  doc.rotations.push_back({"axes:-x,y,z", axes_matrix(Axes::parse("-x,y,z")), "rotate", "ivanic-ruedenberg"});
  io::SourceRecord src;
  src.path = "sky.exr";
  src.sha256 = std::string(64, 'b');
  src.width = 8;
  src.height = 4;
  src.layout = "latlong";
  src.layout_source = "flag";
  src.channels = "R,G,B";
  doc.source = src;
  doc.projection = io::ProjectionRecord{32, 12.5, 1, "keep", "zero", 2, ""};
  doc.color_space.input = "lin_rec709";
  doc.color_space.input_source = "format default";
  const std::string text = io::format_coeff_json(doc);
  SHBAKE_CHECK_SCHEMA(text, "sh-coefficients.schema.json");
  CHECK(text.find("\"handedness\": \"left\"") != std::string::npos);
  const io::CoeffDocument back = io::parse_coeff_json(text, "mem.json");
  REQUIRE(back.frame_rotation);
  CHECK(*back.frame_rotation == *doc.frame_rotation);
  REQUIRE(back.rotations.size() == 2);
  CHECK(back.rotations[0].spec == "zyz-rad:0.1,0.2,0.3");
  CHECK(back.rotations[0].matrix == q);
  CHECK(back.rotations[1].method == "ivanic-ruedenberg");
  REQUIRE(back.source);
  CHECK(back.source->sha256 == src.sha256);
  REQUIRE(back.projection);
  CHECK(back.projection->nonfinite_values == 2);
  CHECK(back.projection->method.empty());  // absent, as in files from before the field
  CHECK(io::format_coeff_json(back) == text);  // nothing lost on a round trip

  // A damaged matrix is refused.
  std::string damaged = text;
  const auto at = damaged.find("\"rotation\": [") + 13;
  damaged.replace(at, 1, "9");
  try {
    io::parse_coeff_json(damaged, "bad.json");
    FAIL("accepted");
  } catch (const Error& e) {
    CHECK(e.kind() == ErrorKind::invalid_input);
    CHECK(std::string(e.what()).find("bad.json: reading SH coefficients: convention.frame.rotation") == 0);
  }
}

TEST_CASE("rotation-table sidecar: header, aligned sections, little-endian values",
          "[io][rotation-table]") {
  io::RotationTableDocument doc;
  doc.kind = "x90";
  doc.lmax = 1;
  doc.x90_nonzeros = 2;
  doc.sections.push_back({"x90_row_start", "rows", true, {}, {0, 1, 2, 2, 2}});
  doc.sections.push_back({"x90_value", "values", false, {0.1, -2.5}, {}});
  for (auto precision : {io::TablePrecision::float32, io::TablePrecision::float64}) {
    const io::EncodedTable t = io::encode_rotation_table(doc, precision, "t.bin");
    SHBAKE_CHECK_SCHEMA(t.json, "sh-rotation-table.schema.json");
    const std::string& b = t.sidecar;
    const int bytes = precision == io::TablePrecision::float32 ? 4 : 8;
    CHECK(b.substr(0, 8) == "SHBAKERT");
    CHECK(le(b, 8, 4) == 1);
    CHECK(le(b, 12, 4) == static_cast<std::uint64_t>(bytes));
    CHECK(le(b, 16, 8) == b.size());
    CHECK(le(b, 24, 4) == 2);
    CHECK(b.size() == 128 + 2 * static_cast<std::size_t>(bytes));
    for (std::uint64_t k = 0; k < 5; ++k) CHECK(le(b, 64 + 4 * k, 4) == doc.sections[0].indices[k]);
    for (std::size_t k = 0; k < 2; ++k) {
      const std::uint64_t bits = le(b, 128 + k * static_cast<std::size_t>(bytes), bytes);
      double v = 0;
      if (bytes == 4) {
        float f = 0;
        const auto b32 = static_cast<std::uint32_t>(bits);
        std::memcpy(&f, &b32, 4);
        v = f;
        CHECK(v == static_cast<double>(static_cast<float>(doc.sections[1].values[k])));
      } else {
        std::memcpy(&v, &bits, 8);
        CHECK(v == doc.sections[1].values[k]);
      }
    }
    for (std::size_t k = 84; k < 128; ++k) CHECK(b[k] == '\0');  // padding
  }
}

TEST_CASE("encoding a rotation table stops when asked, and gives the same bytes when not",
          "[io][rotation-table][cancel]") {
  io::RotationTableDocument doc;
  doc.kind = "x90";
  doc.lmax = 1;
  doc.x90_nonzeros = 2;
  doc.sections.push_back({"x90_row_start", "rows", true, {}, {0, 1, 2, 2, 2}});
  doc.sections.push_back({"x90_value", "values", false, {0.1, -2.5}, {}});
  std::atomic<int> flag{SIGTERM};
  const CancelToken stop(flag);
  CHECK_THROWS_AS(io::encode_rotation_table(doc, io::TablePrecision::float64, "t.bin", stop), Cancelled);
  flag = 0;
  const io::EncodedTable a = io::encode_rotation_table(doc, io::TablePrecision::float64, "t.bin", stop);
  const io::EncodedTable b = io::encode_rotation_table(doc, io::TablePrecision::float64, "t.bin");
  CHECK(a.json == b.json);
  CHECK(a.sidecar == b.sidecar);
}

TEST_CASE("rotation lists: accepted forms and refused ones", "[io][rotation-table]") {
  const std::string good = R"({"format": "shbake.rotation-list", "schema_version": 1,
    "rotations": [{"name": "a", "rotation": "quat:1,0,0,0"}, {"name": "b", "rotation": "axes:x,z,-y"}]})";
  SHBAKE_CHECK_SCHEMA(good, "sh-rotation-list.schema.json");
  const auto list = io::parse_rotation_list(good, "list.json");
  REQUIRE(list.size() == 2);
  CHECK(list[1].name == "b");
  CHECK(list[1].rotation == "axes:x,z,-y");
  for (const char* text : {"[]", "{}", R"({"rotations": []})", R"({"rotations": [{"name": "a"}]})",
                           R"({"rotations": [{"rotation": "quat:1,0,0,0"}]})", R"({"format": "x", "rotations": [{"name": "a", "rotation": "quat:1,0,0,0"}]})",
                           R"({"schema_version": 2, "rotations": [{"name": "a", "rotation": "quat:1,0,0,0"}]})", "{"}) {
    INFO(text);
    try {
      io::parse_rotation_list(text, "list.json");
      FAIL("accepted");
    } catch (const Error& e) {
      CHECK(e.kind() == ErrorKind::invalid_input);
      CHECK(std::string(e.what()).find("list.json: reading the rotation list: ") == 0);
    }
  }
}

}  // namespace t_unit_io_rotation_io_test
