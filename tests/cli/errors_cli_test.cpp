// SPDX-License-Identifier: MIT
// Bad input through the real binary: each case gives its documented exit code, a one-line
// message naming the file, and leaves no output (and no temporary file) behind.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <regex>
#include <string>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

#include "cli/exit_codes.h"
#include "support/maps.h"
#include "support/run.h"
#include "support/schema.h"
#include "support/temp_dir.h"

namespace t_cli_errors_cli_test {

using shbake::cli::ExitCode;
namespace t = shbake::test;

namespace {

struct BadCase {
  std::string name;
  std::vector<std::string> args;  // "OUT" is replaced by the output path
  ExitCode expected;
  std::string message;  // must appear on stderr
};

void check_case(const t::TempDir& dir, const BadCase& c) {
  const std::string out = dir.file("out.json");
  std::vector<std::string> args;
  for (const auto& a : c.args) args.push_back(a == "OUT" ? out : a);
  const t::RunResult r = t::run_shbake(args);
  INFO(c.name << "\nstderr: " << r.err);
  CHECK(r.exit_code == static_cast<int>(c.expected));
  CHECK(r.err.find(c.message) != std::string::npos);
  CHECK(r.err.find("error: ") != std::string::npos);
  CHECK(r.out.empty());
  CHECK_FALSE(std::filesystem::exists(out));
  for (const auto& e : dir.entries()) {
    CHECK(e.find(".tmp-") == std::string::npos);
  }
}

// Rewrites an 8x8 ZIP EXR's data and display windows to claim 1e6 x 1e6 pixels, and pads
// the file so that OpenEXR can read the (now 62500-entry) chunk offset table: a valid
// header for an image that is not there.
void claim_huge_exr(const std::string& path) {
  std::string bytes = t::read_bytes(path);
  for (const std::string& name : {std::string("dataWindow\0box2i\0", 17), std::string("displayWindow\0box2i\0", 20)}) {
    const auto at = bytes.find(name);
    REQUIRE(at != std::string::npos);
    const std::int32_t box[4] = {0, 0, 999999, 999999};  // little-endian on every target we build
    std::memcpy(&bytes[at + name.size() + 4], box, sizeof box);
  }
  bytes.append(62500 * 8, '\0');
  t::write_bytes(path, bytes);
}

}  // namespace

TEST_CASE("project refuses bad input with documented exit codes and no output", "[cli][errors]") {
  t::TempDir dir;
  const std::string good = dir.file("good.exr");
  t::write_image(good, 64, 32, std::vector<float>(64 * 32 * 3, 1.0f));

  t::write_bytes(dir.file("text.exr"), "plain text, not an image\n");
  const std::string bytes = t::read_bytes(good);
  t::write_bytes(dir.file("cut.exr"), bytes.substr(0, bytes.size() * 2 / 3));
  std::vector<float> nan_map(64 * 32 * 3, 1.0f);
  nan_map[(5 * 64 + 7) * 3 + 1] = std::nanf("");
  t::write_image(dir.file("nan.exr"), 64, 32, nan_map);
  t::write_image(dir.file("wide.exr"), 96, 32, std::vector<float>(96 * 32 * 3, 1.0f));
  t::write_bytes(dir.file("huge.hdr"), "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 1000000 +X 1000000\n");
  std::filesystem::create_directory(dir.file("folder.exr"));
  t::write_image(dir.file("one.exr"), 1, 1, {1.0f, 1.0f, 1.0f});
  t::write_image(dir.file("hugeexr.exr"), 8, 8, std::vector<float>(8 * 8 * 3, 1.0f));
  claim_huge_exr(dir.file("hugeexr.exr"));
  t::WriteOptions tiled;
  tiled.tile = 16;
  t::write_image(dir.file("tiled.exr"), 64, 32, std::vector<float>(64 * 32 * 3, 1.0f), tiled);
  const std::string tiled_bytes = t::read_bytes(dir.file("tiled.exr"));
  t::write_bytes(dir.file("cut-tiled.exr"), tiled_bytes.substr(0, tiled_bytes.size() / 2));
  for (const char* f : {"px", "nx", "py", "ny", "pz"}) {
    t::write_image(dir.file(std::string("face_") + f + ".exr"), 8, 8, std::vector<float>(8 * 8 * 3, 1.0f));
  }
  t::write_image(dir.file("face_nz.exr"), 8, 4, std::vector<float>(8 * 4 * 3, 1.0f));
  for (const char* f : {"px", "nx", "py", "ny", "pz", "nz"}) {
    std::vector<float> v(8 * 8 * 3, 1.0f);
    if (std::string(f) == "py") v[(2 * 8 + 3) * 3] = std::nanf("");
    t::write_image(dir.file(std::string("nan_") + f + ".exr"), 8, 8, v);
  }

  const std::vector<BadCase> cases{
      {"missing input", {"project", dir.file("nope.exr"), "-o", "OUT"}, ExitCode::io, "nope.exr: cannot open input"},
      {"directory as input", {"project", dir.file("folder.exr"), "-o", "OUT"}, ExitCode::io, "is a directory"},
      {"not an image", {"project", dir.file("text.exr"), "-o", "OUT"}, ExitCode::invalid_input, "text.exr"},
      {"truncated EXR", {"project", dir.file("cut.exr"), "-o", "OUT"}, ExitCode::invalid_input, "cut.exr"},
      {"NaN texel", {"project", dir.file("nan.exr"), "-o", "OUT"}, ExitCode::invalid_input,
       "1 NaN and 0 infinite values, the first at pixel (7, 5)"},
      {"3:1 image with --layout auto", {"project", dir.file("wide.exr"), "-o", "OUT"}, ExitCode::invalid_input,
       "cannot tell the layout of a 96x32 image"},
      {"absurd header", {"project", dir.file("huge.hdr"), "-o", "OUT"}, ExitCode::limit, "--max-pixels"},
      {"absurd EXR header", {"project", dir.file("hugeexr.exr"), "-o", "OUT"}, ExitCode::limit,
       "hugeexr.exr: reading header: 1000000x1000000 is 1000000000000 pixels, more than --max-pixels"},
      {"absurd header for info", {"info", dir.file("hugeexr.exr"), "-o", "OUT"}, ExitCode::limit, "--max-pixels"},
      {"1x1 image with --layout auto", {"project", dir.file("one.exr"), "-o", "OUT"}, ExitCode::invalid_input,
       "one.exr: choosing the layout: cannot tell the layout of a 1x1 image: its shape fits angular or mirrorball"},
      {"truncated tiled EXR", {"project", dir.file("cut-tiled.exr"), "-o", "OUT"}, ExitCode::invalid_input,
       "cut-tiled.exr"},
      {"layout that does not fit", {"project", good, "-o", "OUT", "--layout", "strip-v"}, ExitCode::invalid_input,
       "a 64x32 image is not a strip-v layout, which needs 1:6 with square faces"},
      {"unknown layout", {"project", good, "-o", "OUT", "--layout", "sphere"}, ExitCode::usage, "--layout"},
      {"unknown cube convention", {"project", good, "-o", "OUT", "--cube-convention", "rh"}, ExitCode::usage,
       "--cube-convention"},
      {"two inputs", {"project", good, good, "-o", "OUT"}, ExitCode::usage, "six face images"},
      {"faces without six files", {"project", good, "-o", "OUT", "--layout", "faces"}, ExitCode::usage,
       "--layout faces needs six face files"},
      {"six files with another layout", {"project", good, good, good, good, good, good, "-o", "OUT", "--layout", "latlong"},
       ExitCode::usage, "six input files need --layout faces"},
      {"faces of different sizes", {"project", dir.file("face_{face}.exr"), "-o", "OUT"}, ExitCode::invalid_input,
       "face_nz.exr: reading header: face is 8x4, expected 8x8"},
      {"NaN texel in a face file", {"project", dir.file("nan_{face}.exr"), "-o", "OUT"}, ExitCode::invalid_input,
       "nan_py.exr: checking texels: 1 NaN and 0 infinite values, the first at pixel (3, 2)"},
      {"missing layer", {"project", good, "-o", "OUT", "--layer", "diffuse"}, ExitCode::invalid_input,
       "no layer 'diffuse'"},
      {"lmax negative", {"project", good, "-o", "OUT", "--lmax", "-1"}, ExitCode::usage, "--lmax"},
      {"lmax too large", {"project", good, "-o", "OUT", "--lmax", "5000"}, ExitCode::usage, "--lmax"},
      {"bad axes", {"project", good, "-o", "OUT", "--axes=x,x,z"}, ExitCode::usage, "--axes 'x,x,z'"},
      {"unknown option", {"project", good, "-o", "OUT", "--frobnicate"}, ExitCode::usage, "frobnicate"},
      {"missing output option", {"project", good}, ExitCode::usage, "--output"},
      {"no command", {}, ExitCode::usage, "no command given"},
  };
  for (const BadCase& c : cases) check_case(dir, c);

  // An output folder that does not exist; and (when not root) one we may not write.
  const t::RunResult r = t::run_shbake({"project", good, "-o", dir.file("no/such/dir/out.json")});
  CHECK(r.exit_code == static_cast<int>(ExitCode::io));
  CHECK(r.err.find("no/such/dir/out.json") != std::string::npos);
  if (::geteuid() != 0) {
    std::filesystem::create_directory(dir.file("ro"));
    ::chmod(dir.file("ro").c_str(), 0500);
    const t::RunResult ro = t::run_shbake({"project", good, "-o", dir.file("ro/out.json")});
    CHECK(ro.exit_code == static_cast<int>(ExitCode::io));
    CHECK(std::filesystem::is_empty(dir.file("ro")));
  }
}

TEST_CASE("a failed run leaves an existing output untouched", "[cli][errors]") {
  t::TempDir dir;
  const std::string out = dir.file("keep.json");
  t::write_bytes(out, "previous contents");
  t::write_bytes(dir.file("text.exr"), "garbage");
  const t::RunResult r = t::run_shbake({"project", dir.file("text.exr"), "-o", out});
  CHECK(r.exit_code == static_cast<int>(ExitCode::invalid_input));
  CHECK(t::read_bytes(out) == "previous contents");
  CHECK(dir.entries().size() == 2);
}

TEST_CASE("project --nonfinite zero and clamp repair maps and say so", "[cli][errors]") {
  t::TempDir dir;
  std::vector<float> img(64 * 32 * 3, 1.0f);
  img[3] = std::numeric_limits<float>::infinity();
  img[100] = std::nanf("");
  t::write_image(dir.file("bad.exr"), 64, 32, img);
  for (const char* policy : {"zero", "clamp"}) {
    const t::RunResult r = t::run_shbake({"project", dir.file("bad.exr"), "-o", "-", "--nonfinite", policy});
    INFO(policy << " " << r.err);
    REQUIRE(r.exit_code == 0);
    SHBAKE_CHECK_SCHEMA(r.out, "sh-coefficients.schema.json");
    const auto j = nlohmann::json::parse(r.out);
    CHECK(j["projection"]["nonfinite_values"] == 2);
    CHECK(j["projection"]["nonfinite_policy"] == policy);
  }
}

namespace {

// The lines of `text` (without their newlines).
std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  for (std::size_t nl; (nl = text.find('\n', start)) != std::string::npos; start = nl + 1) {
    lines.push_back(text.substr(start, nl - start));
  }
  if (start < text.size()) lines.push_back(text.substr(start));
  return lines;
}

// Every line of a diagnostic output starts as shbake's own lines do; none is forged.
void check_no_forged_line(const std::string& err) {
  for (const std::string& line : lines_of(err)) {
    INFO(line);
    const bool ours = line.rfind("shbake ", 0) == 0 || line.rfind("See 'shbake", 0) == 0;
    CHECK(ours);
    const bool escaped = line.find("forged") == std::string::npos || line.find("\\n") != std::string::npos;
    CHECK(escaped);
  }
}

}  // namespace

TEST_CASE("control characters in messages are escaped: one line per message, none forged",
          "[cli][errors][escape]") {
  t::TempDir dir;
  const std::string good = dir.file("good.exr");
  t::write_image(good, 64, 32, std::vector<float>(64 * 32 * 3, 1.0f));

  SECTION("an option value in an error") {
    const t::RunResult r = t::run_shbake(
        {"project", good, "-o", dir.file("out.json"), "--layout", "sphere\nshbake project: note: forged\x1b[2J"});
    INFO(r.err);
    CHECK(r.exit_code == static_cast<int>(ExitCode::usage));
    CHECK(lines_of(r.err).size() == 2);  // the error and "See 'shbake project --help'."
    CHECK_THAT(r.err, Catch::Contains("'sphere\\nshbake project: note: forged\\x1b[2J' is not one of"));
    check_no_forged_line(r.err);
  }
  SECTION("a file name in an error") {
    const t::RunResult r = t::run_shbake({"project", dir.file("no\nshbake project: note: forged.exr"), "-o", "-"});
    INFO(r.err);
    CHECK(r.exit_code == static_cast<int>(ExitCode::io));
    CHECK(lines_of(r.err).size() == 1);
    CHECK_THAT(r.err, Catch::Contains("no\\nshbake project: note: forged.exr: cannot open input"));
    check_no_forged_line(r.err);
  }
  SECTION("a file name in a warning, valid UTF-8 kept") {
    std::vector<float> texels(64 * 32 * 3, 1.0f);
    texels[5] = -1.0f;
    const std::string name = dir.file("n\xc3\xa9g\nshbake project: note: forged\t.exr");
    t::write_image(name, 64, 32, texels);
    const t::RunResult r = t::run_shbake({"project", name, "-o", "-"});
    INFO(r.err);
    CHECK(r.exit_code == 0);
    CHECK_THAT(r.err, Catch::Contains("warning: ") &&
                          Catch::Contains("n\xc3\xa9g\\nshbake project: note: forged\\x09.exr: 1 negative texel values"));
    check_no_forged_line(r.err);
  }
}

TEST_CASE("info's text report keeps one line per field when a name holds control characters",
          "[cli][errors][escape]") {
  t::TempDir dir;
  const std::string name = dir.file("n\nlayout:        forged\x1b[2J.exr");
  t::write_image(name, 64, 32, std::vector<float>(64 * 32 * 3, 1.0f));
  const t::RunResult r = t::run_shbake({"info", name});
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("n\\nlayout:        forged\\x1b[2J.exr\n"));
  std::size_t layout_lines = 0;
  for (const std::string& line : lines_of(r.out)) {
    if (line.rfind("layout:", 0) == 0) ++layout_lines;
    CHECK(line.find('\x1b') == std::string::npos);
  }
  CHECK(layout_lines == 1);
}

TEST_CASE("an empty file name is refused for every option and argument that takes one", "[cli][errors]") {
  // Every option and positional whose help names a FILE or DIR (or MAP... FILE), found in
  // each command's --help, so that a new one is covered too.
  const t::RunResult top = t::run_shbake({"--help"});
  REQUIRE(top.exit_code == 0);
  const std::string commands = top.out.substr(top.out.find("Subcommands:"));
  const std::regex command_line("\n  ([a-z-]+) ");
  const std::regex path_option("\n +(?:-[a-z],)?(--[a-z-]+|[A-Z]+) (?:FILE|DIR|MAP)");
  std::size_t checked = 0;
  for (auto c = std::sregex_iterator(commands.begin(), commands.end(), command_line); c != std::sregex_iterator(); ++c) {
    const std::string command = (*c)[1];
    const t::RunResult help = t::run_shbake({command, "--help"});
    for (auto o = std::sregex_iterator(help.out.begin(), help.out.end(), path_option); o != std::sregex_iterator(); ++o) {
      const std::string opt = (*o)[1];
      std::vector<std::string> args{command};
      if (opt.rfind("--", 0) == 0) args.push_back(opt);
      args.push_back("");
      const t::RunResult r = t::run_shbake(args);
      INFO(command << " " << opt << ": " << r.err);
      CHECK(r.exit_code == static_cast<int>(ExitCode::usage));
      const std::string what = (*o)[0].str().find("DIR") != std::string::npos ? "folder" : "file";
      CHECK_THAT(r.err, Catch::StartsWith("shbake " + command + ": error: " + opt + ": the " + what + " name is empty\n"));
      ++checked;
    }
  }
  CHECK(checked >= 25);  // -o of eight commands, --depfile and --report of nine, the inputs, ...
}

TEST_CASE("integers of an input file are printed as written, and 2^32 + 1 is no version 1", "[cli][errors]") {
  t::TempDir dir;
  t::write_image(dir.file("map.exr"), 16, 8, std::vector<float>(16 * 8 * 3, 1.0f));
  REQUIRE(t::run_shbake({"project", dir.file("map.exr"), "-o", dir.file("c.json")}).exit_code == 0);
  const nlohmann::json good = nlohmann::json::parse(t::read_bytes(dir.file("c.json")));
  const auto refused = [&](const char* key, const nlohmann::json& value, const std::string& message) {
    nlohmann::json j = good;
    j[key] = value;
    t::write_bytes(dir.file("bad.json"), j.dump());
    for (const char* command : {"rotate", "irradiance"}) {
      std::vector<std::string> args{command, dir.file("bad.json"), "-o", dir.file("out.json")};
      if (std::string(command) == "rotate") args.insert(args.end(), {"--rotation", "quat:1,0,0,0"});
      const t::RunResult r = t::run_shbake(args);
      INFO(command << ": " << r.err);
      CHECK(r.exit_code == static_cast<int>(ExitCode::invalid_input));
      CHECK_THAT(r.err, Catch::Contains("bad.json: reading SH coefficients: " + message));
      CHECK_FALSE(std::filesystem::exists(dir.file("out.json")));
    }
  };
  refused("lmax", 9223372036854775808ULL, "lmax 9223372036854775808 is out of range (0..2800)");
  refused("lmax", 18446744073709551615ULL, "lmax 18446744073709551615 is out of range (0..2800)");
  refused("schema_version", 4294967297ULL, "unsupported schema_version");  // int 1 after a 32-bit cut
}

}  // namespace t_cli_errors_cli_test
