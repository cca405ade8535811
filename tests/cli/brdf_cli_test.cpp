// SPDX-License-Identifier: MIT
// `shbake brdf` end to end: the real binary, its multi-part EXR read back with OpenImageIO,
// its sidecar validated against formats/brdf-sh-texture.schema.json.
#include <catch2/catch.hpp>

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
#include "support/brdf_texture_files.h"
#include "support/maps.h"
#include "support/merl_writer.h"
#include "support/run.h"
#include "support/schema.h"
#include "support/temp_dir.h"
#include "support/zonal.h"

namespace t_cli_brdf_cli_test {

using shbake::cli::ExitCode;
using shbake::kPi;
namespace t = shbake::test;
namespace fs = std::filesystem;

namespace {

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
  CHECK(j["texture"]["files"][0]["file"] == "ggx.exr");
  CHECK(j["texture"]["files"][0]["container"] == "openexr");
  CHECK(j["texture"]["layers"] == 4);
  CHECK(j["lmax"] == 3);
  CHECK(j["num_coeffs"] == 16);
  CHECK(j["material"]["parameters"]["alpha"] == 0.4);
  CHECK(j["degree"]["source"] == "lmax");
  CHECK(one.entries().size() == 2);

  const t::ExrParts e = t::read_exr_parts(one.file("ggx.exr"));
  CHECK(e.width == 8);
  CHECK(e.height == 8);
  // One RGBA part per layer of four coefficients, named as the layer, at every lmax with
  // four-digit indices.
  REQUIRE(e.part_names.size() == 4);
  std::map<std::string, int> index;
  for (const auto& [name, c] : t::sidecar_channels(j)) index[name] = c.index;
  REQUIRE(index.size() == 16);
  for (int i = 0; i < 16; ++i) {
    const int first = i / 4 * 4;
    char layer[64];
    std::snprintf(layer, sizeof layer, "sh_%04d_%04d_%04d_%04d", first, first + 1, first + 2, first + 3);
    INFO(layer);
    CHECK(e.part_names[static_cast<std::size_t>(i / 4)] == layer);
    CHECK(e.channels[static_cast<std::size_t>(i / 4)].size() == 4);
    const std::string channel = std::string(layer) + "." + "RGBA"[i % 4];
    REQUIRE(index.count(channel) == 1);
    CHECK(index[channel] == i);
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

TEST_CASE("oiiotool --info -v -a lists the documented part and channel names", "[cli][brdf]") {
  if (!std::filesystem::exists("/usr/bin/oiiotool")) {
    WARN("SKIPPED: oiiotool is not installed");
    return;
  }
  t::TempDir dir;
  REQUIRE(t::run_shbake({"brdf", "--model", "lambert", "--lmax", "2", "--resolution", "4", "-o", dir.file("l.exr")}).exit_code == 0);
  const t::RunResult r = t::run_program("/usr/bin/oiiotool", {"--info", "-v", "-a", dir.file("l.exr")});
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.find("sh_0000_0001_0002_0003.R, sh_0000_0001_0002_0003.G, sh_0000_0001_0002_0003.B, "
                   "sh_0000_0001_0002_0003.A") != std::string::npos);
  CHECK(r.out.find("sh_0004_0005_0006_0007.R") != std::string::npos);
  CHECK(r.out.find("sh_0008.R, sh_0008.G, sh_0008.B, sh_0008.A") != std::string::npos);
  CHECK(r.out.find("3 subimages") != std::string::npos);
  CHECK(r.out.find("oiio:subimagename: \"sh_0004_0005_0006_0007\"") != std::string::npos);
  CHECK(r.out.find("shbake:layer: 2") != std::string::npos);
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
  const t::ExrParts e = t::read_exr_parts(dir.file("l.exr"));
  CHECK(e.types == std::vector<std::string>{"half", "half", "half"});
  // B_l0 = (albedo / pi) sqrt((2l + 1) / (4 pi)) A_l everywhere, others 0; half precision
  // keeps 11 significant bits (relative 4.9e-4).
  for (int y = 0; y < 6; ++y) {
    for (int x = 0; x < 6; ++x) {
      const double b00 = 0.5 / kPi * std::sqrt(1 / (4 * kPi)) * t::clamped_cosine_a(0);
      const double b20 = 0.5 / kPi * std::sqrt(5 / (4 * kPi)) * t::clamped_cosine_a(2);
      CHECK(std::fabs(e.at(x, y, "sh_0000_0001_0002_0003.R") - b00) <= 5e-4 * b00);
      CHECK(std::fabs(e.at(x, y, "sh_0004_0005_0006_0007.B") - b20) <= 5e-4 * b20);
      CHECK(std::fabs(e.at(x, y, "sh_0004_0005_0006_0007.R")) <= 1e-6);
      CHECK(e.at(x, y, "sh_0008.G") == 0.0f);  // padding
    }
  }
}

TEST_CASE("the default degree choice bakes glossy GGX at --max-lmax and says what it reaches, a stated bound fails fast",
          "[cli][brdf]") {
  // GGX's lobe does not vanish at the horizon, so no degree keeps 1 % of it out of band at the
  // rim texels: the default bound (nothing stated) bakes at the default --max-lmax 32 and
  // warns with the energy reached; --max-error-angle 80 for roughness 0.5 cannot be met
  // either (2.2 % at lmax 32 on 64 x 64) and fails with exit status 5.
  t::TempDir dir;
  for (const char* roughness : {"0.3", "1"}) {
    const t::RunResult r = t::run_shbake({"brdf", "--model", "ggx", "--roughness", roughness, "--resolution", "4",
                                          "-o", dir.file("g.exr")});
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(r.err.find("warning: no lmax <= 32 keeps the out-of-band BRDF energy within the default 0.01") != std::string::npos);
    CHECK(r.err.find("at theta_o 90 deg") != std::string::npos);
    const auto j = sidecar(dir.file("g.json"));
    CHECK(j["lmax"] == 32);
    CHECK(j["degree"]["worst_out_of_band_by_lmax"][32].get<double>() > 0.01);
    // Recorded over every texel (from the bake), so the record's last entry is the texture's
    // worst texel.
    CHECK(j["degree"]["worst_out_of_band_by_lmax"].size() == 33);
    CHECK(j["degree"]["worst_out_of_band_by_lmax"][32] == j["out_of_band_energy"]["worst"]);
  }
  const t::RunResult stated = t::run_shbake({"brdf", "--model", "ggx", "--roughness", "0.5", "--max-error-angle", "80",
                                             "-o", dir.file("s.exr")});
  CHECK(stated.exit_code == static_cast<int>(ExitCode::limit));
  CHECK(stated.err.find("needs lmax > 32 (at lmax 32 it is 0.02") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir.file("s.exr")));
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
  const t::ExrParts e = t::read_exr_parts(dir.file("iso.exr"));
  CHECK(e.width == 9);
  CHECK(e.height == 1);
  REQUIRE(e.part_names.size() == 3);
  // Layers list the stored indices: (0,0) (1,0) (1,1) (2,0) | (2,1) (2,2) (3,0) (3,1) | (3,2) (3,3).
  CHECK(e.at(0, 0, "sh_0000_0002_0003_0006.R") != 0.0f);
  const shbake::brdf::Material m(shbake::brdf::PhongParams{8.0, 1.0});
  const shbake::brdf::LobeProjector p(m, 3, {});
  const auto dirs = shbake::brdf::isotropic_directions(9);
  for (int k = 0; k < 9; ++k) {
    const auto b = p.project(dirs[static_cast<std::size_t>(k)]);
    CHECK(std::fabs(e.at(k, 0, "sh_0007_0008_0012_0013.G") - b.coeffs[8]) <= 1e-7);
    CHECK(std::fabs(e.at(k, 0, "sh_0014_0015.G") - b.coeffs[15]) <= 1e-7);
    CHECK(e.at(k, 0, "sh_0014_0015.B") == 0.0f);  // the last layer holds two
  }
  const auto& last = j["layers"][2]["rgba"];
  CHECK(last[1] == nlohmann::json::array({15, 3, 3}));
  CHECK(last[2].is_null());
  CHECK(last[3].is_null());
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
    const t::ExrParts p = t::read_exr_parts(dir.file("p.exr")), it = t::read_exr_parts(dir.file("i.exr"));
    // Channel of each stored (l, m) in each texture, from the sidecars.
    std::map<int, std::string> p_channel, i_channel;
    for (const auto& [name, c] : t::sidecar_channels(jp)) p_channel[c.index] = name;
    for (const auto& [name, c] : t::sidecar_channels(ji)) i_channel[c.index] = name;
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
  const t::ExrParts e = t::read_exr_parts(dir.file("m.exr"));
  // A layer group per colour component: red, then green, then blue.
  CHECK(e.part_names == std::vector<std::string>{"red_sh_0000_0001_0002_0003", "green_sh_0000_0001_0002_0003",
                                                 "blue_sh_0000_0001_0002_0003"});
  CHECK(j["texture"]["layers_per_component"] == 1);
  CHECK(j["layers"][1]["component"] == "G");
  // Red is the brightest channel of the analytic BRDF the table holds.
  CHECK(e.at(0, 0, "red_sh_0000_0001_0002_0003.R") > e.at(0, 0, "green_sh_0000_0001_0002_0003.R"));
  CHECK(e.at(0, 0, "green_sh_0000_0001_0002_0003.R") > e.at(0, 0, "blue_sh_0000_0001_0002_0003.R"));
}

TEST_CASE("brdf records a measured table relative to the sidecar, where preview finds it from any folder",
          "[cli][brdf][merl][preview]") {
  // The table in tables/, the texture and its sidecar in out/sub/, brdf run from the top
  // folder with relative paths and preview from out/: the sidecar says ../../tables/...,
  // the path from its own folder (formats/brdf-sh-texture.schema.json), whatever the
  // folder brdf ran in; an absolute --merl path gives the same record.
  t::TempDir dir;
  fs::create_directories(dir.file("tables"));
  fs::create_directories(dir.file("out/sub"));
  t::write_bytes(dir.file("tables/a.binary"), t::merl_bytes(30, 30, 60, t::make_merl_values(30, 30, 60)));
  for (const std::string& merl : {std::string("tables/a.binary"), dir.file("tables/a.binary")}) {
    t::RunOptions top;
    top.cwd = dir.path().string();
    const t::RunResult r = t::run_shbake({"brdf", "--model", "measured", "--merl", merl, "--lmax", "1", "--resolution",
                                          "2", "--tolerance", "1e-4", "-o", "out/sub/m.exr"},
                                         top);
    INFO(merl << ": " << r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(sidecar(dir.file("out/sub/m.json"))["material"]["parameters"]["source"] == "../../tables/a.binary");
  }
  t::write_image(dir.file("sky.exr"), 32, 16, t::render_latlong(32, 16, [](shbake::Vec3 d) { return t::Rgb{1.0, 0.5 + 0.25 * d.y, 0.25}; }));
  t::RunOptions out;
  out.cwd = dir.file("out");
  const t::RunResult p = t::run_shbake({"preview", "../sky.exr", "-o", "view", "--width", "16", "--sphere-size", "8",
                                        "--material", "sub/m.json"},
                                       out);
  INFO(p.err);
  CHECK(p.exit_code == 0);
  CHECK(fs::exists(dir.file("out/view/spheres_glossy.exr")));
}

TEST_CASE("brdf --ktx2-output writes a KTX2 texture array that ktx-parse reads back as the EXR's layers",
          "[cli][brdf][ktx2]") {
  // ktx-parse (npm) parses the container on its own: header, DFD, key/value data, level
  // index. Its texels must equal the EXR parts' (OpenImageIO) exactly: both are the same
  // floats, and for half both are rounded to nearest even from float.
  struct Case {
    std::vector<std::string> material;
    std::string pixel_type;
    int layers;
  };
  t::TempDir dir;
  const std::string merl = dir.file("analytic.binary");
  t::write_bytes(merl, t::merl_bytes(30, 30, 60, t::make_merl_values(30, 30, 60)));
  const std::vector<Case> cases{{{"--model", "ggx", "--alpha", "0.4", "--lmax", "3"}, "float", 4},
                                {{"--model", "ggx", "--alpha", "0.4", "--lmax", "4"}, "half", 7},
                                {{"--model", "measured", "--merl", merl, "--lmax", "1", "--tolerance", "1e-4"}, "half", 3}};
  const int res = 6;
  for (const Case& c : cases) {
    INFO(c.material[1] << " " << c.pixel_type);
    std::vector<std::string> args{"brdf", "--resolution", std::to_string(res), "--pixel-type", c.pixel_type,
                                  "-o", dir.file("b.exr"), "--ktx2-output", dir.file("b.ktx2")};
    args.insert(args.end(), c.material.begin(), c.material.end());
    const t::RunResult r = t::run_shbake(args);
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    const auto j = sidecar(dir.file("b.json"));
    REQUIRE(j["texture"]["files"].size() == 2);
    CHECK(j["texture"]["files"][1]["file"] == "b.ktx2");
    CHECK(j["texture"]["files"][1]["container"] == "ktx2");
    CHECK(j["texture"]["layers"] == c.layers);
    const auto k = t::read_ktx2(dir.file("b.ktx2"));
    if (!k) return;
    const bool half = c.pixel_type == "half";
    CHECK((*k)["vkFormat"] == (half ? 97 : 109));
    CHECK((*k)["typeSize"] == (half ? 2 : 4));
    CHECK((*k)["pixelWidth"] == res);
    CHECK((*k)["pixelHeight"] == res);
    CHECK((*k)["pixelDepth"] == 0);
    CHECK((*k)["layerCount"] == c.layers);
    CHECK((*k)["faceCount"] == 1);
    CHECK((*k)["levelCount"] == 1);
    CHECK((*k)["supercompressionScheme"] == 0);
    const auto& dfd = (*k)["dataFormatDescriptor"][0];
    CHECK(dfd["colorModel"] == 1);       // RGBSDA
    CHECK(dfd["transferFunction"] == 1);  // linear
    CHECK(dfd["bytesPlane"][0] == (half ? 8 : 16));
    REQUIRE(dfd["samples"].size() == 4);
    const int ids[4] = {0, 1, 2, 15};
    for (std::size_t s = 0; s < 4; ++s) {
      const auto& smp = dfd["samples"][s];
      CHECK(smp["bitOffset"] == static_cast<int>(s) * (half ? 16 : 32));
      CHECK(smp["bitLength"] == (half ? 15 : 31));
      CHECK(smp["channelType"] == (ids[s] | 0x80 | 0x40));  // float, signed
    }
    CHECK((*k)["keyValue"]["KTXorientation"] == "rd");
    CHECK((*k)["keyValue"]["KTXwriter"].get<std::string>().rfind("shbake ", 0) == 0);
    CHECK((*k)["keyValue"]["shbake:sidecar"] == "b.json");
    CHECK((*k)["levels"][0]["byteLength"] == c.layers * res * res * (half ? 8 : 16));
    CHECK((*k)["rewrittenIdentical"] == true);
    const t::ExrParts e = t::read_exr_parts(dir.file("b.exr"));
    REQUIRE(e.part_names.size() == static_cast<std::size_t>(c.layers));
    for (std::size_t layer = 0; layer < e.part_names.size(); ++layer) {
      CHECK(e.part_names[layer] == j["layers"][layer]["name"]);
      const auto& texels = (*k)["layers"][layer];
      REQUIRE(texels.size() == e.pixels[layer].size());
      int differ = 0;
      for (std::size_t v = 0; v < texels.size(); ++v) differ += texels[v].get<double>() == e.pixels[layer][v] ? 0 : 1;
      CHECK(differ == 0);
    }
  }
  // -o NAME.ktx2 alone: the array and its sidecar, no EXR.
  t::TempDir only;
  REQUIRE(t::run_shbake({"brdf", "--model", "lambert", "--lmax", "2", "--resolution", "4", "-o", only.file("l.ktx2")})
              .exit_code == 0);
  CHECK(only.entries() == std::vector<std::string>{"l.json", "l.ktx2"});
  const auto j = sidecar(only.file("l.json"));
  CHECK(j["texture"]["files"].size() == 1);
  CHECK(j["texture"]["files"][0]["container"] == "ktx2");
  if (const auto k = t::read_ktx2(only.file("l.ktx2"))) CHECK((*k)["layerCount"] == 3);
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
  CHECK(txt.err.find("must be an OpenEXR (.exr) or KTX2 (.ktx2) file") != std::string::npos);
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

// One table (brdf/model_table.h) decides which parameters a model takes and needs, for
// `shbake brdf` and for a manifest's materials alike: each refuses the same sets, the
// command line naming its options (exit status 1, usage) and the manifest its keys (3,
// invalid input, at the field). The expected texts are the documented rules written out;
// the ranges are those of man/shbake-brdf.1 and formats/manifest.schema.json.
TEST_CASE("brdf and a manifest refuse the same material parameter sets, each in its own words",
          "[cli][brdf][manifest][errors]") {
  t::TempDir dir;
  struct Case {
    std::string model;
    std::vector<std::pair<std::string, nlohmann::json>> params;  // manifest key, value
    std::string cli;       // the message of `shbake brdf`
    std::string manifest;  // the message of `shbake bake`, after "reading the manifest: "
    bool in_schema = true;  // false: a number the manifest schema refuses too
  };
  const std::string ggx_pair = "exactly one of alpha (GGX alpha) and roughness (perceptual roughness, alpha = roughness^2)";
  const std::string ggx_flags =
      "exactly one of --alpha (GGX alpha) and --roughness (perceptual roughness, alpha = roughness^2)";
  const std::vector<Case> cases{
      {"phong", {{"exponent", 8}, {"alpha", 0.2}},
       "--alpha does not apply to --model phong (it is for ggx)",
       "materials[0].alpha: does not apply to model phong (it is for ggx)"},
      {"lambert", {{"f0", 0.5}}, "--f0 does not apply to --model lambert (it is for ggx)",
       "materials[0].f0: does not apply to model lambert (it is for ggx)"},
      {"blinn-phong", {{"exponent", 8}, {"merl_lookup", "linear"}},
       "--merl-lookup does not apply to --model blinn-phong (it is for measured)",
       "materials[0].merl_lookup: does not apply to model blinn-phong (it is for measured)"},
      {"ggx", {{"alpha", 0.2}, {"roughness", 0.5}}, "--model ggx needs " + ggx_flags,
       "materials[0]: model ggx needs " + ggx_pair},
      {"ggx", {{"f0", 0.1}}, "--model ggx needs " + ggx_flags, "materials[0]: model ggx needs " + ggx_pair},
      {"oren-nayar", {{"albedo", 0.5}}, "--model oren-nayar needs --sigma (facet slope standard deviation in radians)",
       "materials[0]: model oren-nayar needs sigma (facet slope standard deviation in radians)"},
      {"blinn-phong", {}, "--model blinn-phong needs --exponent (specular exponent n)",
       "materials[0]: model blinn-phong needs exponent (specular exponent n)"},
      {"measured", {{"merl_lookup", "reference"}}, "--model measured needs --merl (a MERL binary BRDF file)",
       "materials[0]: model measured needs merl (a MERL binary BRDF file)"},
      {"ggx", {{"alpha", 2}}, "--alpha 2 is out of range (expected 0.001 to 1)",
       "materials[0].alpha: 2 is out of range (expected 0.001 to 1)", false},
      {"ggx", {{"roughness", 0}}, "--roughness 0 is out of range (expected (0, 1])",
       "materials[0].roughness: 0 is out of range (expected (0, 1])", false},
      {"oren-nayar", {{"sigma", 1.6}}, "--sigma 1.6 is out of range (expected 0 to 1.5)",
       "materials[0].sigma: 1.6 is out of range (expected 0 to 1.5)", false},
  };
  t::write_image(dir.file("sky.exr"), 8, 4, t::render_latlong(8, 4, [](shbake::Vec3) { return t::Rgb{1, 1, 1}; }));
  for (const Case& c : cases) {
    INFO(c.model << ": " << c.cli);
    std::vector<std::string> args{"brdf", "--model", c.model, "--lmax", "2", "--resolution", "2", "-o", dir.file("m.exr")};
    nlohmann::json material{{"name", "m"}, {"model", c.model}, {"lmax", 2}};
    for (const auto& [key, value] : c.params) {
      std::string flag = "--" + key;
      std::replace(flag.begin(), flag.end(), '_', '-');
      args.push_back(flag);
      args.push_back(value.is_string() ? value.get<std::string>() : value.dump());
      material[key] = value;
    }
    const t::RunResult cli = t::run_shbake(args);
    CHECK(cli.exit_code == static_cast<int>(ExitCode::usage));
    CHECK_THAT(cli.err, Catch::Contains("error: " + c.cli + "\n"));
    const nlohmann::json manifest{{"format", "shbake.manifest"}, {"schema_version", 1}, {"output", "out"},
                                  {"materials", nlohmann::json::array({material})},
                                  {"environments", nlohmann::json::array({{{"name", "sky"}, {"path", "sky.exr"}}})}};
    if (c.in_schema) SHBAKE_CHECK_SCHEMA(manifest.dump(), "manifest.schema.json");
    t::write_bytes(dir.file("scene.json"), manifest.dump(2));
    const t::RunResult bake = t::run_shbake({"bake", dir.file("scene.json"), "--dry-run"});
    CHECK(bake.exit_code == static_cast<int>(ExitCode::invalid_input));
    CHECK_THAT(bake.err, Catch::Contains("scene.json: reading the manifest: " + c.manifest + "\n"));
    CHECK_FALSE(fs::exists(dir.file("m.exr")));
  }
}

TEST_CASE("brdf names the option of a parameter out of range, and its value as given", "[cli][brdf][errors]") {
  t::TempDir dir;
  const t::RunResult r = t::run_shbake({"brdf", "--model", "ggx", "--roughness", "1.5", "--lmax", "2", "-o", dir.file("m.exr")});
  CHECK(r.exit_code == static_cast<int>(ExitCode::usage));
  CHECK_THAT(r.err, Catch::Contains("error: --roughness 1.5 is out of range (expected (0, 1])\n"));
}

}  // namespace t_cli_brdf_cli_test
