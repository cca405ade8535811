// SPDX-License-Identifier: MIT
// Output safety through the real binary: outputs that cannot be written (a folder that is
// a file, a folder nothing may be created in, a file-size limit standing in for a full
// disk), outputs that are the very file an input is (also through links), and SIGINT /
// SIGTERM during long runs. Each fails cleanly: the documented exit code, nothing partial
// or temporary left, and existing files byte for byte as they were.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <thread>

#include <fcntl.h>
#include <linux/fs.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli/exit_codes.h"
#include "io/color.h"
#include "support/json_checks.h"
#include "support/maps.h"
#include "support/merl_writer.h"
#include "support/run.h"
#include "support/schema.h"
#include "support/temp_dir.h"

namespace t_cli_output_safety_cli_test {

namespace fs = std::filesystem;
namespace t = shbake::test;
using shbake::cli::ExitCode;
using Json = nlohmann::json;

namespace {

int code(ExitCode c) { return static_cast<int>(c); }

// The longest a run that is told to stop may take to do so: the work in progress stops at
// its next check (a strip, a parallel part), which on these maps in a Debug or sanitizer
// build is well under a second; the margin is for a loaded machine.
constexpr double kStopSeconds = 20.0;
// Any single run of this test: a hang shows as a failure instead of a stuck suite.
constexpr double kRunLimitSeconds = 120.0;

// File-size limit (RLIMIT_FSIZE, what `ulimit -f` sets) below the size of every output the
// runs below write (the smallest, a lmax 2 coefficient file, is about 2 KiB).
constexpr long long kFileSizeLimit = 1024;

t::RunResult run(const std::vector<std::string>& args, long long file_size_limit = -1) {
  t::RunOptions options;
  options.timeout_seconds = kRunLimitSeconds;
  options.file_size_limit = file_size_limit;
  return t::run_shbake(args, options);
}

bool has_temporary(const fs::path& dir) {
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.path().filename().string().find(".tmp-") != std::string::npos) return true;
  }
  return false;
}

// A map with some structure (a vertical gradient per channel) so outputs are not trivial.
void write_map(const std::string& path, int width, int height) {
  std::vector<float> rgb(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const std::size_t i = 3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x));
      rgb[i] = 0.1f + static_cast<float>(y) / static_cast<float>(height);
      rgb[i + 1] = 0.5f + 0.25f * static_cast<float>(x % 7);
      rgb[i + 2] = 2.0f - static_cast<float>(y) / static_cast<float>(height);
    }
  }
  t::WriteOptions options;
  options.half = true;
  t::write_image(path, width, height, rgb, options);
}

// FS_IMMUTABLE_FL on a folder: nothing, root included, may create, rename or remove
// anything in it (what `chattr +i` sets). Root ignores permission bits, so a read-only
// mode does not make a folder unwritable for it; this does. Needs CAP_LINUX_IMMUTABLE and a
// file system that keeps the flag (ext4, xfs, btrfs; not tmpfs): false when it cannot be set.
bool set_immutable(const std::string& path, bool on) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd < 0) return false;
  int flags = 0;  // the kernel reads and writes an int, whatever the macro's type says
  bool ok = ::ioctl(fd, FS_IOC_GETFLAGS, &flags) == 0;
  if (ok) {
    flags = on ? (flags | FS_IMMUTABLE_FL) : (flags & ~FS_IMMUTABLE_FL);
    ok = ::ioctl(fd, FS_IOC_SETFLAGS, &flags) == 0;
  }
  ::close(fd);
  return ok;
}

// Makes `path` a folder in which files cannot be created: mode 0555 for a normal user,
// the immutable flag for root. Undone on destruction (so the TempDir can be removed).
class ReadOnlyFolder {
 public:
  explicit ReadOnlyFolder(std::string path) : path_(std::move(path)) {
    if (::geteuid() == 0) {
      immutable_ = set_immutable(path_, true);
      ok_ = immutable_;
    } else {
      fs::permissions(path_, fs::perms::owner_read | fs::perms::owner_exec);
      ok_ = true;
    }
  }
  ~ReadOnlyFolder() {
    if (immutable_) set_immutable(path_, false);
    std::error_code ec;
    fs::permissions(path_, fs::perms::owner_all, fs::perm_options::add, ec);
  }
  ReadOnlyFolder(const ReadOnlyFolder&) = delete;
  ReadOnlyFolder& operator=(const ReadOnlyFolder&) = delete;
  bool ok() const noexcept { return ok_; }

 private:
  std::string path_;
  bool immutable_ = false;
  bool ok_ = false;
};

void check_failed_cleanly(const t::RunResult& r, ExitCode expected, const std::string& named) {
  INFO("exit " << r.exit_code << "\nstderr: " << r.err);
  CHECK_FALSE(r.timed_out);
  CHECK(r.exit_code == code(expected));
  CHECK(r.err.find("error: ") != std::string::npos);
  CHECK(r.err.find(named) != std::string::npos);
}

Json manifest(const std::vector<std::pair<std::string, std::string>>& environments, int lmax = 2,
              const std::string& layout = "auto") {
  Json envs = Json::array();
  for (const auto& [name, path] : environments) {
    envs.push_back(Json{{"name", name}, {"path", path}, {"lmax", lmax}, {"layout", layout}});
  }
  return Json{{"format", "shbake.manifest"}, {"schema_version", 1}, {"output", "out"}, {"environments", envs}};
}

}  // namespace

TEST_CASE("an output whose folder is a regular file fails with an I/O error, writing nothing",
          "[cli][output-safety]") {
  // ENOTDIR whoever runs it, root included.
  t::TempDir dir;
  write_map(dir.file("sky.exr"), 32, 16);
  t::write_bytes(dir.file("file.txt"), "a file, not a folder");
  REQUIRE(run({"project", dir.file("sky.exr"), "-o", dir.file("c.json")}).exit_code == 0);
  const auto before = t::snapshot(dir.path());
  const std::string out = dir.file("file.txt/out.json");
  const std::vector<std::vector<std::string>> commands{
      {"project", dir.file("sky.exr"), "-o", out},
      {"irradiance", dir.file("sky.exr"), "-o", out},
      {"info", dir.file("sky.exr"), "-o", out},
      {"verify", dir.file("sky.exr"), dir.file("c.json"), "-o", out, "--normals", "16"},
      {"rotation-table", "--kind", "x90", "--lmax", "2", "-o", out},
      {"brdf", "--model", "lambert", "--resolution", "4", "--lmax", "1", "-o", dir.file("file.txt/t.exr")},
  };
  for (const auto& args : commands) {
    INFO(args[0]);
    check_failed_cleanly(run(args), ExitCode::io, "file.txt/");
  }
  CHECK(t::snapshot(dir.path()) == before);
}

TEST_CASE("a folder nothing may be created in fails with an I/O error and keeps its files",
          "[cli][output-safety]") {
  t::TempDir dir;
  write_map(dir.file("sky.exr"), 32, 16);
  fs::create_directory(dir.file("locked"));
  const std::string out = dir.file("locked/c.json");
  REQUIRE(run({"project", dir.file("sky.exr"), "-o", out}).exit_code == 0);
  const auto before = t::snapshot(dir.file("locked"));
  const ReadOnlyFolder locked(dir.file("locked"));
  if (!locked.ok()) {
    WARN("SKIPPED: running as root on a file system without the immutable attribute (or without "
         "CAP_LINUX_IMMUTABLE), there is no folder root cannot write in");
    return;
  }
  // Another lmax: different bytes, so the file would be replaced.
  check_failed_cleanly(run({"project", dir.file("sky.exr"), "-o", out, "--lmax", "4"}), ExitCode::io,
                       "locked/c.json: creating a temporary file");
  check_failed_cleanly(run({"irradiance", dir.file("sky.exr"), "-o", dir.file("locked/e.json"),
                            "--native-output", dir.file("n.json")}),
                       ExitCode::io, "locked/e.json");
  CHECK_FALSE(fs::exists(dir.file("n.json")));  // one group with the output that failed
  CHECK(t::snapshot(dir.file("locked")) == before);
}

TEST_CASE("a file-size limit (a full disk) fails with an I/O error and leaves existing files as they were",
          "[cli][output-safety]") {
  // RLIMIT_FSIZE makes write(2) fail with EFBIG once a file would grow beyond it, as a full
  // disk fails with ENOSPC; without shbake ignoring SIGXFSZ the process would be killed.
  t::TempDir dir;
  write_map(dir.file("sky.exr"), 32, 16);
  fs::create_directory(dir.file("maps"));
  write_map(dir.file("maps/studio.exr"), 32, 16);
  // Existing outputs from runs without the limit.
  REQUIRE(run({"project", dir.file("sky.exr"), "-o", dir.file("c.json")}).exit_code == 0);
  REQUIRE(run({"irradiance", dir.file("sky.exr"), "-o", dir.file("e.json"), "--native-output", dir.file("n.json"),
               "--shader", "glsl"})
              .exit_code == 0);
  REQUIRE(run({"rotation-table", "--kind", "x90", "--lmax", "2", "-o", dir.file("x90.json")}).exit_code == 0);
  REQUIRE(run({"brdf", "--model", "lambert", "--resolution", "4", "--lmax", "1", "-o", dir.file("t.exr")}).exit_code ==
          0);
  t::write_bytes(dir.file("scene.json"), manifest({{"studio", "maps/studio.exr"}}).dump());
  REQUIRE(run({"bake", dir.file("scene.json")}).exit_code == 0);
  const auto before = t::snapshot(dir.path());

  // The same commands with other options: every output would change.
  const std::vector<std::vector<std::string>> commands{
      {"project", dir.file("sky.exr"), "-o", dir.file("c.json"), "--lmax", "6"},
      {"irradiance", dir.file("sky.exr"), "-o", dir.file("e.json"), "--native-output", dir.file("n.json"), "--shader",
       "glsl", "--divide-by-pi"},
      // The sidecar (about 560 bytes) fits under the limit and the JSON does not: neither
      // may change.
      {"rotation-table", "--kind", "x90", "--lmax", "4", "-o", dir.file("x90.json")},
      {"brdf", "--model", "lambert", "--resolution", "8", "--lmax", "2", "-o", dir.file("t.exr")},
      {"project", dir.file("sky.exr"), "-o", dir.file("new.json")},
  };
  for (const auto& args : commands) {
    INFO(args[0]);
    const t::RunResult r = run(args, kFileSizeLimit);
    check_failed_cleanly(r, ExitCode::io, "writing");
  }
  // The bake's map changes: the item must be baked again and cannot be written.
  write_map(dir.file("maps/studio.exr"), 64, 32);
  const auto with_new_map = t::snapshot(dir.path());
  check_failed_cleanly(run({"bake", dir.file("scene.json")}, kFileSizeLimit), ExitCode::io, "writing");
  CHECK(t::snapshot(dir.path()) == with_new_map);
  std::map<std::string, std::string> expected = before;
  expected["maps/studio.exr"] = with_new_map.at("maps/studio.exr");
  CHECK(t::snapshot(dir.path()) == expected);
  CHECK_FALSE(has_temporary(dir.path()));
  CHECK_FALSE(fs::exists(dir.file("new.json")));
}

TEST_CASE("an output that is the same file as an input is refused before anything is read or written",
          "[cli][output-safety]") {
  t::TempDir dir;
  write_map(dir.file("sky.exr"), 32, 16);
  REQUIRE(run({"project", dir.file("sky.exr"), "-o", dir.file("c.json")}).exit_code == 0);
  fs::create_symlink(dir.file("sky.exr"), dir.file("link.json"));
  fs::create_hard_link(dir.file("sky.exr"), dir.file("hard.json"));
  fs::create_symlink(dir.file("c.json"), dir.file("c-link.json"));
  t::write_bytes(dir.file("scene.json"), manifest({{"sky", "sky.exr"}}).dump());
  const auto before = t::snapshot(dir.path());
  const std::string sky = dir.file("sky.exr");
  struct SameCase {
    std::string name;
    std::vector<std::string> args;
    std::string output;  // named in the message
  };
  const std::vector<SameCase> cases{
      {"-o the map", {"project", sky, "-o", sky}, sky},
      {"-o a symbolic link to the map", {"project", sky, "-o", dir.file("link.json")}, dir.file("link.json")},
      {"-o a hard link to the map", {"project", sky, "-o", dir.file("hard.json")}, dir.file("hard.json")},
      {"--report the map", {"project", sky, "-o", dir.file("x.json"), "--report", sky}, sky},
      {"--depfile the map", {"project", sky, "-o", dir.file("x.json"), "--depfile", sky}, sky},
      {"--native-output the map", {"irradiance", sky, "-o", dir.file("x.json"), "--native-output", sky}, sky},
      {"irradiance of coefficients onto themselves", {"irradiance", dir.file("c.json"), "-o", dir.file("c-link.json")},
       dir.file("c-link.json")},
      {"verify -o its coefficient file", {"verify", sky, dir.file("c.json"), "-o", dir.file("c.json")},
       dir.file("c.json")},
      {"info -o the map", {"info", sky, "-o", dir.file("hard.json")}, dir.file("hard.json")},
      {"rotate in place", {"rotate", dir.file("c.json"), "-o", dir.file("c.json"), "--rotation", "quat:1,0,0,0"},
       dir.file("c.json")},
      {"bake --report the manifest", {"bake", dir.file("scene.json"), "--report", dir.file("scene.json")},
       dir.file("scene.json")},
  };
  for (const SameCase& c : cases) {
    INFO(c.name);
    const t::RunResult r = run(c.args);
    check_failed_cleanly(r, ExitCode::usage, c.output + ": is the same file as the input");
  }
  CHECK(t::snapshot(dir.path()) == before);
  CHECK_FALSE(fs::exists(dir.file("out")));  // the bake did nothing
}

namespace {

struct ClashCase {
  std::string name;
  std::vector<std::string> args;
  std::string message;  // "ROLE PATH: is the same file as ROLE PATH", both roles named
};

// Runs each case in `dir` and checks that it is refused before anything is read or
// written: exit 1, one error naming both roles, every file of `dir` as it was.
void check_refused(const t::TempDir& dir, const std::vector<ClashCase>& cases) {
  const auto before = t::snapshot(dir.path());
  const auto entries = dir.entries();
  for (const ClashCase& c : cases) {
    INFO(c.name);
    const t::RunResult r = run(c.args);
    check_failed_cleanly(r, ExitCode::usage, c.message);
    CHECK(t::snapshot(dir.path()) == before);
    CHECK(dir.entries() == entries);
  }
}

}  // namespace

TEST_CASE("no output of a run is an input or another output: every pair of roles is refused before any work",
          "[cli][output-safety]") {
  t::TempDir dir;
  const auto f = [&](const std::string& name) { return dir.file(name); };
  write_map(f("sky.exr"), 32, 16);
  REQUIRE(run({"project", f("sky.exr"), "-o", f("c.json")}).exit_code == 0);
  // A coefficient file named like the shader next to -o e2.json, a rotation list named like
  // the sidecar of -o list.json, a MERL table named like the sidecar of -o m.exr, a config.
  fs::copy_file(f("c.json"), f("e2.glsl"));
  t::write_bytes(f("list.bin"), R"({"format": "shbake.rotation-list", "schema_version": 1, "rotations": [
    {"name": "yaw", "rotation": "axis-angle-deg:0,1,0,30"}]})");
  t::write_bytes(f("m.json"), t::merl_bytes(4, 4, 8, t::make_merl_values(4, 4, 8)));
  t::write_bytes(f("studio.ocio"), shbake::io::builtin_config_yaml());
  t::write_bytes(f("old.json"), "an earlier output");
  fs::create_symlink(f("old.json"), f("old-link.json"));
  // An earlier preview: its map image is an EXR a user may give back as a map.
  REQUIRE(run({"preview", f("sky.exr"), "-o", f("pv"), "--width", "16", "--sphere-size", "8"}).exit_code == 0);
  fs::create_directory(f("pv1"));
  fs::copy_file(f("c.json"), f("pv1/preview.json"));
  const std::string sky = f("sky.exr");
  const std::vector<std::string> lambert{"brdf", "--model", "lambert", "--resolution", "4", "--lmax", "1"};
  const auto brdf = [&](std::vector<std::string> more) {
    std::vector<std::string> a = lambert;
    a.insert(a.end(), more.begin(), more.end());
    return a;
  };
  const std::vector<ClashCase> cases{
      // project: -o, --depfile, --report and the inputs.
      {"--depfile = -o", {"project", sky, "-o", f("o.json"), "--depfile", f("o.json")},
       "--depfile " + f("o.json") + ": is the same file as -o " + f("o.json")},
      {"--report = -o", {"project", sky, "-o", f("o.json"), "--report", f("o.json")},
       "--report " + f("o.json") + ": is the same file as -o " + f("o.json")},
      {"--report = --depfile", {"project", sky, "-o", f("o.json"), "--depfile", f("d.d"), "--report", f("d.d")},
       "--report " + f("d.d") + ": is the same file as --depfile " + f("d.d")},
      {"spelt differently, not there yet", {"project", sky, "-o", f("./o.json"), "--depfile", dir.path().string() + "//o.json"},
       "--depfile " + dir.path().string() + "//o.json: is the same file as -o " + f("./o.json")},
      {"in a folder not there yet", {"project", sky, "-o", f("new/a/../o.json"), "--report", f("new/o.json")},
       "--report " + f("new/o.json") + ": is the same file as -o " + f("new/a/../o.json")},
      {"through a symbolic link", {"project", sky, "-o", f("old-link.json"), "--report", f("old.json")},
       "--report " + f("old.json") + ": is the same file as -o " + f("old-link.json")},
      {"--ocio-config = -o", {"project", sky, "-o", f("studio.ocio"), "--ocio-config", f("studio.ocio")},
       "-o " + f("studio.ocio") + ": is the same file as the input " + f("studio.ocio") + " (--ocio-config)"},
      // Without the claim up front, the report of this run (which fails before it reads
      // the map) would replace the map.
      {"--report = the map", {"project", sky, "-o", f("o.json"), "--axes", "bogus", "--report", sky},
       "--report " + sky + ": is the same file as the input " + sky},
      // irradiance: -o, --native-output, --shader-output, the default shader path.
      {"--native-output = -o", {"irradiance", sky, "-o", f("e.json"), "--native-output", f("e.json")},
       "--native-output " + f("e.json") + ": is the same file as -o " + f("e.json")},
      {"--shader-output = -o", {"irradiance", sky, "-o", f("e.json"), "--shader", "glsl", "--shader-output", f("e.json")},
       "--shader-output " + f("e.json") + ": is the same file as -o " + f("e.json")},
      {"--shader-output = --native-output", {"irradiance", sky, "-o", f("e.json"), "--native-output", f("n.json"),
                                             "--shader", "hlsl", "--shader-output", f("n.json")},
       "--shader-output " + f("n.json") + ": is the same file as --native-output " + f("n.json")},
      {"the shader next to -o = --native-output", {"irradiance", sky, "-o", f("e.json"), "--shader", "glsl",
                                                   "--native-output", f("e.glsl")},
       "the shader snippet " + f("e.glsl") + ": is the same file as --native-output " + f("e.glsl")},
      {"the shader next to -o = INPUT", {"irradiance", f("e2.glsl"), "-o", f("e2.json"), "--shader", "glsl"},
       "the shader snippet " + f("e2.glsl") + ": is the same file as the input " + f("e2.glsl")},
      {"--depfile = --shader-output", {"irradiance", sky, "-o", f("e.json"), "--shader", "glsl", "--shader-output",
                                       f("s.glsl"), "--depfile", f("s.glsl")},
       "--depfile " + f("s.glsl") + ": is the same file as --shader-output " + f("s.glsl")},
      // brdf: -o, --sidecar, the default sidecar, --merl.
      {"--sidecar = -o", brdf({"-o", f("t.exr"), "--sidecar", f("t.exr")}),
       "--sidecar " + f("t.exr") + ": is the same file as -o " + f("t.exr")},
      {"the default sidecar = --report", brdf({"-o", f("t.exr"), "--report", f("t.json")}),
       "the sidecar " + f("t.json") + ": is the same file as --report " + f("t.json")},
      {"the default sidecar = --depfile", brdf({"-o", f("t.exr"), "--depfile", f("t.json")}),
       "the sidecar " + f("t.json") + ": is the same file as --depfile " + f("t.json")},
      {"the default sidecar = --merl", {"brdf", "--model", "measured", "--merl", f("m.json"), "--resolution", "4",
                                        "--lmax", "1", "-o", f("m.exr")},
       "the sidecar " + f("m.json") + ": is the same file as the input " + f("m.json") + " (--merl)"},
      {"-o = --merl", {"brdf", "--model", "measured", "--merl", f("m.json"), "--lmax", "1", "-o", f("m.json")},
       "-o " + f("m.json") + ": is the same file as the input " + f("m.json") + " (--merl)"},
      // rotation-table: -o, --data, the default sidecar, --rotations.
      {"--data = -o", {"rotation-table", "--kind", "x90", "-o", f("x.json"), "--data", "x.json"},
       "--data " + f("x.json") + ": is the same file as -o " + f("x.json")},
      {"the default sidecar = --report", {"rotation-table", "--kind", "x90", "-o", f("x.json"), "--report", f("x.bin")},
       "the binary sidecar " + f("x.bin") + ": is the same file as --report " + f("x.bin")},
      {"the default sidecar = --rotations", {"rotation-table", "--kind", "matrices", "--rotations", f("list.bin"), "-o",
                                             f("list.json")},
       "the binary sidecar " + f("list.bin") + ": is the same file as the input " + f("list.bin") + " (--rotations)"},
      {"-o = --rotations", {"rotation-table", "--kind", "matrices", "--rotations", f("list.bin"), "-o", f("list.bin"),
                            "--data", "other.bin"},
       "-o " + f("list.bin") + ": is the same file as the input " + f("list.bin") + " (--rotations)"},
      // preview: the folder, its files, the map and the SH file.
      {"--report = a preview file", {"preview", sky, "-o", f("pv2"), "--report", f("pv2/preview.json")},
       "the preview file " + f("pv2/preview.json") + ": is the same file as --report " + f("pv2/preview.json")},
      {"--depfile = the folder", {"preview", sky, "-o", f("pv2"), "--depfile", f("pv2")},
       "--depfile " + f("pv2") + ": is the same file as -o " + f("pv2")},
      {"the map = a preview file", {"preview", f("pv/latlong_map.exr"), "-o", f("pv")},
       "the preview file " + f("pv/latlong_map.exr") + ": is the same file as the input " + f("pv/latlong_map.exr")},
      {"the SH file = a preview file", {"preview", sky, f("pv1/preview.json"), "-o", f("pv1")},
       "the preview file " + f("pv1/preview.json") + ": is the same file as the input " + f("pv1/preview.json")},
      // rotate, verify, info: -o against --depfile and --report.
      {"rotate --depfile = -o", {"rotate", f("c.json"), "-o", f("r.json"), "--rotation", "quat:1,0,0,0", "--depfile",
                                 f("r.json")},
       "--depfile " + f("r.json") + ": is the same file as -o " + f("r.json")},
      {"verify --report = -o", {"verify", sky, f("c.json"), "-o", f("v.txt"), "--normals", "16", "--report", f("v.txt")},
       "--report " + f("v.txt") + ": is the same file as -o " + f("v.txt")},
      {"info --report = -o", {"info", sky, "-o", f("i.txt"), "--report", f("i.txt")},
       "--report " + f("i.txt") + ": is the same file as -o " + f("i.txt")},
  };
  check_refused(dir, cases);
  CHECK_FALSE(fs::exists(f("new")));
  CHECK_FALSE(fs::exists(f("pv2")));
}

TEST_CASE("several outputs may go to /dev/null, but no output may have a temporary file's name",
          "[cli][output-safety]") {
  t::TempDir dir;
  write_map(dir.file("sky.exr"), 32, 16);
  struct stat st {};
  if (::stat("/dev/null", &st) == 0 && S_ISCHR(st.st_mode)) {
    const t::RunResult r = run({"irradiance", dir.file("sky.exr"), "-o", "/dev/null", "--native-output", "/dev/null",
                                "--report", "/dev/null"});
    INFO(r.err);
    CHECK(r.exit_code == 0);
  } else {
    WARN("SKIPPED: /dev/null is not a character device here");
  }
  const std::string temp_like = dir.file(".c.json.tmp-AbC123.part");
  check_failed_cleanly(run({"project", dir.file("sky.exr"), "-o", temp_like}), ExitCode::usage,
                       "-o " + temp_like + ": has the name of a temporary file");
  CHECK(dir.entries() == std::vector<std::string>{"sky.exr"});
}

namespace {

// Ends a reader thread still blocked opening `fifo` (nobody opened it for writing): a
// writer that opens and closes it gives the reader an end of file.
void release_reader(const std::string& fifo) {
  const int fd = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
  if (fd >= 0) ::close(fd);
}

}  // namespace

TEST_CASE("an output FIFO is written when a reader has it open, and refused promptly when none does",
          "[cli][output-safety][fifo]") {
  t::TempDir dir;
  const std::string sky = dir.file("sky.exr"), fifo = dir.file("pipe");
  write_map(sky, 32, 16);
  REQUIRE(run({"project", sky, "-o", dir.file("c.json")}).exit_code == 0);
  const std::string expected = t::read_bytes(dir.file("c.json"));
  fs::remove(dir.file("c.json"));
  REQUIRE(::mkfifo(fifo.c_str(), 0644) == 0);
  SECTION("a reader, there before shbake or a moment after it (mkfifo p; consumer < p & shbake ... -o p)") {
    for (const int delay_ms : {0, 300}) {
      INFO("reader opens after " << delay_ms << " ms");
      std::string received;
      std::thread reader([&] {
        std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
        received = t::read_bytes(fifo);
      });
      const t::RunResult r = run({"project", sky, "-o", fifo});
      release_reader(fifo);
      reader.join();
      INFO(r.err);
      CHECK(r.exit_code == 0);
      CHECK(received == expected);
    }
  }
  SECTION("no reader: exit 2 after a short wait, and no file of the group is written") {
    for (const auto& args : std::vector<std::vector<std::string>>{
             {"project", sky, "-o", fifo},
             {"irradiance", sky, "-o", fifo, "--native-output", dir.file("n.json")},
             {"project", sky, "-o", dir.file("c.json"), "--report", fifo}}) {
      INFO(args[0] << " " << args[3] << " " << args.back());
      const t::RunResult r = run(args);
      check_failed_cleanly(r, ExitCode::io, fifo + ": cannot write output: is a FIFO (named pipe) with no reader");
      CHECK(r.seconds < kStopSeconds);
    }
    // The report was the only output that failed; -o was written before it.
    CHECK(t::read_bytes(dir.file("c.json")) == expected);
    CHECK_FALSE(fs::exists(dir.file("n.json")));
    CHECK_FALSE(has_temporary(dir.path()));
  }
  SECTION("a reader that stops reading does not keep shbake from stopping at SIGTERM") {
    // A reader that opens the FIFO and never reads: the pipe buffer (64 KiB on Linux) fills,
    // and the writer waits. The output at lmax 48 is 7203 coefficients, well over 64 KiB.
    const int reader = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
    REQUIRE(reader >= 0);
    t::RunOptions options;
    options.timeout_seconds = kRunLimitSeconds;
    t::Child child(t::shbake_exe(), {"project", sky, "-o", fifo, "--lmax", "48"}, options);
    // Long enough for the run to reach the full pipe in any build type; either way SIGTERM
    // must stop it.
    std::this_thread::sleep_for(std::chrono::seconds(3));
    child.send(SIGTERM);
    const t::RunResult r = child.wait();
    ::close(reader);
    INFO(r.err);
    CHECK_FALSE(r.timed_out);
    CHECK(r.exit_code == code(ExitCode::terminated));
    CHECK(dir.entries() == std::vector<std::string>{"pipe", "sky.exr"});
  }
}

namespace {

// Maps that take long to project: cube strips (per-texel projection, no fast kernel) at
// lmax 64, (lmax + 1)^2 = 4225 basis functions per texel; 512 x 3072 takes minutes in a
// Debug build, so a signal always arrives in the middle.
constexpr int kBigFace = 512;
constexpr int kLongLmax = 64;

// Starts `project` of dir/big.exr at kLongLmax (far longer than any test waits) and waits
// until its progress line shows that it is projecting. `options` gets kRunLimitSeconds.
std::unique_ptr<t::Child> start_long_project(const t::TempDir& dir, t::RunOptions options) {
  options.timeout_seconds = kRunLimitSeconds;
  auto child = std::make_unique<t::Child>(
      t::shbake_exe(),
      std::vector<std::string>{"project", dir.file("big.exr"), "-o", dir.file("out.json"), "--lmax",
                               std::to_string(kLongLmax), "--layout", "strip-v", "--progress", "always"},
      options);
  REQUIRE(child->wait_for_stderr("[1/1]", kStopSeconds));
  return child;
}

}  // namespace

TEST_CASE("SIGINT and SIGTERM stop a long project: exit 130 / 143, no output, no temporary file",
          "[cli][output-safety][signals]") {
  t::TempDir dir;
  write_map(dir.file("big.exr"), kBigFace, 6 * kBigFace);
  t::write_bytes(dir.file("out.json"), "previous output");
  for (const auto& [sig, expected] : {std::pair{SIGINT, ExitCode::interrupted}, std::pair{SIGTERM, ExitCode::terminated}}) {
    INFO("signal " << sig);
    t::RunOptions options;
    options.timeout_seconds = kRunLimitSeconds;
    t::Child child(t::shbake_exe(),
                   {"project", dir.file("big.exr"), "-o", dir.file("out.json"), "--lmax", std::to_string(kLongLmax),
                    "--layout", "strip-v", "--progress", "always", "--report", dir.file("report.json")},
                   options);
    REQUIRE(child.wait_for_stderr("[1/1]", kStopSeconds));
    child.send(sig);
    const t::RunResult r = child.wait();
    INFO(r.err);
    CHECK_FALSE(r.timed_out);
    CHECK(r.exit_code == code(expected));
    CHECK(r.err.find(sig == SIGINT ? "error: interrupted by SIGINT" : "error: terminated by SIGTERM") !=
          std::string::npos);
    CHECK(t::read_bytes(dir.file("out.json")) == "previous output");
    CHECK_FALSE(fs::exists(dir.file("report.json")));  // an interrupted run writes nothing more
    CHECK(dir.entries().size() == 2);
  }
}

TEST_CASE("a second SIGINT stops at once, still without temporary files", "[cli][output-safety][signals]") {
  t::TempDir dir;
  write_map(dir.file("big.exr"), kBigFace, 6 * kBigFace);
  const auto child = start_long_project(dir, {});
  child->send(SIGINT);
  child->send(SIGINT);
  const t::RunResult r = child->wait();
  INFO(r.err);
  // Either the first request was honoured before the second arrived (exit 130), or the
  // second ended the process by SIGINT's default action (which a parent also sees as 130).
  CHECK(r.exit_code == code(ExitCode::interrupted));
  CHECK(dir.entries() == std::vector<std::string>{"big.exr"});
}

TEST_CASE("a SIGINT that was ignored when shbake started stays ignored", "[cli][output-safety][signals]") {
  // A background job of a non-interactive shell starts with SIGINT ignored; the watcher
  // blocks the signal, and Linux queues a blocked signal even when it is ignored, so shbake
  // itself must drop it. SIGTERM (not ignored) then stops the run as usual.
  t::TempDir dir;
  write_map(dir.file("big.exr"), kBigFace, 6 * kBigFace);
  t::RunOptions options;
  options.ignore_sigint = true;
  const auto child = start_long_project(dir, options);
  child->send(SIGINT);
  // Still running a second later: not stopped by the SIGINT. (The whole run takes far
  // longer than that in every build type.)
  ::usleep(1000 * 1000);
  siginfo_t info{};
  REQUIRE(::waitid(P_PID, static_cast<id_t>(child->pid()), &info, WEXITED | WNOHANG | WNOWAIT) == 0);
  CHECK(info.si_pid == 0);
  child->send(SIGTERM);
  const t::RunResult r = child->wait();
  INFO(r.err);
  CHECK(r.exit_code == code(ExitCode::terminated));
  CHECK(r.err.find("interrupted") == std::string::npos);
  CHECK(dir.entries() == std::vector<std::string>{"big.exr"});
}

TEST_CASE("SIGINT during a bake keeps the finished items, writes nothing of the others, leaves no temporary",
          "[cli][output-safety][signals]") {
  t::TempDir dir;
  write_map(dir.file("small.exr"), 8, 48);
  write_map(dir.file("big1.exr"), kBigFace, 6 * kBigFace);
  write_map(dir.file("big2.exr"), kBigFace, 6 * kBigFace);
  const Json m = manifest({{"small", "small.exr"}, {"big1", "big1.exr"}, {"big2", "big2.exr"}}, kLongLmax, "strip-v");
  const std::string text = m.dump(2);
  SHBAKE_CHECK_SCHEMA(text, "manifest.schema.json");
  t::write_bytes(dir.file("scene.json"), text);
  t::RunOptions options;
  options.timeout_seconds = kRunLimitSeconds;
  t::Child child(t::shbake_exe(), {"bake", dir.file("scene.json"), "--progress", "always"}, options);
  // The first item is done once the second starts.
  REQUIRE(child.wait_for_stderr("[2/3] environment big1", kRunLimitSeconds));
  child.send(SIGINT);
  const t::RunResult r = child.wait();
  INFO(r.err);
  CHECK_FALSE(r.timed_out);
  CHECK(r.exit_code == code(ExitCode::interrupted));
  CHECK(r.err.find("shbake bake: error: interrupted by SIGINT") != std::string::npos);
  CHECK_FALSE(has_temporary(dir.path()));
  // small: its outputs and records, complete and valid.
  const std::string radiance = t::read_bytes(dir.file("out/small.radiance.json"));
  SHBAKE_CHECK_SCHEMA(radiance, "sh-coefficients.schema.json");
  CHECK(t::first_nonfinite(Json::parse(radiance)) == "");
  CHECK(fs::exists(dir.file("out/.shbake/small.radiance.json.record.json")));
  CHECK(fs::exists(dir.file("out/small.irradiance.json")));
  // big1 (interrupted) and big2 (not started): nothing.
  for (const auto& e : fs::recursive_directory_iterator(dir.file("out"))) {
    INFO(e.path().string());
    CHECK(e.path().filename().string().find("big") == std::string::npos);
  }
  // The next bake knows what is done: small is up to date, the others are not.
  const t::RunResult plan = run({"bake", dir.file("scene.json"), "--dry-run", "--json"});
  REQUIRE(plan.exit_code == 0);
  const Json p = Json::parse(plan.out);
  REQUIRE(p["items"].size() == 3);
  CHECK(p["items"][0]["up_to_date"] == true);
  CHECK(p["items"][1]["up_to_date"] == false);
  CHECK(p["items"][2]["up_to_date"] == false);
}

}  // namespace t_cli_output_safety_cli_test
