// SPDX-License-Identifier: MIT
// Load: a scene of 200 small environments baked by the real binary with 2 threads, twice
// (the second time with --force, so every item is baked again). Both runs succeed with the
// same bytes; their peak memory is no higher than that of a scene of the first 20 items,
// so nothing is kept per item; in the asan-ubsan build (what CI runs) LeakSanitizer checks
// each shbake process at exit, which then fails with its report on stderr.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "support/maps.h"
#include "support/run.h"
#include "support/schema.h"
#include "support/temp_dir.h"

namespace t_cli_load_cli_test {

namespace t = shbake::test;
namespace fs = std::filesystem;
using Json = nlohmann::json;

namespace {

constexpr int kEnvironments = 200;
constexpr int kSmallScene = 20;
constexpr int kWidth = 128;
constexpr int kHeight = 64;
// What the 200-item runs may use above the 20-item run's peak. Keeping each item's map
// (96 KiB of floats) would add 17 MiB for the 180 extra items; the slack is a third of that:
// - kRssSlackKib plus kRssSlackFraction of the small run's peak for the variation between
//   identical runs (measured 0.4 MiB in a plain build, 0.6 MiB under AddressSanitizer);
// - kBookkeepingKibPerItem for what the run rightly holds per item until it ends: the run
//   report lists every item's inputs, outputs and notes (700 bytes of JSON each here, held
//   as a JSON tree). Measured 2.6 KiB per item in a plain build and 7.6 KiB under
//   AddressSanitizer, whose redzones pad every small block; the allowance is twice that.
// The children run with t::steady_allocator_environment(): a single malloc arena (glibc
// otherwise gives threads arenas of their own, which keep up to 6 MiB of freed memory each
// at this map size, a bounded amount that is not what this test is after) and no
// AddressSanitizer quarantine of freed blocks (256 MiB, which a longer run fills further:
// measured 475 to 482 MiB for these 200 items).
// ThreadSanitizer (the tsan preset) maps shadow memory for every heap byte the run touches:
// GCC 12's runtime keeps 4 shadow bytes and half a byte of synchronisation metadata per
// byte, so whatever the run holds per item takes 5.5 times its size in resident memory
// there. Measured: the 200-item runs hold 46 KiB per extra item under TSan (50.5 MiB against
// 42.2 MiB for 20 items) and 8.3 KiB in the ci build; over 800 items, 37 KiB against 7 KiB.
// The allowance scales by the same factor; keeping each item's map would grow by it too
// (17 MiB becomes 95 MiB), so under TSan the check still tells the two apart.
#if defined(__SANITIZE_THREAD__)  // GCC
constexpr bool kThreadSanitizer = true;
#elif defined(__has_feature)  // Clang
constexpr bool kThreadSanitizer = __has_feature(thread_sanitizer);
#else
constexpr bool kThreadSanitizer = false;
#endif
constexpr long kShadowFactorTenths = kThreadSanitizer ? 55 : 10;
constexpr long kRssSlackKib = 2048;
constexpr double kRssSlackFraction = 0.01;
constexpr long kBookkeepingKibPerItem = 16 * kShadowFactorTenths / 10;
// A run of 200 small items takes a few seconds; the limit turns a hang into a failure.
constexpr double kRunLimitSeconds = 300.0;

// A distinct smooth sky per item: brightness and tint vary with the index.
void write_sky(const std::string& path, int i) {
  const double gain = 0.5 + 0.01 * i;
  const double tint = static_cast<double>(i % 7) / 7.0;
  t::write_image(path, kWidth, kHeight, t::render_latlong(kWidth, kHeight, [=](shbake::Vec3 d) {
                   return t::Rgb{gain * (1.5 + d.y), gain * (1.0 + tint * d.x), gain * (0.8 + 0.3 * d.z)};
                 }));
}

struct BakeRun {
  t::RunResult result;
  Json report;
};

BakeRun bake(const t::TempDir& dir, const std::string& manifest, const std::vector<std::string>& extra) {
  t::RunOptions options;
  options.timeout_seconds = kRunLimitSeconds;
  options.environment = t::steady_allocator_environment();  // see kBookkeepingKibPerItem
  std::vector<std::string> args{"bake", dir.file(manifest), "--threads", "2", "--report", dir.file("report.json")};
  args.insert(args.end(), extra.begin(), extra.end());
  BakeRun run{t::run_shbake(args, options), Json()};
  if (fs::exists(dir.file("report.json"))) {
    const std::string text = t::read_bytes(dir.file("report.json"));
    SHBAKE_CHECK_SCHEMA(text, "report.schema.json");
    run.report = Json::parse(text);
    fs::remove(dir.file("report.json"));
  }
  return run;
}

// Items of a run report with status "ok".
int baked_items(const Json& report) {
  int n = 0;
  for (const Json& item : report.at("items")) n += item.at("status") == "ok" ? 1 : 0;
  return n;
}

}  // namespace

TEST_CASE("200 environments baked twice with 2 threads: same bytes, peak memory as for 20, no leak",
          "[cli][bake][load]") {
  t::TempDir dir;
  fs::create_directory(dir.path() / "maps");
  Json envs = Json::array();
  for (int i = 0; i < kEnvironments; ++i) {
    const std::string rel = "maps/sky" + std::to_string(i) + ".exr";
    write_sky(dir.file(rel), i);
    Json e{{"name", "sky" + std::to_string(i)}, {"path", rel}, {"lmax", 2 + i % 3}};
    if (i % 4 == 1) e["rotation"] = Json::array({"axis-angle-deg:0,1,0," + std::to_string(i)});
    envs.push_back(e);
  }
  auto write_manifest = [&](const std::string& file, const std::string& output, const Json& environments) {
    const Json manifest{
        {"format", "shbake.manifest"}, {"schema_version", 1}, {"output", output}, {"environments", environments}};
    const std::string text = manifest.dump(2);
    SHBAKE_CHECK_SCHEMA(text, "manifest.schema.json");
    t::write_bytes(dir.file(file), text);
  };
  write_manifest("scene.json", "out", envs);
  write_manifest("small.json", "out-small", Json(envs.begin(), envs.begin() + kSmallScene));

  const BakeRun first = bake(dir, "scene.json", {});
  INFO(first.result.err);
  REQUIRE_FALSE(first.result.timed_out);
  REQUIRE(first.result.exit_code == 0);
  CHECK(first.result.err.find("LeakSanitizer") == std::string::npos);
  CHECK(baked_items(first.report) == kEnvironments);
  const auto after_first = t::snapshot(dir.path() / "out");
  // Every environment's radiance file exists and is valid.
  int radiance = 0;
  for (const auto& [path, bytes] : after_first) {
    if (path.size() > 14 && path.compare(path.size() - 14, 14, ".radiance.json") == 0) {
      ++radiance;
      if (radiance % 50 == 1) SHBAKE_CHECK_SCHEMA(bytes, "sh-coefficients.schema.json");
    }
  }
  CHECK(radiance == kEnvironments);

  const BakeRun second = bake(dir, "scene.json", {"--force"});
  INFO(second.result.err);
  REQUIRE_FALSE(second.result.timed_out);
  REQUIRE(second.result.exit_code == 0);
  CHECK(second.result.err.find("LeakSanitizer") == std::string::npos);
  CHECK(baked_items(second.report) == kEnvironments);
  CHECK(t::snapshot(dir.path() / "out") == after_first);


  const BakeRun small = bake(dir, "small.json", {});
  REQUIRE(small.result.exit_code == 0);
  CHECK(baked_items(small.report) == kSmallScene);
  const auto peak_small = small.report.at("peak_memory_bytes").get<long long>();
  const double limit = static_cast<double>(peak_small) * (1.0 + kRssSlackFraction) +
                       static_cast<double>(kRssSlackKib + kBookkeepingKibPerItem * (kEnvironments - kSmallScene)) * 1024.0;
  for (const BakeRun* run : {&first, &second}) {
    const auto peak = run->report.at("peak_memory_bytes").get<long long>();
    INFO("peak memory: " << kSmallScene << " items " << peak_small / 1024 << " KiB, " << kEnvironments << " items "
                         << peak / 1024 << " KiB");
    CHECK(peak > 0);
    CHECK(static_cast<double>(peak) <= limit);
  }
}

TEST_CASE("a run report's peak memory is shbake's own, not that of the process that started it",
          "[cli][report]") {
  // This process touches kParentBytes before it starts shbake. Linux folds the peak of the
  // address space an exec replaces into getrusage's ru_maxrss, so a report based on it
  // would show at least kParentBytes; shbake's own peak for a 64 x 32 map is a few tens of
  // MiB (more under sanitizers), far below kOwnLimitBytes.
  constexpr std::size_t kParentBytes = std::size_t{512} << 20;
  constexpr long long kOwnLimitBytes = 256LL << 20;
  t::TempDir dir;
  write_sky(dir.file("sky.exr"), 0);
  std::vector<char> ballast(kParentBytes);
  std::memset(ballast.data(), 1, ballast.size());
  const t::RunResult r = t::run_shbake({"project", dir.file("sky.exr"), "-o", dir.file("c.json"), "--report", dir.file("r.json")});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(ballast[kParentBytes / 2] == 1);  // the ballast stayed alive (and resident) until now
  const Json report = Json::parse(t::read_bytes(dir.file("r.json")));
  const auto peak = report.at("peak_memory_bytes").get<long long>();
  INFO("reported peak " << peak / 1024 << " KiB");
  CHECK(peak > 0);
  CHECK(peak < kOwnLimitBytes);
}

}  // namespace t_cli_load_cli_test
