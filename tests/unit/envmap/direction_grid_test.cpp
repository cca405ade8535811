// SPDX-License-Identifier: MIT
// Direction grids and tangent frames (src/envmap/direction_grid.h): the cube strip against
// OpenEXR's Imf::CubeMap, the octahedral map against its inverse, the paraboloid grid
// against envmap/paraboloid.h, and the tangent frame against its defining properties.
#include <catch2/catch.hpp>

#include <ImfEnvmap.h>

#include <cmath>
#include <random>

#include "core/constants.h"
#include "core/rotation.h"
#include "envmap/direction_grid.h"
#include "envmap/paraboloid.h"

namespace t_unit_envmap_direction_grid_test {

using namespace shbake;
using envmap::DirectionGrid;

namespace {

double max_diff(const Mat3& a, const Mat3& b) {
  double e = 0.0;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) e = std::fmax(e, std::fabs(a(i, j) - b(i, j)));
  }
  return e;
}

}  // namespace

TEST_CASE("cube grid directions agree with OpenEXR CubeMap::direction", "[envmap][grid]") {
  // ImfEnvmap works in float (~1e-7) and puts the first and last pixel centres of a face
  // on its edges, as for lat-long maps: our texel centre i + 0.5 is its position
  // (i + 0.5)(N - 1)/N. For each face and in-face position, OpenEXR's pixelPosition tells
  // which of our texels it is, and its direction must be ours.
  constexpr double kFloat = 2e-6;
  for (int n : {2, 4, 7}) {
    const Imath::Box2i window(Imath::V2i(0, 0), Imath::V2i(n - 1, 6 * n - 1));
    const double scale = static_cast<double>(n - 1) / n;
    for (int face = 0; face < 6; ++face) {
      for (int b = 0; b < n; ++b) {
        for (int a = 0; a < n; ++a) {
          const Imath::V2f pif(static_cast<float>((a + 0.5) * scale), static_cast<float>((b + 0.5) * scale));
          const auto f = static_cast<Imf::CubeMapFace>(face);
          const Imath::V2f img = Imf::CubeMap::pixelPosition(f, window, pif);
          const int i = static_cast<int>(std::lround(img.x / scale - 0.5));
          const int j = static_cast<int>(std::lround((img.y - face * n) / scale - 0.5)) + face * n;
          Imath::V3f e = Imf::CubeMap::direction(f, window, pif);
          e.normalize();
          const Vec3 d = envmap::grid_texel_dir(DirectionGrid::cube, i, j, n);
          INFO("n " << n << " face " << face << " texel " << i << "," << j);
          CHECK(std::fabs(length(d) - 1.0) <= 1e-15);
          CHECK(std::fabs(d.x - e.x) + std::fabs(d.y - e.y) + std::fabs(d.z - e.z) <= kFloat);
        }
      }
    }
  }
  CHECK(envmap::grid_height(DirectionGrid::cube, 5) == 30);
  CHECK(envmap::grid_width(DirectionGrid::cube, 5) == 5);
}

TEST_CASE("octahedral map: landmarks and round trip", "[envmap][grid]") {
  CHECK(envmap::octahedral_to_dir(0, 0) == Vec3{0, 0, 1});
  CHECK(envmap::octahedral_to_dir(1, 0) == Vec3{1, 0, 0});
  CHECK(envmap::octahedral_to_dir(0, 1) == Vec3{0, 1, 0});
  for (double u : {1.0, -1.0}) {
    for (double v : {1.0, -1.0}) CHECK(envmap::octahedral_to_dir(u, v) == Vec3{0, 0, -1});
  }
  std::mt19937_64 rng(1);
  std::normal_distribution<double> g;
  for (int t = 0; t < 1000; ++t) {
    const Vec3 d = normalize(Vec3{g(rng), g(rng), g(rng)});
    double u = 0, v = 0;
    envmap::dir_to_octahedral(d, u, v);
    CHECK(std::fabs(u) <= 1.0);
    CHECK(std::fabs(v) <= 1.0);
    CHECK(length(envmap::octahedral_to_dir(u, v) - d) <= 1e-15);
  }
  // Texel centres: +u right, +v up, every texel a distinct unit direction.
  const int r = 8;
  CHECK(envmap::grid_texel_dir(DirectionGrid::octahedral, r - 1, r / 2, r).x > 0.5);
  CHECK(envmap::grid_texel_dir(DirectionGrid::octahedral, r / 2, 0, r).y > 0.5);
}

TEST_CASE("the paraboloid grid is envmap/paraboloid.h's texel mapping", "[envmap][grid]") {
  const int r = 9;
  for (int j = 0; j < r; ++j) {
    for (int i = 0; i < r; ++i) {
      CHECK(envmap::grid_texel_dir(DirectionGrid::paraboloid, i, j, r) ==
            envmap::paraboloid_to_dir(envmap::paraboloid_texel_centre(i, j, r)));
    }
  }
}

TEST_CASE("tangent frames: W n = z, proper, shortest arc, smooth, and its ZYZ angles",
          "[envmap][grid]") {
  constexpr double kRounding = 4e-16 * 4;  // a few rounding steps of O(1) entries
  std::mt19937_64 rng(2);
  std::normal_distribution<double> g;
  for (int t = 0; t < 500; ++t) {
    Vec3 n = normalize(Vec3{g(rng), g(rng), g(rng)});
    if (t % 2) n.z = std::fabs(n.z);  // the hemisphere, where the frame is used most
    const Mat3 w = envmap::tangent_frame(n);
    const Vec3 wz = w * n;
    CHECK(std::fabs(wz.x) + std::fabs(wz.y) + std::fabs(wz.z - 1.0) <= 2 * kRounding);
    CHECK(orthogonality_error(w) <= 2 * kRounding);
    CHECK(determinant(w) > 0.0);
    // Shortest arc: W^T turns +z into n about the axis z x n, which it therefore fixes.
    const Vec3 axis = cross(Vec3{0, 0, 1}, n);
    const Vec3 fixed = transpose(w) * axis;
    CHECK(length(fixed - axis) <= 4 * kRounding);
    // The ZYZ angles give the same rotation.
    CHECK(max_diff(matrix_from_zyz(envmap::tangent_frame_zyz(n)), w) <= 8 * kRounding);
  }
  CHECK(envmap::tangent_frame({0, 0, 1}) == Mat3::identity());
  const Mat3 south = envmap::tangent_frame({0, 0, -1});
  CHECK(south == Mat3::from_rows({-1, 0, 0}, {0, 1, 0}, {0, 0, -1}));
  CHECK(max_diff(matrix_from_zyz(envmap::tangent_frame_zyz({0, 0, -1})), south) <= kRounding);
  CHECK(max_diff(matrix_from_zyz(envmap::tangent_frame_zyz({-0.0, -0.0, -1})), south) <= kRounding);
  // The limit from +x: close to -z along phi = 0 the frame tends to W(-z), and stays
  // orthonormal there (no cancellation in 1 + nz).
  for (double e : {1e-3, 1e-6, 1e-9}) {
    const Vec3 n{std::sin(kPi - e), 0, std::cos(kPi - e)};
    const Mat3 w = envmap::tangent_frame(n);
    CHECK(max_diff(w, south) <= 2 * e);
    CHECK(orthogonality_error(w) <= 2 * kRounding);
    CHECK(length(w * n - Vec3{0, 0, 1}) <= 2 * kRounding);
  }
  // Smooth over the hemisphere: neighbouring paraboloid texels have nearby frames
  // (|dW| <= about 2 |dn| there), so no texel flips.
  const int r = 64;
  for (int j = 0; j < r; ++j) {
    for (int i = 0; i + 1 < r; ++i) {
      const Vec3 a = envmap::grid_texel_dir(DirectionGrid::paraboloid, i, j, r);
      const Vec3 b = envmap::grid_texel_dir(DirectionGrid::paraboloid, i + 1, j, r);
      CHECK(max_diff(envmap::tangent_frame(a), envmap::tangent_frame(b)) <= 3.0 * length(a - b) + 1e-15);
    }
  }
}

}  // namespace t_unit_envmap_direction_grid_test
