// SPDX-License-Identifier: MIT
// The lat-long row kernel (src/envmap/latlong_rows.h), used by Projector for lat-long maps
// at lmax <= 4, against the per-texel projector (ProjectionMethod::per_texel, the reference):
// the same quadrature computed by a second algorithm (Fourier sums over unit symmetries
// plus one SH rotation instead of the basis at every texel).
//
// Tolerance. Both paths sum the same terms L_t dOmega_t Y_i(F d_t) in double in different
// orders. Recursive summation of n terms errs by at most (n - 1) u sum |terms| with
// u = 2^-53 (Higham, "Accuracy and Stability of Numerical Algorithms", 2nd ed., eq. 4.4);
// the longest chains are n <= W + H + 64 (a row, the rows of a lane, the lanes) in
// either path. Evaluating Y (a few ulp in either path), the trigonometric tables (1 ulp)
// and the rotation D (orthogonal to 1e-15, sh/rotation.h) add a few dozen u more. With
// T_c = sum_t |L_c(t)| dOmega_t sqrt((2 lmax + 1) / (4 pi)) bounding sum |terms| (the
// addition theorem bounds |Y_lm| by sqrt((2l+1)/(4 pi))), the bound used is
//   |fast - reference| <= 2 (W + H + 64 + kEvalUlps) u T_c,
// the factor 2 for the two paths. The measured differences are far smaller (the test
// prints them); the bound is what rounding can reach, not a fit to this machine.
#include <catch2/catch.hpp>

#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "core/axes.h"
#include "core/constants.h"
#include "core/rotation.h"
#include "envmap/cube.h"
#include "envmap/latlong.h"
#include "envmap/latlong_rows.h"
#include "envmap/project.h"

namespace t_unit_envmap_latlong_rows_test {

using shbake::Axes;
using shbake::Exec;
using shbake::Mat3;
using shbake::envmap::LatLongLayout;
using shbake::envmap::LatLongRowKernel;
using shbake::envmap::ProjectionMethod;
using shbake::envmap::ProjectOptions;
using shbake::envmap::Projector;
using shbake::envmap::RowIsa;
using shbake::sh::ShCoeffs;

namespace {

constexpr double kUnitRoundoff = DBL_EPSILON / 2;  // u = 2^-53
constexpr double kEvalUlps = 64;                    // basis, tables and rotation rounding

// Deterministic texels: a smooth sky, per-texel noise (so no symmetry cancels), negative
// values and a bright sun of 1e6.
std::vector<float> test_map(int w, int h) {
  std::vector<float> rgb(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3);
  std::uint64_t state = 0x9E3779B97F4A7C15ull;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      for (int c = 0; c < 3; ++c) {
        state = state * 6364136223846793005ull + 1442695040888963407ull;
        const double noise = static_cast<double>(state >> 11) / 9007199254740992.0;  // [0, 1)
        const double sky = 1.0 + 0.5 * std::cos(3.0 * (y + 0.5) / h + c) * std::sin(7.0 * (x + 0.5) / w);
        rgb[(static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)) * 3 +
            static_cast<std::size_t>(c)] = static_cast<float>(sky + noise - 0.4);
      }
    }
  }
  const std::size_t sun = (static_cast<std::size_t>(h / 3) * static_cast<std::size_t>(w) +
                           static_cast<std::size_t>(w / 5)) * 3;
  rgb[sun] = rgb[sun + 1] = rgb[sun + 2] = 1e6f;
  return rgb;
}

ShCoeffs project(const std::vector<float>& img, int w, int h, ProjectOptions opt,
                 int strip = 0, std::string* kernel = nullptr) {
  const LatLongLayout layout(w, h);
  Projector p(layout, opt);
  const int s = strip > 0 ? strip : h;
  for (int y0 = 0; y0 < h; y0 += s) {
    const int rows = std::min(s, h - y0);
    const auto offset = static_cast<std::size_t>(y0) * static_cast<std::size_t>(w) * 3;
    p.add_rows({y0, rows, std::span<const float>(img.data() + offset,
                                                static_cast<std::size_t>(rows) * static_cast<std::size_t>(w) * 3)});
  }
  if (kernel != nullptr) *kernel = p.kernel_name();
  return p.result();
}

// The same texels in planar rows (core/rgb_layout.h): per row R[w], G[w], B[w].
std::vector<float> to_planar(const std::vector<float>& rgb, int w, int h) {
  std::vector<float> planar(rgb.size());
  const auto width = static_cast<std::size_t>(w);
  for (std::size_t y = 0; y < static_cast<std::size_t>(h); ++y) {
    for (std::size_t x = 0; x < width; ++x) {
      for (std::size_t c = 0; c < 3; ++c) {
        planar[3 * width * y + c * width + x] = rgb[3 * width * y + 3 * x + c];
      }
    }
  }
  return planar;
}

bool bitwise_equal(const ShCoeffs& a, const ShCoeffs& b) {
  return a.lmax() == b.lmax() && a.channels() == b.channels() &&
         std::memcmp(a.data().data(), b.data().data(), a.data().size_bytes()) == 0;
}

struct Frame {
  const char* name;
  Axes axes;
  Mat3 rotation;
};

std::vector<Frame> frames() {
  return {
      {"identity", Axes{}, Mat3::identity()},
      {"axes z,x,y (the grid frame: no rotation step)", Axes::parse("z,x,y"), Mat3::identity()},
      {"axes -x,y,z (a mirror)", Axes::parse("-x,y,z"), Mat3::identity()},
      {"axes x,z,-y then a rotation", Axes::parse("x,z,-y"),
       shbake::parse_rotation("zyz-deg:30,50,-20").matrix},
  };
}

}  // namespace

TEST_CASE("row kernel equals the per-texel projection for lmax 0..4, any frame and size",
          "[envmap][latlong_rows]") {
  // Widths: odd (pairs, all staged), W % 4 == 2 (a unit without its second pair), below
  // and above one 16-unit vector group (W = 64), with vector groups plus a tail, and with
  // several blocks of 4 groups plus a partial block (1030: quads; 2049: pairs).
  const std::vector<std::pair<int, int>> sizes{{1, 1},   {2, 1},    {3, 2},    {4, 2},
                                               {7, 4},   {62, 31},  {64, 32},  {66, 33},
                                               {98, 49}, {127, 64}, {130, 65}, {260, 130},
                                               {1030, 9}, {2049, 5}};
  double worst_ratio = 0.0;  // largest |difference| / T over all cases, for the report
  for (const Frame& f : frames()) {
    for (auto [w, h] : sizes) {
      const std::vector<float> img = test_map(w, h);
      double t[3] = {0, 0, 0};  // sum |L_c| dOmega
      for (int y = 0; y < h; ++y) {
        const double omega = shbake::envmap::latlong_texel_solid_angle(y, w, h);
        for (int x = 0; x < w; ++x) {
          for (int c = 0; c < 3; ++c) {
            t[c] += std::fabs(img[(static_cast<std::size_t>(y) * static_cast<std::size_t>(w) +
                                   static_cast<std::size_t>(x)) * 3 + static_cast<std::size_t>(c)]) * omega;
          }
        }
      }
      for (int lmax = 0; lmax <= shbake::envmap::kMaxRowKernelLmax; ++lmax) {
        ProjectOptions opt;
        opt.lmax = lmax;
        opt.axes = f.axes;
        opt.rotation = f.rotation;
        std::string kernel;
        const ShCoeffs fast = project(img, w, h, opt, 0, &kernel);
        opt.method = ProjectionMethod::per_texel;
        const ShCoeffs reference = project(img, w, h, opt);
        REQUIRE(kernel.rfind("latlong-rows", 0) == 0);
        const double ymax = std::sqrt((2.0 * lmax + 1.0) / shbake::kFourPi);
        const double factor = 2.0 * (w + h + 64 + kEvalUlps) * kUnitRoundoff * ymax;
        for (int i = 0; i < fast.size(); ++i) {
          for (int c = 0; c < 3; ++c) {
            const double diff = std::fabs(fast(i, c) - reference(i, c));
            INFO(f.name << ", " << w << "x" << h << ", lmax " << lmax << ", coefficient " << i
                        << " channel " << c << ": fast " << fast(i, c) << " reference "
                        << reference(i, c));
            CHECK(diff <= factor * t[c]);
            worst_ratio = std::max(worst_ratio, diff / (ymax * t[c]));
          }
        }
      }
    }
  }
  // Recorded for the reader: the largest difference in units of u T (the bound allows
  // 2 (W + H + 128) of them).
  WARN("row kernel vs per-texel: largest difference " << worst_ratio / kUnitRoundoff
                                                     << " u T");
}

TEST_CASE("row kernel is byte-identical for any thread count and strip size",
          "[envmap][latlong_rows]") {
  for (auto [w, h] : std::vector<std::pair<int, int>>{{130, 65}, {127, 64}, {256, 128}}) {
    const std::vector<float> img = test_map(w, h);
    for (int lmax = 0; lmax <= shbake::envmap::kMaxRowKernelLmax; ++lmax) {
      ProjectOptions opt;
      opt.lmax = lmax;
      opt.axes = Axes::parse("x,z,-y");
      opt.exec = Exec{1};
      const ShCoeffs reference = project(img, w, h, opt);
      for (int threads : {2, 3, 8}) {
        for (int strip : {1, 7, 64, h}) {
          opt.exec = Exec{threads};
          INFO(w << "x" << h << " lmax " << lmax << " threads " << threads << " strip " << strip);
          CHECK(bitwise_equal(project(img, w, h, opt, strip), reference));
        }
      }
    }
  }
}

TEST_CASE("every instruction-set build of the row kernel gives the same bytes",
          "[envmap][latlong_rows]") {
  // The portable build against the AVX2 and the default build of this CPU (the same
  // build when the CPU lacks the instructions; the names are in the failure message).
  // The builds walk the 8 partial sums in slices of 2, 4 and 8 lanes, one channel at a
  // time, over blocks of 4 groups of 16 units: the widths cover pairs and quads, partial
  // blocks, several blocks and the staged tail.
  const Mat3 frame = shbake::parse_rotation("zyz-deg:10,80,45").matrix;
  for (int w : {1, 2, 3, 63, 64, 66, 127, 130, 1000, 1030, 2049, 4096}) {
    const int h = 3;
    const std::vector<float> img = test_map(w, h);
    for (int lmax = 0; lmax <= shbake::envmap::kMaxRowKernelLmax; ++lmax) {
      const auto n = static_cast<std::size_t>(3 * (lmax + 1) * (lmax + 1));
      const auto run = [&](RowIsa isa, std::string& name) {
        const LatLongRowKernel k(w, h, lmax, frame, isa);
        name = k.isa_name();
        LatLongRowKernel::Scratch scratch;
        std::vector<double> grid(n, 0.0), out(n);
        for (int y = 0; y < h; ++y) {
          const auto offset = static_cast<std::size_t>(y) * static_cast<std::size_t>(w) * 3;
          const std::span<const float> row(img.data() + offset, static_cast<std::size_t>(w) * 3);
          // The next row is prefetched when there is one; that must not change anything.
          const std::span<const float> next =
              y + 1 < h ? std::span<const float>(row.data() + row.size(), row.size()) : std::span<const float>{};
          k.add_row(y, row, grid, scratch, isa == RowIsa::baseline ? std::span<const float>{} : next);
        }
        k.to_frame(grid, out);
        return out;
      };
      std::string base_name, avx2_name, best_name;
      const std::vector<double> base = run(RowIsa::baseline, base_name);
      const std::vector<double> avx2 = run(RowIsa::avx2, avx2_name);
      const std::vector<double> best = run(RowIsa::best, best_name);
      CHECK(base_name == "baseline");
      INFO("width " << w << " lmax " << lmax << ": " << best_name << " and " << avx2_name
                    << " vs baseline");
      CHECK(std::memcmp(avx2.data(), base.data(), n * sizeof(double)) == 0);
      CHECK(std::memcmp(best.data(), base.data(), n * sizeof(double)) == 0);
    }
  }
}

TEST_CASE("row kernel add_rows gives the bytes of add_row row by row, in every build",
          "[envmap][latlong_rows]") {
  // add_rows takes rows in pairs (AVX-512 at lmax <= 2: one pass over the tables for
  // both); the independent expectation is add_row called once per row, and the baseline
  // build's add_rows must match too. An odd row count leaves a single last row; the
  // widths cover pairs and quads, partial blocks and the staged tail.
  const Mat3 frame = shbake::parse_rotation("zyz-deg:30,20,70").matrix;
  for (int w : {3, 64, 130, 1030, 2049}) {
    const int h = 5;
    const std::vector<float> img = test_map(w, h);
    const auto row_of = [&](int y) {
      const auto offset = static_cast<std::size_t>(y) * static_cast<std::size_t>(w) * 3;
      return std::span<const float>(img.data() + offset, static_cast<std::size_t>(w) * 3);
    };
    for (int lmax = 0; lmax <= shbake::envmap::kMaxRowKernelLmax; ++lmax) {
      const auto n = static_cast<std::size_t>(3 * (lmax + 1) * (lmax + 1));
      for (RowIsa isa : {RowIsa::best, RowIsa::avx2, RowIsa::baseline}) {
        const LatLongRowKernel k(w, h, lmax, frame, isa);
        LatLongRowKernel::Scratch scratch;
        std::vector<std::vector<double>> single(h, std::vector<double>(n, 0.0));
        std::vector<std::vector<double>> paired(h, std::vector<double>(n, 0.0));
        std::vector<LatLongRowKernel::Row> rows;
        for (int y = 0; y < h; ++y) {
          k.add_row(y, row_of(y), single[static_cast<std::size_t>(y)], scratch);
          rows.push_back({y, row_of(y), paired[static_cast<std::size_t>(y)],
                          y + 2 < h ? row_of(y + 2) : std::span<const float>{}});
        }
        k.add_rows(rows, scratch);
        INFO("width " << w << " lmax " << lmax << " build " << k.isa_name());
        for (int y = 0; y < h; ++y) {
          const auto i = static_cast<std::size_t>(y);
          CHECK(std::memcmp(single[i].data(), paired[i].data(), n * sizeof(double)) == 0);
        }
      }
    }
  }
}

TEST_CASE("planar rows give the bytes of interleaved rows, in every build and in Projector",
          "[envmap][latlong_rows]") {
  // The independent expectation is the interleaved path (checked against the per-texel
  // reference above): the same texels in the other layout must give the same doubles in
  // the same order. add_rows pairs rows (AVX-512, lmax <= 2) and prefetches; the widths
  // cover pairs and quads, partial blocks and the staged tail.
  const Mat3 frame = shbake::parse_rotation("zyz-deg:15,65,-40").matrix;
  for (int w : {1, 2, 3, 63, 64, 66, 127, 130, 1030, 2049, 4096}) {
    const int h = 5;
    const std::vector<float> img = test_map(w, h);
    const std::vector<float> planar = to_planar(img, w, h);
    const auto row_of = [&](const std::vector<float>& m, int y) {
      const auto offset = static_cast<std::size_t>(y) * static_cast<std::size_t>(w) * 3;
      return std::span<const float>(m.data() + offset, static_cast<std::size_t>(w) * 3);
    };
    for (int lmax = 0; lmax <= shbake::envmap::kMaxRowKernelLmax; ++lmax) {
      const auto n = static_cast<std::size_t>(3 * (lmax + 1) * (lmax + 1));
      for (RowIsa isa : {RowIsa::best, RowIsa::avx2, RowIsa::baseline}) {
        const LatLongRowKernel k(w, h, lmax, frame, isa);
        LatLongRowKernel::Scratch scratch;
        const auto run = [&](const std::vector<float>& m, shbake::RgbLayout layout) {
          std::vector<std::vector<double>> out(h, std::vector<double>(n, 0.0));
          std::vector<LatLongRowKernel::Row> rows;
          for (int y = 0; y < h; ++y) {
            rows.push_back({y, row_of(m, y), out[static_cast<std::size_t>(y)],
                            y + 2 < h ? row_of(m, y + 2) : std::span<const float>{}});
          }
          k.add_rows(rows, scratch, layout);
          return out;
        };
        const auto a = run(img, shbake::RgbLayout::interleaved);
        const auto b = run(planar, shbake::RgbLayout::planar_rows);
        INFO("width " << w << " lmax " << lmax << " build " << k.isa_name());
        for (int y = 0; y < h; ++y) {
          const auto i = static_cast<std::size_t>(y);
          CHECK(std::memcmp(a[i].data(), b[i].data(), n * sizeof(double)) == 0);
        }
      }
    }
  }
  // Projector, both kernels, strips of 3 rows on 2 threads.
  for (auto [w, h] : std::vector<std::pair<int, int>>{{127, 64}, {130, 65}}) {
    const std::vector<float> img = test_map(w, h);
    const std::vector<float> planar = to_planar(img, w, h);
    const LatLongLayout layout(w, h);
    for (ProjectionMethod kernel : {ProjectionMethod::automatic, ProjectionMethod::per_texel}) {
      for (int lmax : {0, 2, 4}) {
        ProjectOptions opt;
        opt.lmax = lmax;
        opt.axes = Axes::parse("x,z,-y");
        opt.exec = Exec{2};
        opt.method = kernel;
        Projector a(layout, opt), b(layout, opt);
        CHECK(a.preferred_layout() == (kernel == ProjectionMethod::automatic
                                           ? shbake::RgbLayout::planar_rows
                                           : shbake::RgbLayout::interleaved));
        for (int y0 = 0; y0 < h; y0 += 3) {
          const int rows = std::min(3, h - y0);
          const auto offset = static_cast<std::size_t>(y0) * static_cast<std::size_t>(w) * 3;
          const auto count = static_cast<std::size_t>(rows) * static_cast<std::size_t>(w) * 3;
          a.add_rows({y0, rows, std::span<const float>(img.data() + offset, count)});
          b.add_rows({y0, rows, std::span<const float>(planar.data() + offset, count),
                     shbake::RgbLayout::planar_rows});
        }
        INFO(w << "x" << h << " lmax " << lmax << " " << a.kernel_name());
        CHECK(bitwise_equal(a.result(), b.result()));
      }
    }
  }
}

TEST_CASE("projector uses the row kernel for lat-long maps at lmax <= 4 only",
          "[envmap][latlong_rows]") {
  const LatLongLayout latlong(16, 8);
  for (int lmax = 0; lmax <= 6; ++lmax) {
    ProjectOptions opt;
    opt.lmax = lmax;
    const Projector p(latlong, opt);
    CHECK((p.kernel_name().rfind("latlong-rows", 0) == 0) == (lmax <= 4));
    opt.method = ProjectionMethod::per_texel;
    CHECK(Projector(latlong, opt).kernel_name() == "per-texel");
  }
  const shbake::envmap::CubeLayout cube(shbake::envmap::CubeArrangement::strip_v, 16,
                                        shbake::envmap::CubeConvention::openexr);
  CHECK(Projector(cube, ProjectOptions{}).kernel_name() == "per-texel");
}

TEST_CASE("row kernel counts texels and solid angle like the per-texel path",
          "[envmap][latlong_rows]") {
  // The solid angle is summed per row (W dOmega_y) instead of per texel: the two sums
  // differ by rounding over at most W + H + 64 additions of terms below 4 pi.
  for (auto [w, h] : std::vector<std::pair<int, int>>{{1, 1}, {127, 64}, {512, 256}}) {
    const std::vector<float> img = test_map(w, h);
    const LatLongLayout layout(w, h);
    ProjectOptions opt;
    Projector fast(layout, opt);
    opt.method = ProjectionMethod::per_texel;
    Projector reference(layout, opt);
    fast.add_rows({0, h, img});
    reference.add_rows({0, h, img});
    CHECK(fast.texel_count() == reference.texel_count());
    CHECK(fast.texel_count() == std::int64_t{w} * h);
    const double bound = (w + h + 64) * kUnitRoundoff * shbake::kFourPi;
    CHECK(std::fabs(fast.solid_angle_sum() - reference.solid_angle_sum()) <= bound);
    CHECK(std::fabs(fast.solid_angle_sum() - shbake::kFourPi) <= bound);
  }
}

TEST_CASE("row kernel refuses bad sizes and degrees", "[envmap][latlong_rows]") {
  CHECK_THROWS(LatLongRowKernel(0, 4, 2, Mat3::identity()));
  CHECK_THROWS(LatLongRowKernel(8, 0, 2, Mat3::identity()));
  CHECK_THROWS(LatLongRowKernel(8, 4, -1, Mat3::identity()));
  CHECK_THROWS(LatLongRowKernel(8, 4, 5, Mat3::identity()));
}

}  // namespace t_unit_envmap_latlong_rows_test
