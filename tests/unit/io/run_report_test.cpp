// SPDX-License-Identifier: MIT
// The run report: its JSON against formats/report.schema.json, the input records against
// known SHA-256 values, and the peak-memory figure against memory the test itself touches.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <atomic>
#include <csignal>
#include <cstring>
#include <memory>

#include "core/cancel.h"
#include "io/run_report.h"
#include "support/maps.h"
#include "support/schema.h"
#include "support/temp_dir.h"

namespace t_unit_io_run_report_test {

namespace io = shbake::io;
namespace t = shbake::test;

namespace {

// SHA-256("abc"), FIPS 180-4 example B.1.
constexpr const char* kShaAbc = "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad";

io::RunReport sample_report() {
  io::RunReport r;
  r.command = "project";
  r.arguments = {"project", "in.exr", "-o", "out.json", "--lmax", "3"};
  r.options = {{"INPUT", {"in.exr"}}, {"--output", {"out.json"}}, {"--lmax", {"3"}}, {"--flag", {}}};
  r.lmax = 3;
  r.inputs = {{"in.exr", 3, kShaAbc}, {"gone.exr", std::nullopt, ""}};
  r.outputs = {{"out.json", 3, kShaAbc, false}};
  r.depfile = "out.d";
  r.timings = {{"run", 0.25}, {"write", 0.001}, {"total", 0.3}};
  r.peak_memory_bytes = 1 << 20;
  r.warnings = {"in.exr: 3 negative texel values"};
  r.notes = {"in.exr: layout latlong"};
  r.items = {{"project", io::ItemStatus::ok, ""}};
  return r;
}

}  // namespace

TEST_CASE("a run report is schema-valid and holds what it was given", "[io][report]") {
  const std::string text = io::format_run_report(sample_report());
  SHBAKE_CHECK_SCHEMA(text, "report.schema.json");
  const auto j = nlohmann::json::parse(text);
  CHECK(j["format"] == "shbake.report");
  CHECK(j["status"] == "ok");
  CHECK_FALSE(j.contains("error"));
  CHECK(j["lmax"] == 3);
  CHECK(j["options"]["--lmax"] == nlohmann::json::array({"3"}));
  CHECK(j["options"]["--flag"] == nlohmann::json::array());
  CHECK(j["inputs"][0]["sha256"] == kShaAbc);
  CHECK(j["inputs"][1]["size"].is_null());
  CHECK(j["inputs"][1]["sha256"].is_null());
  CHECK(j["outputs"][0]["rewritten"] == false);
  CHECK(j["depfile"] == "out.d");
  CHECK(j["timings"][0]["stage"] == "run");
  CHECK(j["items"][0]["status"] == "ok");
  CHECK_FALSE(j["items"][0].contains("message"));
}

TEST_CASE("a failed run's report carries the error, and the schema insists on it",
          "[io][report]") {
  io::RunReport r = sample_report();
  r.lmax.reset();
  r.depfile.clear();
  r.failure = io::RunFailure{2, "io", "in.exr: cannot open input"};
  r.items = {{"project", io::ItemStatus::failed, "in.exr: cannot open input"}};
  const std::string text = io::format_run_report(r);
  SHBAKE_CHECK_SCHEMA(text, "report.schema.json");
  auto j = nlohmann::json::parse(text);
  CHECK(j["status"] == "failed");
  CHECK(j["error"]["exit_name"] == "io");
  CHECK(j["lmax"].is_null());
  CHECK(j["depfile"].is_null());
  CHECK(j["items"][0]["message"] == "in.exr: cannot open input");

  // The schema is not vacuous: failed without error, or ok with one, is rejected.
  auto no_error = j;
  no_error.erase("error");
  CHECK_FALSE(t::schema_violations(no_error.dump(), "report.schema.json").empty());
  auto ok_with_error = j;
  ok_with_error["status"] = "ok";
  CHECK_FALSE(t::schema_violations(ok_with_error.dump(), "report.schema.json").empty());
  auto bad_hash = j;
  bad_hash["outputs"][0]["sha256"] = "abc";
  CHECK_FALSE(t::schema_violations(bad_hash.dump(), "report.schema.json").empty());
}

TEST_CASE("describe_input gives size and SHA-256, or nulls for a missing file", "[io][report]") {
  t::TempDir dir;
  const std::string path = dir.file("abc.txt");
  t::write_bytes(path, "abc");
  const io::ReportInput rec = io::describe_input(path);
  REQUIRE(rec.size.has_value());
  CHECK(*rec.size == 3);
  CHECK(rec.sha256 == kShaAbc);
  const io::ReportInput missing = io::describe_input(dir.file("missing"));
  CHECK_FALSE(missing.size.has_value());
  CHECK(missing.sha256.empty());
  // A stop request ends the hashing (an input of hundreds of MB is seconds of it) with
  // Cancelled, not with a record of an unreadable file.
  std::atomic<int> flag{SIGTERM};
  CHECK_THROWS_AS(io::describe_input(path, shbake::CancelToken(flag)), shbake::Cancelled);
}

TEST_CASE("peak memory counts memory the process has touched", "[io][report]") {
  constexpr std::size_t kTouched = std::size_t{64} << 20;  // 64 MiB, written byte by byte
  const auto block = std::make_unique<unsigned char[]>(kTouched);
  std::memset(block.get(), 0x5a, kTouched);
  // Peak RSS cannot be below the resident pages just written (plus the program itself).
  CHECK(io::peak_memory_bytes() >= static_cast<std::int64_t>(kTouched));
  CHECK(block[kTouched - 1] == 0x5a);
}

}  // namespace t_unit_io_run_report_test
