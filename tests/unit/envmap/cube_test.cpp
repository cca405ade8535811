// SPDX-License-Identifier: MIT
// Cube-map layouts against OpenEXR's CubeMap functions (ImfEnvmap), the OpenGL cube-map
// table, the folding of a cross, and a long-double evaluation of the texel solid angles.
#include <catch2/catch.hpp>

#include <ImfEnvmap.h>

#include <cmath>
#include <vector>

#include "core/constants.h"
#include "envmap/cube.h"
#include "support/layout_dirs.h"

namespace t_unit_envmap_cube_test {

using shbake::Vec3;
using namespace shbake::envmap;

namespace {

// ImfEnvmap works in float: ~1e-7 relative per operation, a few operations: 2e-6.
constexpr double kFloatOracle = 2e-6;

double distance(Vec3 a, Vec3 b) { return shbake::length(a - b); }

std::vector<Vec3> layout_dirs(const Layout& layout, std::vector<double>* omega = nullptr) {
  const auto w = static_cast<std::size_t>(layout.width());
  std::vector<Vec3> all, row(w);
  std::vector<double> om(w);
  for (int y = 0; y < layout.height(); ++y) {
    layout.row_geometry(y, row, om);
    all.insert(all.end(), row.begin(), row.end());
    if (omega) omega->insert(omega->end(), om.begin(), om.end());
  }
  return all;
}

Vec3 exr_texel_dir(Imf::CubeMapFace f, int i, int j, int n) {
  return shbake::test::exr_face_texel_dir(static_cast<int>(f), i, j, n);
}

// The OpenGL 4.6 cube-map table 8.19: the face (in file order) and (s, t) a direction
// samples.
struct GlSample {
  int face;
  double s, t;
};
GlSample gl_lookup(Vec3 r) {
  const double ax = std::fabs(r.x), ay = std::fabs(r.y), az = std::fabs(r.z);
  double sc, tc, ma;
  int face;
  if (ax >= ay && ax >= az) {
    face = r.x > 0 ? 0 : 1;
    sc = r.x > 0 ? -r.z : r.z;
    tc = -r.y;
    ma = ax;
  } else if (ay >= az) {
    face = r.y > 0 ? 2 : 3;
    sc = r.x;
    tc = r.y > 0 ? r.z : -r.z;
    ma = ay;
  } else {
    face = r.z > 0 ? 4 : 5;
    sc = r.z > 0 ? r.x : -r.x;
    tc = -r.y;
    ma = az;
  }
  return {face, (sc / ma + 1) / 2, (tc / ma + 1) / 2};
}

// The corner formula of docs/numerics.md#cube-solid-angle in long double: an independent
// evaluation of the same exact solid angle (its own cancellation costs ~1e-19 / Omega,
// below 1e-11 relative at n = 4096).
long double corner_solid_angle(int i, int j, int n) {
  auto a = [](long double x, long double y) { return std::atan2(x * y, std::sqrt(x * x + y * y + 1)); };
  const long double nn = n;
  const long double x0 = (2.0L * i - nn) / nn, x1 = (2.0L * (i + 1) - nn) / nn;
  const long double y0 = (2.0L * j - nn) / nn, y1 = (2.0L * (j + 1) - nn) / nn;
  return a(x0, y0) - a(x0, y1) - a(x1, y0) + a(x1, y1);
}

}  // namespace

TEST_CASE("openexr cube faces agree with OpenEXR CubeMap::direction", "[envmap][cube]") {
  for (int n : {1, 2, 7, 16}) {
    const CubeLayout strip(CubeArrangement::strip_v, n, CubeConvention::openexr);
    REQUIRE(strip.width() == n);
    REQUIRE(strip.height() == 6 * n);
    const std::vector<Vec3> dirs = layout_dirs(strip);
    for (int y = 0; y < 6 * n; ++y) {
      for (int x = 0; x < n; ++x) {
        const auto face = static_cast<Imf::CubeMapFace>(y / n);
        INFO("n " << n << " texel (" << x << ", " << y << ")");
        const Vec3 ours = dirs[static_cast<std::size_t>(y * n + x)];
        CHECK(std::fabs(shbake::length(ours) - 1.0) <= 1e-15);
        if (n > 1) CHECK(distance(ours, exr_texel_dir(face, x, y % n, n)) <= kFloatOracle);
      }
    }
  }
}

TEST_CASE("openexr cube texel directions map back to their texel through CubeMap::pixelPosition",
          "[envmap][cube]") {
  const int n = 32;
  const Imath::Box2i dw({0, 0}, {n - 1, 6 * n - 1});
  const CubeLayout strip(CubeArrangement::strip_v, n, CubeConvention::openexr);
  const std::vector<Vec3> dirs = layout_dirs(strip);
  for (int y = 0; y < 6 * n; ++y) {
    for (int x = 0; x < n; ++x) {
      const Vec3 d = dirs[static_cast<std::size_t>(y * n + x)];
      Imf::CubeMapFace face;
      Imath::V2f pif;
      Imf::CubeMap::faceAndPixelPosition(
          Imath::V3f(static_cast<float>(d.x), static_cast<float>(d.y), static_cast<float>(d.z)), dw,
          face, pif);
      const Imath::V2f pos = Imf::CubeMap::pixelPosition(face, dw, pif);
      INFO("texel (" << x << ", " << y << ")");
      CHECK(static_cast<int>(face) == y / n);
      // Texel centre (x + 0.5) in OpenEXR's pixel-centre positions, within float rounding.
      CHECK(std::fabs(pos.x - (x + 0.5) * (n - 1) / n) <= 1e-3);
      CHECK(std::fabs(pos.y - ((y / n) * n + (y % n + 0.5) * (n - 1) / n)) <= 1e-3);
    }
  }
}

TEST_CASE("gl cube faces follow the OpenGL cube-map table with x mirrored", "[envmap][cube]") {
  // The documented rule: the file's face k texel (i, j) is sampled by the OpenGL table for
  // the direction (-x, y, z) of shbake's texel direction (x, y, z).
  for (auto arrangement : {CubeArrangement::strip_v, CubeArrangement::strip_h, CubeArrangement::faces}) {
    const int n = 9;
    const CubeLayout layout(arrangement, n, CubeConvention::gl);
    const std::vector<Vec3> dirs = layout_dirs(layout);
    for (int y = 0; y < layout.height(); ++y) {
      for (int x = 0; x < layout.width(); ++x) {
        const Vec3 d = dirs[static_cast<std::size_t>(y * layout.width() + x)];
        const GlSample g = gl_lookup({-d.x, d.y, d.z});
        const bool horizontal = arrangement == CubeArrangement::strip_h;
        const int face = horizontal ? x / n : y / n;
        const int i = horizontal ? x % n : x, j = horizontal ? y : y % n;
        INFO(layout.name() << " texel (" << x << ", " << y << ")");
        CHECK(g.face == face);
        CHECK(std::fabs(g.s - (i + 0.5) / n) <= 1e-15);
        CHECK(std::fabs(g.t - (j + 0.5) / n) <= 1e-15);
      }
    }
  }
}

TEST_CASE("openexr strip-h holds the strip-v faces side by side", "[envmap][cube]") {
  const int n = 5;
  const CubeLayout v(CubeArrangement::strip_v, n, CubeConvention::openexr);
  const CubeLayout h(CubeArrangement::strip_h, n, CubeConvention::openexr);
  const std::vector<Vec3> dv = layout_dirs(v), dh = layout_dirs(h);
  for (int f = 0; f < 6; ++f) {
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        CHECK(dv[static_cast<std::size_t>((f * n + j) * n + i)] ==
              dh[static_cast<std::size_t>(j * 6 * n + f * n + i)]);
      }
    }
  }
}

TEST_CASE("crosses are OpenEXR faces unfolded: sides as they are, top, bottom and back turned",
          "[envmap][cube]") {
  // formats/conventions.md: the side cells are OpenEXR's faces unchanged; +Y and -Y are
  // OpenEXR's faces turned by 180 degrees, and so is the vertical cross's -Z cell.
  struct Cell {
    int col, row;
    Imf::CubeMapFace face;
    bool turned;
  };
  const std::vector<Cell> h_cells{{1, 0, Imf::CUBEFACE_POS_Y, true}, {0, 1, Imf::CUBEFACE_POS_X, false},
                                  {1, 1, Imf::CUBEFACE_POS_Z, false}, {2, 1, Imf::CUBEFACE_NEG_X, false},
                                  {3, 1, Imf::CUBEFACE_NEG_Z, false}, {1, 2, Imf::CUBEFACE_NEG_Y, true}};
  const std::vector<Cell> v_cells{{1, 0, Imf::CUBEFACE_POS_Y, true}, {0, 1, Imf::CUBEFACE_POS_X, false},
                                  {1, 1, Imf::CUBEFACE_POS_Z, false}, {2, 1, Imf::CUBEFACE_NEG_X, false},
                                  {1, 2, Imf::CUBEFACE_NEG_Y, true}, {1, 3, Imf::CUBEFACE_NEG_Z, true}};
  const int n = 8;
  for (auto [arrangement, cells] : {std::pair{CubeArrangement::cross_h, h_cells},
                                    std::pair{CubeArrangement::cross_v, v_cells}}) {
    const CubeLayout layout(arrangement, n, CubeConvention::openexr);
    std::vector<double> omega;
    const std::vector<Vec3> dirs = layout_dirs(layout, &omega);
    std::vector<bool> used(dirs.size(), false);
    for (const Cell& c : cells) {
      for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
          const auto t = static_cast<std::size_t>((c.row * n + j) * layout.width() + c.col * n + i);
          used[t] = true;
          const Vec3 expect = c.turned ? exr_texel_dir(c.face, n - 1 - i, n - 1 - j, n)
                                       : exr_texel_dir(c.face, i, j, n);
          INFO(layout.name() << " cell (" << c.col << ", " << c.row << ") texel (" << i << ", " << j << ")");
          CHECK(distance(dirs[t], expect) <= kFloatOracle);
          CHECK(omega[t] == cube_texel_solid_angle(i, j, n));
        }
      }
    }
    for (std::size_t t = 0; t < dirs.size(); ++t) {
      if (!used[t]) CHECK(omega[t] == 0.0);  // empty cells are ignored
    }
  }
}

TEST_CASE("crosses fold: neighbouring texels across cell edges are neighbours on the sphere",
          "[envmap][cube]") {
  // A second, table-free check: in an unfolded cube every pair of image-adjacent texels in
  // used cells is adjacent on the cube, so their directions are about one texel apart (at
  // most the texel's angular size at the face centre, 2/n rad, with margin for rounding).
  const int n = 16;
  for (auto arrangement : {CubeArrangement::cross_h, CubeArrangement::cross_v}) {
    const CubeLayout layout(arrangement, n, CubeConvention::openexr);
    std::vector<double> omega;
    const std::vector<Vec3> d = layout_dirs(layout, &omega);
    const int w = layout.width(), h = layout.height();
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const auto t = static_cast<std::size_t>(y * w + x);
        if (omega[t] == 0) continue;
        for (auto [dx, dy] : {std::pair{1, 0}, std::pair{0, 1}}) {
          if (x + dx >= w || y + dy >= h) continue;
          const auto u = static_cast<std::size_t>((y + dy) * w + x + dx);
          if (omega[u] == 0) continue;
          INFO(layout.name() << " (" << x << ", " << y << ") +(" << dx << ", " << dy << ")");
          CHECK(std::acos(std::min(1.0, shbake::dot(d[t], d[u]))) <= 2.0 / n * 1.01);
        }
      }
    }
    // The front cell's centre is +Z with +Y above it and -X to its right, as in a lat-long.
    const auto centre = [&](int col, int row) {
      return d[static_cast<std::size_t>((row * n + n / 2) * w + col * n + n / 2)];
    };
    CHECK(centre(1, 1).z > 0.99);
    CHECK(centre(1, 0).y > 0.99);
    CHECK(centre(2, 1).x < -0.99);
  }
}

TEST_CASE("every face of every cube layout is seen unmirrored from the inside", "[envmap][cube]") {
  // right x down = centre for a face seen from the cube's centre without a mirror, in every
  // convention: the property that makes OpenEXR faces, OpenGL faces and crosses the same
  // photographs of the surroundings. Checked on texel directions (not the tables): the
  // steps to the right and down neighbours of a face's central texels.
  const int n = 4;
  for (auto arrangement : {CubeArrangement::cross_h, CubeArrangement::cross_v, CubeArrangement::strip_h,
                           CubeArrangement::strip_v}) {
    for (auto convention : {CubeConvention::openexr, CubeConvention::gl}) {
      const CubeLayout layout(arrangement, n, convention);
      std::vector<double> omega;
      const std::vector<Vec3> d = layout_dirs(layout, &omega);
      const int w = layout.width();
      for (int y = 1; y + 1 < layout.height(); y += n) {
        for (int x = 1; x + 1 < w; x += n) {
          const auto t = static_cast<std::size_t>(y * w + x);
          if (omega[t] == 0) continue;
          const Vec3 right = d[t + 1] - d[t], down = d[t + static_cast<std::size_t>(w)] - d[t];
          INFO(layout.name() << " " << convention_name(convention) << " texel (" << x << ", " << y << ")");
          CHECK(shbake::dot(shbake::cross(right, down), d[t]) > 0);
        }
      }
    }
  }
}

TEST_CASE("cube texel solid angles sum to 4 pi at every size", "[envmap][cube]") {
  for (int n : {1, 2, 3, 5, 8, 17, 64, 127, 1000}) {
    long double face = 0;
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) face += cube_texel_solid_angle(i, j, n);
    }
    INFO("n " << n);
    // Each texel is exact to a few ulp; n^2 of them summed in long double: 1e-13 holds.
    CHECK(std::fabs(static_cast<double>(6 * face) - shbake::kFourPi) / shbake::kFourPi <= 1e-13);
    if (n > 127) continue;  // the layout check below is the same sum again, in image order
    const CubeLayout cross(CubeArrangement::cross_v, n, CubeConvention::openexr);
    std::vector<double> omega;
    layout_dirs(cross, &omega);
    long double total = 0;
    for (double o : omega) total += o;
    CHECK(std::fabs(static_cast<double>(total) - shbake::kFourPi) / shbake::kFourPi <= 1e-12);
  }
  CHECK(cube_texel_solid_angle(0, 0, 1) == Approx(shbake::kFourPi / 6).epsilon(1e-15));
}

TEST_CASE("cube texel solid angles at 4096 per face match a long-double reference to 1e-9",
          "[envmap][cube]") {
  // Every texel of the edge rows and columns, the centre rows and a diagonal, where the
  // float and double forms of the corner formula fail most (docs/numerics.md#cube-solid-angle-float).
  const int n = 4096;
  std::vector<std::pair<int, int>> texels;
  for (int k = 0; k < n; ++k) {
    for (int fixed : {0, 1, n / 2 - 1, n / 2, n - 1}) {
      texels.emplace_back(k, fixed);
      texels.emplace_back(fixed, k);
    }
    texels.emplace_back(k, k);
  }
  double worst = 0;
  for (auto [i, j] : texels) {
    const long double ref = corner_solid_angle(i, j, n);
    worst = std::max(worst, static_cast<double>(std::fabs(cube_texel_solid_angle(i, j, n) - ref) / ref));
  }
  // Measured: 2.3e-12, which is the long-double reference's own cancellation; the double
  // corner formula itself would be off by 4e-9 here.
  INFO("worst relative error " << worst);
  CHECK(worst <= 1e-9);
}

TEST_CASE("cube shapes: face sizes of each arrangement", "[envmap][cube]") {
  CHECK(CubeLayout::face_size_for(CubeArrangement::cross_h, 400, 300) == 100);
  CHECK(CubeLayout::face_size_for(CubeArrangement::cross_h, 400, 301) == 0);
  CHECK(CubeLayout::face_size_for(CubeArrangement::cross_v, 300, 400) == 100);
  CHECK(CubeLayout::face_size_for(CubeArrangement::strip_h, 600, 100) == 100);
  CHECK(CubeLayout::face_size_for(CubeArrangement::strip_v, 256, 1536) == 256);
  CHECK(CubeLayout::face_size_for(CubeArrangement::strip_v, 256, 1535) == 0);
  CHECK(CubeLayout::face_size_for(CubeArrangement::strip_v, 255, 1536) == 0);
  CHECK_THROWS(CubeLayout(CubeArrangement::cross_h, 0, CubeConvention::openexr));
}

}  // namespace t_unit_envmap_cube_test
