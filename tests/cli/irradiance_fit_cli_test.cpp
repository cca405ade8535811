// SPDX-License-Identifier: MIT
// `shbake irradiance --window nonnegative-fit` end to end on a synthetic sky with a 1e5 sun:
// the written irradiance (coefficients and matrices) is >= 0 at a dense set of normals
// evaluated here, its RMS change is at most the nonnegative window's, the record has no band
// weights, engine targets carry the fitted numbers, and lmax above 8 is refused.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "cli/exit_codes.h"
#include "core/constants.h"
#include "sh/basis.h"
#include "support/maps.h"
#include "support/run.h"
#include "support/schema.h"
#include "support/sphere.h"
#include "support/temp_dir.h"

namespace t_cli_irradiance_fit_cli_test {

namespace t = shbake::test;
using shbake::Vec3;
using shbake::cli::ExitCode;

namespace {

// A sky of 1 over the upper hemisphere (+y), 0.05 below, and a sun of 1e5 in the texels
// within 0.81 degrees of a direction 30 degrees above the horizon: its plain irradiance
// rings below zero at every lmax up to 8 on the side away from the sun.
std::string sun_map(const t::TempDir& dir) {
  const std::string map = dir.file("sun.exr");
  const Vec3 sun{std::cos(shbake::kPi / 6), std::sin(shbake::kPi / 6), 0.0};
  t::write_image(map, 512, 256, t::render_latlong(512, 256, [sun](Vec3 d) {
    const double v = dot(d, sun) > 0.9999 ? 1e5 : (d.y > 0 ? 1.0 : 0.05);
    return t::Rgb{v, 0.9 * v, 0.8 * v};
  }));
  return map;
}

nlohmann::json bake(const std::string& map, const std::string& window, const std::string& lmax,
                    const std::string& threads = "1") {
  const t::RunResult r = t::run_shbake({"irradiance", map, "-o", "-", "--window", window, "--lmax", lmax,
                                        "--threads", threads});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  SHBAKE_CHECK_SCHEMA(r.out, "irradiance.schema.json");
  return nlohmann::json::parse(r.out);
}

std::vector<std::vector<double>> coefficients(const nlohmann::json& j) {
  return j["coefficients"].get<std::vector<std::vector<double>>>();
}

// Per channel, the least value of the written SH at 100 000 random normals and 20 000 on a
// Fibonacci spiral (none of them the fit's own constraint normals).
std::vector<double> lowest(const std::vector<std::vector<double>>& c, int lmax) {
  const shbake::sh::Basis basis(lmax);
  std::vector<double> y(c.size()), low(3, 1e300);
  std::vector<Vec3> normals = t::random_dirs(100000, 7);
  for (const Vec3 n : t::fibonacci_dirs(20000)) normals.push_back(n);
  for (const Vec3 n : normals) {
    basis.eval(n, y);
    for (std::size_t ch = 0; ch < 3; ++ch) {
      double v = 0.0;
      for (std::size_t i = 0; i < c.size(); ++i) v += c[i][ch] * y[i];
      low[ch] = std::min(low[ch], v);
    }
  }
  return low;
}

// The E_2(n) = n^T M n the file's matrix of `channel` gives.
double matrix_value(const nlohmann::json& j, const char* channel, Vec3 n) {
  const auto m = j["matrices"][channel].get<std::vector<std::vector<double>>>();
  const double v[4] = {n.x, n.y, n.z, 1.0};
  double s = 0.0;
  for (std::size_t r = 0; r < 4; ++r) {
    for (std::size_t k = 0; k < 4; ++k) s += v[r] * m[r][k] * v[k];
  }
  return s;
}

// sqrt(sum_i (a_i - b_i)^2 / 4 pi) per channel: the RMS over the sphere by Parseval.
std::vector<double> rms_between(const std::vector<std::vector<double>>& a, const std::vector<std::vector<double>>& b) {
  std::vector<double> out(3, 0.0);
  for (std::size_t ch = 0; ch < 3; ++ch) {
    for (std::size_t i = 0; i < a.size(); ++i) out[ch] += (a[i][ch] - b[i][ch]) * (a[i][ch] - b[i][ch]);
    out[ch] = std::sqrt(out[ch] / (4.0 * shbake::kPi));
  }
  return out;
}

}  // namespace

TEST_CASE("irradiance --window nonnegative-fit of a 1e5 sun is >= 0 and closer than the nonnegative window",
          "[cli][irradiance][nonneg]") {
  t::TempDir dir;
  const std::string map = sun_map(dir);
  for (const std::string lmax : {"2", "4"}) {
    INFO("lmax " << lmax);
    const int l = std::stoi(lmax);
    const nlohmann::json fit = bake(map, "nonnegative-fit", lmax);
    const nlohmann::json plain = bake(map, "none", lmax);
    const nlohmann::json window = bake(map, "nonnegative", lmax);
    const auto& w = fit["window"];
    CHECK(w["name"] == "nonnegative-fit");
    CHECK(w["applied"] == true);
    CHECK_FALSE(w.contains("weights"));  // coefficients change one by one, not by band
    CHECK_FALSE(w.contains("width"));
    const auto c = coefficients(fit), e = coefficients(plain);
    // The plain irradiance rings below zero in every channel; the fit's is >= 0 at 120 000
    // normals of its own. The fit keeps a margin of 1e-7 of the mean irradiance (about 17
    // here) above 0, far above the rounding of a sum of at most 25 terms, so no tolerance.
    const auto low_plain = lowest(e, l), low_fit = lowest(c, l);
    for (std::size_t ch = 0; ch < 3; ++ch) {
      INFO("channel " << ch);
      CHECK(low_plain[ch] < 0.0);
      CHECK(w["min_before"][ch].get<double>() < 0.0);
      CHECK(low_fit[ch] >= 0.0);
      CHECK(w["min_after"][ch].get<double>() >= 0.0);
    }
    // The recorded RMS change is the distance to the plain coefficients (Parseval), and at
    // most the window's: the window's result is one non-negative irradiance (its bands
    // scaled, odd bands above 1 still 0), the fit the nearest one. The fit's margin can
    // cost up to 1e-7 of the mean (2e-6 here) beyond the nearest point: allowed 1e-5.
    const auto change = rms_between(c, e);
    for (std::size_t ch = 0; ch < 3; ++ch) {
      INFO("channel " << ch << ": fit " << change[ch] << ", window " << window["window"]["rms_change"][ch]);
      CHECK(w["rms_change"][ch].get<double>() == Approx(change[ch]).epsilon(1e-12));
      CHECK(change[ch] > 0.0);
      CHECK(change[ch] <= window["window"]["rms_change"][ch].get<double>() + 1e-5);
    }
    // An irradiance has no odd band above 1 (A_l = 0): the fit keeps them 0.
    for (int i = 9; i < 16 && i < static_cast<int>(c.size()); ++i) {
      for (std::size_t ch = 0; ch < 3; ++ch) CHECK(c[static_cast<std::size_t>(i)][ch] == 0.0);
    }
    // The representation lN+nonneg is the same fit over every band (sh/nonneg_fit.h): >= 0 too.
    const t::RunResult rep = t::run_shbake({"irradiance", map, "-o", "-", "--representation", "l" + lmax + "+nonneg"});
    REQUIRE(rep.exit_code == 0);
    const auto low_rep = lowest(coefficients(nlohmann::json::parse(rep.out)), l);
    for (std::size_t ch = 0; ch < 3; ++ch) CHECK(low_rep[ch] >= 0.0);
    // The matrices are built from the fitted coefficients: at lmax 2, n^T M n is the SH sum
    // (to rounding, 1e-12 of the peak) and so >= 0 as well.
    if (l == 2) {
      const shbake::sh::Basis basis(2);
      std::vector<double> y(9);
      double worst = 0.0, least = 1e300;
      for (const Vec3 n : t::fibonacci_dirs(20000)) {
        basis.eval(n, y);
        double sh = 0.0;
        for (std::size_t i = 0; i < 9; ++i) sh += c[i][0] * y[i];
        const double m = matrix_value(fit, "R", n);
        worst = std::max(worst, std::fabs(m - sh));
        least = std::min(least, m);
      }
      CHECK(worst <= 1e-12 * c[0][0]);
      CHECK(least >= 0.0);
    }
  }
}

TEST_CASE("irradiance --window nonnegative-fit: same bytes for --threads 1 and 2, targets carry the fit, lmax 9 refused",
          "[cli][irradiance][nonneg]") {
  t::TempDir dir;
  const std::string map = sun_map(dir);
  const std::string one = dir.file("one.json"), two = dir.file("two.json");
  for (const auto& [out, threads] : std::vector<std::pair<std::string, std::string>>{{one, "1"}, {two, "2"}}) {
    const t::RunResult r = t::run_shbake({"irradiance", map, "-o", out, "--lmax", "4", "--threads", threads,
                                          "--window", "nonnegative-fit"});
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
  }
  CHECK(t::read_bytes(one) == t::read_bytes(two));

  // DirectX keeps the frame and stores (-1)^m A_l L'_lm: the fitted E'_lm of the native file.
  const std::string dx = dir.file("sun.dx.json"), native = dir.file("sun.native.json");
  const t::RunResult r = t::run_shbake({"irradiance", map, "-o", dx, "--lmax", "4", "--target", "directx",
                                        "--native-output", native, "--window", "nonnegative-fit"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto target = nlohmann::json::parse(t::read_bytes(dx));
  const auto c = coefficients(nlohmann::json::parse(t::read_bytes(native)));
  CHECK(t::read_bytes(native) == t::read_bytes(one));
  CHECK(target["shbake"]["window"] == "nonnegative-fit");
  for (int i = 0; i < 25; ++i) {
    const int l = static_cast<int>(std::sqrt(static_cast<double>(i)));
    const double sign = (i - l * (l + 1)) % 2 != 0 ? -1.0 : 1.0;
    const auto k = static_cast<std::size_t>(i);
    // L'_lm = E'_lm / A_l and back: two roundings, 1e-15 of the largest coefficient.
    CHECK(std::fabs(sign * target["R"][k].get<double>() - c[k][0]) <= 1e-15 * c[0][0]);
    CHECK(std::fabs(sign * target["B"][k].get<double>() - c[k][2]) <= 1e-15 * c[0][2]);
  }

  // Above lmax 8 the fit is not offered: exit 4 before any work, nothing written.
  const std::string high = dir.file("high.json");
  const t::RunResult refused = t::run_shbake({"irradiance", map, "-o", high, "--lmax", "9", "--window",
                                              "nonnegative-fit"});
  CHECK(refused.exit_code == static_cast<int>(ExitCode::unsupported));
  CHECK(refused.err.find("nonnegative-fit") != std::string::npos);
  CHECK(refused.err.find("lmax 8") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(high));
}

}  // namespace t_cli_irradiance_fit_cli_test
