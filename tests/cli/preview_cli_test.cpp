// SPDX-License-Identifier: MIT
// `shbake preview` end to end: the files it writes (read back with OpenImageIO), their
// sizes and values against independent expectations, the index against
// formats/preview.schema.json, and error exits that leave nothing behind.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "cli/exit_codes.h"
#include "support/maps.h"
#include "support/preview_image.h"
#include "support/run.h"
#include "support/schema.h"
#include "support/temp_dir.h"

namespace t_cli_preview_cli_test {

namespace t = shbake::test;
namespace fs = std::filesystem;
using shbake::Vec3;
using shbake::cli::ExitCode;

namespace {

constexpr double kPi = 3.14159265358979323846;

using Image = t::PreviewImageFile;
Image read(const std::string& path) { return t::read_preview_image(path); }

// The l <= 2 function of the tests, written out from formats/conventions.md.
std::array<double, 9> ylm(Vec3 d) {
  const double x = d.x, y = d.y, z = d.z;
  return {0.5 / std::sqrt(kPi), std::sqrt(3 / (4 * kPi)) * y, std::sqrt(3 / (4 * kPi)) * z,
          std::sqrt(3 / (4 * kPi)) * x, 0.5 * std::sqrt(15 / kPi) * x * y, 0.5 * std::sqrt(15 / kPi) * y * z,
          0.25 * std::sqrt(5 / kPi) * (3 * z * z - 1), 0.5 * std::sqrt(15 / kPi) * x * z,
          0.25 * std::sqrt(15 / kPi) * (x * x - y * y)};
}
constexpr double kCoeffs[9][3] = {{3, 2, 1.5},       {0.4, 0.3, 0.2},  {-0.3, -0.2, 0.1},
                                  {0.25, 0.1, -0.1}, {0.2, 0.1, 0.05}, {-0.15, 0.1, 0.05},
                                  {0.1, 0.2, -0.1},  {0.12, 0.0, 0.1}, {-0.08, 0.05, 0.02}};
std::array<double, 3> radiance(Vec3 d) {
  const auto y = ylm(d);
  std::array<double, 3> v{};
  for (std::size_t i = 0; i < 9; ++i) {
    for (std::size_t c = 0; c < 3; ++c) v[c] += kCoeffs[i][c] * y[i];
  }
  return v;
}
std::array<double, 3> irradiance(Vec3 n) {
  const double a[3] = {kPi, 2 * kPi / 3, kPi / 4};
  const auto y = ylm(n);
  std::array<double, 3> v{};
  for (std::size_t i = 0; i < 9; ++i) {
    for (std::size_t c = 0; c < 3; ++c) v[c] += a[i == 0 ? 0 : i < 4 ? 1 : 2] * kCoeffs[i][c] * y[i];
  }
  return v;
}

// The band-limited map (W x W/2) and a coefficient file with its exact coefficients.
void band_limited_inputs(const t::TempDir& dir, int w, std::string& map, std::string& coeffs) {
  map = dir.file("band.exr");
  coeffs = dir.file("band.json");
  t::write_image(map, w, w / 2, t::render_latlong(w, w / 2, [](Vec3 d) {
                   const auto v = radiance(d);
                   return t::Rgb{v[0], v[1], v[2]};
                 }));
  REQUIRE(t::run_shbake({"project", map, "-o", coeffs, "--lmax", "2"}).exit_code == 0);
  auto j = nlohmann::json::parse(t::read_bytes(coeffs));
  for (std::size_t i = 0; i < 9; ++i) {
    for (std::size_t c = 0; c < 3; ++c) j["coefficients"][i][c] = kCoeffs[i][c];
  }
  t::write_bytes(coeffs, j.dump(2));
}

const std::vector<std::string> kAllImages = {"latlong_map",
                                             "latlong_reconstruction",
                                             "latlong_irradiance",
                                             "latlong_irradiance_reference",
                                             "latlong_irradiance_error",
                                             "spheres_irradiance",
                                             "spheres_irradiance_reference",
                                             "spheres_irradiance_error"};

double srgb(double v) { return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1 / 2.4) - 0.055; }

}  // namespace

TEST_CASE("preview writes every image at its documented size, finite, with the index", "[cli][preview]") {
  t::TempDir dir;
  std::string map, coeffs;
  band_limited_inputs(dir, 256, map, coeffs);
  const std::string out = dir.file("out");
  constexpr int kSphere = 65;  // odd: the centre pixel of each view is the pole of the view
  const t::RunResult r = t::run_shbake({"preview", map, coeffs, "-o", out, "--width", "256", "--sphere-size",
                                        std::to_string(kSphere)});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.empty());

  const std::string index_text = t::read_bytes(out + "/preview.json");
  SHBAKE_CHECK_SCHEMA(index_text, "preview.schema.json");
  const auto index = nlohmann::json::parse(index_text);
  CHECK(index["sh"]["projected"] == false);
  CHECK(index["sh"]["lmax"] == 2);
  REQUIRE(index["images"].size() == kAllImages.size());
  std::size_t files = 1;
  for (std::size_t k = 0; k < kAllImages.size(); ++k) {
    CHECK(index["images"][k]["name"] == kAllImages[k]);
    const bool sphere = kAllImages[k].rfind("spheres", 0) == 0;
    for (const char* ext : {".exr", ".png"}) {
      const Image im = read(out + "/" + kAllImages[k] + ext);
      ++files;
      INFO(kAllImages[k] << ext);
      CHECK(im.width == (sphere ? 2 * kSphere : 256));
      CHECK(im.height == (sphere ? kSphere : 128));
      CHECK(im.channels == (sphere ? 4 : 3));
      CHECK(std::all_of(im.pixels.begin(), im.pixels.end(), [](float v) { return std::isfinite(v); }));
      CHECK(im.attribute("shbake:view") == (sphere ? "spheres" : "latlong"));
      if (sphere) {
        CHECK(im.at(0, 0, 3) == 0.0f);                       // outside the disks
        CHECK(im.at(kSphere / 2, kSphere / 2, 3) == 1.0f);   // front centre
        CHECK(im.at(kSphere + kSphere / 2, kSphere / 2, 3) == 1.0f);
      }
    }
  }
  CHECK(fs::exists(out));
  std::size_t entries = 0;
  for (const auto& e : fs::directory_iterator(out)) {
    (void)e;
    ++entries;
  }
  CHECK(entries == files);  // nothing else, no temporaries
}

TEST_CASE("preview of a band-limited map: reconstruction equals the map, irradiance the closed form",
          "[cli][preview]") {
  // The preview has the map's own size, so each preview texel holds exactly one map texel
  // and the map image is the map; the reconstruction of the exact coefficients is the same
  // function at the same texel centres. They differ by the map's float rounding (2^-24
  // relative) and the float rounding of the image: kFloatRounding.
  constexpr double kFloatRounding = 2e-7;
  t::TempDir dir;
  std::string map, coeffs;
  constexpr int kWidth = 256;
  band_limited_inputs(dir, kWidth, map, coeffs);
  const std::string out = dir.file("out");
  REQUIRE(t::run_shbake({"preview", map, coeffs, "-o", out, "--width", std::to_string(kWidth), "--sphere-size", "65",
                         "--threads", "2"})
              .exit_code == 0);
  const Image m = read(out + "/latlong_map.exr"), rec = read(out + "/latlong_reconstruction.exr");
  double worst = 0;
  for (std::size_t i = 0; i < m.pixels.size(); ++i) {
    worst = std::max(worst, std::fabs(static_cast<double>(m.pixels[i]) - rec.pixels[i]) / std::fabs(m.pixels[i]));
  }
  INFO("max relative difference map/reconstruction " << worst);
  CHECK(worst <= kFloatRounding);

  // SH irradiance at the spheres' poles against the closed form, and the brute-force
  // reference against it within the texel quadrature error, h^2 with h = pi / H
  // (tests/unit/bake/irradiance_bruteforce_test.cpp).
  const double h = kPi / (kWidth / 2);
  const Image sph = read(out + "/spheres_irradiance.exr"), sref = read(out + "/spheres_irradiance_reference.exr");
  for (const auto& [x, n] : std::vector<std::pair<int, Vec3>>{{32, {0, 0, 1}}, {65 + 32, {0, 0, -1}}}) {
    const auto e = irradiance(n);
    for (int c = 0; c < 3; ++c) {
      CHECK(sph.at(x, 32, c) == Approx(e[static_cast<std::size_t>(c)] / kPi).epsilon(kFloatRounding));
      CHECK(sref.at(x, 32, c) == Approx(e[static_cast<std::size_t>(c)] / kPi).epsilon(h * h));
    }
  }
  // Exact SH: the error image is the brute force's quadrature error, nowhere above h^2.
  const Image err = read(out + "/latlong_irradiance_error.exr");
  CHECK(*std::max_element(err.pixels.begin(), err.pixels.end()) <= h * h);

  // The exposure: the solid-angle weighted mean of (R + G + B) / 3 is L00 / (2 sqrt pi)
  // averaged over channels (only Y_00 has a non-zero mean), up to quadrature (h^2); auto
  // maps it to 0.18. The PNG holds the tone curve of the EXR value at that exposure.
  const auto index = nlohmann::json::parse(t::read_bytes(out + "/preview.json"));
  const double mean = (kCoeffs[0][0] + kCoeffs[0][1] + kCoeffs[0][2]) / 3 / (2 * std::sqrt(kPi));
  const double stops = index["exposure"]["stops"].get<double>();
  CHECK(index["exposure"]["source"] == "auto");
  CHECK(stops == Approx(std::log2(0.18 / mean)).margin(h * h));
  const Image png = read(out + "/latlong_map.png");
  CHECK(std::stod(png.attribute("shbake:exposure_stops")) == stops);
  for (const auto& [x, y] : std::vector<std::pair<int, int>>{{10, 10}, {128, 64}, {200, 100}}) {
    for (int c = 0; c < 3; ++c) {
      const double v = m.at(x, y, c) * std::exp2(stops);
      CHECK(png.at(x, y, c) == Approx(srgb(v / (1 + v))).margin(0.5 / 255 + 1e-6));
    }
  }
}

TEST_CASE("preview without a coefficient file projects the map, and irradiance files have no reconstruction",
          "[cli][preview]") {
  t::TempDir dir;
  const std::string map = t::source_dir() + "/data/sample/studio.exr";
  const std::string own = dir.file("own"), irr_dir = dir.file("irr"), irr = dir.file("irr.json");
  const t::RunResult r = t::run_shbake({"preview", map, "-o", own, "--lmax", "4", "--width", "64", "--sphere-size",
                                        "16", "--exposure", "-1.5"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto index = nlohmann::json::parse(t::read_bytes(own + "/preview.json"));
  SHBAKE_CHECK_SCHEMA(index.dump(), "preview.schema.json");
  CHECK(index["sh"]["projected"] == true);
  CHECK(index["sh"]["lmax"] == 4);
  CHECK(index["exposure"]["stops"] == -1.5);
  CHECK(index["exposure"]["source"] == "--exposure");
  CHECK(fs::exists(own + "/latlong_reconstruction.exr"));

  REQUIRE(t::run_shbake({"irradiance", map, "-o", irr}).exit_code == 0);
  const t::RunResult ri = t::run_shbake({"preview", map, irr, "-o", irr_dir, "--width", "64", "--sphere-size", "16"});
  INFO(ri.err);
  REQUIRE(ri.exit_code == 0);
  const auto iindex = nlohmann::json::parse(t::read_bytes(irr_dir + "/preview.json"));
  SHBAKE_CHECK_SCHEMA(iindex.dump(), "preview.schema.json");
  CHECK(iindex["images"].size() == kAllImages.size() - 1);
  CHECK(iindex["sh"]["kind"] == "irradiance");
  CHECK_FALSE(fs::exists(irr_dir + "/latlong_reconstruction.png"));
  // The same irradiance as the map's own lmax 2 projection: identical irradiance images.
  const t::RunResult ro = t::run_shbake({"preview", map, "-o", dir.file("own2"), "--width", "64", "--sphere-size", "16"});
  REQUIRE(ro.exit_code == 0);
  CHECK(t::read_bytes(irr_dir + "/latlong_irradiance.exr") == t::read_bytes(dir.file("own2") + "/latlong_irradiance.exr"));
}

TEST_CASE("preview output is identical for --threads 1 and 2", "[cli][preview]") {
  t::TempDir dir;
  const std::string map = t::source_dir() + "/data/sample/studio.exr";
  for (const char* threads : {"1", "2"}) {
    REQUIRE(t::run_shbake({"preview", map, "-o", dir.file(std::string("t") + threads), "--width", "64",
                           "--sphere-size", "16", "--threads", threads})
                .exit_code == 0);
  }
  for (const auto& e : fs::directory_iterator(dir.file("t1"))) {
    INFO(e.path().filename());
    CHECK(t::read_bytes(e.path().string()) == t::read_bytes(dir.file("t2") + "/" + e.path().filename().string()));
  }
}

TEST_CASE("preview errors exit with their codes and leave no outputs", "[cli][preview]") {
  t::TempDir dir;
  const std::string map = t::source_dir() + "/data/sample/studio.exr";
  const std::string garbage = dir.file("garbage.json"), plain = dir.file("plain.txt"), keep = dir.file("keep");
  t::write_bytes(garbage, "{\"format\": 1}");
  t::write_bytes(plain, "x");
  fs::create_directory(keep);
  t::write_bytes(keep + "/mine.txt", "mine");
  struct Case {
    std::vector<std::string> args;
    ExitCode expected;
    std::string message;
  };
  const std::string fresh = dir.file("fresh");
  const std::vector<Case> cases = {
      {{"preview", dir.file("missing.exr"), "-o", fresh}, ExitCode::io, "missing.exr"},
      {{"preview", map, garbage, "-o", fresh}, ExitCode::invalid_input, "garbage.json"},
      {{"preview", map, garbage, "-o", keep}, ExitCode::invalid_input, "garbage.json"},
      {{"preview", map, "-o", plain, "--width", "16", "--sphere-size", "8"}, ExitCode::io, "plain.txt"},
      {{"preview", map, "-o", fresh, "--width", "33"}, ExitCode::usage, "--width"},
      {{"preview", map, garbage, "-o", fresh, "--lmax", "3"}, ExitCode::usage, "--lmax"},
      {{"preview", map}, ExitCode::usage, "--output"},
  };
  for (const Case& c : cases) {
    const t::RunResult r = t::run_shbake(c.args);
    std::string line;
    for (const auto& a : c.args) line += a + " ";
    INFO(line << ": " << r.err);
    CHECK(r.exit_code == static_cast<int>(c.expected));
    CHECK(r.err.find(c.message) != std::string::npos);
    CHECK_FALSE(fs::exists(fresh));
  }
  CHECK(t::read_bytes(plain) == "x");
  std::vector<std::string> kept;
  for (const auto& e : fs::directory_iterator(keep)) kept.push_back(e.path().filename().string());
  CHECK(kept == std::vector<std::string>{"mine.txt"});
}

TEST_CASE("preview refuses images beyond --max-memory before reading anything", "[cli][preview]") {
  // bake::preview_memory: 130 bytes per lat-long texel, 100 per sphere pixel, 235 per
  // brute-force leaf. --width 2048 --sphere-size 8 at level 7: 130 x 2048 x 1024 + 100 x 128 +
  // 235 x 2^15 = 280 MB (267.4 MiB, said as 268), over a budget of 200 MiB and under one of 300.
  t::TempDir dir;
  const std::string out = dir.file("out");
  const std::string missing = dir.file("missing.exr");  // never opened: the estimate comes first
  const t::RunResult r = t::run_shbake({"preview", missing, "-o", out, "--width", "2048", "--sphere-size", "8",
                                        "--max-memory", "200"});
  INFO(r.err);
  CHECK(r.exit_code == static_cast<int>(ExitCode::limit));
  CHECK(r.err.find("need about 268 MiB") != std::string::npos);
  CHECK(r.err.find("more than the memory budget of 200 MiB") != std::string::npos);
  CHECK_FALSE(fs::exists(out));
  // Within the budget the estimate lets the run go on (here to the missing map).
  CHECK(t::run_shbake({"preview", missing, "-o", out, "--width", "2048", "--sphere-size", "8", "--max-memory", "300"})
            .exit_code == static_cast<int>(ExitCode::io));
  // The documented maxima need 28.8 GiB: refused at the default budget (8 GiB), at once.
  t::RunOptions quick;
  quick.timeout_seconds = 60;
  const t::RunResult big =
      t::run_shbake({"preview", missing, "-o", out, "--width", "16384", "--sphere-size", "8192"}, quick);
  INFO(big.err);
  CHECK(big.exit_code == static_cast<int>(ExitCode::limit));
  CHECK(big.err.find("more than the memory budget of 8192 MiB") != std::string::npos);
  CHECK(big.seconds < 10);
  CHECK_FALSE(fs::exists(out));
}

TEST_CASE("preview's peak memory grows by less than its documented per-texel figures", "[cli][preview]") {
  // Peak resident memory (the run report's VmHWM) of a small and a large preview of the
  // same map, one thread: the growth is at most what bake::preview_memory charges for the
  // extra texels (130 bytes a lat-long texel, 100 a sphere pixel) and at least half of it,
  // so the figures are neither exceeded nor padded. Measured: 101 and 78 bytes; 85 and 78
  // under AddressSanitizer, whose quarantine of freed blocks is off for these runs (with it,
  // the peaks include up to 256 MiB of freed temporaries: 415 and 233 bytes).
  t::TempDir dir;
  const std::string map = t::source_dir() + "/data/sample/studio.exr";
  t::RunOptions steady;
  steady.environment = t::steady_allocator_environment();
  const auto peak = [&](const std::string& width, const std::string& sphere) {
    const std::string report = dir.file("report.json");
    const t::RunResult r = t::run_shbake({"preview", map, "-o", dir.file("p" + width + "-" + sphere), "--width", width,
                                          "--sphere-size", sphere, "--reference-level", "0", "--threads", "1",
                                          "--report", report},
                                         steady);
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    return nlohmann::json::parse(t::read_bytes(report))["peak_memory_bytes"].get<double>();
  };
  const double base = peak("256", "8");
  const double latlong_texels = 1024.0 * 512 - 256.0 * 128, sphere_pixels = 2.0 * (768 * 768 - 8 * 8);
  const double latlong = (peak("1024", "8") - base) / latlong_texels;
  const double sphere = (peak("256", "768") - base) / sphere_pixels;
  INFO("bytes per lat-long texel " << latlong << ", per sphere pixel " << sphere);
  CHECK(latlong <= 130);
  CHECK(latlong >= 65);
  CHECK(sphere <= 100);
  CHECK(sphere >= 50);
}

}  // namespace t_cli_preview_cli_test
