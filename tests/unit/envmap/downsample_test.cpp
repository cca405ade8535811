// SPDX-License-Identifier: MIT
// Downsampling onto a reduced lat-long grid (src/envmap/downsample.h) and projecting it
// (src/envmap/project_reduced.h), against sums the test does itself: texel directions and
// exact solid angles written out here in long double from formats/conventions.md, cells
// from the integer rule of the header, and closed-form coefficients.
//
// Error bound of the reduced grid, used by the band-limited test (formats/conventions.md,
// "Quality"). A cell with flux F and flux-weighted mean direction m (|m| < 1) contributes
// F Y(m / |m|) instead of the integral of L Y over the cell. With Y_lm a homogeneous
// harmonic polynomial of degree l, Taylor expansion about m (the first-order term vanishes
// because m is the flux-weighted mean) gives F Y(m) (|m|^-l - 1) from the normalisation and
// -F Y l (l - 1) s^2 / 4 from the tangential Hessian (trace -l (l - 1) Y), where s^2 is the
// flux-weighted spread of directions in the cell and |m| = 1 - s^2 / 2: in all
// F Y l (l + 1) s^2 / 4 + O(s^4). A cell of a 2H x H grid spans pi/H in both angles, so
// s^2 <= 2 (pi/H)^2 / 12, and with |Y_lm| <= sqrt((2l + 1) / (4 pi)) (addition theorem)
//   |error of L_lm| <= (l (l + 1) / 24) (pi / H)^2 sqrt((2l + 1) / (4 pi)) * integral |L|.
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
    d.add_rows(y0, n, std::span<const float>(img.data() + offset, static_cast<std::size_t>(n) * w * 3));
  }
  REQUIRE(d.complete());
  return d.finish();
}

ShCoeffs project_full(const shbake::envmap::Layout& layout, const std::vector<float>& img,
                      const ProjectOptions& opt) {
  shbake::envmap::Projector p(layout, opt);
  p.add_rows(0, layout.height(), img);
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
    const double pa[7] = {p.dir.x, p.dir.y, p.dir.z, p.solid_angle, p.flux[0], p.flux[1], p.flux[2]};
    const double qa[7] = {q.dir.x, q.dir.y, q.dir.z, q.solid_angle, q.flux[0], q.flux[1], q.flux[2]};
    if (std::memcmp(pa, qa, sizeof pa) != 0) return false;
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

TEST_CASE("quality rows follow the documented rule", "[envmap][quality]") {
  using shbake::envmap::Quality;
  using shbake::envmap::quality_rows;
  // formats/conventions.md, "Quality": draft max(4 (lmax+1), 64), balanced max(8 (lmax+1), 128).
  CHECK(quality_rows(Quality::draft, 2) == 64);
  CHECK(quality_rows(Quality::draft, 32) == 132);
  CHECK(quality_rows(Quality::balanced, 2) == 128);
  CHECK(quality_rows(Quality::balanced, 32) == 264);
  CHECK(quality_rows(Quality::reference, 32) == 0);

  const LatLongLayout big(1024, 512), small(128, 64);
  shbake::envmap::QualityOptions q;
  q.quality = Quality::draft;
  CHECK(shbake::envmap::reduced_rows(big, 2, q) == 64);
  CHECK(shbake::envmap::reduced_rows(small, 2, q) == 0);  // no fewer cells than texels
  q.max_resolution = 16;
  CHECK(shbake::envmap::reduced_rows(big, 2, q) == 16);
  q.quality = Quality::reference;
  CHECK(shbake::envmap::reduced_rows(big, 2, q) == 16);  // the cap applies to reference too
  q.max_resolution = 0;
  CHECK(shbake::envmap::reduced_rows(big, 2, q) == 0);
  q.quality = Quality::balanced;
  CHECK(shbake::envmap::reduced_rows(big, 100, q) == 0);  // 808 rows: more cells than texels
}

TEST_CASE("downsampling keeps every texel's flux and solid angle in its cell", "[envmap][downsample]") {
  // Odd sizes everywhere: source columns and rows do not divide into cells evenly.
  for (auto [w, h, rows] : std::vector<std::tuple<int, int, int>>{
           {37, 19, 5}, {1001, 501, 64}, {1024, 512, 7}, {64, 33, 1}}) {
    INFO(w << "x" << h << " -> " << 2 * rows << "x" << rows);
    const LatLongLayout layout(w, h);
    const std::vector<float> img = shbake::test::render_latlong(w, h, [](Vec3 d) {
      return Rgb{1.0 + 0.5 * d.y + 0.3 * d.x * d.z, 2.0 + std::sin(7 * d.x), 0.25 + d.z * d.z};
    });
    const ReducedMap map = downsample(layout, img, rows);
    REQUIRE(map.width == 2 * rows);
    REQUIRE(map.height == rows);
    std::vector<long double> flux(map.texels.size() * 3, 0.0L), omega(map.texels.size(), 0.0L);
    long double total[3] = {0, 0, 0};
    for (int y = 0; y < h; ++y) {
      const long double o = latlong_omega(y, w, h);
      for (int x = 0; x < w; ++x) {
        const auto c = static_cast<std::size_t>(cell_of(x, y, w, h, map.width, map.height));
        omega[c] += o;
        for (std::size_t k = 0; k < 3; ++k) {
          const long double f = o * img[(static_cast<std::size_t>(y) * w + x) * 3 + k];
          flux[3 * c + k] += f;
          total[k] += f;
        }
      }
    }
    long double sum[3] = {0, 0, 0};
    double worst_cell = 0;
    for (std::size_t c = 0; c < map.texels.size(); ++c) {
      const auto& t = map.texels[c];
      // Per cell: a few hundred terms at most, so the same 1e-12 (relative to the cell).
      worst_cell = std::max(worst_cell, static_cast<double>(std::fabs(t.solid_angle - omega[c]) / omega[c]));
      for (std::size_t k = 0; k < 3; ++k) {
        worst_cell = std::max(worst_cell, static_cast<double>(std::fabs(t.flux[k] - flux[3 * c + k]) /
                                                              flux[3 * c + k]));
        sum[k] += t.flux[k];
      }
      CHECK(std::fabs(length(t.dir) - 1.0) <= 1e-15);
    }
    CHECK(worst_cell <= kFluxTolerance);
    for (std::size_t k = 0; k < 3; ++k) {
      CHECK(static_cast<double>(std::fabs(sum[k] - total[k]) / total[k]) <= kFluxTolerance);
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
      for (std::size_t k = 0; k < 3; ++k) sum[k] += t.flux[k];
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
  Vec3 reduced{0, 0, 0};
  for (std::size_t c = 0; c < map.texels.size(); ++c) {
    if (!sun_cell[c]) continue;
    const auto& t = map.texels[c];
    const double f = t.flux[0] + t.flux[1] + t.flux[2];
    reduced = reduced + f * t.dir;
    sky_in_sun_cells += f;
  }
  sky_in_sun_cells -= sun_flux;
  // The sky sharing the sun's cells moves the combined direction by at most its flux share
  // times the cell's angular diameter sqrt(2) pi / rows (a point anywhere in the cell), and
  // the normalisation of each cell's centroid by its spread (the sun's texels span well
  // under a cell: s^2 <= (0.8 deg)^2) adds s^2 / 2; together, with a factor 2 of margin:
  const double diameter = std::sqrt(2.0) * shbake::kPi / rows;
  const double spread = std::pow(0.8 * shbake::kPi / 180.0, 2);
  const double bound = 2.0 * (static_cast<double>(sky_in_sun_cells / sun_flux) * diameter + spread / 2);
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

TEST_CASE("draft and balanced stay within the documented bound on a band-limited map",
          "[envmap][downsample]") {
  // f = 1 + 0.5 y + 0.25 x z (positive), in three proportional channels. Closed form:
  // L00 = 2 sqrt(pi), L1,-1 = 0.5 sqrt(4 pi / 3), L2,1 = 0.25 / ((1/2) sqrt(15 / pi)), all
  // others 0; integral |f| = 4 pi.
  const double scale[3] = {1.0, 0.5, 2.0};
  const auto f = [](Vec3 d) { return 1.0 + 0.5 * d.y + 0.25 * d.x * d.z; };
  const int lmax = 4;
  ShCoeffs exact(lmax, 3);
  for (std::size_t c = 0; c < 3; ++c) {
    const int ch = static_cast<int>(c);
    exact(shbake::sh::sh_index(0, 0), ch) = scale[c] * 2 * std::sqrt(shbake::kPi);
    exact(shbake::sh::sh_index(1, -1), ch) = scale[c] * 0.5 * std::sqrt(4 * shbake::kPi / 3);
    exact(shbake::sh::sh_index(2, 1), ch) = scale[c] * 0.25 / (0.5 * std::sqrt(15 / shbake::kPi));
  }
  double coeff_sum = 0;
  for (int i = 0; i < exact.size(); ++i) coeff_sum += std::fabs(exact(i, 0));
  for (auto [w, h] : std::vector<std::pair<int, int>>{{1024, 512}, {1001, 501}}) {
    const LatLongLayout layout(w, h);
    const std::vector<float> img = shbake::test::render_latlong(w, h, [&](Vec3 d) {
      return Rgb{scale[0] * f(d), scale[1] * f(d), scale[2] * f(d)};
    });
    for (auto q : {shbake::envmap::Quality::draft, shbake::envmap::Quality::balanced}) {
      const int rows = shbake::envmap::quality_rows(q, lmax);
      INFO(w << "x" << h << " " << shbake::envmap::quality_name(q) << ": " << rows << " rows");
      ProjectOptions opt;
      opt.lmax = lmax;
      const ShCoeffs got = shbake::envmap::project_reduced(downsample(layout, img, rows), opt);
      const double hc = shbake::kPi / rows, hs = shbake::kPi / h;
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
            INFO("l " << l << " m " << m << " c " << c << ": " << got(i, c) - exact(i, c) << " vs " << tol);
            CHECK(std::fabs(got(i, c) - exact(i, c)) <= tol);
          }
        }
      }
      // The total flux is exact: L00 equals the full-resolution projection's to rounding.
      const ShCoeffs full = project_full(layout, img, opt);
      for (int c = 0; c < 3; ++c) CHECK(std::fabs(got(0, c) - full(0, c)) <= kFluxTolerance * full(0, c));
    }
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
  CHECK_THROWS(d.add_rows(4, 4, strip));
  CHECK_THROWS(d.finish());
  d.add_rows(0, 4, strip);
  CHECK_FALSE(d.complete());
  d.add_rows(4, 4, strip);
  CHECK(d.complete());
  CHECK_THROWS(Downsampler(layout, 0));
}
