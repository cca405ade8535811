// SPDX-License-Identifier: MIT
// Paraboloid and isotropic BRDF coefficient tables (src/brdf/sh_texture.h).
#include <catch2/catch.hpp>

#include <cmath>
#include <memory>
#include <vector>

#include "brdf/sh_texture.h"
#include "core/constants.h"
#include "envmap/paraboloid.h"
#include "sh/z_rotation.h"
#include "support/merl_writer.h"
#include "support/zonal.h"

namespace t_unit_brdf_sh_texture_test {

using shbake::Exec;
using shbake::kPi;
using shbake::Vec3;
using namespace shbake::brdf;
using shbake::sh::sh_index;
namespace t = shbake::test;

TEST_CASE("Lambert texels are albedo/pi times the clamped-cosine zonal coefficients",
          "[brdf][texture]") {
  // For f = rho/pi, g = (rho/pi) max(0, cos theta_i) whatever w_o is: B_l0 = (rho/pi) z_l,
  // z_l = sqrt((2l + 1) / (4 pi)) A_l, every other B_lm = 0 (docs/numerics.md#brdf-tables).
  // Every texel, inside the disk and out, within the quadrature tolerance.
  const double rho = 0.7;
  const Material m(LambertParams{rho});
  BakeOptions opt;
  opt.lmax = 8;
  const int res = 9;
  const LobeTable table = bake_paraboloid(m, res, opt);
  REQUIRE(table.count == res * res);
  for (int k = 0; k < table.count; ++k) {
    for (int l = 0; l <= opt.lmax; ++l) {
      const double zl = std::sqrt((2.0 * l + 1.0) / (4.0 * kPi)) * t::clamped_cosine_a(l);
      for (int mm = -l; mm <= l; ++mm) {
        INFO("texel " << k << " l " << l << " m " << mm);
        const double expect = mm == 0 ? rho / kPi * zl : 0.0;
        CHECK(std::fabs(table.coeff(k, sh_index(l, mm), 0) - expect) <= opt.quadrature.tolerance);
      }
    }
    CHECK(table.converged[static_cast<std::size_t>(k)] == 1);
  }
  // Out-of-band fractions of the clamped cosine, exactly: 1 - sum_{l <= L} z_l^2 / (2 pi / 3).
  for (const int lmax : {0, 1, 2, 4, 8}) {
    double in_band = 0.0;
    for (int l = 0; l <= lmax; ++l) {
      const double zl = std::sqrt((2.0 * l + 1.0) / (4.0 * kPi)) * t::clamped_cosine_a(l);
      in_band += zl * zl;
    }
    CHECK(std::fabs(table.out_of_band(4 * res + 4, lmax) - (1.0 - in_band / (2.0 * kPi / 3.0))) <= 1e-9);
  }
  CHECK(std::fabs(table.out_of_band(0, 2) - (1.0 - 0.9922)) <= 1e-4);  // docs/numerics.md#clamped-cosine: 99.22 %
}

TEST_CASE("paraboloid texels stand for the texel-centre directions, outside ones for the rim",
          "[brdf][texture]") {
  const int res = 8;
  const std::vector<Vec3> dirs = paraboloid_directions(res);
  REQUIRE(dirs.size() == 64);
  for (int j = 0; j < res; ++j) {
    for (int i = 0; i < res; ++i) {
      const Vec3 d = dirs[static_cast<std::size_t>(j * res + i)];
      const auto st = shbake::envmap::paraboloid_texel_centre(i, j, res);
      const double r = std::hypot(st.s, st.t);
      if (r > 1.0) {
        CHECK(d.z == 0.0);
        CHECK(std::fabs(d.x - st.s / r) <= 1e-15);
        CHECK(std::fabs(d.y - st.t / r) <= 1e-15);
      } else {
        CHECK(std::fabs(d.x / (1 + d.z) - st.s) <= 1e-15);
        CHECK(std::fabs(d.y / (1 + d.z) - st.t) <= 1e-15);
      }
    }
  }
  // Top-left texel: s < 0, t > 0, i.e. towards -x and +y.
  CHECK(dirs[0].x < 0.0);
  CHECK(dirs[0].y > 0.0);
  // The radial samples cover every texel's polar angle.
  const std::vector<Vec3> radial = paraboloid_radial_directions(res);
  for (const Vec3 d : dirs) {
    bool found = false;
    for (const Vec3 r : radial) found = found || std::fabs(r.z - d.z) <= 1e-14;
    CHECK(found);
  }
}

TEST_CASE("texture bakes are identical for any thread count", "[brdf][texture]") {
  for (const int res : {6, 7}) {
    const Material m(GgxParams{0.4, 0.04});
    BakeOptions one, two, three;
    one.lmax = two.lmax = three.lmax = 4;
    one.exec = Exec{1};
    two.exec = Exec{2};
    three.exec = Exec{3};
    const LobeTable a = bake_paraboloid(m, res, one), b = bake_paraboloid(m, res, two),
                    c = bake_paraboloid(m, res, three);
    CHECK(a.coeffs == b.coeffs);
    CHECK(a.coeffs == c.coeffs);
    CHECK(a.norm2 == b.norm2);
    CHECK(a.norm2 == c.norm2);
    CHECK(a.points == b.points);
    CHECK(a.points == c.points);
    CHECK(a.error_estimate == c.error_estimate);
  }
}

namespace {

// A measured material: a small MERL table of the analytic coloured BRDF of
// tests/support/merl_writer.h.
Material small_measured() {
  const int nh = 16, nd = 16, np = 32;
  MeasuredParams p;
  p.table = std::make_shared<const MerlTable>(merl_table_from_planar(nh, nd, np, t::make_merl_values(nh, nd, np)));
  return Material(std::move(p));
}

}  // namespace

TEST_CASE("the symmetric bake equals the direct per-texel quadrature", "[brdf][texture][symmetry]") {
  // Second algorithm: every texel projected on its own at its own w_o over the full phi'
  // range with sh::Basis (bake_directions_direct). Each result is within its tolerance of
  // the converged integral, so the two agree to twice the tolerance (1e-6 analytic, 1e-4
  // for the measured table, the CLI's defaults).
  struct Case {
    Material material;
    double tolerance;
    int res;
  };
  const std::vector<Case> cases{{Material(GgxParams{0.3, 0.04}), 1e-6, 8},
                                {Material(GgxParams{0.09, 0.04}), 1e-6, 5},
                                {Material(PhongParams{12.0, 1.0}), 1e-6, 7},
                                {Material(BlinnPhongParams{50.0, 1.0}), 1e-6, 6},
                                {Material(OrenNayarParams{0.8, 1.0}), 1e-6, 6},
                                {Material(LambertParams{0.6}), 1e-6, 5},
                                {small_measured(), 1e-4, 4}};
  for (const Case& c : cases) {
    BakeOptions opt;
    opt.lmax = 6;
    opt.quadrature.tolerance = c.tolerance;
    opt.exec = Exec{2};
    const LobeTable fast = bake_paraboloid(c.material, c.res, opt);
    const LobeTable direct = bake_directions_direct(c.material, paraboloid_directions(c.res), opt);
    REQUIRE(fast.coeffs.size() == direct.coeffs.size());
    double worst = 0.0, worst_n2 = 0.0;
    for (std::size_t i = 0; i < fast.coeffs.size(); ++i) worst = std::fmax(worst, std::fabs(fast.coeffs[i] - direct.coeffs[i]));
    for (std::size_t i = 0; i < fast.norm2.size(); ++i) {
      worst_n2 = std::fmax(worst_n2, std::fabs(fast.norm2[i] - direct.norm2[i]) / direct.norm2[i]);
    }
    INFO(c.material.name() << " R " << c.res);
    CHECK(worst <= 2.0 * c.tolerance);
    CHECK(worst_n2 <= 2.0 * c.tolerance);
  }
}

TEST_CASE("a paraboloid bake projects one lobe per distinct texel radius", "[brdf][texture][symmetry]") {
  // The work of an R x R bake is that of its radial directions (one per a^2 + b^2, plus the
  // rim): 297 lobes for 64 x 64 rather than 4096. For 8 x 8, a, b in {1, 3, 5, 7} give the
  // sums 2, 10, 18, 26, 34, 50 (= 1 + 49 = 25 + 25), 58 within the disk, and the rim.
  const Material m(GgxParams{0.5, 0.04});
  BakeOptions opt;
  opt.lmax = 4;
  for (const int res : {1, 2, 8, 9}) {
    const std::vector<Vec3> radial = paraboloid_radial_directions(res);
    INFO("R " << res);
    CHECK(bake_paraboloid(m, res, opt).points == bake_directions(m, radial, opt).points);
  }
  CHECK(paraboloid_radial_directions(8).size() == 8);
  CHECK(paraboloid_radial_directions(64).size() == 297);
}

TEST_CASE("mirror-image texels hold mirrored coefficients", "[brdf][texture][symmetry]") {
  // y -> -y (row j <-> R - 1 - j) negates phi_o: B_l,m is kept and B_l,-m negated, exactly
  // (atan2, cos and sin are odd or even to the bit). x -> -x (column i <-> R - 1 - i) takes
  // phi_o to pi - phi_o: B_l,m -> (-1)^m B_l,m, B_l,-m -> -(-1)^m B_l,-m, to rounding of the
  // azimuth (1e-14 of the largest coefficient).
  const Material m(GgxParams{0.2, 0.04});
  for (const int res : {8, 9}) {
    BakeOptions opt;
    opt.lmax = 5;
    const LobeTable tab = bake_paraboloid(m, res, opt);
    double scale = 0.0;
    for (const double v : tab.coeffs) scale = std::fmax(scale, std::fabs(v));
    for (int j = 0; j < res; ++j) {
      for (int i = 0; i < res; ++i) {
        const int k = j * res + i, ky = (res - 1 - j) * res + i, kx = j * res + (res - 1 - i);
        for (int l = 0; l <= opt.lmax; ++l) {
          for (int mm = -l; mm <= l; ++mm) {
            const int idx = sh_index(l, mm);
            const double v = tab.coeff(k, idx, 0);
            INFO("R " << res << " texel " << i << "," << j << " l " << l << " m " << mm);
            // (The middle row of an odd R is its own image; its azimuths 0 and pi are exact
            // only to rounding.)
            if (ky != k) CHECK(tab.coeff(ky, idx, 0) == (mm < 0 ? -v : v));
            const double sign = (mm % 2 == 0 ? 1.0 : -1.0) * (mm < 0 ? -1.0 : 1.0);
            CHECK(std::fabs(tab.coeff(kx, idx, 0) - sign * v) <= 1e-14 * scale);
          }
        }
      }
    }
  }
}

TEST_CASE("isotropic table: m < 0 vanish, and z rotation rebuilds the paraboloid texels",
          "[brdf][texture][isotropic]") {
  // B(theta_o, phi_o) = D_z(phi_o) B(theta_o, 0) for isotropic BRDFs. The paraboloid bake
  // groups texels by radius and the in-plane list by w_o.z, whose rounding can differ, so
  // the lobes may stop at different levels: they agree to twice the quadrature tolerance.
  const int lmax = 6, res = 10;
  for (const Material& m : {Material(GgxParams{0.3, 1.0}), Material(OrenNayarParams{0.8, 1.0}),
                            Material(PhongParams{12.0, 1.0})}) {
    BakeOptions opt;
    opt.lmax = lmax;
    const LobeTable grid = bake_paraboloid(m, res, opt);
    const std::vector<Vec3> dirs = paraboloid_directions(res);
    std::vector<Vec3> in_plane;
    for (const Vec3 d : dirs) in_plane.push_back({std::hypot(d.x, d.y), 0.0, d.z});
    const LobeTable iso = bake_directions(m, in_plane, opt);
    for (int k = 0; k < grid.count; ++k) {
      // Mirror symmetry y -> -y of the xz plane: the m < 0 coefficients vanish (the nodes are
      // symmetric, so only rounding remains).
      for (int l = 1; l <= lmax; ++l) {
        for (int mm = 1; mm <= l; ++mm) CHECK(std::fabs(iso.coeff(k, sh_index(l, -mm), 0)) <= 1e-12);
      }
      const Vec3 d = dirs[static_cast<std::size_t>(k)];
      const auto rebuilt = shbake::sh::rotate_about_z(iso.entry(k), std::atan2(d.y, d.x));
      for (int i = 0; i < rebuilt.size(); ++i) {
        INFO(m.name() << " texel " << k << " i " << i);
        CHECK(std::fabs(rebuilt(i, 0) - grid.coeff(k, i, 0)) <= 2.0 * opt.quadrature.tolerance);
      }
    }
  }
  // The N-sample table runs from the normal to the horizon along +x.
  const std::vector<Vec3> samples = isotropic_directions(5);
  CHECK(samples.front() == Vec3{0.0, 0.0, 1.0});
  CHECK(samples.back() == Vec3{1.0, 0.0, 0.0});
  CHECK(std::fabs(samples[2].x / (1.0 + samples[2].z) - 0.5) <= 1e-15);
}

}  // namespace t_unit_brdf_sh_texture_test
