// SPDX-License-Identifier: MIT
// Every layout through the real binary on real maps: every real map (tests/support/hdri.h)
// loads and projects to finite coefficients; OpenEXR's Cube and LatLong versions of the same scenes
// agree; and the faces of a real cube, rearranged here into every other cube layout (by the
// orientations of formats/conventions.md) or resampled into probes, give the same result.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <set>

#include "support/hdri.h"
#include "support/layout_dirs.h"
#include "support/maps.h"
#include "support/run.h"
#include "support/schema.h"
#include "support/temp_dir.h"

namespace t_cli_layouts_cli_test {

namespace t = shbake::test;
using nlohmann::json;

namespace {

json project(const std::vector<std::string>& args) {
  std::vector<std::string> full{"project"};
  full.insert(full.end(), args.begin(), args.end());
  full.insert(full.end(), {"-o", "-"});
  const t::RunResult r = t::run_shbake(full);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  SHBAKE_CHECK_SCHEMA(r.out, "sh-coefficients.schema.json");
  return json::parse(r.out);
}

double coeff(const json& j, int i, int c) { return j["coefficients"][i][c].get<double>(); }

// Largest coefficient difference as a fraction of that channel's L00.
double difference_of_l00(const json& a, const json& b) {
  double worst = 0;
  for (std::size_t i = 0; i < a["coefficients"].size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      worst = std::max(worst, std::fabs(coeff(a, static_cast<int>(i), c) - coeff(b, static_cast<int>(i), c)) /
                                  std::fabs(coeff(a, 0, c)));
    }
  }
  return worst;
}

bool all_finite(const json& j) {
  for (const auto& row : j["coefficients"]) {
    for (const auto& v : row) {
      if (!std::isfinite(v.get<double>())) return false;
    }
  }
  return true;
}

// A face-sized RGB image.
struct Face {
  int n = 0;
  std::vector<float> rgb;
  float* at(int i, int j) { return &rgb[static_cast<std::size_t>((j * n + i) * 3)]; }
  const float* at(int i, int j) const { return &rgb[static_cast<std::size_t>((j * n + i) * 3)]; }
};

Face turned(const Face& f) {  // rotated by 180 degrees
  Face out{f.n, f.rgb};
  for (int j = 0; j < f.n; ++j) {
    for (int i = 0; i < f.n; ++i) std::copy_n(f.at(f.n - 1 - i, f.n - 1 - j), 3, out.at(i, j));
  }
  return out;
}

// An image of cols x rows cells of n x n, filled with a value no projection may see.
struct Canvas {
  int n, cols, rows;
  std::vector<float> rgb;
  Canvas(int n_, int c, int r)
      : n(n_), cols(c), rows(r), rgb(static_cast<std::size_t>(n_ * c * n_ * r * 3), 1e6f) {}
  void put(int col, int row, const Face& f) {
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        const auto t = static_cast<std::size_t>(((row * n + j) * cols * n + col * n + i) * 3);
        std::copy_n(f.at(i, j), 3, &rgb[t]);
      }
    }
  }
  void write(const std::string& path) const { t::write_image(path, cols * n, rows * n, rgb); }
};

}  // namespace

// Whether a Radiance file's first scanline is new-style run-length encoded (starts 2, 2).
bool radiance_rle(const std::string& path) {
  const std::string bytes = t::read_bytes(path);
  const auto blank = bytes.find("\n\n");
  if (blank == std::string::npos) return false;
  const auto size_end = bytes.find('\n', blank + 2);
  return size_end != std::string::npos && size_end + 2 < bytes.size() &&
         bytes[size_end + 1] == 2 && bytes[size_end + 2] == 2;
}

TEST_CASE("every real map loads and projects to finite coefficients", "[cli][layouts][hdri]") {
  // Every .exr and .hdr file in the folder projects with --layout auto (the one square
  // file, WavyLinesSphere.exr, is refused by auto as angular or mirror ball and projects as
  // either when asked). info on one representative of each kind shows what is covered:
  // DWAB EXR in float and half, tiled + mip-mapped RGBA EXR with an envmap attribute, the
  // 1000x500 map, new-style RLE Radiance files. EXR stores channels in B, G, R order; a
  // file written with B,G,R names is also read in tests/unit/io/image_reader_test.cpp.
  const t::RealMaps real = t::real_maps();
  std::set<std::string> seen_layouts;
  int maps = 0, rle = 0;
  for (const t::RealMap& m : real.maps) {
    const std::string ext = m.path.extension().string();
    const std::string map = m.path.string();
    INFO(map);
    ++maps;
    if (ext == ".hdr") rle += radiance_rle(map) ? 1 : 0;
    std::vector<json> results;
    const t::RunResult automatic = t::run_shbake({"project", map, "-o", "-", "--lmax", "2"});
    if (automatic.exit_code == 0) {
      SHBAKE_CHECK_SCHEMA(automatic.out, "sh-coefficients.schema.json");
      results.push_back(json::parse(automatic.out));
    } else {
      CHECK(automatic.exit_code == 3);
      CHECK(automatic.err.find("its shape fits angular or mirrorball") != std::string::npos);
      for (const char* layout : {"angular", "mirrorball"}) {
        results.push_back(project({map, "--lmax", "2", "--layout", layout}));
      }
    }
    for (const json& j : results) {
      seen_layouts.insert(j["source"]["layout"].get<std::string>());
      CHECK(all_finite(j));
      CHECK(j["projection"]["solid_angle_sum"].get<double>() == Approx(4 * M_PI).epsilon(1e-12));
    }
  }
  if (real.shared) {
    CHECK(maps == 59);
    CHECK(rle == 23);  // every Radiance file: 18 Poly Haven, 5 Probulator
    CHECK(seen_layouts == std::set<std::string>{"latlong", "strip-v", "angular", "mirrorball"});
  } else {
    CHECK(maps == 5);  // data/hdri/README.md
    CHECK(rle == 1);
    CHECK(seen_layouts == std::set<std::string>{"latlong", "strip-v"});
  }

  // The image record of `name`, or null when it is a map of ../shared/hdri that is missing.
  auto info = [&](const char* name) {
    const auto file = t::real_map(name);
    if (!file) return json();
    const t::RunResult r = t::run_shbake({"info", "--json", file->string()});
    REQUIRE(r.exit_code == 0);
    SHBAKE_CHECK_SCHEMA(r.out, "info.schema.json");
    return json::parse(r.out)["image"];
  };
  const json city = info("blender-studiolights/city.exr");
  CHECK(city["compression"] == "dwab");
  CHECK(city["channels"][0]["type"] == "float");
  const json sky = info("polyhaven-512-dwab-exr/sky.exr");
  CHECK(sky["compression"] == "dwab");
  CHECK(sky["channels"][0]["type"] == "half");
  const json wavy = info("openexr-images/WavyLinesCube.exr");
  CHECK(wavy["tiled"] == true);
  CHECK(wavy["miplevels"].get<int>() > 1);
  CHECK(wavy["texture_format"] == "CubeFace Environment");
  CHECK(info("polyhaven-1k-hdr/sunrise.hdr")["format"] == "hdr");
  if (const json kerner = info("openexr-images/KernerEnvLatLong.exr"); !kerner.is_null()) {
    CHECK(kerner["tiled"] == true);
    CHECK(kerner["miplevels"].get<int>() > 1);
    CHECK(kerner["channels"].size() == 4);
    CHECK(kerner["texture_format"] == "LatLong Environment");
  }
  if (const json stage = info("openexr-images/StageEnvLatLong.exr"); !stage.is_null()) {
    CHECK(stage["width"] == 1000);
    CHECK(stage["height"] == 500);
  }
}

TEST_CASE("Kerner and Stage: OpenEXR's Cube and LatLong files agree within 1% of L00",
          "[cli][layouts][hdri]") {
  // The two files of each scene differ by about 0.5 % in the data itself (resampled by
  // ILM); agreement within 1 % of L00 in every coefficient up to lmax 2 shows that both
  // layouts put every texel in the same direction with the right weight. Measured: 0.31 %
  // (Kerner) and 0.50 % (Stage).
  constexpr double kAgreement = 0.01;
  for (const char* scene : {"Kerner", "Stage"}) {
    const auto cube_file = t::real_map("openexr-images/" + std::string(scene) + "EnvCube.exr");  // shared only
    const auto ll_file = t::real_map("openexr-images/" + std::string(scene) + "EnvLatLong.exr");
    if (!cube_file || !ll_file) continue;
    const json cube = project({cube_file->string()});
    const json ll = project({ll_file->string()});
    CHECK(cube["source"]["layout"] == "strip-v");
    CHECK(cube["source"]["layout_source"] == "envmap attribute");
    CHECK(cube["source"]["cube_convention"] == "openexr");
    CHECK(ll["source"]["layout"] == "latlong");
    const double d = difference_of_l00(cube, ll);
    INFO(scene << ": largest difference " << d << " of L00");
    CHECK(d <= kAgreement);
  }
}

namespace {

// Same texels, same directions and solid angles, summed in another order: 1e-12 of L00
// is rounding. Six face files are projected as the rows of the strip: identical bytes.
void check_rearranged_cube(const std::string& cube_file) {
  constexpr double kRounding = 1e-12;
  int w = 0, h = 0;
  const std::vector<float> strip = t::read_image_rgb(cube_file, w, h);
  REQUIRE(h == 6 * w);
  const int n = w;
  std::vector<Face> face(6, Face{n, {}});
  for (int k = 0; k < 6; ++k) {
    face[static_cast<std::size_t>(k)].rgb.assign(strip.begin() + static_cast<std::ptrdiff_t>(k * n * n * 3),
                                                 strip.begin() + static_cast<std::ptrdiff_t>((k + 1) * n * n * 3));
  }
  const json reference = project({cube_file, "--lmax", "4"});

  t::TempDir dir;
  // Crosses: OpenEXR's side faces as they are, +Y, -Y (and cross-v's -Z) turned.
  Canvas ch(n, 4, 3), cv(n, 3, 4), sh(n, 6, 1), gl(n, 1, 6);
  for (Canvas* c : {&ch, &cv}) {
    c->put(1, 0, turned(face[2]));
    c->put(0, 1, face[0]);
    c->put(1, 1, face[4]);
    c->put(2, 1, face[1]);
    c->put(1, 2, turned(face[3]));
  }
  ch.put(3, 1, face[5]);
  cv.put(1, 3, turned(face[5]));
  for (int k = 0; k < 6; ++k) sh.put(k, 0, face[static_cast<std::size_t>(k)]);
  // OpenGL order and orientation: the file's +X is OpenEXR's -X face and vice versa, +Y and
  // -Y turned, +Z and -Z as they are.
  const std::vector<Face> gl_faces{face[1], face[0], turned(face[2]), turned(face[3]), face[4], face[5]};
  for (int k = 0; k < 6; ++k) gl.put(0, k, gl_faces[static_cast<std::size_t>(k)]);
  ch.write(dir.file("cross-h.exr"));
  cv.write(dir.file("cross-v.exr"));
  sh.write(dir.file("strip-h.exr"));
  gl.write(dir.file("strip-v-gl.exr"));
  const char* names[6] = {"px", "nx", "py", "ny", "pz", "nz"};
  std::vector<std::string> face_files;
  for (int k = 0; k < 6; ++k) {
    t::write_image(dir.file(std::string("exr_") + names[k] + ".exr"), n, n, face[static_cast<std::size_t>(k)].rgb);
    t::write_image(dir.file(std::string("gl_") + names[k] + ".exr"), n, n, gl_faces[static_cast<std::size_t>(k)].rgb);
    face_files.push_back(dir.file(std::string("exr_") + names[k] + ".exr"));
  }

  struct Run {
    std::vector<std::string> args;
    std::string layout, source;
  };
  const std::vector<Run> runs{
      {{dir.file("cross-h.exr")}, "cross-h", "aspect ratio"},
      {{dir.file("cross-v.exr")}, "cross-v", "aspect ratio"},
      {{dir.file("strip-h.exr")}, "strip-h", "aspect ratio"},
      {{dir.file("strip-v-gl.exr"), "--cube-convention", "gl"}, "strip-v", "aspect ratio"},
      {{dir.file("exr_{face}.exr")}, "faces", "input files"},
      {{dir.file("gl_{face}.exr"), "--layout", "faces", "--cube-convention", "gl"}, "faces", "flag"},
  };
  for (const Run& run : runs) {
    std::vector<std::string> args = run.args;
    args.insert(args.end(), {"--lmax", "4"});
    const json j = project(args);
    INFO(run.args.front());
    CHECK(j["source"]["layout"] == run.layout);
    CHECK(j["source"]["layout_source"] == run.source);
    CHECK(difference_of_l00(reference, j) <= kRounding);
  }
  // Six paths in file order: the strip's very bytes.
  std::vector<std::string> args = face_files;
  args.insert(args.end(), {"--lmax", "4"});
  const json six = project(args);
  CHECK(six["coefficients"] == reference["coefficients"]);
  CHECK(six["source"]["faces"].size() == 6);
  CHECK(six["source"]["cube_convention"] == "openexr");
}

}  // namespace

TEST_CASE("a real cube rearranged into every cube layout gives the same coefficients",
          "[cli][layouts][hdri]") {
  // WavyLinesCube (ILM's seam test) is bundled; KernerEnvCube, a real scene with the sun,
  // needs ../shared/hdri.
  for (const char* name : {"openexr-images/WavyLinesCube.exr", "openexr-images/KernerEnvCube.exr"}) {
    INFO(name);
    if (const auto cube = t::real_map(name)) check_rearranged_cube(cube->string());
  }
}

TEST_CASE("a real lat-long resampled into angular and mirror-ball probes gives its coefficients",
          "[cli][layouts][hdri]") {
  // The test resamples StageEnvLatLong (an indoor stage, peak 4096) into 512x512 probes
  // with its own mapping (support/layout_dirs.h), averaging 2x2 bilinear samples per texel.
  // Resampling blurs the bright lights slightly: the measured largest differences up to
  // lmax 2 are 4.4e-4 (angular) and 2.2e-4 (mirror ball) of L00 (1.1e-4 and 5.4e-5 with
  // 4x4 samples); kResampling allows 2e-3. A wrong axis or handedness moves band-1 and
  // band-2 coefficients by tens of percent.
  constexpr double kResampling = 2e-3;
  const auto stage = t::real_map("openexr-images/StageEnvLatLong.exr");  // ../shared/hdri only
  if (!stage) return;
  const std::string ll_file = stage->string();
  int w = 0, h = 0;
  const std::vector<float> ll = t::read_image_rgb(ll_file, w, h);
  auto sample = [&](shbake::Vec3 d, int c) {
    const double u = 0.5 - std::atan2(d.x, d.z) / (2 * M_PI), v = 0.5 - std::asin(std::clamp(d.y, -1.0, 1.0)) / M_PI;
    const double px = u * w - 0.5, py = std::clamp(v * h - 0.5, 0.0, h - 1.0);
    const int x0 = static_cast<int>(std::floor(px)), y0 = static_cast<int>(std::floor(py));
    const double fx = px - x0, fy = py - y0;
    auto at = [&](int x, int y) {
      x = ((x % w) + w) % w;
      y = std::min(y, h - 1);
      return static_cast<double>(ll[static_cast<std::size_t>((y * w + x) * 3 + c)]);
    };
    return (1 - fy) * ((1 - fx) * at(x0, y0) + fx * at(x0 + 1, y0)) +
           fy * ((1 - fx) * at(x0, y0 + 1) + fx * at(x0 + 1, y0 + 1));
  };
  const json reference = project({ll_file});
  t::TempDir dir;
  const int n = 512, ss = 2;
  for (const char* layout : {"angular", "mirrorball"}) {
    std::vector<float> img(static_cast<std::size_t>(n * n * 3), 0.0f);
    for (int y = 0; y < n; ++y) {
      for (int x = 0; x < n; ++x) {
        double acc[3] = {0, 0, 0};
        int inside = 0;
        for (int sy = 0; sy < ss; ++sy) {
          for (int sx = 0; sx < ss; ++sx) {
            // Sub-sample centres of a (ss*n)^2 image: the same mapping at a finer size.
            const int X = x * ss + sx, Y = y * ss + sy, N = n * ss;
            const double u = (X + 0.5 - N / 2.0) / (N / 2.0), v = (N / 2.0 - Y - 0.5) / (N / 2.0);
            if (u * u + v * v > 1) continue;
            const shbake::Vec3 d = t::layout_texel_dir(layout, "", X, Y, N, N);
            for (int c = 0; c < 3; ++c) acc[c] += sample(d, c);
            ++inside;
          }
        }
        for (int c = 0; c < 3; ++c) {
          img[static_cast<std::size_t>((y * n + x) * 3 + c)] = inside ? static_cast<float>(acc[c] / inside) : 0.0f;
        }
      }
    }
    const std::string path = dir.file(std::string(layout) + ".exr");
    t::write_image(path, n, n, img);
    const json j = project({path, "--layout", layout});
    const double d = difference_of_l00(reference, j);
    INFO(layout << ": largest difference " << d << " of L00");
    CHECK(d <= kResampling);
  }
}

}  // namespace t_cli_layouts_cli_test
