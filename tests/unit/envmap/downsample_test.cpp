// SPDX-License-Identifier: MIT
// Downsampling onto a reduced lat-long grid (src/envmap/downsample.h) and projecting it
// (src/envmap/project_reduced.h), against sums the test does itself: texel directions and
// exact solid angles written out here in long double from formats/conventions.md, cells
// from the integer rule of the header, and closed-form coefficients.
//
// Error bound of the reduced grid, used by the band-limited test (formats/conventions.md,
// "Quality"). Each channel of a cell becomes the point F |m|^(l(l+1)/2) Y(m^) with m^ = m/|m|
// (envmap/project_reduced.h). In tangent coordinates about m^ the cell's flux has mean 0
// (m^ is its normalised mean) and some covariance C; averaging the Taylor expansion of Y
// gives <Y> = Y(m^) (1 - l (l + 1) tr C / 4) + tr(H C0) / 2 + O(s^3), with H the covariant
// Hessian (trace -l (l + 1) Y) and C0 the traceless part of C. Since |m| = 1 - tr C / 2 +
// O(s^4), the factor |m|^(l(l+1)/2) reproduces the first part, and the error per cell is
// F tr(H C0) / 2, at most F h c with h <= l^2 max |Y| (Bernstein's inequality along great
// circles) and c the larger eigenvalue of C0: (pi/H)^2 cos^2(theta) / 24 <= (pi/H)^2 / 24
// for a uniform cell of pi/H by sin(theta) pi/H. With |Y_lm| <= sqrt((2l + 1) / (4 pi))
// (addition theorem), summed over cells:
//   |error of L_lm| <= (l^2 / 24) (pi / H)^2 sqrt((2l + 1) / (4 pi)) * integral |L|,
// and the test takes l (l + 1) for l^2 to cover the O(s^3) remainder (skewness of cells
// whose width changes with latitude).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "core/constants.h"
#include "envmap/cube.h"
#include "envmap/downsample.h"
#include "envmap/latlong.h"
#include "envmap/project.h"
#include "envmap/project_reduced.h"
#include "envmap/quality.h"
#include "sh/coeffs.h"
#include "sh/evaluate.h"
#include "sh/irradiance.h"
#include "support/layout_dirs.h"
#include "support/maps.h"
#include "support/sphere.h"

namespace t_unit_envmap_downsample_test {

using shbake::Exec;
using shbake::Vec3;
using shbake::envmap::Downsampler;
using shbake::envmap::LatLongLayout;
using shbake::envmap::ProjectOptions;
using shbake::envmap::ReducedMap;
using shbake::sh::ShCoeffs;
using shbake::test::Rgb;

namespace {

constexpr long double kPiL = 3.141592653589793238462643383279502884L;

// Flux totals are sums of ~1e6 positive double terms against a long-double sum: rounding
// is ~1e-16 per term in the worst case, 1e-12 relative is the bar.
constexpr double kFluxTolerance = 1e-12;

// A part's centroid is m / |m| for m = (sum of w d) / (sum of w), computed in double from
// the same terms: an angle (and a length |m|) good to a few ulp per term summed, so 1e-12
// over a cell's few thousand texels at most, against the test's long-double sums.
constexpr double kCentroidTolerance = 1e-12;

// Unit vectors are normalised by one division: a few ulp.
constexpr double kUnitTolerance = 1e-15;

// Exact solid angle of a texel in row y of a w x h lat-long, in long double.
long double latlong_omega(int y, int w, int h) {
  return (2 * kPiL / w) * (std::cos(kPiL * y / h) - std::cos(kPiL * (y + 1) / h));
}

ReducedMap downsample(const shbake::envmap::Layout& layout, const std::vector<float>& img, int rows,
                      const Exec& exec = {}, int strip = 0) {
  Downsampler d(layout, rows, exec);
  const int w = layout.width(), h = layout.height();
  const int step = strip > 0 ? strip : h;
  for (int y0 = 0; y0 < h; y0 += step) {
    const int n = std::min(step, h - y0);
    const auto offset = static_cast<std::size_t>(y0) * static_cast<std::size_t>(w) * 3;
    d.add_rows({y0, n, std::span<const float>(img.data() + offset, static_cast<std::size_t>(n) * w * 3)});
  }
  REQUIRE(d.complete());
  return d.finish();
}

ShCoeffs project_full(const shbake::envmap::Layout& layout, const std::vector<float>& img,
                      const ProjectOptions& opt) {
  shbake::envmap::Projector p(layout, opt);
  p.add_rows({0, layout.height(), img});
  return p.result();
}

// The cell of source texel (x, y) of a w x h lat-long in a W x H grid (the header's rule).
int cell_of(int x, int y, int w, int h, int cw, int ch) {
  const auto col = (2 * static_cast<long long>(x) + 1) * cw / (2 * static_cast<long long>(w));
  const auto row = (2 * static_cast<long long>(y) + 1) * ch / (2 * static_cast<long long>(h));
  return static_cast<int>(row * cw + col);
}

bool same_bytes(const ReducedMap& a, const ReducedMap& b) {
  if (a.texels.size() != b.texels.size() || a.source_texels != b.source_texels ||
      std::memcmp(&a.source_solid_angle, &b.source_solid_angle, sizeof(double)) != 0) {
    return false;
  }
  for (std::size_t i = 0; i < a.texels.size(); ++i) {
    const auto& p = a.texels[i];
    const auto& q = b.texels[i];
    if (std::memcmp(&p.solid_angle, &q.solid_angle, sizeof(double)) != 0) return false;
    for (std::size_t k = 0; k < p.parts.size(); ++k) {
      const auto& u = p.parts[k];
      const auto& v = q.parts[k];
      const double ua[5] = {u.dir.x, u.dir.y, u.dir.z, u.mean_length, u.flux};
      const double va[5] = {v.dir.x, v.dir.y, v.dir.z, v.mean_length, v.flux};
      if (std::memcmp(ua, va, sizeof ua) != 0) return false;
    }
  }
  return true;
}

bool same_bytes(const ShCoeffs& a, const ShCoeffs& b) {
  return a.lmax() == b.lmax() &&
         std::memcmp(a.data().data(), b.data().data(), a.data().size_bytes()) == 0;
}

double angle_between(Vec3 a, Vec3 b) {
  const Vec3 c = cross(a, b);
  return std::atan2(length(c), dot(a, b));
}

}  // namespace

TEST_CASE("grid rows follow the documented rule", "[envmap][quality]") {
  using shbake::envmap::Quality;
  using shbake::envmap::reduced_rows;
  // formats/conventions.md, "Quality": a grid only for a max_resolution cap, for degrees
  // above 4, and only with >= 8 source texels per cell.
  const LatLongLayout big(1024, 512), small(256, 128);
  shbake::envmap::QualityOptions q;
  for (const Quality quality : {Quality::reference, Quality::automatic}) {
    q.quality = quality;
    q.max_resolution = 0;
    CHECK(reduced_rows(big, 8, q) == 0);  // no cap: every texel
    CHECK(reduced_rows(big, 32, q) == 0);
    q.max_resolution = 64;
    CHECK(reduced_rows(big, 8, q) == 64);
    CHECK(reduced_rows(big, 32, q) == 64);
    CHECK(reduced_rows(big, 4, q) == 0);    // lmax <= 4 is always exact
    CHECK(reduced_rows(small, 8, q) == 0);  // 2 x 64^2 cells: 4 texels per cell, fewer than 8
    q.max_resolution = 16;
    CHECK(reduced_rows(big, 8, q) == 16);
    CHECK(reduced_rows(small, 8, q) == 16);
    CHECK(reduced_rows(big, 4, q) == 0);
  }
  q.max_resolution = 396;
  // The memory cap, kMaxGridBytes for accumulators and reduced map (448 bytes a cell):
  // 2 x 396^2 cells take 140 MiB and fit; 2 x 2412^2 (lmax 200) would take 5 GB.
  const LatLongLayout huge(65536, 32768);
  CHECK(reduced_rows(huge, 32, q) == 396);
  q.max_resolution = 2412;
  CHECK(reduced_rows(huge, 200, q) == 0);
  CHECK(Downsampler::kCellBytes + Downsampler::kReducedTexelBytes == 448);
}

TEST_CASE("downsampling keeps every texel's flux and solid angle in its cell", "[envmap][downsample]") {
  // Odd sizes everywhere: source columns and rows do not divide into cells evenly. Blue
  // changes sign inside many cells, so both parts of a cell are exercised.
  for (auto [w, h, rows] : std::vector<std::tuple<int, int, int>>{
           {37, 19, 5}, {1001, 501, 64}, {1024, 512, 7}, {64, 33, 1}}) {
    INFO(w << "x" << h << " -> " << 2 * rows << "x" << rows);
    const LatLongLayout layout(w, h);
    const std::vector<float> img = shbake::test::render_latlong(w, h, [](Vec3 d) {
      return Rgb{1.0 + 0.5 * d.y + 0.3 * d.x * d.z, 2.0 + std::sin(7 * d.x), d.z - 0.3 + 0.2 * d.x};
    });
    const ReducedMap map = downsample(layout, img, rows);
    REQUIRE(map.width == 2 * rows);
    REQUIRE(map.height == rows);
    // The test's own sums per cell and part (2 c + 0 positive, 2 c + 1 negative values of
    // channel c): |L| dOmega and its first moment, in long double.
    struct Sums {
      long double weight = 0, x = 0, y = 0, z = 0;
    };
    std::vector<Sums> parts(map.texels.size() * 6);
    std::vector<long double> omega(map.texels.size(), 0.0L);
    long double total[3] = {0, 0, 0}, total_abs[3] = {0, 0, 0};
    for (int y = 0; y < h; ++y) {
      const long double o = latlong_omega(y, w, h);
      for (int x = 0; x < w; ++x) {
        const auto c = static_cast<std::size_t>(cell_of(x, y, w, h, map.width, map.height));
        const Vec3 d = shbake::test::latlong_texel_dir(x, y, w, h);
        omega[c] += o;
        for (std::size_t k = 0; k < 3; ++k) {
          const long double v = img[(static_cast<std::size_t>(y) * w + x) * 3 + k];
          if (v == 0) continue;
          Sums& part = parts[6 * c + 2 * k + (v < 0 ? 1 : 0)];
          const long double f = o * std::fabs(v);
          part.weight += f;
          part.x += f * d.x;
          part.y += f * d.y;
          part.z += f * d.z;
          total[k] += o * v;
          total_abs[k] += f;
        }
      }
    }
    long double sum[3] = {0, 0, 0};
    double worst_flux = 0, worst_dir = 0, worst_length = 0;
    int signed_cells = 0;
    for (std::size_t c = 0; c < map.texels.size(); ++c) {
      const auto& t = map.texels[c];
      // Per cell: a few hundred terms at most, so the same 1e-12 (relative to the cell).
      worst_flux = std::max(worst_flux, static_cast<double>(std::fabs(t.solid_angle - omega[c]) / omega[c]));
      signed_cells += parts[6 * c + 5].weight > 0 && parts[6 * c + 4].weight > 0 ? 1 : 0;
      for (std::size_t k = 0; k < 6; ++k) {
        const auto& got = t.parts[k];
        const Sums& want = parts[6 * c + k];
        const long double sign = k % 2 == 0 ? 1 : -1;
        sum[k / 2] += got.flux;
        if (want.weight == 0) {
          CHECK(got.flux == 0.0);
          continue;
        }
        worst_flux = std::max(worst_flux, static_cast<double>(std::fabs(got.flux - sign * want.weight) / want.weight));
        const long double len = std::sqrt(want.x * want.x + want.y * want.y + want.z * want.z);
        const Vec3 centroid{static_cast<double>(want.x / len), static_cast<double>(want.y / len),
                            static_cast<double>(want.z / len)};
        worst_dir = std::max(worst_dir, angle_between(got.dir, centroid));
        worst_length = std::max(worst_length, std::fabs(got.mean_length - static_cast<double>(len / want.weight)));
        CHECK(std::fabs(length(got.dir) - 1.0) <= kUnitTolerance);
        CHECK((got.mean_length > 0.0 && got.mean_length <= 1.0));
      }
    }
    INFO("worst flux " << worst_flux << ", direction " << worst_dir << " rad, |m| " << worst_length);
    CHECK(signed_cells > 0);
    CHECK(worst_flux <= kFluxTolerance);
    CHECK(worst_dir <= kCentroidTolerance);
    CHECK(worst_length <= kCentroidTolerance);
    for (std::size_t k = 0; k < 3; ++k) {
      // Relative to the sum of |L| dOmega: blue's positive and negative flux cancel.
      CHECK(static_cast<double>(std::fabs(sum[k] - total[k]) / total_abs[k]) <= kFluxTolerance);
    }
    CHECK(map.source_texels == std::int64_t{w} * h);
    CHECK(std::fabs(map.source_solid_angle - shbake::kFourPi) <= kFluxTolerance * shbake::kFourPi);
  }
}

TEST_CASE("downsampling a cube keeps the total flux (directions to cells)", "[envmap][downsample]") {
  using shbake::envmap::CubeArrangement;
  for (auto [arrangement, name, n] :
       std::vector<std::tuple<CubeArrangement, const char*, int>>{
           {CubeArrangement::strip_v, "strip-v", 33}, {CubeArrangement::cross_h, "cross-h", 20}}) {
    INFO(name);
    const shbake::envmap::CubeLayout layout(arrangement, n, shbake::envmap::CubeConvention::openexr);
    const int w = layout.width(), h = layout.height();
    std::vector<float> img(static_cast<std::size_t>(w) * h * 3);
    std::vector<Vec3> dirs(static_cast<std::size_t>(w));
    std::vector<double> om(static_cast<std::size_t>(w));
    long double total[3] = {0, 0, 0}, omega = 0;
    for (int y = 0; y < h; ++y) {
      layout.row_geometry(y, dirs, om);
      for (int x = 0; x < w; ++x) {
        const Vec3 d = shbake::test::layout_texel_dir(name, "openexr", x, y, w, h);
        const float v[3] = {static_cast<float>(1.5 + d.x), static_cast<float>(2 - d.y * d.z), 1e3f};
        for (std::size_t k = 0; k < 3; ++k) {
          img[(static_cast<std::size_t>(y) * w + x) * 3 + k] = v[k];
          total[k] += static_cast<long double>(om[static_cast<std::size_t>(x)]) * v[k];
        }
        omega += om[static_cast<std::size_t>(x)];
      }
    }
    const ReducedMap map = downsample(layout, img, 9);
    long double sum[3] = {0, 0, 0}, cells = 0;
    for (const auto& t : map.texels) {
      cells += t.solid_angle;
      for (std::size_t k = 0; k < 6; ++k) sum[k / 2] += t.parts[k].flux;
    }
    for (std::size_t k = 0; k < 3; ++k) {
      CHECK(static_cast<double>(std::fabs(sum[k] - total[k]) / total[k]) <= kFluxTolerance);
    }
    CHECK(static_cast<double>(std::fabs(cells - omega) / omega) <= kFluxTolerance);
    CHECK(std::fabs(map.source_solid_angle - shbake::kFourPi) <= kFluxTolerance * shbake::kFourPi);
  }
}

TEST_CASE("a 1e6 sun keeps its flux-weighted centroid through downsampling", "[envmap][downsample]") {
  const int w = 1024, h = 512, rows = 64;
  const LatLongLayout layout(w, h);
  const Vec3 sun = normalize(Vec3{0.31, 0.52, 0.79});  // not on a cell centre or edge
  const double cos_radius = std::cos(0.4 * shbake::kPi / 180.0);
  constexpr double kSun = 1e6;
  const auto sky = [](Vec3 d) { return 1.0 + 0.5 * d.y; };
  const std::vector<float> img = shbake::test::render_latlong(w, h, [&](Vec3 d) {
    const double v = dot(d, sun) >= cos_radius ? kSun : sky(d);
    return Rgb{v, v, 0.8 * v};
  });
  const ReducedMap map = downsample(layout, img, rows);

  // The sun's texels and their cells, by the test's own geometry and cell rule.
  Vec3 centroid{0, 0, 0};
  long double sun_flux = 0, sky_in_sun_cells = 0;
  std::vector<char> sun_cell(map.texels.size(), 0);
  for (int y = 0; y < h; ++y) {
    const long double o = latlong_omega(y, w, h);
    for (int x = 0; x < w; ++x) {
      const Vec3 d = shbake::test::latlong_texel_dir(x, y, w, h);
      if (dot(d, sun) < cos_radius) continue;
      const double f = static_cast<double>(o) * 2.8 * kSun;  // R + G + B
      centroid = centroid + f * d;
      sun_flux += f;
      sun_cell[static_cast<std::size_t>(cell_of(x, y, w, h, map.width, map.height))] = 1;
    }
  }
  REQUIRE(sun_flux > 0);
  // The first moments of the sun's cells, sum over parts of F |m| d (each part's F |m| d is
  // the sum of L dOmega d over its texels), and the sky flux that shares those cells.
  Vec3 reduced{0, 0, 0};
  for (std::size_t c = 0; c < map.texels.size(); ++c) {
    if (!sun_cell[c]) continue;
    for (const auto& part : map.texels[c].parts) {
      reduced = reduced + (part.flux * part.mean_length) * part.dir;
      sky_in_sun_cells += part.flux;
    }
  }
  sky_in_sun_cells -= sun_flux;
  // The sun's own first moment is `centroid` (length |centroid|, nearly its flux); the sky
  // sharing its cells adds a vector of length at most its flux, which turns the sum by at
  // most asin(sky / |centroid|); plus the rounding of the centroids.
  const double diameter = std::sqrt(2.0) * shbake::kPi / rows;
  const double bound = std::asin(static_cast<double>(sky_in_sun_cells) / length(centroid)) + kCentroidTolerance;
  const double err = angle_between(normalize(reduced), normalize(centroid));
  INFO("centroid error " << err << " rad, bound " << bound << " rad, cell " << diameter << " rad");
  CHECK(err <= bound);
  CHECK(bound < 0.01 * diameter);  // a cell centre would miss by up to diameter / 2

  // Irradiance at lmax 2 from the reduced map against the full-resolution projection, both
  // relative to the brute-force irradiance of the map: within the 0.1 % the default quality
  // is chosen for (a sun moved to a cell centre would be off by several per cent).
  ProjectOptions opt;
  opt.lmax = 2;
  const ShCoeffs e_reduced = shbake::sh::irradiance_from_radiance(shbake::envmap::project_reduced(map, opt));
  const ShCoeffs e_full = shbake::sh::irradiance_from_radiance(project_full(layout, img, opt));
  const shbake::test::LatLongTexels texels(img, w, h);
  double worst = 0;
  for (const Vec3 n : shbake::test::fibonacci_dirs(100)) {
    const auto truth = texels.integrate(n, [](double t) { return std::max(t, 0.0); });
    const auto a = shbake::sh::evaluate(e_reduced, n);
    const auto b = shbake::sh::evaluate(e_full, n);
    for (std::size_t c = 0; c < 3; ++c) {
      worst = std::max(worst, std::fabs(a[c] - b[c]) / static_cast<double>(truth[c]));
    }
  }
  INFO("irradiance error " << worst);
  CHECK(worst <= 1e-3);
}

TEST_CASE("grids of 64 and 128 rows stay within the documented bound on a band-limited map",
          "[envmap][downsample]") {
  // f = 1 + 0.5 y + 0.25 x z + 0.3 P_6(z) (positive: at least 0.075), in three proportional
  // channels, projected at lmax 8: degree 6 is above envmap::kExactLmax, where the grid is
  // what the library uses. Closed form: L00 = 2 sqrt(pi), L1,-1 = 0.5 sqrt(4 pi / 3),
  // L2,1 = 0.25 / ((1/2) sqrt(15 / pi)), L6,0 = 0.3 sqrt(4 pi / 13) (P_l = sqrt(4 pi /
  // (2l + 1)) Y_l0), all others 0; integral |f| = 4 pi.
  const double scale[3] = {1.0, 0.5, 2.0};
  const auto f = [](Vec3 d) {
    return 1.0 + 0.5 * d.y + 0.25 * d.x * d.z + 0.3 * static_cast<double>(shbake::test::legendre(6, d.z));
  };
  const int lmax = 8;
  ShCoeffs exact(lmax, 3);
  for (std::size_t c = 0; c < 3; ++c) {
    const int ch = static_cast<int>(c);
    exact(shbake::sh::sh_index(0, 0), ch) = scale[c] * 2 * std::sqrt(shbake::kPi);
    exact(shbake::sh::sh_index(1, -1), ch) = scale[c] * 0.5 * std::sqrt(4 * shbake::kPi / 3);
    exact(shbake::sh::sh_index(2, 1), ch) = scale[c] * 0.25 / (0.5 * std::sqrt(15 / shbake::kPi));
    exact(shbake::sh::sh_index(6, 0), ch) = scale[c] * 0.3 * std::sqrt(4 * shbake::kPi / 13);
  }
  double coeff_sum = 0;
  for (int i = 0; i < exact.size(); ++i) coeff_sum += std::fabs(exact(i, 0));
  for (auto [w, h] : std::vector<std::pair<int, int>>{{1024, 512}, {1001, 501}}) {
    const LatLongLayout layout(w, h);
    const std::vector<float> img = shbake::test::render_latlong(w, h, [&](Vec3 d) {
      return Rgb{scale[0] * f(d), scale[1] * f(d), scale[2] * f(d)};
    });
    std::vector<double> grid_errors;
    for (const int rows : {64, 128}) {
      INFO(w << "x" << h << ": " << rows << " rows");
      ProjectOptions opt;
      opt.lmax = lmax;
      const ShCoeffs got = shbake::envmap::project_reduced(downsample(layout, img, rows), opt);
      const double hc = shbake::kPi / rows, hs = shbake::kPi / h;
      double worst = 0;
      for (int l = 0; l <= lmax; ++l) {
        // The reduced grid's bound (header) plus the source's own texel-centre quadrature,
        // (pi/h)^2 / 24 (2 lmax + 2) for each product Y_k Y_lm of degrees <= lmax
        // (tests/unit/envmap/project_test.cpp) times sum |c_k| over f's coefficients; 25 %
        // on top for the higher-order terms of both.
        const double grid = l * (l + 1) / 24.0 * hc * hc * std::sqrt((2 * l + 1) / (4 * shbake::kPi)) *
                            shbake::kFourPi;
        const double source = hs * hs / 24.0 * (2.0 * lmax + 2.0) * coeff_sum;
        for (int m = -l; m <= l; ++m) {
          const int i = shbake::sh::sh_index(l, m);
          for (int c = 0; c < 3; ++c) {
            const double tol = 1.25 * (grid + source) * scale[c];
            worst = std::max(worst, std::fabs(got(i, c) - exact(i, c)) / tol);
          }
        }
      }
      INFO("largest error / bound " << worst);
      CHECK(worst <= 1.0);
      // The total flux is exact: L00 equals the full-resolution projection's to rounding. So is
      // band 1 for a positive map: each cell's F |m| d is its first moment, sum L d dOmega.
      const ShCoeffs full = project_full(layout, img, opt);
      double grid_error = 0;  // the grid's own error: against the source's exact projection
      for (int i = 0; i < got.size(); ++i) grid_error = std::max(grid_error, std::fabs(got(i, 0) - full(i, 0)));
      grid_errors.push_back(grid_error);
      for (int c = 0; c < 3; ++c) {
        CHECK(std::fabs(got(0, c) - full(0, c)) <= kFluxTolerance * full(0, c));
        for (int m = -1; m <= 1; ++m) {
          const int i = shbake::sh::sh_index(1, m);
          CHECK(std::fabs(got(i, c) - full(i, c)) <= kFluxTolerance * full(0, c));
        }
      }
    }
    // Second order, as derived in the header: twice the rows, a quarter of the error. The
    // next order, O(pi / H) relative, moves the ratio by about 10 % at 64 rows; an error of
    // first order in the cell size would halve it.
    const double ratio = grid_errors[0] / grid_errors[1];
    INFO("64-row / 128-row grid error: " << grid_errors[0] << " / " << grid_errors[1] << " = " << ratio);
    CHECK(ratio >= 3.2);
    CHECK(ratio <= 5.0);
  }
}

TEST_CASE("downsampling and its projection are identical for any threads and strips",
          "[envmap][downsample]") {
  const LatLongLayout latlong(1000, 500);
  const shbake::envmap::CubeLayout cube(shbake::envmap::CubeArrangement::strip_v, 40,
                                        shbake::envmap::CubeConvention::openexr);
  for (const shbake::envmap::Layout* layout : {static_cast<const shbake::envmap::Layout*>(&latlong),
                                                static_cast<const shbake::envmap::Layout*>(&cube)}) {
    INFO(layout->name());
    const int w = layout->width(), h = layout->height();
    std::vector<float> img(static_cast<std::size_t>(w) * h * 3);
    for (std::size_t i = 0; i < img.size(); ++i) {
      img[i] = static_cast<float>(1.0 + std::sin(0.37 * static_cast<double>(i)) * 0.9 + (i % 9973 == 0 ? 1e5 : 0));
    }
    const ReducedMap one = downsample(*layout, img, 48, Exec{1}, 0);
    ProjectOptions opt;
    opt.lmax = 6;
    opt.exec = Exec{1};
    const ShCoeffs sh_one = shbake::envmap::project_reduced(one, opt);
    for (auto [threads, strip] : std::vector<std::pair<int, int>>{{2, 64}, {3, 7}, {5, 1}, {0, 13}}) {
      INFO(threads << " threads, strips of " << strip);
      const ReducedMap other = downsample(*layout, img, 48, Exec{threads}, strip);
      CHECK(same_bytes(one, other));
      opt.exec = Exec{threads};
      CHECK(same_bytes(sh_one, shbake::envmap::project_reduced(other, opt)));
    }
  }
}

TEST_CASE("downsampler refuses out-of-order strips and early results", "[envmap][downsample]") {
  const LatLongLayout layout(16, 8);
  Downsampler d(layout, 2);
  const std::vector<float> strip(16 * 4 * 3, 1.0f);
  CHECK_THROWS(d.add_rows({4, 4, strip}));
  CHECK_THROWS(d.finish());
  d.add_rows({0, 4, strip});
  CHECK_FALSE(d.complete());
  d.add_rows({4, 4, strip});
  CHECK(d.complete());
  CHECK_THROWS(Downsampler(layout, 0));
}

}  // namespace t_unit_envmap_downsample_test
