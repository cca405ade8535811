// SPDX-License-Identifier: MIT
// Prompt stop through the real binary: a signal sent 2 s into a long run of each kind of
// long loop (a per-texel projection at lmax 1000, irradiance at lmax 2800 by the per-texel
// path, a BRDF quadrature, rotations at lmax 512) ends it within a second, with the
// documented status 128 + the signal (man shbake, EXIT STATUS), its one error line, the
// previous output untouched and no temporary file. The issue 18 acceptance test sends
// SIGTERM to each of the four; SIGINT, SIGHUP and SIGPIPE are each sent to one of them. A
// reader that closes standard output (`shbake project IN -o - | head -c 10`) ends the run
// the same way with status 141.
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <csignal>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include <sys/wait.h>

#include "cli/exit_codes.h"
#include "io/coeff_json.h"
#include "sh/coeffs.h"
#include "support/maps.h"
#include "support/run.h"
#include "support/temp_dir.h"

namespace t_cli_signals_cli_test {

namespace t = shbake::test;
using shbake::cli::ExitCode;
using Clock = std::chrono::steady_clock;

namespace {

// When the signal is sent: the "2 s into the run". Every run below takes far
// longer than that in every build type (at least 20 s in an optimised build on two cores),
// so the signal lands in its long loop; a run that is not running any more then fails the
// test (its workload would be too small to show anything).
constexpr double kSignalAfterSeconds = 2.0;
// The promise (man shbake, EXIT STATUS): stopped within a second of the signal. The loops
// check every ~0.1 ms of work (core/cancel.h), so the time is unwinding and exit; the
// margin is for a loaded machine.
constexpr double kPromptSeconds = 1.0;
// A run that ignores the signal is killed after this and fails the test instead of
// holding up the suite.
constexpr double kRunLimitSeconds = 60.0;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

bool running(const t::Child& child) {
  siginfo_t info{};
  return ::waitid(P_PID, static_cast<id_t>(child.pid()), &info, WEXITED | WNOHANG | WNOWAIT) == 0 &&
         info.si_pid == 0;
}

// A lat-long map with some structure, written as float EXR.
void write_map(const std::string& path, int width, int height) {
  const std::vector<float> rgb = t::render_latlong(width, height, [](shbake::Vec3 d) {
    return t::Rgb{1.0 + d.x, 1.5 + 0.5 * d.y * d.z, 2.0 - d.z};
  });
  t::write_image(path, width, height, rgb);
}

struct Stop {
  t::RunResult result;
  double seconds = 0.0;  ///< from the signal to the exit
};

// Starts shbake with `args`, waits until `started` is on its stderr (when given) and until
// kSignalAfterSeconds have passed since the start, sends `sig` and waits for the exit.
Stop stop_run(const std::vector<std::string>& args, int sig, const std::string& started = "") {
  t::RunOptions options;
  options.timeout_seconds = kRunLimitSeconds;
  const Clock::time_point start = Clock::now();
  t::Child child(t::shbake_exe(), args, options);
  if (!started.empty()) REQUIRE(child.wait_for_stderr(started, kRunLimitSeconds));
  const double left = kSignalAfterSeconds - seconds_since(start);
  if (left > 0) std::this_thread::sleep_for(std::chrono::duration<double>(left));
  REQUIRE(running(child));
  const Clock::time_point sent = Clock::now();
  child.send(sig);
  Stop s;
  s.result = child.wait();
  s.seconds = seconds_since(sent);
  return s;
}

// The documented end of a run stopped by `sig`: status 128 + sig, within a second, one
// error line naming the command and the stop, and the folder exactly as before.
void check_stopped(const Stop& s, const std::string& command, int sig, const std::string& what,
                   const t::TempDir& dir, const std::map<std::string, std::string>& before) {
  INFO(s.result.err);
  CHECK_FALSE(s.result.timed_out);
  CHECK(s.result.exit_code == static_cast<int>(shbake::cli::exit_code_for_signal(sig)));
  CHECK(s.seconds < kPromptSeconds);
  CHECK(s.result.err.find("shbake " + command + ": error: " + what +
                          "; stopped, unfinished outputs removed\n") != std::string::npos);
  CHECK(t::snapshot(dir.path()) == before);  // old output untouched, nothing new, no .tmp-
}

// The four long runs of the acceptance test, each writing into `dir` over an
// output "previous output" (which must survive the stop).
// project: 128 x 64 texels of 10^6 basis functions each, one lane (project.h): minutes.
std::vector<std::string> project_run(const t::TempDir& dir) {
  write_map(dir.file("map.exr"), 128, 64);
  t::write_bytes(dir.file("out.json"), "previous output");
  return {"project", dir.file("map.exr"), "-o", dir.file("out.json"), "--lmax", "1000",
          "--method", "per-texel", "--progress", "always"};
}
// project's first progress line: the signal is sent once the projection runs.
const std::string kProjectStarted = "[1/1]";

// irradiance: in the default frame a lat-long map at lmax 2800 is projected texel by
// texel (the separable method reaches only frames that keep the grid's polar axis there):
// 7.8 million basis functions per texel.
std::vector<std::string> irradiance_run(const t::TempDir& dir) {
  write_map(dir.file("map.exr"), 64, 32);
  t::write_bytes(dir.file("irr.json"), "previous output");
  return {"irradiance", dir.file("map.exr"), "-o", dir.file("irr.json"), "--lmax", "2800"};
}

// brdf: a very sharp GGX lobe at lmax 64 that never meets its tolerance: every texel
// refines to level 16, minutes per texel.
std::vector<std::string> brdf_run(const t::TempDir& dir) {
  t::write_bytes(dir.file("b.exr"), "previous texture");
  return {"brdf", "--model", "ggx", "--alpha", "0.001", "--lmax", "64", "--resolution", "2",
          "--tolerance", "1e-15", "--max-refinement", "16", "-o", dir.file("b.exr")};
}

// rotate: ten rotations of a coefficient file of lmax 512 (written here, as projecting
// one takes seconds); each builds the X(90) table of lmax 512 and rotates, seconds each.
std::vector<std::string> rotate_run(const t::TempDir& dir) {
  shbake::io::CoeffDocument doc;
  doc.coeffs = shbake::sh::ShCoeffs(512, 3);
  doc.color_space.input = "lin_rec709";  // a hand-made file still needs a valid colour record
  doc.color_space.input_source = "format default";
  for (int i = 0; i < doc.coeffs.size(); ++i) {
    for (int c = 0; c < 3; ++c) doc.coeffs(i, c) = std::sin(1.0 + 0.37 * i + c) / (1.0 + 0.01 * i);
  }
  t::write_bytes(dir.file("c.json"), shbake::io::format_coeff_json(doc));
  t::write_bytes(dir.file("r.json"), "previous output");
  std::vector<std::string> args{"rotate", dir.file("c.json"), "-o", dir.file("r.json")};
  for (int k = 0; k < 10; ++k) {
    args.push_back("--rotation");
    args.push_back("zyz-deg:" + std::to_string(10 + k) + ",20,30");
  }
  return args;
}

bool has_temporary(const t::TempDir& dir) {
  for (const std::string& e : dir.entries()) {
    if (e.find(".tmp-") != std::string::npos) return true;
  }
  return false;
}

}  // namespace

TEST_CASE("issue 18 acceptance: SIGTERM 2 s into project, irradiance, brdf and rotate exits 143 within 1 s, no temporary",
          "[cli][signals][acceptance]") {
  // project --lmax 1000 (per-texel forced), irradiance --lmax 2800, a brdf bake and a
  // rotate at lmax 512: each ends within a second of the signal with 143, its one error
  // line, the previous output untouched and no temporary file.
  t::TempDir dir;
  std::vector<std::string> args;
  std::string command, started;
  SECTION("project --lmax 1000 --method per-texel") {
    args = project_run(dir);
    started = kProjectStarted;
  }
  SECTION("irradiance --lmax 2800") { args = irradiance_run(dir); }
  SECTION("brdf, a GGX lobe refined to level 16") { args = brdf_run(dir); }
  SECTION("rotate at lmax 512") { args = rotate_run(dir); }
  const auto before = t::snapshot(dir.path());
  const Stop s = stop_run(args, SIGTERM, started);
  check_stopped(s, args.front(), SIGTERM, "terminated by SIGTERM", dir, before);
  CHECK(s.result.exit_code == 143);
  CHECK_FALSE(has_temporary(dir));
}

TEST_CASE("SIGINT 2 s into project --lmax 1000 (per-texel) stops it within a second", "[cli][signals]") {
  t::TempDir dir;
  const std::vector<std::string> args = project_run(dir);
  const auto before = t::snapshot(dir.path());
  check_stopped(stop_run(args, SIGINT, kProjectStarted), "project", SIGINT, "interrupted by SIGINT", dir, before);
}

TEST_CASE("SIGHUP 2 s into irradiance --lmax 2800 stops it within a second", "[cli][signals]") {
  t::TempDir dir;
  const std::vector<std::string> args = irradiance_run(dir);
  const auto before = t::snapshot(dir.path());
  check_stopped(stop_run(args, SIGHUP), "irradiance", SIGHUP, "hung up by SIGHUP", dir, before);
}

TEST_CASE("SIGPIPE 2 s into rotate at lmax 512 stops it within a second", "[cli][signals]") {
  t::TempDir dir;
  const std::vector<std::string> args = rotate_run(dir);
  const auto before = t::snapshot(dir.path());
  check_stopped(stop_run(args, SIGPIPE), "rotate", SIGPIPE, "stopped by SIGPIPE", dir, before);
}

TEST_CASE("a reader that closes standard output ends the run with 141 at once, leaving nothing",
          "[cli][signals]") {
  // `shbake project IN -o - --report R | head -c 10`: the coefficients (about 250 KB at
  // lmax 64, more than a pipe holds) are written to stdout at the end; the reader takes
  // 10 bytes and goes. The next write fails with EPIPE: a stop by SIGPIPE, as a shell
  // expects of a writer whose reader went away, with the report (written after the
  // output) not written.
  t::TempDir dir;
  write_map(dir.file("map.exr"), 64, 32);
  const auto before = t::snapshot(dir.path());
  t::RunOptions options;
  options.timeout_seconds = kRunLimitSeconds;
  t::Child child(t::shbake_exe(),
                 {"project", dir.file("map.exr"), "-o", "-", "--lmax", "64", "--report", dir.file("report.json")},
                 options);
  REQUIRE(child.wait_for_stdout(10, kRunLimitSeconds));
  const Clock::time_point closed = Clock::now();
  child.close_stdout();
  Stop s;
  s.result = child.wait();
  s.seconds = seconds_since(closed);
  check_stopped(s, "project", SIGPIPE, "<stdout>: writing: the reader closed the pipe (SIGPIPE)", dir, before);
  CHECK(s.result.exit_code == static_cast<int>(ExitCode::broken_pipe));
}

}  // namespace t_cli_signals_cli_test
