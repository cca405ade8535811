// SPDX-License-Identifier: MIT
// `shbake brdf` end to end: the real binary, its EXR read back with OpenImageIO, its sidecar
// validated against formats/brdf-sh-texture.schema.json.
#include <catch2/catch.hpp>

#include <OpenImageIO/imageio.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sys/stat.h>
#include <unistd.h>

#include "brdf/lobe_quadrature.h"
#include "brdf/sh_texture.h"
#include "cli/exit_codes.h"
#include "core/constants.h"
#include "support/maps.h"
#include "support/merl_writer.h"
#include "support/run.h"
#include "support/schema.h"
#include "support/temp_dir.h"
#include "support/zonal.h"

using shbake::cli::ExitCode;
using shbake::kPi;
namespace t = shbake::test;

namespace {

struct Exr {
  int width = 0, height = 0;
  std::vector<std::string> names;
  std::vector<std::string> types;
  std::vector<float> pixels;  // width * height * names.size(), in names order
  float at(int x, int y, const std::string& channel) const {
    for (std::size_t c = 0; c < names.size(); ++c) {
      if (names[c] == channel) return pixels[(static_cast<std::size_t>(y) * width + x) * names.size() + c];
    }
    FAIL("no channel " << channel);
    return 0.0f;
  }
};

Exr read_exr(const std::string& path) {
  auto in = OIIO::ImageInput::open(path);
  REQUIRE(in);
  const OIIO::ImageSpec& spec = in->spec();
  Exr e;
  e.width = spec.width;
  e.height = spec.height;
  e.names = spec.channelnames;
  for (int c = 0; c < spec.nchannels; ++c) e.types.push_back(spec.channelformat(c).c_str());
  e.pixels.resize(static_cast<std::size_t>(e.width) * e.height * e.names.size());
  REQUIRE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, e.pixels.data()));
  return e;
}

nlohmann::json sidecar(const std::string& path) {
  const std::string text = t::read_bytes(path);
  SHBAKE_CHECK_SCHEMA(text, "brdf-sh-texture.schema.json");
  return nlohmann::json::parse(text);
}

}  // namespace

TEST_CASE("brdf writes the documented EXR channels and a schema-valid sidecar, identical for any thread count",
          "[cli][brdf]") {
  t::TempDir one, two;
  for (const auto& [dir, threads] : std::vector<std::pair<const t::TempDir*, std::string>>{{&one, "1"}, {&two, "2"}}) {
    const t::RunResult r = t::run_shbake({"brdf", "--model", "ggx", "--alpha", "0.4", "--lmax", "3",
                                          "--resolution", "8", "-o", dir->file("ggx.exr"), "--threads", threads});
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(r.out.empty());
    CHECK(r.err.find("lmax 3 given") != std::string::npos);
  }
  CHECK(t::read_bytes(one.file("ggx.exr")) == t::read_bytes(two.file("ggx.exr")));
  CHECK(t::read_bytes(one.file("ggx.json")) == t::read_bytes(two.file("ggx.json")));
  const auto j = sidecar(one.file("ggx.json"));
  CHECK(j["texture"]["file"] == "ggx.exr");
  CHECK(j["lmax"] == 3);
  CHECK(j["num_coeffs"] == 16);
  CHECK(j["material"]["parameters"]["alpha"] == 0.4);
  CHECK(j["degree"]["source"] == "lmax");
  CHECK(one.entries().size() == 2);

  const Exr e = read_exr(one.file("ggx.exr"));
  CHECK(e.width == 8);
  CHECK(e.height == 8);
  REQUIRE(e.names.size() == 16);
  std::map<std::string, int> index;
  for (const auto& row : j["channel_mapping"]["channels"]) index[row[0].get<std::string>()] = row[1].get<int>();
  for (int i = 0; i < 16; ++i) {
    const int first = i / 4 * 4;
    char layer[64];
    std::snprintf(layer, sizeof layer, "sh_%02d_%02d_%02d_%02d.%c", first, first + 1, first + 2, first + 3, "RGBA"[i % 4]);
    INFO(layer);
    REQUIRE(index.count(layer) == 1);
    CHECK(index[layer] == i);
  }
  // Texel values are the library's projections at the texel-centre directions, rounded to
  // float (relative 6e-8 of values <= 1).
  const shbake::brdf::Material m(shbake::brdf::GgxParams{0.4, 0.04});
  const shbake::brdf::LobeProjector p(m, 3, {});
  const auto dirs = shbake::brdf::paraboloid_directions(8);
  for (const auto& [x, y] : std::vector<std::pair<int, int>>{{0, 0}, {3, 4}, {7, 2}}) {
    const auto b = p.project(dirs[static_cast<std::size_t>(y * 8 + x)]);
    for (const auto& [name, i] : index) CHECK(std::fabs(e.at(x, y, name) - b.coeffs[static_cast<std::size_t>(i)]) <= 1e-7);
  }
}

TEST_CASE("oiiotool --info -v lists the documented channel names", "[cli][brdf]") {
  if (!std::filesystem::exists("/usr/bin/oiiotool")) {
    WARN("SKIPPED: oiiotool is not installed");
    return;
  }
  t::TempDir dir;
  REQUIRE(t::run_shbake({"brdf", "--model", "lambert", "--lmax", "2", "--resolution", "4", "-o", dir.file("l.exr")}).exit_code == 0);
  const t::RunResult r = t::run_program("/usr/bin/oiiotool", {"--info", "-v", dir.file("l.exr")});
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.find("sh_0_1_2_3.R, sh_0_1_2_3.G, sh_0_1_2_3.B, sh_0_1_2_3.A, sh_4_5_6_7.R") != std::string::npos);
  CHECK(r.out.find("sh_8.R") != std::string::npos);
  CHECK(r.out.find("shbake:format: \"shbake.brdf-sh-texture\"") != std::string::npos);
  CHECK(r.out.find("DateTime") == std::string::npos);
}

TEST_CASE("brdf --max-error chooses and reports the degree, and Lambert texels are closed-form",
          "[cli][brdf]") {
  t::TempDir dir;
  const t::RunResult r = t::run_shbake({"brdf", "--model", "lambert", "--albedo", "0.5", "--resolution", "6",
                                        "--pixel-type", "half", "-o", dir.file("l.exr"), "--sidecar", dir.file("meta.json")});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.err.find("lmax 2 chosen") != std::string::npos);
  const auto j = sidecar(dir.file("meta.json"));
  CHECK(j["lmax"] == 2);
  CHECK(j["degree"]["source"] == "max-error");
  CHECK(j["degree"]["max_error"] == 0.01);
  CHECK(j["texture"]["pixel_type"] == "half");
  // Clamped cosine: 0.78 % out of band at lmax 2, 12.5 % at lmax 1.
  CHECK(std::fabs(j["out_of_band_energy"]["worst"].get<double>() - 0.0078) <= 1e-4);
  CHECK(std::fabs(j["degree"]["worst_out_of_band_by_lmax"][1].get<double>() - 0.125) <= 1e-6);
  const Exr e = read_exr(dir.file("l.exr"));
  CHECK(e.types[0] == "half");
  // B_l0 = (albedo / pi) sqrt((2l + 1) / (4 pi)) A_l everywhere, others 0; half precision
  // keeps 11 significant bits (relative 4.9e-4).
  for (int y = 0; y < 6; ++y) {
    for (int x = 0; x < 6; ++x) {
      const double b00 = 0.5 / kPi * std::sqrt(1 / (4 * kPi)) * t::clamped_cosine_a(0);
      const double b20 = 0.5 / kPi * std::sqrt(5 / (4 * kPi)) * t::clamped_cosine_a(2);
      CHECK(std::fabs(e.at(x, y, "sh_0_1_2_3.R") - b00) <= 5e-4 * b00);
      CHECK(std::fabs(e.at(x, y, "sh_4_5_6_7.B") - b20) <= 5e-4 * b20);
      CHECK(std::fabs(e.at(x, y, "sh_4_5_6_7.R")) <= 1e-6);
    }
  }
}

TEST_CASE("brdf --form isotropic writes the m >= 0 table over theta_o", "[cli][brdf][isotropic]") {
  t::TempDir dir;
  const t::RunResult r = t::run_shbake({"brdf", "--model", "phong", "--exponent", "8", "--form", "isotropic",
                                        "--resolution", "9", "--lmax", "3", "-o", dir.file("iso.exr")});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto j = sidecar(dir.file("iso.json"));
  CHECK(j["form"] == "isotropic");
  CHECK(j["stored_coeffs"] == 10);  // (lmax + 1)(lmax + 2) / 2
  CHECK(j["texture"]["height"] == 1);
  const Exr e = read_exr(dir.file("iso.exr"));
  CHECK(e.width == 9);
  CHECK(e.height == 1);
  REQUIRE(e.names.size() == 10);
  // Layers list the stored indices: (0,0) (1,0) (1,1) (2,0) | (2,1) (2,2) (3,0) (3,1) | (3,2) (3,3).
  CHECK(e.at(0, 0, "sh_00_02_03_06.R") != 0.0f);
  const shbake::brdf::Material m(shbake::brdf::PhongParams{8.0, 1.0});
  const shbake::brdf::LobeProjector p(m, 3, {});
  const auto dirs = shbake::brdf::isotropic_directions(9);
  for (int k = 0; k < 9; ++k) {
    const auto b = p.project(dirs[static_cast<std::size_t>(k)]);
    CHECK(std::fabs(e.at(k, 0, "sh_07_08_12_13.G") - b.coeffs[8]) <= 1e-7);
    CHECK(std::fabs(e.at(k, 0, "sh_14_15.G") - b.coeffs[15]) <= 1e-7);
  }
  CHECK(e.names.back() == "sh_14_15.G");  // the last layer holds two
}

TEST_CASE("the isotropic texture, turned about z as its sidecar says, rebuilds the paraboloid texture",
          "[cli][brdf][isotropic]") {
  // Both textures from the real binary. For each paraboloid texel: r = |(s, t)| (1 outside
  // the disk: the rim), the table linearly interpolated at u = (0.5 + r (N - 1)) / N as the
  // sidecar's lookup says, then B_l,0 = T_l,0, B_l,m = T_l,m cos(m phi_o),
  // B_l,-m = T_l,m sin(m phi_o), phi_o = atan2(t, s), written out here from the sidecar's
  // "rotation" text. Error budget per coefficient: linear interpolation, at most
  // (dr)^2 / 8 max |T''| on the interval, with |T''| taken from the table's second
  // differences on the interval's two ends (kCurvatureSafety for the curvature between
  // them); both bakes' quadrature tolerance (1e-6 each); float storage (6e-8 of values <= 1).
  // The paraboloid bake integrates every texel at its own w_o, so nothing is shared but the
  // material.
  constexpr double kCurvatureSafety = 2.0;
  constexpr double kStorageTol = 1e-7;
  const int res = 8, n = 65, lmax = 4;
  for (const std::vector<std::string>& model : {std::vector<std::string>{"ggx", "--alpha", "0.4"},
                                                std::vector<std::string>{"phong", "--exponent", "12"}}) {
    t::TempDir dir;
    std::vector<std::string> para{"brdf", "--lmax", std::to_string(lmax), "--model"};
    para.insert(para.end(), model.begin(), model.end());
    std::vector<std::string> iso = para;
    para.insert(para.end(), {"--resolution", std::to_string(res), "-o", dir.file("p.exr")});
    iso.insert(iso.end(), {"--form", "isotropic", "--resolution", std::to_string(n), "-o", dir.file("i.exr")});
    REQUIRE(t::run_shbake(para).exit_code == 0);
    REQUIRE(t::run_shbake(iso).exit_code == 0);
    const auto jp = sidecar(dir.file("p.json")), ji = sidecar(dir.file("i.json"));
    const Exr p = read_exr(dir.file("p.exr")), it = read_exr(dir.file("i.exr"));
    // Channel of each stored (l, m) in each texture, from the sidecars.
    std::map<int, std::string> p_channel, i_channel;
    for (const auto& row : jp["channel_mapping"]["channels"]) p_channel[row[1].get<int>()] = row[0].get<std::string>();
    for (const auto& row : ji["channel_mapping"]["channels"]) i_channel[row[1].get<int>()] = row[0].get<std::string>();
    REQUIRE(p_channel.size() == static_cast<std::size_t>((lmax + 1) * (lmax + 1)));
    REQUIRE(i_channel.size() == static_cast<std::size_t>((lmax + 1) * (lmax + 2) / 2));
    auto table = [&](int k, int l, int m) { return static_cast<double>(it.at(k, 0, i_channel.at(l * (l + 1) + m))); };
    auto second_diff = [&](int k, int l, int m) {
      const int c = std::clamp(k, 1, n - 2);
      return std::fabs(table(c + 1, l, m) - 2.0 * table(c, l, m) + table(c - 1, l, m));
    };
    for (int j = 0; j < res; ++j) {
      for (int i = 0; i < res; ++i) {
        const double s = 2.0 * (i + 0.5) / res - 1.0, tt = 1.0 - 2.0 * (j + 0.5) / res;
        const double r = std::fmin(1.0, std::hypot(s, tt)), phi = std::atan2(tt, s);
        const double x = r * (n - 1);
        const int k0 = std::min(static_cast<int>(x), n - 2);
        const double w = x - k0;
        for (int l = 0; l <= lmax; ++l) {
          for (int m = 0; m <= l; ++m) {
            const double tlm = (1.0 - w) * table(k0, l, m) + w * table(k0 + 1, l, m);
            const double bound = kCurvatureSafety * std::fmax(second_diff(k0, l, m), second_diff(k0 + 1, l, m)) / 8.0 +
                                 2e-6 + kStorageTol;
            const double want_pos = m == 0 ? tlm : tlm * std::cos(m * phi);
            const double got_pos = p.at(i, j, p_channel.at(l * (l + 1) + m));
            INFO(model[0] << " texel " << i << "," << j << " l " << l << " m " << m);
            CHECK(std::fabs(got_pos - want_pos) <= bound);
            if (m > 0) {
              const double got_neg = p.at(i, j, p_channel.at(l * (l + 1) - m));
              CHECK(std::fabs(got_neg - tlm * std::sin(m * phi)) <= bound);
            }
          }
        }
      }
    }
    // Measured: the worst error is 0.43 (ggx) and 0.47 (phong) of its bound; a wrong sign of
    // the sin term fails 1248 of the checks.
  }
}

TEST_CASE("brdf bakes measured MERL tables as R, G, B per coefficient", "[cli][brdf][merl]") {
  t::TempDir dir;
  const std::string merl = dir.file("analytic.binary");
  t::write_bytes(merl, t::merl_bytes(30, 30, 60, t::make_merl_values(30, 30, 60)));
  const t::RunResult r = t::run_shbake({"brdf", "--model", "measured", "--merl", merl, "--lmax", "1",
                                        "--resolution", "2", "--tolerance", "1e-4", "-o", dir.file("m.exr")});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto j = sidecar(dir.file("m.json"));
  CHECK(j["material"]["channels"] == nlohmann::json::array({"R", "G", "B"}));
  CHECK(j["material"]["parameters"]["table"] == "30x30x60");
  CHECK(j["material"]["parameters"]["source"].get<std::string>().find('/') == std::string::npos);
  CHECK(j["material"]["parameters"]["sha256"].get<std::string>().size() == 64);
  const Exr e = read_exr(dir.file("m.exr"));
  CHECK(e.names == std::vector<std::string>{"sh_0.R", "sh_0.G", "sh_0.B", "sh_1.R", "sh_1.G", "sh_1.B",
                                            "sh_2.R", "sh_2.G", "sh_2.B", "sh_3.R", "sh_3.G", "sh_3.B"});
  // Red is the brightest channel of the analytic BRDF the table holds.
  CHECK(e.at(0, 0, "sh_0.R") > e.at(0, 0, "sh_0.G"));
  CHECK(e.at(0, 0, "sh_0.G") > e.at(0, 0, "sh_0.B"));
}

TEST_CASE("brdf refuses bad input with documented exit codes and no output", "[cli][brdf][errors]") {
  t::TempDir dir;
  t::write_bytes(dir.file("short.binary"), "not a MERL file");
  struct Bad {
    std::vector<std::string> args;
    ExitCode code;
    std::string message;
  };
  const std::string out = dir.file("out.exr");
  const std::vector<Bad> cases{
      {{"--model", "plastic"}, ExitCode::usage, "plastic"},
      {{"--model", "phong"}, ExitCode::usage, "needs --exponent"},
      {{"--model", "ggx", "--alpha", "0.3", "--exponent", "4"}, ExitCode::usage, "--exponent does not apply to --model ggx"},
      {{"--model", "ggx", "--alpha", "0.3", "--roughness", "0.5"}, ExitCode::usage, "exactly one of --alpha"},
      {{"--model", "ggx", "--alpha", "2"}, ExitCode::usage, "alpha 2 is out of range"},
      {{"--model", "lambert", "--lmax", "2", "--max-error", "0.1"}, ExitCode::usage, "--lmax fixes the degree"},
      {{"--model", "measured", "--merl", dir.file("missing.binary")}, ExitCode::io, "missing.binary"},
      {{"--model", "measured", "--merl", dir.file("short.binary")}, ExitCode::invalid_input, "short.binary: reading MERL BRDF"},
      {{"--model", "ggx", "--alpha", "0.05", "--resolution", "4", "--max-lmax", "4"}, ExitCode::limit, "needs lmax > 4"},
  };
  for (const auto& c : cases) {
    std::vector<std::string> args{"brdf", "-o", out};
    args.insert(args.end(), c.args.begin(), c.args.end());
    const t::RunResult r = t::run_shbake(args);
    INFO(r.err);
    CHECK(r.exit_code == static_cast<int>(c.code));
    CHECK(r.err.find(c.message) != std::string::npos);
    CHECK(r.err.find("error: ") == r.err.rfind("error: "));  // one error line
    CHECK(r.err.find("error: ") < r.err.find(c.message));
    CHECK(r.out.empty());
    CHECK_FALSE(std::filesystem::exists(out));
  }
  const t::RunResult txt = t::run_shbake({"brdf", "--model", "lambert", "-o", dir.file("out.png")});
  CHECK(txt.exit_code == static_cast<int>(ExitCode::usage));
  CHECK(txt.err.find("must be an OpenEXR file") != std::string::npos);
  // An unwritable folder: nothing is left behind, not even the sidecar.
  const std::string locked = dir.file("locked");
  std::filesystem::create_directory(locked);
  ::chmod(locked.c_str(), 0500);
  if (::access(locked.c_str(), W_OK) != 0) {  // root ignores the mode
    const t::RunResult w = t::run_shbake({"brdf", "--model", "lambert", "--lmax", "1", "--resolution", "2",
                                          "-o", locked + "/x.exr"});
    CHECK(w.exit_code == static_cast<int>(ExitCode::io));
    CHECK(std::filesystem::is_empty(locked));
  }
  // The sidecar's folder unwritable: the EXR must not appear either.
  const t::RunResult s = t::run_shbake({"brdf", "--model", "lambert", "--lmax", "1", "--resolution", "2",
                                        "-o", dir.file("y.exr"), "--sidecar", dir.file("no/such/dir/y.json")});
  CHECK(s.exit_code == static_cast<int>(ExitCode::io));
  CHECK_FALSE(std::filesystem::exists(dir.file("y.exr")));
  ::chmod(locked.c_str(), 0700);
  for (const auto& e : dir.entries()) CHECK(e.find(".tmp-") == std::string::npos);
}
