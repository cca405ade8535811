// SPDX-License-Identifier: MIT
// The build-system plumbing end to end: --depfile, --report, -q/-v and outputs that keep
// their mtime when unchanged. The independent checks are the real tools: Ninja (deps = gcc,
// restat = 1) and GNU Make read the depfiles back, coreutils' sha256sum checks the report.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <regex>

#include "cli/exit_codes.h"
#include "io/color.h"
#include "support/maps.h"
#include "support/run.h"
#include "support/schema.h"
#include "support/temp_dir.h"
#include "support/tools.h"

namespace t_cli_build_cli_test {

namespace t = shbake::test;
namespace fs = std::filesystem;
using Json = nlohmann::json;
using shbake::cli::ExitCode;

namespace {

// The acceptance case of issue 8: a name with a space, '$', '#' and ':'.
constexpr const char* kTrickyName = "my map $x#y:z.exr";
// Its depfile spelling, derived by hand from the rules in io/depfile.h.
constexpr const char* kTrickyEscaped = "my\\ map\\ $$x\\#y\\:z.exr";

std::string sample_map() { return t::source_dir() + "/data/sample/studio.exr"; }

int code(ExitCode c) { return static_cast<int>(c); }

// The temporary folder's path, which the tests splice into expected depfiles unescaped.
std::string plain_dir(const t::TempDir& dir) {
  const std::string p = dir.path().string();
  REQUIRE(std::regex_match(p, std::regex("[A-Za-z0-9/._-]+")));
  return p;
}

std::string sha256sum(const std::string& path) {
  const t::RunResult r = t::run_program("/usr/bin/sha256sum", {path});
  REQUIRE(r.exit_code == 0);
  return r.out.substr(0, 64);
}

// Sets a file's mtime `seconds` away from now (negative: the past), so that "unchanged" is
// decided without sleeping.
void set_mtime(const std::string& path, int seconds) {
  fs::last_write_time(path, fs::file_time_type::clock::now() + std::chrono::seconds(seconds));
}

// `touch`: the precise current time, later than the kernel's coarse timestamp of any file
// written before (Ninja and Make compare nanoseconds).
void touch(const std::string& path) { set_mtime(path, 0); }

void write_constant_map(const std::string& path, int width, int height, float value) {
  t::write_image(path, width, height,
                 std::vector<float>(static_cast<std::size_t>(width * height * 3), value));
}

}  // namespace

TEST_CASE("project --depfile escapes a path with a space, $, # and :", "[cli][depfile]") {
  t::TempDir dir;
  const std::string d = plain_dir(dir);
  fs::copy_file(sample_map(), dir.file(kTrickyName));
  const t::RunResult r = t::run_shbake({"project", dir.file(kTrickyName), "-o", dir.file("out.json"),
                                        "--depfile", dir.file("out.json.d")});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.empty());
  const std::string input = d + "/" + kTrickyEscaped;
  CHECK(t::read_bytes(dir.file("out.json.d")) ==
        d + "/out.json: \\\n  " + input + "\n" + input + ":\n");
}

TEST_CASE("depfiles list all six faces, the OCIO config, and every output of a command",
          "[cli][depfile]") {
  t::TempDir dir;
  const std::string d = plain_dir(dir);
  for (const char* f : {"px", "nx", "py", "ny", "pz", "nz"}) {
    write_constant_map(dir.file(std::string("sky_") + f + ".exr"), 8, 8, 1.0f);
  }
  const std::string config = dir.file("studio config.ocio");
  t::write_bytes(config, shbake::io::builtin_config_yaml());
  const std::string faces = d + "/sky_px.exr \\\n  " + d + "/sky_nx.exr \\\n  " + d +
                            "/sky_py.exr \\\n  " + d + "/sky_ny.exr \\\n  " + d +
                            "/sky_pz.exr \\\n  " + d + "/sky_nz.exr";
  const std::string config_escaped = d + "/studio\\ config.ocio";
  SECTION("--ocio-config") {
    const t::RunResult r = t::run_shbake({"project", dir.file("sky_{face}.exr"), "--layout", "faces",
                                          "-o", dir.file("sky.json"), "--ocio-config", config,
                                          "--depfile", dir.file("sky.d")});
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    const std::string text = t::read_bytes(dir.file("sky.d"));
    CHECK(text.substr(0, text.find('\n', text.find(config_escaped))) ==
          d + "/sky.json: \\\n  " + faces + " \\\n  " + config_escaped);
  }
  SECTION("$OCIO") {
    ::setenv("OCIO", config.c_str(), 1);
    const t::RunResult r = t::run_shbake({"info", dir.file("sky_{face}.exr"), "--layout", "faces",
                                          "-o", dir.file("sky.txt"), "--depfile", dir.file("sky.d")});
    ::setenv("OCIO", "", 1);
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(t::read_bytes(dir.file("sky.d")).find(faces + " \\\n  " + config_escaped + "\n") !=
          std::string::npos);
  }
}

TEST_CASE("rotation-table and rotate depfiles: both outputs with the -o file first, and the input JSON",
          "[cli][depfile]") {
  t::TempDir dir;
  const std::string d = plain_dir(dir);
  t::write_bytes(dir.file("list.json"),
                 R"({"rotations": [{"name": "turn", "rotation": "zyz-deg:30,0,0"}]})");
  t::RunResult r = t::run_shbake({"rotation-table", "--kind", "matrices", "--rotations",
                                  dir.file("list.json"), "-o", dir.file("t.json"), "--depfile",
                                  dir.file("t.d")});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(t::read_bytes(dir.file("t.d")) == d + "/t.json " + d + "/t.bin: \\\n  " + d +
                                               "/list.json\n" + d + "/list.json:\n");

  r = t::run_shbake({"project", sample_map(), "-o", dir.file("a.json")});
  REQUIRE(r.exit_code == 0);
  r = t::run_shbake({"rotate", dir.file("a.json"), "-o", dir.file("b.json"), "--rotation",
                     "zyz-deg:90,0,0", "--depfile", dir.file("b.d")});
  REQUIRE(r.exit_code == 0);
  CHECK(t::read_bytes(dir.file("b.d")) ==
        d + "/b.json: \\\n  " + d + "/a.json\n" + d + "/a.json:\n");
}

TEST_CASE("irradiance and brdf depfiles: every output, -o first, and what they read",
          "[cli][depfile]") {
  t::TempDir dir;
  const std::string d = plain_dir(dir);
  t::RunResult r = t::run_shbake({"irradiance", sample_map(), "-o", dir.file("e.json"),
                                  "--native-output", dir.file("e.native.json"), "--shader", "glsl",
                                  "--depfile", dir.file("e.d")});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(t::read_bytes(dir.file("e.d")) == d + "/e.json " + d + "/e.native.json " + d +
                                              "/e.glsl: \\\n  " + sample_map() + "\n" +
                                              sample_map() + ":\n");
  // From a coefficient file: that file is the prerequisite.
  REQUIRE(t::run_shbake({"project", sample_map(), "-o", dir.file("l.json")}).exit_code == 0);
  r = t::run_shbake({"irradiance", dir.file("l.json"), "-o", dir.file("f.json"), "--depfile",
                     dir.file("f.d")});
  REQUIRE(r.exit_code == 0);
  CHECK(t::read_bytes(dir.file("f.d")) ==
        d + "/f.json: \\\n  " + d + "/l.json\n" + d + "/l.json:\n");

  // brdf writes the texture and its sidecar as one group; an analytic model reads nothing.
  const std::vector<std::string> brdf{"brdf", "--model", "lambert", "--resolution", "8", "--lmax",
                                      "2", "-o", dir.file("lam.exr"), "--depfile", dir.file("lam.d"),
                                      "--report", dir.file("lam.report.json")};
  r = t::run_shbake(brdf);
  REQUIRE(r.exit_code == 0);
  CHECK(t::read_bytes(dir.file("lam.d")) == d + "/lam.exr " + d + "/lam.json:\n");
  const Json rep = Json::parse(t::read_bytes(dir.file("lam.report.json")));
  SHBAKE_CHECK_SCHEMA(rep.dump(), "report.schema.json");
  REQUIRE(rep["outputs"].size() == 2);
  CHECK(rep["outputs"][0]["sha256"] == sha256sum(dir.file("lam.exr")));
  CHECK(rep["outputs"][1]["sha256"] == sha256sum(dir.file("lam.json")));
  CHECK(rep["lmax"] == 2);
  // The same bake again leaves both files untouched (the EXR carries no time stamp).
  set_mtime(dir.file("lam.exr"), -3600);
  set_mtime(dir.file("lam.json"), -3600);
  const auto exr_time = fs::last_write_time(dir.file("lam.exr"));
  const auto json_time = fs::last_write_time(dir.file("lam.json"));
  REQUIRE(t::run_shbake(brdf).exit_code == 0);
  CHECK(fs::last_write_time(dir.file("lam.exr")) == exr_time);
  CHECK(fs::last_write_time(dir.file("lam.json")) == json_time);
}

TEST_CASE("verify and preview depfiles: the report or every image, and both inputs",
          "[cli][depfile]") {
  t::TempDir dir;
  const std::string d = plain_dir(dir);
  REQUIRE(t::run_shbake({"project", sample_map(), "-o", dir.file("l.json")}).exit_code == 0);
  t::RunResult r = t::run_shbake({"verify", sample_map(), dir.file("l.json"), "--normals", "500",
                                  "-o", dir.file("v.txt"), "--depfile", dir.file("v.d")});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(t::read_bytes(dir.file("v.d")) == d + "/v.txt: \\\n  " + sample_map() + " \\\n  " + d +
                                              "/l.json\n" + sample_map() + ":\n" + d + "/l.json:\n");
  r = t::run_shbake({"preview", sample_map(), dir.file("l.json"), "-o", dir.file("p"), "--width", "64",
                     "--sphere-size", "17", "--depfile", dir.file("p.d"), "--report", dir.file("p.json")});
  REQUIRE(r.exit_code == 0);
  const std::string dep = t::read_bytes(dir.file("p.d"));
  const std::string first = dep.substr(0, dep.find(' '));
  CHECK(first == d + "/p/preview.json");  // the index is the build target Ninja sees first
  const Json rep = Json::parse(t::read_bytes(dir.file("p.json")));
  const std::string targets = " " + dep.substr(0, dep.find(':')) + " ";
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir.file("p"))) {
    ++files;
    CHECK(targets.find(" " + e.path().string() + " ") != std::string::npos);  // every file is a target
  }
  CHECK(rep["outputs"].size() == files);
}

TEST_CASE("depfiles refuse unrepresentable paths before doing any work", "[cli][depfile]") {
  t::TempDir dir;
  SECTION("an output named a=b.json") {
    const t::RunResult r = t::run_shbake({"project", sample_map(), "-o", dir.file("a=b.json"),
                                          "--depfile", dir.file("d.d")});
    CHECK(r.exit_code == code(ExitCode::usage));
    CHECK_THAT(r.err, Catch::Contains("a=b.json") && Catch::Contains("depfile"));
  }
  SECTION("an input with a newline in its name: one line of error") {
    const std::string odd = dir.file("two\nlines.exr");
    fs::copy_file(sample_map(), odd);
    const t::RunResult r = t::run_shbake({"project", odd, "-o", dir.file("o.json"), "--depfile",
                                          dir.file("d.d")});
    CHECK(r.exit_code == code(ExitCode::usage));
    CHECK_THAT(r.err, Catch::StartsWith("shbake project: error: '") && Catch::Contains("two\\nlines.exr"));
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 2);  // the error and "See ... --help"
    fs::remove(odd);
  }
  SECTION("standard output as the only output") {
    const t::RunResult r = t::run_shbake({"info", sample_map(), "--depfile", dir.file("d.d")});
    CHECK(r.exit_code == code(ExitCode::usage));
    CHECK(r.out.empty());
    CHECK_THAT(r.err, Catch::Contains("-o FILE"));
  }
  CHECK(dir.entries().empty());
}

TEST_CASE("a report records hashes that sha256sum agrees with, and validates", "[cli][report]") {
  t::TempDir dir;
  const std::string out = dir.file("sky.json"), rep = dir.file("report.json");
  const t::RunResult r = t::run_shbake({"-q", "project", sample_map(), "-o", out, "--lmax", "3",
                                        "--report", rep, "--depfile", dir.file("sky.d")});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.empty());
  CHECK(r.err.empty());  // -q: the warning about negative texels goes to the report only
  const std::string text = t::read_bytes(rep);
  SHBAKE_CHECK_SCHEMA(text, "report.schema.json");
  const Json j = Json::parse(text);
  CHECK(j["command"] == "project");
  CHECK(j["status"] == "ok");
  CHECK(j["lmax"] == 3);
  CHECK(j["options"]["--lmax"] == Json::array({"3"}));
  REQUIRE(j["inputs"].size() == 1);
  CHECK(j["inputs"][0]["path"] == sample_map());
  CHECK(j["inputs"][0]["size"] == fs::file_size(sample_map()));
  CHECK(j["inputs"][0]["sha256"] == sha256sum(sample_map()));
  REQUIRE(j["outputs"].size() == 1);
  CHECK(j["outputs"][0]["sha256"] == sha256sum(out));
  CHECK(j["outputs"][0]["size"] == fs::file_size(out));
  CHECK(j["outputs"][0]["rewritten"] == true);
  CHECK(j["depfile"] == dir.file("sky.d"));
  REQUIRE(j["warnings"].size() == 1);
  CHECK_THAT(j["warnings"][0].get<std::string>(), Catch::Contains("negative texel"));
  std::vector<std::string> stages;
  for (const auto& s : j["timings"]) stages.push_back(s["stage"]);
  CHECK(stages == std::vector<std::string>{"run", "write", "depfile", "hash", "total"});
  CHECK(j["peak_memory_bytes"].get<std::int64_t>() > 0);
  CHECK(j["items"] == Json::parse(R"([{"name": "project", "status": "ok"}])"));
}

TEST_CASE("report to - writes it on stdout, which -o - cannot share",
          "[cli][report]") {
  t::TempDir dir;
  t::RunResult r = t::run_shbake({"info", sample_map(), "--json", "-o", dir.file("i.json"), "--report", "-"});
  REQUIRE(r.exit_code == 0);
  SHBAKE_CHECK_SCHEMA(r.out, "report.schema.json");
  CHECK(Json::parse(r.out)["outputs"][0]["path"] == dir.file("i.json"));
  SHBAKE_CHECK_SCHEMA(t::read_bytes(dir.file("i.json")), "info.schema.json");

  r = t::run_shbake({"project", sample_map(), "-o", "-", "--report", "-"});
  CHECK(r.exit_code == code(ExitCode::usage));
  CHECK_THAT(r.err, Catch::Contains("standard output"));
  SHBAKE_CHECK_SCHEMA(r.out, "report.schema.json");  // only the (failed) report on stdout
  CHECK(Json::parse(r.out)["error"]["exit_name"] == "usage");
}

TEST_CASE("a failed run still writes its report, and no depfile", "[cli][report]") {
  t::TempDir dir;
  const std::string rep = dir.file("r.json");
  const t::RunResult r = t::run_shbake({"project", dir.file("missing.exr"), "-o", dir.file("o.json"),
                                        "--report", rep, "--depfile", dir.file("o.d")});
  CHECK(r.exit_code == code(ExitCode::io));
  const std::string text = t::read_bytes(rep);
  SHBAKE_CHECK_SCHEMA(text, "report.schema.json");
  const Json j = Json::parse(text);
  CHECK(j["status"] == "failed");
  CHECK(j["error"]["exit_code"] == code(ExitCode::io));
  CHECK(j["error"]["exit_name"] == "io");
  CHECK(j["depfile"].is_null());
  CHECK(j["inputs"][0]["sha256"].is_null());
  CHECK(j["items"][0]["status"] == "failed");
  CHECK_THAT(j["items"][0]["message"].get<std::string>(), Catch::Contains("missing.exr"));
  CHECK(dir.entries() == std::vector<std::string>{"r.json"});
}

TEST_CASE("an output whose bytes do not change keeps its mtime, and -v says so", "[cli][restat]") {
  t::TempDir dir;
  const std::string out = dir.file("sky.json");
  REQUIRE(t::run_shbake({"project", sample_map(), "-o", out}).exit_code == 0);
  set_mtime(out, -3600);
  const auto old_time = fs::last_write_time(out);
  t::RunResult r = t::run_shbake({"-v", "project", sample_map(), "-o", out, "--report", dir.file("r.json")});
  REQUIRE(r.exit_code == 0);
  CHECK(fs::last_write_time(out) == old_time);
  CHECK_THAT(r.err, Catch::Contains(out + ": unchanged, not rewritten") && Catch::Contains("timings:"));
  CHECK(Json::parse(t::read_bytes(dir.file("r.json")))["outputs"][0]["rewritten"] == false);

  r = t::run_shbake({"-v", "project", sample_map(), "-o", out, "--lmax", "3"});
  REQUIRE(r.exit_code == 0);
  CHECK(fs::last_write_time(out) != old_time);
  CHECK_THAT(r.err, Catch::Contains("wrote " + out));
  CHECK(r.out.empty());
}

TEST_CASE("the global flags -q and -v exclude each other", "[cli][report]") {
  // The sample map has three negative texels: project warns about them.
  const t::RunResult quiet = t::run_shbake({"-q", "project", sample_map(), "-o", "-"});
  CHECK(quiet.exit_code == 0);
  CHECK(quiet.err.empty());
  const t::RunResult loud = t::run_shbake({"project", sample_map(), "-o", "-"});
  CHECK_THAT(loud.err, Catch::Contains("warning:") && Catch::Contains("note:"));
  CHECK(loud.out == quiet.out);
  const t::RunResult both = t::run_shbake({"-q", "-v", "info", sample_map()});
  CHECK(both.exit_code == code(ExitCode::usage));
}

TEST_CASE("real Ninja: deps from the depfile, no-op runs, rebuilds, restat pruning",
          "[cli][depfile][ninja]") {
  const auto ninja = t::find_tool("ninja", "ninja-build");
  if (!ninja) return;
  t::TempDir dir;
  fs::copy_file(sample_map(), dir.file(kTrickyName));
  // The map reaches Ninja only through the depfile: the build statement has no inputs.
  t::write_bytes(dir.file("build.ninja"),
                 "shbake = " + t::shbake_exe() +
                     "\n"
                     "rule project\n"
                     "  command = '$shbake' project '$map' -o $out --depfile $out.d\n"
                     "  depfile = $out.d\n"
                     "  deps = gcc\n"
                     "  restat = 1\n"
                     "  description = PROJECT $out\n"
                     "rule copy\n"
                     "  command = cp $in $out\n"
                     "  description = COPY $out\n"
                     "build sky.json: project\n"
                     "  map = my map $$x#y:z.exr\n"
                     "build final.json: copy sky.json\n");
  const auto run_ninja = [&](const std::vector<std::string>& extra) {
    std::vector<std::string> args{"-C", dir.path().string()};
    args.insert(args.end(), extra.begin(), extra.end());
    t::RunResult r = t::run_program(*ninja, args);
    INFO(r.out << r.err);
    REQUIRE(r.exit_code == 0);
    return r.out;
  };
  std::string log = run_ninja({});
  CHECK_THAT(log, Catch::Contains("PROJECT sky.json") && Catch::Contains("COPY final.json"));
  CHECK_THAT(run_ninja({"-t", "deps", "sky.json"}),
             Catch::Contains("sky.json: #deps 1") && Catch::Contains("\n    my map $x#y:z.exr\n"));
  CHECK_THAT(run_ninja({}), Catch::Contains("no work to do"));

  // Touched, same bytes: shbake runs, leaves sky.json as it was, and restat spares the copy.
  touch(dir.file(kTrickyName));
  log = run_ninja({});
  CHECK_THAT(log, Catch::Contains("PROJECT sky.json"));
  CHECK_THAT(log, !Catch::Contains("COPY final.json"));
  CHECK_THAT(run_ninja({}), Catch::Contains("no work to do"));

  // New content: both steps run.
  fs::remove(dir.file(kTrickyName));
  write_constant_map(dir.file(kTrickyName), 16, 8, 2.0f);
  touch(dir.file(kTrickyName));
  log = run_ninja({});
  CHECK_THAT(log, Catch::Contains("PROJECT sky.json") && Catch::Contains("COPY final.json"));
  CHECK_THAT(run_ninja({}), Catch::Contains("no work to do"));
}

TEST_CASE("real GNU Make reads the same depfile back", "[cli][depfile][make]") {
  const auto make = t::find_tool("make", "make");
  if (!make) return;
  t::TempDir dir;
  fs::copy_file(sample_map(), dir.file(kTrickyName));
  t::write_bytes(dir.file("Makefile"),
                 "sky.json:\n"
                 "\t'" + t::shbake_exe() + "' project 'my map $$x#y:z.exr' -o $@ --depfile $@.d\n"
                 "-include sky.json.d\n");
  const auto run_make = [&](const std::vector<std::string>& extra) {
    std::vector<std::string> args{"-C", dir.path().string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return t::run_program(*make, args);
  };
  t::RunResult r = run_make({});
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  // Up to date: every prerequisite Make parsed names an existing, older file (a misparsed
  // name would be a missing file with an empty rule, which is always out of date).
  CHECK(run_make({"-q", "sky.json"}).exit_code == 0);
  touch(dir.file(kTrickyName));
  CHECK(run_make({"-q", "sky.json"}).exit_code == 1);  // the map itself is a prerequisite
}

}  // namespace t_cli_build_cli_test
