// SPDX-License-Identifier: MIT
// Cross-layout agreement: one band-limited function rendered into every layout by the
// test's own texel directions (support/layout_dirs.h: OpenEXR's CubeMap functions, the
// OpenGL cube-map table, prefilter.c's probe mapping, the law of reflection) and projected
// by the library gives the function's own coefficients, within each layout's quadrature
// error, which falls as the square of the texel size.
#include <catch2/catch.hpp>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "core/constants.h"
#include "envmap/cube.h"
#include "envmap/latlong.h"
#include "envmap/probe.h"
#include "envmap/project.h"
#include "sh/basis.h"
#include "support/layout_dirs.h"

namespace t_unit_envmap_layout_agreement_test {

using namespace shbake;
namespace t = shbake::test;

namespace {

constexpr int kLmaxF = 4;      // the function's highest degree
constexpr int kLmaxProject = 6;  // projected further: coefficients above kLmaxF must vanish

// Coefficients of the test function, a different set per channel, decaying with l.
double coefficient(int i, int channel) {
  const int l = static_cast<int>(std::sqrt(static_cast<double>(i)));
  if (l > kLmaxF) return 0.0;
  return std::sin(1.7 * i + 2.3 * channel + 0.4) / (1.0 + l);
}

std::unique_ptr<envmap::Layout> library_layout(const std::string& name, const std::string& conv,
                                               int w, int h) {
  const auto c = conv == "gl" ? envmap::CubeConvention::gl : envmap::CubeConvention::openexr;
  if (name == "latlong") return std::make_unique<envmap::LatLongLayout>(w, h);
  if (name == "angular") return std::make_unique<envmap::ProbeLayout>(envmap::ProbeKind::angular, w);
  if (name == "mirrorball") return std::make_unique<envmap::ProbeLayout>(envmap::ProbeKind::mirrorball, w);
  const envmap::CubeArrangement a =
      name == "cross-h" ? envmap::CubeArrangement::cross_h
      : name == "cross-v" ? envmap::CubeArrangement::cross_v
      : name == "strip-h" ? envmap::CubeArrangement::strip_h
      : name == "strip-v" ? envmap::CubeArrangement::strip_v
                          : envmap::CubeArrangement::faces;
  return std::make_unique<envmap::CubeLayout>(a, envmap::CubeLayout::face_size_for(a, w, h), c);
}

// Largest coefficient error of the rendered-and-projected function.
double projection_error(const std::string& name, const std::string& conv, int n) {
  int w = 0, h = 0;
  t::layout_size(name, n, w, h);
  const sh::Basis basis(kLmaxF);
  std::vector<double> y(static_cast<std::size_t>(basis.size()));
  std::vector<float> rgb(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3);
  for (int yy = 0; yy < h; ++yy) {
    for (int x = 0; x < w; ++x) {
      basis.eval(t::layout_texel_dir(name, conv, x, yy, w, h), y);
      for (int c = 0; c < 3; ++c) {
        double v = 0;
        for (int i = 0; i < basis.size(); ++i) v += coefficient(i, c) * y[static_cast<std::size_t>(i)];
        rgb[(static_cast<std::size_t>(yy) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)) * 3 +
            static_cast<std::size_t>(c)] = static_cast<float>(v);
      }
    }
  }
  const auto layout = library_layout(name, conv, w, h);
  REQUIRE(layout->width() == w);
  REQUIRE(layout->height() == h);
  envmap::ProjectOptions options;
  options.lmax = kLmaxProject;
  envmap::Projector projector(*layout, options);
  projector.add_rows({0, h, rgb});
  const sh::ShCoeffs got = projector.result();
  double worst = 0;
  for (int i = 0; i < got.size(); ++i) {
    for (int c = 0; c < 3; ++c) worst = std::max(worst, std::fabs(got(i, c) - coefficient(i, c)));
  }
  return worst;
}

}  // namespace

TEST_CASE("every layout recovers the same band-limited function", "[envmap][layouts]") {
  // Texel-centre sampling with exact texel solid angles is a second-order rule: each
  // halving of the texel size divides the error by 4 (measured ratios 0.249-0.250). A wrong
  // face orientation, direction or weight leaves an error that does not shrink, a
  // first-order defect halves it. kRatio accepts 4 +- 20 %. The mirror ball's rim, where
  // dtheta/dr is unbounded, adds an O(h^1.5) term (measured ratio 0.28 at the finest step):
  // kRatioMirror. At the finest level here (lat-long 256x128, 64^2 per face, 256^2 probes)
  // the measured worst coefficient errors are 4.2e-5, 1.0e-4, 4.4e-5 (angular) and 6.2e-4
  // (mirror ball) for coefficients of size <= 1: kFinest and kFinestMirror bound them with
  // a factor 2 to spare.
  constexpr double kRatioLow = 0.2, kRatioHigh = 0.3, kRatioHighMirror = 0.35;
  constexpr double kFinest = 2e-4, kFinestMirror = 1.3e-3;
  struct Case {
    std::string layout, convention;
    int n;  // face size, probe size or lat-long height at the coarsest level
  };
  const std::vector<Case> cases{
      {"latlong", "", 32},          {"cross-h", "", 16},          {"cross-v", "", 16},
      {"strip-h", "openexr", 16},   {"strip-v", "openexr", 16},   {"faces", "openexr", 16},
      {"strip-h", "gl", 16},        {"strip-v", "gl", 16},        {"faces", "gl", 16},
      {"angular", "", 64},          {"mirrorball", "", 64},
  };
  for (const Case& c : cases) {
    const double e1 = projection_error(c.layout, c.convention, c.n);
    const double e2 = projection_error(c.layout, c.convention, 2 * c.n);
    const double e3 = projection_error(c.layout, c.convention, 4 * c.n);
    INFO(c.layout << " " << c.convention << " n " << c.n << ": errors " << e1 << ", " << e2
                  << ", " << e3);
    const bool mirror = c.layout == "mirrorball";
    for (double ratio : {e2 / e1, e3 / e2}) {
      CHECK(ratio >= kRatioLow);
      CHECK(ratio <= (mirror ? kRatioHighMirror : kRatioHigh));
    }
    CHECK(e3 <= (mirror ? kFinestMirror : kFinest));
  }
}

}  // namespace t_unit_envmap_layout_agreement_test
