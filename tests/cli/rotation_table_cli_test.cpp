// SPDX-License-Identifier: MIT
// `shbake rotation-table` end to end: the JSON validates, the sidecar is read back with an
// independent little-endian decoder following formats/rotation-tables.md, and its content
// is checked against independent expectations (IR band matrices, the point identity of
// the local-frame lighting, and an engine-style float32 zxzxz written here from the
// JSON's own recipe).
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <iterator>
#include <map>
#include <random>
#include <sstream>

#include "cli/exit_codes.h"
#include "core/rotation.h"
#include "core/sha256.h"
#include "envmap/direction_grid.h"
#include "sh/basis.h"
#include "sh/rotation.h"
#include "support/maps.h"
#include "support/render.h"
#include "support/run.h"
#include "support/schema.h"
#include "support/temp_dir.h"

namespace t_cli_rotation_table_cli_test {

namespace t = shbake::test;
using namespace shbake;
using cli::ExitCode;
using nlohmann::json;

namespace {

/// A table read back from disk.
struct Table {
  json meta;
  std::string bytes;

  std::uint64_t le(std::size_t at, int n) const {
    std::uint64_t v = 0;
    for (int b = n - 1; b >= 0; --b) v = (v << 8) | static_cast<unsigned char>(bytes.at(at + static_cast<std::size_t>(b)));
    return v;
  }
  const json& section(const std::string& name) const {
    for (const auto& s : meta["sections"]) {
      if (s["name"] == name) return s;
    }
    FAIL("no section " << name);
    return meta;
  }
  std::vector<std::uint32_t> indices(const std::string& name) const {
    const json& s = section(name);
    REQUIRE(s["type"] == "uint32");
    std::vector<std::uint32_t> out;
    const auto off = s["offset"].get<std::size_t>();
    for (std::size_t k = 0; k < s["count"].get<std::size_t>(); ++k) out.push_back(static_cast<std::uint32_t>(le(off + 4 * k, 4)));
    return out;
  }
  std::vector<double> reals(const std::string& name) const {
    const json& s = section(name);
    const bool f32 = s["type"] == "float32";
    REQUIRE((f32 || s["type"] == "float64"));
    std::vector<double> out;
    const auto off = s["offset"].get<std::size_t>();
    const std::size_t w = f32 ? 4 : 8;
    for (std::size_t k = 0; k < s["count"].get<std::size_t>(); ++k) {
      const std::uint64_t bits = le(off + w * k, static_cast<int>(w));
      if (f32) {
        const auto b32 = static_cast<std::uint32_t>(bits);
        float f = 0;
        std::memcpy(&f, &b32, 4);
        out.push_back(f);
      } else {
        double d = 0;
        std::memcpy(&d, &bits, 8);
        out.push_back(d);
      }
    }
    return out;
  }
};

Table run_table(const t::TempDir& dir, std::vector<std::string> args) {
  const std::string out = dir.file("table.json");
  args.insert(args.begin(), "rotation-table");
  args.push_back("-o");
  args.push_back(out);
  const t::RunResult r = t::run_shbake(args);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  Table tab;
  const std::string text = t::read_bytes(out);
  SHBAKE_CHECK_SCHEMA(text, "sh-rotation-table.schema.json");
  tab.meta = json::parse(text);
  tab.bytes = t::read_bytes(dir.file(tab.meta["data"]["file"].get<std::string>()));
  // The sidecar is the one described: size, hash, header.
  CHECK(tab.bytes.size() == tab.meta["data"]["bytes"].get<std::size_t>());
  Sha256 h;
  h.update(std::string_view(tab.bytes));
  CHECK(h.hex_digest() == tab.meta["data"]["sha256"]);
  CHECK(tab.bytes.substr(0, 8) == "SHBAKERT");
  CHECK(tab.le(8, 4) == 1);
  CHECK(tab.le(12, 4) == (tab.meta["data"]["precision"] == "float32" ? 4u : 8u));
  CHECK(tab.le(16, 8) == tab.bytes.size());
  CHECK(tab.le(24, 4) == tab.meta["sections"].size());
  return tab;
}

/// Engine-style zxzxz from a decoded table, following the JSON's "zxzxz" recipe
/// literally: f <- Dz(gamma) f; f <- X f; f <- Dz(beta) f; f <- X^T f; f <- Dz(alpha) f,
/// with X from the CSR arrays. Products and sums in T; cos(m t) and sin(m t) are taken in
/// double and rounded to T (a float angle, or a float recurrence for cos(m t), would carry
/// m times its rounding, 2.4e-5 at m = 128).
template <class T>
std::vector<T> engine_rotate(const std::vector<std::uint32_t>& rs, const std::vector<std::uint32_t>& col,
                             const std::vector<double>& val, int lmax, double alpha, double beta, double gamma,
                             std::vector<T> f) {
  auto dz = [&](double angle, std::vector<T>& v) {
    for (int l = 1; l <= lmax; ++l) {
      for (int m = 1; m <= l; ++m) {
        const T c = static_cast<T>(std::cos(m * angle)), s = static_cast<T>(std::sin(m * angle));
        T& p = v[static_cast<std::size_t>(sh::sh_index(l, m))];
        T& n = v[static_cast<std::size_t>(sh::sh_index(l, -m))];
        const T fp = p, fn = n;
        p = c * fp - s * fn;
        n = s * fp + c * fn;
      }
    }
  };
  const std::size_t nc = f.size();
  std::vector<T> g(nc, T(0));
  dz(gamma, f);
  for (std::size_t i = 0; i < nc; ++i) {
    T s = 0;
    for (std::uint32_t k = rs[i]; k < rs[i + 1]; ++k) s += static_cast<T>(val[k]) * f[col[k]];
    g[i] = s;
  }
  dz(beta, g);
  std::fill(f.begin(), f.end(), T(0));
  for (std::size_t i = 0; i < nc; ++i) {
    for (std::uint32_t k = rs[i]; k < rs[i + 1]; ++k) f[col[k]] += static_cast<T>(val[k]) * g[i];
  }
  dz(alpha, f);
  return f;
}

std::vector<double> random_unit(int lmax, std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  std::vector<double> f(static_cast<std::size_t>(sh::num_coeffs(lmax)));
  double n = 0;
  for (double& v : f) {
    v = g(rng);
    n += v * v;
  }
  for (double& v : f) v /= std::sqrt(n);
  return f;
}

double max_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double e = 0;
  for (std::size_t i = 0; i < a.size(); ++i) e = std::fmax(e, std::fabs(a[i] - b[i]));
  return e;
}

// Float32 tables are meant to reproduce the double result to 1e-6 of the vector's norm
// (the issue's bar; float rounding of the entries is 6e-8 relative, summed over ~l terms).
constexpr double kFloat32 = 1e-6;
// IR in double at lmax <= 16 (docs/numerics.md#rotation-accuracy: <= 1e-14).
constexpr double kIr = 5e-14;

}  // namespace

TEST_CASE("rotation-table --kind x90: the CSR table, in float64 and float32", "[cli][rotation-table]") {
  t::TempDir dir;
  const int lmax = 128;
  const sh::X90Table ref(lmax);
  const Table f64 = run_table(dir, {"--kind", "x90", "--lmax", "128", "--precision", "float64"});
  CHECK(f64.meta["x90"]["nonzeros"] == ref.nonzeros());
  const auto rs = f64.indices("x90_row_start");
  const auto col = f64.indices("x90_column");
  const auto val = f64.reals("x90_value");
  CHECK(std::equal(rs.begin(), rs.end(), ref.row_start().begin(), ref.row_start().end()));
  CHECK(std::equal(col.begin(), col.end(), ref.column().begin(), ref.column().end()));
  CHECK(std::equal(val.begin(), val.end(), ref.value().begin(), ref.value().end()));

  const Table f32 = run_table(dir, {"--kind", "x90", "--lmax", "128", "--data", "x32.bin"});
  CHECK(f32.meta["data"]["file"] == "x32.bin");
  CHECK(f32.meta["data"]["precision"] == "float32");
  const auto val32 = f32.reals("x90_value");
  REQUIRE(val32.size() == val.size());
  for (std::size_t k = 0; k < val.size(); ++k) CHECK(val32[k] == static_cast<double>(static_cast<float>(val[k])));

  // The JSON's recipe, implemented independently here, reproduces the library in double,
  // and float32 tables with float arithmetic stay within 1e-6 up to lmax 128.
  std::mt19937_64 rng(1);
  for (int trial = 0; trial < 3; ++trial) {
    const EulerZyz e{2.0 * trial - 2.5, 0.4 + trial, -1.0 + 0.3 * trial};
    const std::vector<double> f = random_unit(lmax, rng);
    sh::ShCoeffs c(lmax, 1);
    std::copy(f.begin(), f.end(), c.data().begin());
    const sh::ShCoeffs expect = sh::rotate(c, matrix_from_zyz(e), {sh::RotationMethod::zxzxz, false}, e);
    const std::vector<double> exp(expect.data().begin(), expect.data().end());
    CHECK(max_diff(engine_rotate<double>(rs, col, val, lmax, e.alpha, e.beta, e.gamma, f), exp) <= 1e-13);
    // Float table, float vector, float arithmetic: within 1e-6 up to lmax 128.
    const std::vector<float> g32 = engine_rotate<float>(rs, col, val32, lmax, e.alpha, e.beta, e.gamma,
                                                        std::vector<float>(f.begin(), f.end()));
    CHECK(max_diff(std::vector<double>(g32.begin(), g32.end()), exp) <= kFloat32);
  }
}

TEST_CASE("rotation-table --kind matrices: dense band matrices of a rotation list", "[cli][rotation-table]") {
  t::TempDir dir;
  const std::string list = dir.file("list.json");
  const std::string text = R"({"format": "shbake.rotation-list", "schema_version": 1, "rotations": [
    {"name": "yaw", "rotation": "axis-angle-deg:0,1,0,30"},
    {"name": "tilt", "rotation": "zyz-rad:0.3,1e-12,-0.2"},
    {"name": "mirror", "rotation": "matrix:-1,0,0,0,1,0,0,0,1"},
    {"name": "q", "rotation": "quat:0.5,0.5,-0.5,0.5"}]})";
  SHBAKE_CHECK_SCHEMA(text, "sh-rotation-list.schema.json");
  t::write_bytes(list, text);
  const int lmax = 16;
  for (const char* precision : {"float64", "float32"}) {
    const Table tab = run_table(dir, {"--kind", "matrices", "--lmax", "16", "--rotations", list, "--precision", precision});
    REQUIRE(tab.meta["rotations"].size() == 4);
    CHECK(tab.meta["rotations"][2]["determinant"] == -1);
    const std::vector<double> m = tab.reals("matrices");
    const std::size_t stride = sh::band_matrices_size(lmax);
    REQUIRE(m.size() == 4 * stride);
    for (std::size_t r = 0; r < 4; ++r) {
      Mat3 mat;
      for (std::size_t k = 0; k < 9; ++k) mat.m[k / 3][k % 3] = tab.meta["rotations"][r]["matrix"][k].get<double>();
      // Independent method: IR from the recorded matrix (it handles mirrors natively).
      const sh::BandMatrices ir = sh::ivanic_ruedenberg(mat, lmax);
      double e = 0;
      for (std::size_t k = 0; k < stride; ++k) e = std::fmax(e, std::fabs(m[r * stride + k] - ir.values()[k]));
      INFO(tab.meta["rotations"][r]["name"] << " " << precision);
      // float32 entries round by 6e-8 relative; float64 ones carry only IR's rounding.
      CHECK(e <= (std::string(precision) == "float32" ? 1e-7 : kIr));
    }
  }
}

TEST_CASE("rotation-table --kind frames: normals, tangent frames and local lighting", "[cli][rotation-table]") {
  t::TempDir dir;
  std::mt19937_64 rng(2);
  const int lmax = 2;
  const sh::Basis basis(lmax);
  for (const char* grid : {"paraboloid", "octahedral", "cube"}) {
    const int res = 6;
    const auto g = std::string(grid) == "paraboloid" ? envmap::DirectionGrid::paraboloid
                   : std::string(grid) == "octahedral" ? envmap::DirectionGrid::octahedral
                                                        : envmap::DirectionGrid::cube;
    const Table f64 = run_table(dir, {"--kind", "frames", "--grid", grid, "--resolution", "6", "--lmax", "2", "--precision", "float64"});
    const Table f32 = run_table(dir, {"--kind", "frames", "--grid", grid, "--resolution", "6", "--lmax", "2"});
    const int w = f64.meta["grid"]["width"], h = f64.meta["grid"]["height"];
    CHECK(f64.meta["grid"]["texels"] == w * h);
    const auto normal = f64.reals("frame_normal");
    const auto frame = f64.reals("frame_world_to_local");
    const auto zyz = f64.reals("frame_zyz");
    const auto zyz32 = f32.reals("frame_zyz");
    const auto rs = f64.indices("x90_row_start");
    const auto col = f64.indices("x90_column");
    const auto val = f64.reals("x90_value");
    const auto val32 = f32.reals("x90_value");
    for (int j = 0; j < h; ++j) {
      for (int i = 0; i < w; ++i) {
        const auto k = static_cast<std::size_t>(j * w + i);
        const Vec3 n = envmap::grid_texel_dir(g, i, j, res);
        CHECK(normal[3 * k] == n.x);
        CHECK(normal[3 * k + 2] == n.z);
        Mat3 wl;
        for (std::size_t r = 0; r < 9; ++r) wl.m[r / 3][r % 3] = frame[9 * k + r];
        // The local z axis is the normal, and the angles are the same rotation.
        const Vec3 z = wl * n;
        CHECK(std::fabs(z.z - 1.0) <= 1e-12);
        const EulerZyz e{zyz[3 * k], zyz[3 * k + 1], zyz[3 * k + 2]};
        const Mat3 from_angles = matrix_from_zyz(e);
        for (int a = 0; a < 3; ++a) {
          for (int b = 0; b < 3; ++b) CHECK(std::fabs(from_angles(a, b) - wl(a, b)) <= 1e-12);
        }
        // Lighting L rotated by D(W) with the stored angles and x90 table is the lighting of
        // the local frame: at local direction v it equals L at world direction W^T v.
        const std::vector<double> light = random_unit(lmax, rng);
        const std::vector<double> local = engine_rotate<double>(rs, col, val, lmax, e.alpha, e.beta, e.gamma, light);
        std::vector<double> yv(light.size()), yw(light.size());
        const Vec3 v = normalize(Vec3{0.3, -0.5, 0.8});
        basis.eval(v, yv);
        basis.eval(transpose(wl) * v, yw);
        double lv = 0, lw = 0;
        for (std::size_t q = 0; q < light.size(); ++q) {
          lv += local[q] * yv[q];
          lw += light[q] * yw[q];
        }
        CHECK(std::fabs(lv - lw) <= 1e-13);
        // float32 angles and table with float arithmetic: within 1e-6 at lmax 2 (angle
        // rounding 1.2e-7 rad times m <= 2, three angles).
        std::vector<float> lf(light.begin(), light.end());
        const std::vector<float> l32 =
            engine_rotate<float>(rs, col, val32, lmax, zyz32[3 * k], zyz32[3 * k + 1], zyz32[3 * k + 2], lf);
        CHECK(max_diff(std::vector<double>(l32.begin(), l32.end()), local) <= kFloat32);
      }
    }
  }
}

TEST_CASE("rotation-table --kind frames --storage matrices: D(W) per texel, deterministic",
          "[cli][rotation-table]") {
  t::TempDir dir;
  const int lmax = 4;
  const Table tab = run_table(dir, {"--kind", "frames", "--grid", "cube", "--resolution", "3", "--lmax", "4",
                                    "--storage", "matrices", "--precision", "float64", "--threads", "1"});
  const std::string one = tab.bytes;
  const Table two = run_table(dir, {"--kind", "frames", "--grid", "cube", "--resolution", "3", "--lmax", "4",
                                    "--storage", "matrices", "--precision", "float64", "--threads", "2"});
  CHECK(one == two.bytes);
  CHECK(tab.meta["grid"]["storage"] == "matrices");
  const auto frame = tab.reals("frame_world_to_local");
  const auto mats = tab.reals("frame_matrices");
  const std::size_t stride = sh::band_matrices_size(lmax);
  const std::size_t texels = 3 * 18;
  REQUIRE(mats.size() == texels * stride);
  for (std::size_t k = 0; k < texels; ++k) {
    Mat3 wl;
    for (std::size_t r = 0; r < 9; ++r) wl.m[r / 3][r % 3] = frame[9 * k + r];
    const sh::BandMatrices ir = sh::ivanic_ruedenberg(wl, lmax);
    double e = 0;
    for (std::size_t q = 0; q < stride; ++q) e = std::fmax(e, std::fabs(mats[k * stride + q] - ir.values()[q]));
    CHECK(e <= kIr);
  }
  // float32 matrices reproduce the float64 ones to float rounding.
  const Table f32 = run_table(dir, {"--kind", "frames", "--grid", "cube", "--resolution", "3", "--lmax", "4", "--storage", "matrices"});
  CHECK(max_diff(f32.reals("frame_matrices"), mats) <= 1e-7);
}

TEST_CASE("rotation-table refuses bad options with documented exit codes and no output",
          "[cli][rotation-table][errors]") {
  t::TempDir dir;
  const std::string out = dir.file("t.json");
  t::write_bytes(dir.file("bad.json"), R"({"rotations": [{"name": "a", "rotation": "quat:0,0,0,0"}]})");
  struct Case {
    std::vector<std::string> args;
    ExitCode code;
    std::string message;
  };
  const std::vector<Case> cases{
      {{"--kind", "matrices"}, ExitCode::usage, "--kind matrices needs --rotations"},
      {{"--kind", "x90", "--rotations", dir.file("bad.json")}, ExitCode::usage, "--rotations is only for --kind matrices"},
      {{"--kind", "x90", "--resolution", "4"}, ExitCode::usage, "--resolution is only for --kind frames"},
      {{"--kind", "matrices", "--rotations", dir.file("bad.json")}, ExitCode::invalid_input, "bad.json: reading the rotation list: 'a': rotation 'quat:0,0,0,0'"},
      {{"--kind", "matrices", "--rotations", dir.file("none.json")}, ExitCode::io, "none.json"},
      {{"--kind", "frames", "--storage", "matrices", "--lmax", "9"}, ExitCode::usage, "--storage matrices"},
      {{"--kind", "frames", "--storage", "matrices", "--lmax", "8", "--resolution", "4096"}, ExitCode::limit, "more than the limit"},
      {{"--kind", "x90", "--lmax", "513"}, ExitCode::usage, "--lmax"},
      {{"--kind", "x90", "--data", "sub/t.bin"}, ExitCode::usage, "expected a file name"},
      {{"--kind", "spin"}, ExitCode::usage, "--kind"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args{"rotation-table"};
    args.insert(args.end(), c.args.begin(), c.args.end());
    args.push_back("-o");
    args.push_back(out);
    const t::RunResult r = t::run_shbake(args);
    INFO(c.message << "\nstderr: " << r.err);
    CHECK(r.exit_code == static_cast<int>(c.code));
    CHECK(r.err.find(c.message) != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(out));
    CHECK_FALSE(std::filesystem::exists(dir.file("t.bin")));
  }
  const t::RunResult r = t::run_shbake({"rotation-table", "--kind", "x90", "-o", "-"});
  CHECK(r.exit_code == static_cast<int>(ExitCode::usage));
  for (const auto& e : dir.entries()) CHECK(e.find(".tmp-") == std::string::npos);
}

TEST_CASE("the C99 reader users copy (shaders/shbake_rotation_table.c) finds every section, value for value",
          "[cli][rotation-table][runtime]") {
  // rotation_table_dump prints what the C reader finds from the binary alone (given the
  // kind, lmax and item count the JSON states); the reference is this file's reader of the
  // JSON's own section list. Reals are printed as hex floats, so equality is exact.
  t::TempDir dir;
  const std::string list = dir.file("list.json");
  t::write_bytes(list, R"({"rotations": [{"name": "a", "rotation": "axis-angle-deg:0,1,0,30"},
                                         {"name": "b", "rotation": "quat:0.5,0.5,-0.5,0.5"}]})");
  struct Case {
    std::vector<std::string> args;
    std::string kind;
    int lmax;
  };
  const std::vector<Case> cases{
      {{"--kind", "x90", "--lmax", "8"}, "x90", 8},
      {{"--kind", "x90", "--lmax", "5", "--precision", "float64"}, "x90", 5},
      {{"--kind", "matrices", "--lmax", "3", "--rotations", list}, "matrices", 3},
      {{"--kind", "frames", "--grid", "paraboloid", "--resolution", "4", "--lmax", "3"}, "frames-angles", 3},
      {{"--kind", "frames", "--grid", "cube", "--resolution", "2", "--lmax", "2", "--storage", "matrices",
        "--precision", "float64"}, "frames-matrices", 2},
  };
  for (const Case& c : cases) {
    INFO(c.kind << " lmax " << c.lmax);
    const Table tab = run_table(dir, c.args);
    const std::string bin = dir.file(tab.meta["data"]["file"].get<std::string>());
    const std::uint64_t items = tab.meta.contains("grid") ? tab.meta["grid"]["texels"].get<std::uint64_t>()
                                                          : tab.meta.value("rotations", json::array()).size();
    const auto r = t::rotation_table_dump({bin, c.kind, std::to_string(c.lmax), std::to_string(items)});
    if (!r) return;
    INFO(r->err);
    REQUIRE(r->exit_code == 0);
    std::map<std::string, std::vector<std::string>> found;
    std::istringstream lines(r->out);
    std::string line;
    while (std::getline(lines, line)) {
      std::istringstream words(line);
      std::vector<std::string> w{std::istream_iterator<std::string>(words), {}};
      REQUIRE(w.size() >= 4);
      found[w[0]] = w;
    }
    CHECK(found.size() == tab.meta["sections"].size());
    for (const auto& sec : tab.meta["sections"]) {
      const std::string name = sec["name"];
      INFO(name);
      REQUIRE(found.count(name) == 1);
      const auto& w = found[name];
      CHECK(std::stoull(w[1]) == sec["offset"].get<std::uint64_t>());
      CHECK(std::stoull(w[2]) == sec["count"].get<std::uint64_t>());
      CHECK(w[3] == sec["type"].get<std::string>());
      REQUIRE(w.size() == 4 + sec["count"].get<std::size_t>());
      int differ = 0;
      if (sec["type"] == "uint32") {
        const auto v = tab.indices(name);
        for (std::size_t k = 0; k < v.size(); ++k) differ += std::stoull(w[4 + k]) == v[k] ? 0 : 1;
      } else {
        const auto v = tab.reals(name);
        for (std::size_t k = 0; k < v.size(); ++k) differ += std::strtod(w[4 + k].c_str(), nullptr) == v[k] ? 0 : 1;
      }
      CHECK(differ == 0);
    }
  }
  // Refused, with a one-line reason: another lmax or item count than the file's, a short
  // file, a foreign file.
  run_table(dir, {"--kind", "x90", "--lmax", "4", "--data", "x4.bin"});
  const std::string good = t::read_bytes(dir.file("x4.bin"));
  t::write_bytes(dir.file("short.bin"), good.substr(0, good.size() - 4));
  t::write_bytes(dir.file("foreign.bin"), "KTX 20" + good.substr(6));
  struct Bad {
    std::vector<std::string> args;
    std::string reason;
  };
  const std::vector<Bad> bad{
      {{dir.file("x4.bin"), "x90", "3", "0"}, "file size does not match"},
      {{dir.file("x4.bin"), "frames-angles", "4", "16"}, "section count"},
      {{dir.file("short.bin"), "x90", "4", "0"}, "header's file size"},
      {{dir.file("foreign.bin"), "x90", "4", "0"}, "no SHBAKERT magic"},
  };
  for (const Bad& b : bad) {
    const auto r = t::rotation_table_dump(b.args);
    if (!r) return;
    INFO(b.args[0] << " " << b.args[1] << ": " << r->err);
    CHECK(r->exit_code == 2);
    CHECK(r->err.find(b.reason) != std::string::npos);
    CHECK(std::count(r->err.begin(), r->err.end(), '\n') == 1);
  }
}

}  // namespace t_cli_rotation_table_cli_test
