// SPDX-License-Identifier: MIT
// The separable lat-long transform against the per-texel projector (a second algorithm
// over the same quadrature): with axes "z,x,y" the projector evaluates exactly the basis
// the transform factors, so the two agree to rounding.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <tuple>

#include "core/axes.h"
#include "core/isa.h"
#include "envmap/latlong.h"
#include "envmap/latlong_transform.h"
#include "envmap/project.h"
#include "envmap/ring_legendre.h"
#include "sh/basis.h"
#include "support/maps.h"

namespace t_unit_envmap_latlong_transform_test {

using shbake::Vec3;
using shbake::envmap::LatLongTransform;
using shbake::sh::ShCoeffs;
using shbake::test::Rgb;

namespace {

std::vector<float> test_map(int w, int h) {
  return shbake::test::render_latlong(w, h, [](Vec3 d) {
    const double spot = std::exp(40.0 * (d.x * 0.6 + d.y * 0.64 + d.z * 0.48 - 1.0));
    return Rgb{1.0 + 0.5 * d.x + d.y * d.z, 0.2 + 500.0 * spot, std::fabs(d.z) + (d.x > 0.3 ? 2.0 : 0.0)};
  });
}

ShCoeffs per_texel(const std::vector<float>& img, int w, int h, int lmax) {
  const shbake::envmap::LatLongLayout layout(w, h);
  shbake::envmap::ProjectOptions opt;
  opt.lmax = lmax;
  opt.axes = shbake::Axes::parse("z,x,y");
  opt.method = shbake::envmap::ProjectionMethod::per_texel;
  shbake::envmap::Projector p(layout, opt);
  p.add_rows({0, h, img});
  return p.result();
}

ShCoeffs separable(const std::vector<float>& img, int w, int h, int lmax, int threads, int strip,
                   shbake::IsaChoice isa = shbake::IsaChoice::best) {
  LatLongTransform t(w, h, lmax, {shbake::Exec{threads}, isa});
  for (int y0 = 0; y0 < h; y0 += strip) {
    const int rows = std::min(strip, h - y0);
    t.add_rows({y0, rows, std::span<const float>(img.data() + static_cast<std::size_t>(y0) * w * 3,
                                                static_cast<std::size_t>(rows) * w * 3)});
  }
  return t.result();
}

}  // namespace

TEST_CASE("separable lat-long transform equals the per-texel projection", "[envmap][transform]") {
  // Same quadrature, different summation order and trigonometry: the difference is
  // rounding, a few ulp of the largest partial sums; 1e-12 of the largest coefficient.
  // 601 and 600 rows: 301 and 300 ring pairs, summed in two chunks of kChunkPairs (the
  // second partial) as their lower rows arrive, with and without an equator row.
  REQUIRE(shbake::envmap::kChunkPairs < 300);
  constexpr double kRelative = 1e-12;
  for (auto [w, h, lmax] : std::vector<std::tuple<int, int, int>>{{64, 32, 0}, {64, 32, 8}, {257, 129, 12},
                                                                  {100, 50, 24}, {511, 256, 40}, {20, 10, 15},
                                                                  {24, 601, 30}, {24, 600, 30}}) {
    const std::vector<float> img = test_map(w, h);
    const ShCoeffs a = per_texel(img, w, h, lmax);
    const ShCoeffs b = separable(img, w, h, lmax, 2, 16);
    double scale = 0, worst = 0;
    for (std::size_t i = 0; i < a.data().size(); ++i) {
      scale = std::max(scale, std::fabs(a.data()[i]));
      worst = std::max(worst, std::fabs(a.data()[i] - b.data()[i]));
    }
    INFO(w << "x" << h << " lmax " << lmax << ": worst " << worst << " of " << scale);
    CHECK(worst <= kRelative * scale);
  }
}

TEST_CASE("separable transform is byte-identical for any thread count and strip size",
          "[envmap][transform]") {
  // 65 rows: one chunk of ring pairs; 601 rows: 301 pairs in two chunks, the second
  // partial, with strips that end inside a chunk and inside the upper half.
  for (auto [w, h, lmax] : std::vector<std::tuple<int, int, int>>{{130, 65, 20}, {24, 601, 40}}) {
    const std::vector<float> img = test_map(w, h);
    const ShCoeffs reference = separable(img, w, h, lmax, 1, h);
    for (int threads : {2, 3}) {
      for (int strip : {1, 9, 64}) {
        const ShCoeffs c = separable(img, w, h, lmax, threads, strip);
        INFO(w << "x" << h << ", " << threads << " threads, strips of " << strip);
        CHECK(std::memcmp(c.data().data(), reference.data().data(), c.data().size_bytes()) == 0);
      }
    }
  }
}

TEST_CASE("separable transform gives the same bytes from every build of its vector code",
          "[envmap][transform]") {
  // AVX-512, AVX2 and the baseline (those this CPU has; the others resolve to a narrower
  // one): the same operations per lane in the same order (core/lanes8.inc). Widths with
  // radix 2 and 5 passes, a generic radix (129 = 3 x 43) and Bluestein (2 x 61).
  for (int w : {130, 129, 122}) {
    const int h = 65, lmax = 70;
    const std::vector<float> img = test_map(w, h);
    const ShCoeffs best = separable(img, w, h, lmax, 2, 16, shbake::IsaChoice::best);
    for (shbake::IsaChoice isa : {shbake::IsaChoice::avx2, shbake::IsaChoice::baseline}) {
      const ShCoeffs other = separable(img, w, h, lmax, 2, 16, isa);
      INFO("width " << w << ", " << shbake::isa_name(shbake::resolve_isa(isa)));
      CHECK(std::memcmp(other.data().data(), best.data().data(), best.data().size_bytes()) == 0);
    }
  }
}

TEST_CASE("orders skipped for a ring stay below 2^-60 at every degree", "[envmap][transform]") {
  // envmap::ring_live_until: the Legendre sums skip a block of rings from this order on.
  // Checked against sh::Basis (azimuth 0: Y_l,m = sqrt(2) P̄_lm) at every degree up to lmax,
  // for rings from near the pole to near the equator; the bound must also leave orders
  // that are not negligible (for a ring near the pole, far fewer than lmax).
  const int lmax = 400;
  const shbake::envmap::LegendreTables tables(lmax);
  const shbake::sh::Basis basis(lmax);
  std::vector<double> y(static_cast<std::size_t>(basis.size()));
  for (double theta : {0.02, 0.3, 0.8, 1.4}) {
    const double z = std::cos(theta), s = std::sin(theta);
    const int from = shbake::envmap::ring_live_until(tables, z, s);
    basis.eval({s, 0.0, z}, y);
    double skipped = 0.0;
    for (int m = std::max(from, 1); m <= lmax; ++m) {
      for (int l = m; l <= lmax; ++l) {
        skipped = std::max(skipped, std::fabs(y[static_cast<std::size_t>(shbake::sh::sh_index(l, m))]) / std::sqrt(2.0));
      }
    }
    INFO("theta " << theta << ": skipped from m = " << from << ", largest skipped value " << skipped);
    CHECK(skipped < std::ldexp(1.0, -60));
    if (theta < 0.5) CHECK(from < lmax / 2);
  }
}

}  // namespace t_unit_envmap_latlong_transform_test
