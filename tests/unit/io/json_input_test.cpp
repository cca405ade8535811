// SPDX-License-Identifier: MIT
// The bounds every JSON reader keeps (io/json_limits.h), linear-time keys and the UTF-8
// byte-order mark, for each reader: coefficient and irradiance files, manifests, rotation
// lists and bake records.
#include <catch2/catch.hpp>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <fcntl.h>
#include <unistd.h>

#include "core/error.h"
#include "io/bake_record.h"
#include "io/coeff_json.h"
#include "io/files.h"
#include "io/irradiance_json.h"
#include "io/json_input.h"
#include "io/manifest_json.h"
#include "io/rotation_table_io.h"
#include "support/maps.h"
#include "support/temp_dir.h"

namespace t_unit_io_json_input_test {

namespace io = shbake::io;
namespace t = shbake::test;
using shbake::Error;
using shbake::ErrorKind;

namespace {

std::string coefficient_text() {
  io::CoeffDocument doc;
  doc.coeffs = shbake::sh::ShCoeffs(1, 3);
  for (int i = 0; i < doc.coeffs.size(); ++i) doc.coeffs(i, 0) = 0.25 * i;
  return io::format_coeff_json(doc);
}

std::string irradiance_text() {
  io::IrradianceDocument doc;
  doc.coeffs = shbake::sh::ShCoeffs(1, 3);
  doc.window.weights = {1, 1};
  doc.window.rms_change = {0, 0, 0};
  return io::format_irradiance_json(doc);
}

const char* kManifest = R"({"format": "shbake.manifest", "schema_version": 1, "output": "out",
                            "environments": [{"name": "sky", "path": "sky.exr"}]})";
const char* kRotationList = R"({"format": "shbake.rotation-list", "schema_version": 1,
                                "rotations": [{"name": "a", "rotation": "quat:1,0,0,0"}]})";

std::string record_text() {
  io::BakeRecord r;
  r.output = "sky.radiance.json";
  r.output_sha256 = std::string(64, 'a');
  r.options_sha256 = std::string(64, 'c');
  r.tool_version = "0.1.0";
  return io::format_bake_record(r);
}

// `text` (a JSON object) with `member` added as its first member.
std::string with_member(const std::string& text, const std::string& member) {
  const auto brace = text.find('{');
  REQUIRE(brace != std::string::npos);
  return text.substr(0, brace + 1) + member + "," + text.substr(brace + 1);
}

struct Reader {
  std::string what;
  std::string text;  ///< a valid document
  std::function<void(const std::string&)> parse;
};

std::vector<Reader> readers() {
  return {
      {"coefficient file", coefficient_text(), [](const std::string& s) { io::parse_coeff_json(s, "in.json"); }},
      {"irradiance file", irradiance_text(), [](const std::string& s) { io::parse_irradiance_json(s, "in.json"); }},
      {"manifest", kManifest, [](const std::string& s) { io::parse_manifest(s, "in.json"); }},
      {"rotation list", kRotationList, [](const std::string& s) { io::parse_rotation_list(s, "in.json"); }},
  };
}

std::string nested(std::size_t depth) { return std::string(depth, '[') + std::string(depth, ']'); }

}  // namespace

TEST_CASE("every JSON reader refuses nesting deeper than 64 levels, naming the file and the limit",
          "[io][json][limits]") {
  // 100,000 levels: a 200 KB file whose tree, once built, overflows the stack when copied.
  for (const Reader& r : readers()) {
    INFO(r.what);
    const std::string deep = with_member(r.text, "\"extra\": " + nested(100'000));
    try {
      r.parse(deep);
      FAIL("accepted");
    } catch (const Error& e) {
      CHECK(e.kind() == ErrorKind::invalid_input);
      CHECK_THAT(e.what(), Catch::StartsWith("in.json: reading ") &&
                               Catch::Contains("nesting deeper than the limit of 64 levels for a JSON input"));
    }
  }
  CHECK(!io::parse_bake_record(with_member(record_text(), "\"extra\": " + nested(100'000))));
  CHECK(!io::is_irradiance_json(with_member(irradiance_text(), "\"extra\": " + nested(100'000))));
}

TEST_CASE("JSON nesting: 64 levels are read, 65 are not, and 5 million open brackets fail at once",
          "[io][json][limits]") {
  const io::JsonSource source{"in.json", "reading"};
  CHECK(io::parse_json_input(nested(64), source).is_array());
  CHECK_THROWS_WITH(io::parse_json_input(nested(65), source),
                    "in.json: reading: nesting deeper than the limit of 64 levels for a JSON input");
  // Objects count as levels too: {"a": ... } 64 deep.
  std::string objects;
  for (int k = 0; k < 64; ++k) objects += "{\"a\":";
  objects += "0" + std::string(64, '}');
  CHECK(io::parse_json_input(objects, source).is_object());
  CHECK_THROWS_WITH(io::parse_json_input("[" + objects + "]", source), Catch::Contains("nesting deeper"));
  // Unterminated: refused for its depth (before the end is reached), not built.
  CHECK_THROWS_WITH(io::parse_json_input(std::string(5'000'000, '['), source), Catch::Contains("nesting deeper"));
}

TEST_CASE("JSON inputs hold at most a million values, and coefficient rows read as a stream do not count",
          "[io][json][limits]") {
  const io::JsonSource source{"in.json", "reading"};
  auto zeros = [](std::size_t n) {
    std::string s = "[";
    for (std::size_t k = 0; k < n; ++k) s += k ? ",0" : "0";
    return s + "]";
  };
  // The array and its elements: 1,000,000 values are read, 1,000,001 are not.
  CHECK(io::parse_json_input(zeros(999'999), source).size() == 999'999);
  CHECK_THROWS_WITH(io::parse_json_input(zeros(1'000'000), source),
                    "in.json: reading: more than the limit of 1000000 values for a JSON input");
  CHECK_THROWS_WITH(io::parse_manifest(with_member(kManifest, "\"x\": " + zeros(1'000'000)), "m.json"),
                    Catch::StartsWith("m.json: reading the manifest: more than the limit"));
  // lmax 1000 with one channel: 1,002,001 rows of one number each, 2 million values as a tree.
  io::CoeffDocument doc;
  doc.channels = {"Y"};
  doc.coeffs = shbake::sh::ShCoeffs(1000, 1);
  for (int i = 0; i < doc.coeffs.size(); ++i) doc.coeffs(i, 0) = 1.0 / (1 + i);
  const io::CoeffDocument back = io::parse_coeff_json(io::format_coeff_json(doc), "big.json");
  CHECK(back.coeffs == doc.coeffs);
}

TEST_CASE("JSON objects of many keys parse in n log n", "[io][json][limits]") {
  // 200,000 keys in an extra member: the ordered tree outputs are built in inserts each key
  // by a linear search (68 s for this file); the input tree takes about 0.2 s. 10 s only
  // separates the two behaviours, it measures nothing.
  std::string keys = "\"extra\": {";
  for (int k = 0; k < 200'000; ++k) keys += (k ? ",\"k" : "\"k") + std::to_string(k) + "\":0";
  keys += "}";
  const std::string text = with_member(coefficient_text(), keys);
  const auto start = std::chrono::steady_clock::now();
  const io::CoeffDocument doc = io::parse_coeff_json(text, "keys.json");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  CHECK(doc.coeffs.lmax() == 1);
  CHECK(seconds < 10.0);
}

TEST_CASE("a JSON input above 1 GiB is refused from its size, before it is read", "[io][json][limits]") {
  t::TempDir dir;
  const std::string path = dir.file("huge.json");
  // A sparse file: no disk space, and reading it would take a gigabyte of memory.
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  REQUIRE(fd >= 0);
  REQUIRE(::ftruncate(fd, static_cast<off_t>(io::kJsonMaxBytes + 1)) == 0);
  ::close(fd);
  try {
    io::read_json_file({path, "reading the manifest"});
    FAIL("read");
  } catch (const Error& e) {
    CHECK(e.kind() == ErrorKind::invalid_input);
    CHECK(std::string(e.what()) == path + ": reading the manifest: 1073741825 bytes, more than the limit of "
                                          "1073741824 (1 GiB) for a JSON input");
  }
  const std::string small = dir.file("small.json");
  t::write_bytes(small, kManifest);
  CHECK(io::read_json_file({small, "reading the manifest"}) == kManifest);
}

TEST_CASE("every JSON reader and the JSON sniffer accept a leading UTF-8 byte-order mark", "[io][json]") {
  const std::string bom = "\xEF\xBB\xBF";
  for (const Reader& r : readers()) {
    INFO(r.what);
    CHECK_NOTHROW(r.parse(bom + r.text));
  }
  CHECK(io::parse_bake_record(bom + record_text()));
  CHECK(io::is_irradiance_json(bom + irradiance_text()));
  t::TempDir dir;
  const std::string path = dir.file("bom.json");
  t::write_bytes(path, bom + coefficient_text());
  CHECK(io::file_looks_like_json(path));
  t::write_bytes(path, bom + " \n{}");
  CHECK(io::file_looks_like_json(path));
  // A BOM followed by something else is still not JSON; a lone BOM neither.
  t::write_bytes(path, bom + "#?RADIANCE");
  CHECK(!io::file_looks_like_json(path));
  t::write_bytes(path, bom);
  CHECK(!io::file_looks_like_json(path));
  t::write_bytes(path, "\xEF\xBB{");
  CHECK(!io::file_looks_like_json(path));
}

TEST_CASE("int64_value reads integers that fit int64 and no others", "[io][json]") {
  using shbake::io::InputJson;
  using shbake::io::int64_value;
  CHECK(int64_value(InputJson::parse("9223372036854775807")) == std::numeric_limits<std::int64_t>::max());
  CHECK(int64_value(InputJson::parse("-9223372036854775808")) == std::numeric_limits<std::int64_t>::min());
  CHECK(int64_value(InputJson::parse("2")) == 2);
  // 2^63 and 2^64 - 1 are stored unsigned; a signed conversion would give -2^63 and -1.
  CHECK_FALSE(int64_value(InputJson::parse("9223372036854775808")));
  CHECK_FALSE(int64_value(InputJson::parse("18446744073709551615")));
  CHECK(InputJson::parse("9223372036854775808").dump() == "9223372036854775808");
  CHECK_FALSE(int64_value(InputJson::parse("2.0")));
  CHECK_FALSE(int64_value(InputJson::parse("\"2\"")));
}

}  // namespace t_unit_io_json_input_test
