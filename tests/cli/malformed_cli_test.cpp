// SPDX-License-Identifier: MIT
// Malformed inputs through the real binary, for every command that reads a map (project,
// info, irradiance, verify): a corpus made by the test from two bundled real maps (an
// OpenEXR and a Radiance .hdr, data/hdri/) cut short at several points and with bits flipped, plus
// hand-made bad files: empty, wrong magic, absurd dimensions, a directory, an unreadable
// file, a FIFO and a missing file.
//
// Every run must end within kTimeLimitSeconds, never crash (no exit status of 128 or more),
// and either
//  * succeed with an output that validates against its schema and holds finite numbers
//    only (a bit-flipped file that still decodes may do that), or
//  * fail with the documented exit code (man/shbake.1, EXIT STATUS), exactly one error line
//    "shbake CMD: error: FILE: STAGE: DETAIL" naming the file and the stage, every other
//    line of stderr also shbake's own, nothing on stdout, and nothing left in the output
//    folder (no output, no temporary file).
// The expectations are about behaviour (codes, messages, files), not any image library's
// wording, so that they hold for any reader behind io::ImageReader.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <random>
#include <set>
#include <sstream>

#include <sys/stat.h>
#include <unistd.h>

#include "cli/exit_codes.h"
#include "support/hdri.h"
#include "support/json_checks.h"
#include "support/maps.h"
#include "support/run.h"
#include "support/schema.h"
#include "support/temp_dir.h"

namespace t_cli_malformed_cli_test {

namespace fs = std::filesystem;
namespace t = shbake::test;
using shbake::cli::ExitCode;

namespace {

// A healthy run on these maps (at most 1024 x 512) takes well under a second, most of it
// process start-up; the limit is there to catch a hang (a FIFO read, a loop that never ends)
// or runaway work, with a wide margin for a Debug or sanitizer build on a loaded machine.
constexpr double kTimeLimitSeconds = 30.0;

// Bit flips: a fixed seed (std::mt19937_64's sequence is fixed by the standard; positions are
// taken modulo the size, so no distribution's implementation is involved), kFlippedCopies
// copies of each map with 1, 4, 16 or 64 flipped bits, the later half in the header only.
constexpr std::uint64_t kFlipSeed = 0x5eedf11b;
constexpr int kFlippedCopies = 8;

// The user under which the unreadable-file case runs when the tests run as root (root reads
// a file whatever its mode): nobody.
constexpr int kNobody = 65534;

enum class Expect {
  io,               ///< 2: cannot be read at all (missing, directory, FIFO, permission)
  invalid,          ///< 3: not an image, truncated
  too_large,        ///< 5 for a header the reader accepts; 3 when it finds the claimed size's
                    ///< tables missing first (OpenEXR reads its chunk table on open)
  decoded_or_bad,   ///< 0 with a valid output, or 3 / 4 / 5 (bit flips)
  same_as_pristine, ///< 0 with the pristine file's coefficients (a reader may tolerate a
                    ///< damaged magic line when the rest is intact), or 3
};

struct Case {
  std::string name;
  std::string path;
  Expect expect;
  bool unreadable = false;  ///< run as kNobody when root
};

std::string exr_path() { return (t::bundled_hdri_dir() / "polyhaven-512-dwab-exr/sky.exr").string(); }
std::string hdr_path() { return (t::bundled_hdri_dir() / "polyhaven-1k-hdr/sunrise.hdr").string(); }

// End of an OpenEXR single-part header: magic and version, then attributes (name, type,
// int32 size, value) up to an empty name.
std::size_t exr_header_end(const std::string& b) {
  std::size_t i = 8;
  while (i < b.size() && b[i] != '\0') {
    const std::size_t name_end = b.find('\0', i);
    const std::size_t type_end = b.find('\0', name_end + 1);
    std::int32_t size = 0;
    std::memcpy(&size, b.data() + type_end + 1, 4);  // little-endian on every target we build
    i = type_end + 5 + static_cast<std::size_t>(size);
  }
  return i + 1;
}

// End of a Radiance header: the line after the empty line, "-Y H +X W".
std::size_t hdr_header_end(const std::string& b) {
  const std::size_t res = b.find("\n-Y ");
  return b.find('\n', res + 1) + 1;
}

std::string with_box(std::string bytes, std::int32_t x1, std::int32_t y1) {
  for (const std::string& name : {std::string("dataWindow\0box2i\0", 17), std::string("displayWindow\0box2i\0", 20)}) {
    const auto at = bytes.find(name);
    REQUIRE(at != std::string::npos);
    const std::int32_t box[4] = {0, 0, x1, y1};
    std::memcpy(&bytes[at + name.size() + 4], box, sizeof box);
  }
  return bytes;
}

struct Corpus {
  t::TempDir dir;
  std::vector<Case> cases;
  std::string pristine_json;  // project of the EXR, for verify and comparisons
  std::string pristine_hdr_json;

  void add(const std::string& name, const std::string& bytes, Expect e) {
    const std::string path = dir.file(name);
    t::write_bytes(path, bytes);
    cases.push_back({name, path, e});
  }

  void add_map(const std::string& stem, const std::string& bytes, std::size_t header_end) {
    const std::size_t n = bytes.size();
    // Inside the magic, inside the header, its last byte, just after it (OpenEXR: in the
    // chunk table; Radiance: in the first scanline), and at 1/4, 1/2, 3/4 and n - 1 of the
    // pixel data.
    for (const std::size_t cut : {std::size_t{3}, header_end / 2, header_end - 1, header_end + 8, n / 4, n / 2,
                                  3 * n / 4, n - 1}) {
      add(stem + "-cut" + std::to_string(cut) + "." + stem, bytes.substr(0, cut), Expect::invalid);
    }
    std::mt19937_64 rng(kFlipSeed);
    for (int k = 0; k < kFlippedCopies; ++k) {
      std::string copy = bytes;
      const int flips = 1 << (2 * (k % 4));
      const std::size_t span = k < kFlippedCopies / 2 ? n : header_end;
      for (int f = 0; f < flips; ++f) {
        const auto at = static_cast<std::size_t>(rng() % span);
        copy[at] = static_cast<char>(copy[at] ^ static_cast<char>(1u << (rng() % 8)));
      }
      add(stem + "-flip" + std::to_string(k) + "." + stem, copy, Expect::decoded_or_bad);
    }
  }

  Corpus() {
    const std::string exr = t::read_bytes(exr_path());
    const std::string hdr = t::read_bytes(hdr_path());
    add_map("exr", exr, exr_header_end(exr));
    add_map("hdr", hdr, hdr_header_end(hdr));

    add("empty.exr", "", Expect::invalid);
    add("empty.hdr", "", Expect::invalid);
    std::string magic = exr;
    magic[0] = 'X';
    add("magic.exr", magic, Expect::invalid);
    add("gif.exr", "GIF89a" + exr.substr(6), Expect::invalid);
    std::string hdr_magic = hdr;
    hdr_magic.replace(0, 10, "#?NOTRADNC");
    add("magic.hdr", hdr_magic, Expect::same_as_pristine);
    // Headers claiming 1e9 x 1e9 texels: Radiance's is complete as it stands; OpenEXR's would
    // need a 500 MB chunk table after it.
    add("huge.hdr", "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 1000000000 +X 1000000000\n", Expect::too_large);
    add("huge.exr", with_box(exr, 999'999'999, 999'999'999), Expect::too_large);
    add("negative-window.exr", with_box(exr, -5, -5), Expect::invalid);

    fs::create_directory(dir.file("folder.exr"));
    cases.push_back({"directory", dir.file("folder.exr"), Expect::io});
    REQUIRE(::mkfifo(dir.file("fifo.exr").c_str(), 0644) == 0);
    cases.push_back({"FIFO", dir.file("fifo.exr"), Expect::io});
    cases.push_back({"missing", dir.file("missing.exr"), Expect::io});
    t::write_bytes(dir.file("locked.exr"), exr);
    ::chmod(dir.file("locked.exr").c_str(), 0);
    cases.push_back({"unreadable", dir.file("locked.exr"), Expect::io, true});

    fs::create_directory(dir.file("out"));
    // The unreadable case may run as nobody: it must reach the files and write the output.
    fs::permissions(dir.path(), fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                                    fs::perms::others_read | fs::perms::others_exec);
    fs::permissions(dir.file("out"), fs::perms::all);
    const t::RunResult p = t::run_shbake({"project", exr_path(), "-o", dir.file("pristine.json")});
    REQUIRE(p.exit_code == 0);
    pristine_json = t::read_bytes(dir.file("pristine.json"));
    const t::RunResult ph = t::run_shbake({"project", hdr_path(), "-o", dir.file("pristine-hdr.json")});
    REQUIRE(ph.exit_code == 0);
    pristine_hdr_json = t::read_bytes(dir.file("pristine-hdr.json"));
    ::chmod(dir.file("pristine.json").c_str(), 0644);
  }

  std::string out_dir() const { return dir.file("out"); }
};

struct CommandSpec {
  std::string name;
  std::string schema;
  // The arguments for map `map`, writing to `out`; `second` is the coefficient file for
  // verify (ignored by the others).
  std::vector<std::string> (*args)(const std::string& map, const std::string& second, const std::string& out);
};

const CommandSpec kProject{"project", "sh-coefficients.schema.json",
                           [](const std::string& m, const std::string&, const std::string& o) {
                             return std::vector<std::string>{"project", m, "-o", o};
                           }};
const CommandSpec kInfo{"info", "info.schema.json", [](const std::string& m, const std::string&, const std::string& o) {
                          return std::vector<std::string>{"info", m, "--json", "-o", o};
                        }};
const CommandSpec kIrradiance{"irradiance", "irradiance.schema.json",
                              [](const std::string& m, const std::string&, const std::string& o) {
                                return std::vector<std::string>{"irradiance", m, "-o", o};
                              }};
// Few normals and a coarse reference: the brute force is what costs in verify, and this
// test is about reading, not accuracy.
const CommandSpec kVerify{"verify", "verify.schema.json", [](const std::string& m, const std::string& s, const std::string& o) {
                            return std::vector<std::string>{"verify", m, s, "--json", "-o", o, "--normals", "64",
                                                            "--reference-level", "4"};
                          }};

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

bool accepted(Expect e, int code) {
  const auto is = [code](ExitCode c) { return code == static_cast<int>(c); };
  switch (e) {
    case Expect::io: return is(ExitCode::io);
    case Expect::invalid: return is(ExitCode::invalid_input);
    case Expect::too_large: return is(ExitCode::limit) || is(ExitCode::invalid_input);
    case Expect::decoded_or_bad:
      return is(ExitCode::ok) || is(ExitCode::invalid_input) || is(ExitCode::unsupported) || is(ExitCode::limit);
    case Expect::same_as_pristine: return is(ExitCode::ok) || is(ExitCode::invalid_input);
  }
  return false;
}

// The stderr of a failed run: every line shbake's own ("shbake CMD: note|warning|error: "),
// exactly one error, and that one "FILE: STAGE: DETAIL" with `file` named.
void check_error_message(const std::string& err, const std::string& command, const std::string& file) {
  const std::string prefix = "shbake " + command + ": ";
  int errors = 0;
  for (const std::string& line : lines_of(err)) {
    INFO("stderr line: " << line);
    CHECK(line.rfind(prefix, 0) == 0);
    if (line.rfind(prefix + "error: ", 0) != 0) continue;
    ++errors;
    const std::string message = line.substr(prefix.size() + 7);
    const auto at = message.find(file + ": ");
    REQUIRE(at != std::string::npos);
    const std::string after = message.substr(at + file.size() + 2);
    const auto stage_end = after.find(": ");
    CHECK(stage_end != std::string::npos);  // a stage, then what went wrong
    CHECK(stage_end > 0);
  }
  CHECK(errors == 1);
}

// An output of a successful run: valid, finite, and then removed for the next case.
void check_output(const std::string& out, const std::string& schema) {
  REQUIRE(fs::exists(out));
  const std::string text = t::read_bytes(out);
  SHBAKE_CHECK_SCHEMA(text, schema);
  CHECK(t::first_nonfinite(nlohmann::json::parse(text)) == "");
  fs::remove(out);
}

nlohmann::json coefficients_of(const std::string& json_text) {
  return nlohmann::json::parse(json_text)["coefficients"];
}

void run_case(const Corpus& corpus, const CommandSpec& cmd, const Case& c, const std::string& second,
              const std::string& shown_file) {
  const std::string out = corpus.dir.file("out/result.json");
  t::RunOptions options;
  options.timeout_seconds = kTimeLimitSeconds;
  if (c.unreadable && ::geteuid() == 0) options.uid = options.gid = kNobody;
  const t::RunResult r = t::run_shbake(cmd.args(c.path, second, out), options);
  INFO(cmd.name << " on " << c.name << " (" << c.path << "): exit " << r.exit_code << "\nstderr: " << r.err);
  if (c.unreadable && ::geteuid() == 0 && r.exit_code >= 126 && r.exit_code <= 127 && r.err.empty()) {
    WARN("SKIPPED: running as root, the unreadable-file case needs to run shbake as nobody, which cannot "
         "execute it here (a build folder nobody may enter)");
    return;
  }
  REQUIRE_FALSE(r.timed_out);
  CHECK(r.exit_code < 128);  // not ended by a signal (a crash)
  CHECK(accepted(c.expect, r.exit_code));
  if (r.exit_code == 0) {
    if (c.expect == Expect::same_as_pristine && cmd.name == "project") {
      CHECK(coefficients_of(t::read_bytes(out)) == coefficients_of(corpus.pristine_hdr_json));
    }
    check_output(out, cmd.schema);
  } else {
    check_error_message(r.err, cmd.name, shown_file);
    CHECK(r.out.empty());
  }
  CHECK(fs::is_empty(corpus.out_dir()));
}

void run_corpus(const CommandSpec& cmd) {
  const Corpus corpus;
  const std::string good = corpus.dir.file("pristine.json");
  for (const Case& c : corpus.cases) run_case(corpus, cmd, c, good, c.path);
}

}  // namespace

TEST_CASE("project: malformed maps fail with their documented codes, in time, leaving nothing", "[cli][malformed]") {
  run_corpus(kProject);
}

TEST_CASE("info: malformed maps fail with their documented codes, in time, leaving nothing", "[cli][malformed]") {
  run_corpus(kInfo);
}

TEST_CASE("irradiance: malformed maps fail with their documented codes, in time, leaving nothing",
          "[cli][malformed]") {
  run_corpus(kIrradiance);
}

TEST_CASE("verify: malformed maps fail with their documented codes, in time, leaving nothing", "[cli][malformed]") {
  run_corpus(kVerify);
}

TEST_CASE("malformed coefficient files for irradiance and verify fail cleanly", "[cli][malformed]") {
  const Corpus corpus;
  const std::string& good = corpus.pristine_json;
  const t::TempDir& dir = corpus.dir;
  std::vector<Case> files{
      {"truncated JSON", dir.file("cut.json"), Expect::invalid},
      {"empty JSON", dir.file("empty.json"), Expect::invalid},
      {"bit-flipped JSON", dir.file("flip.json"), Expect::decoded_or_bad},
      {"JSON of another kind", dir.file("other.json"), Expect::invalid},
      {"directory", dir.file("folder.exr"), Expect::io},
      {"FIFO", dir.file("fifo.exr"), Expect::io},
  };
  t::write_bytes(files[0].path, good.substr(0, good.size() / 2));
  t::write_bytes(files[1].path, "");
  std::string flipped = good;
  std::mt19937_64 rng(kFlipSeed);
  for (int f = 0; f < 16; ++f) {
    const auto at = static_cast<std::size_t>(rng() % flipped.size());
    flipped[at] = static_cast<char>(flipped[at] ^ static_cast<char>(1u << (rng() % 8)));
  }
  t::write_bytes(files[2].path, flipped);
  t::write_bytes(files[3].path, R"({"format": "shbake.info", "schema_version": 1})");
  for (const Case& f : files) {
    // verify: the map is fine, the coefficient file is not.
    run_case(corpus, kVerify, {f.name, exr_path(), f.expect}, f.path, f.path);
    // irradiance reads a file starting with '{' as coefficients (the empty file is read as a
    // map: not an image either).
    run_case(corpus, kIrradiance, f, "", f.path);
  }
}

}  // namespace t_cli_malformed_cli_test
