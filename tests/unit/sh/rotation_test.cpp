// SPDX-License-Identifier: MIT
// SH rotation (src/sh/rotation.h) against independent expectations: the point identity
// sum_m D_mn Y_m(w) = Y_n(M^T w) with the basis evaluated directly, closed-form z
// rotations from the basis definition, band 1 against the 3x3 matrix, group laws, the
// zonal addition theorem, and the two methods against each other
// (docs/numerics.md#analytic-tests, T7 and T10-T12).
#include <catch2/catch.hpp>

#include <atomic>
#include <cmath>
#include <csignal>
#include <random>

#include "core/cancel.h"
#include "core/constants.h"
#include "core/error.h"
#include "core/rotation.h"
#include "sh/basis.h"
#include "sh/rotation.h"

namespace t_unit_sh_rotation_test {

using namespace shbake;
using sh::BandMatrices;
using sh::RotationMethod;
using sh::RotationPlan;

namespace {

// Tolerances, in double:
// zxzxz is orthogonal to rounding at every lmax (measured <= 2e-15 up to 128); the issue's
// bar is 1e-13.
constexpr double kZxzxzOrthogonality = 1e-13;
// IR drifts by about x1e3 per 32 degrees; at lmax <= 32 it stays below 3e-14 (measured
// 1.7e-14 at 32, docs/numerics.md#rotation-accuracy).
constexpr double kIrOrthogonality = 5e-14;
// Point identity: up to 2l+1 = 257 terms of size <= sqrt((2l+1)/(4 pi)) = 3.2 at l = 128,
// and the basis itself carries ~1e-14 there; measured 2.3e-14.
constexpr double kPointIdentity = 1e-13;
// Products and comparisons of band matrices: rounding of (2l+1)-term dot products.
constexpr double kMatrixRounding = 1e-13;
// Rotating vectors with entries in [-1, 1] (band norms up to ~sqrt(2l+1)): a few eps times
// the band norm.
constexpr double kVectorRounding = 2e-14;

// Raw loops over the band storage: these run at lmax 128 in the Debug build too.
double orthogonality(const BandMatrices& d) {
  double e = 0.0;
  for (int l = 0; l <= d.lmax(); ++l) {
    const auto w = static_cast<std::size_t>(2 * l + 1);
    const double* b = d.band(l).data();
    for (std::size_t i = 0; i < w; ++i) {
      for (std::size_t j = 0; j < w; ++j) {
        double s = 0.0;
        for (std::size_t k = 0; k < w; ++k) s += b[i * w + k] * b[j * w + k];
        e = std::fmax(e, std::fabs(s - (i == j ? 1.0 : 0.0)));
      }
    }
  }
  return e;
}

BandMatrices product(const BandMatrices& a, const BandMatrices& b) {
  BandMatrices p(a.lmax());
  for (int l = 0; l <= a.lmax(); ++l) {
    const auto w = static_cast<std::size_t>(2 * l + 1);
    const double* x = a.band(l).data();
    const double* y = b.band(l).data();
    double* z = p.band(l).data();
    for (std::size_t i = 0; i < w; ++i) {
      for (std::size_t j = 0; j < w; ++j) {
        double s = 0.0;
        for (std::size_t k = 0; k < w; ++k) s += x[i * w + k] * y[k * w + j];
        z[i * w + j] = s;
      }
    }
  }
  return p;
}

double max_diff(const BandMatrices& a, const BandMatrices& b) {
  double e = 0.0;
  for (std::size_t i = 0; i < a.values().size(); ++i) {
    e = std::fmax(e, std::fabs(a.values()[i] - b.values()[i]));
  }
  return e;
}

Vec3 random_dir(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  return normalize(Vec3{g(rng), g(rng), g(rng)});
}

Mat3 random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  return matrix_from_quaternion(g(rng), g(rng), g(rng), g(rng));
}

/// max over random w, l, n of |sum_m D_mn Y_m(w) - Y_n(M^T w)|.
double point_identity_error(const BandMatrices& d, const Mat3& m, std::mt19937_64& rng,
                            int points = 4) {
  const sh::Basis basis(d.lmax());
  std::vector<double> y(static_cast<std::size_t>(basis.size())), yr(y.size());
  double e = 0.0;
  for (int p = 0; p < points; ++p) {
    const Vec3 w = random_dir(rng);
    basis.eval(w, y);
    basis.eval(transpose(m) * w, yr);
    for (int l = 0; l <= d.lmax(); ++l) {
      for (int n = -l; n <= l; ++n) {
        double s = 0.0;
        for (int mm = -l; mm <= l; ++mm) s += d(l, mm, n) * y[static_cast<std::size_t>(sh::sh_index(l, mm))];
        e = std::fmax(e, std::fabs(s - yr[static_cast<std::size_t>(sh::sh_index(l, n))]));
      }
    }
  }
  return e;
}

/// Dense D(m) by zxzxz, from angles extracted from the matrix; mirrors via the inversion.
BandMatrices zxzxz_of(const Mat3& m, const sh::X90Table& x90) {
  const int lmax = x90.lmax();
  const sh::ProperSplit s = sh::split_proper(m);
  BandMatrices d = sh::zxzxz_band_matrices(x90, zyz_from_matrix(s.rotation), lmax);
  if (s.inversion) {
    for (int l = 1; l <= lmax; l += 2) {
      for (double& v : d.band(l)) v = -v;
    }
  }
  return d;
}

const Mat3 kMirrorZ = Mat3::from_rows({1, 0, 0}, {0, 1, 0}, {0, 0, -1});

}  // namespace

TEST_CASE("band 1 is the 3x3 matrix permuted to (y, z, x)", "[sh][rotation]") {
  std::mt19937_64 rng(1);
  constexpr int kAxis[3] = {1, 2, 0};
  for (int t = 0; t < 6; ++t) {
    Mat3 m = random_rotation(rng);
    if (t % 2) m = m * kMirrorZ;
    const BandMatrices ir = sh::ivanic_ruedenberg(m, 1);
    const BandMatrices zx = zxzxz_of(m, sh::X90Table(1));
    for (int a = -1; a <= 1; ++a) {
      for (int b = -1; b <= 1; ++b) {
        CHECK(ir(1, a, b) == m(kAxis[a + 1], kAxis[b + 1]));
        CHECK(std::fabs(zx(1, a, b) - m(kAxis[a + 1], kAxis[b + 1])) <= 1e-15);
      }
    }
  }
}

TEST_CASE("z rotations match the closed form of the basis", "[sh][rotation]") {
  // Y_l,m ~ cos(m phi) and Y_l,-m ~ sin(m phi); g(w) = f(Rz(t)^T w) shifts phi by -t, so
  // cos(m(phi - t)) = cos(mt) cos(m phi) + sin(mt) sin(m phi):
  // D_mm = D_-m-m = cos(mt), D_-m,m = sin(mt), D_m,-m = -sin(mt), all else 0.
  const sh::X90Table x90(128);
  for (double t : {0.3, -2.9, 1e-9}) {
    for (auto [method, lmax] : {std::pair{RotationMethod::ivanic_ruedenberg, 24},
                                std::pair{RotationMethod::zxzxz, 128}}) {
      if (method == RotationMethod::zxzxz && t == 1e-9) continue;  // covered by the IR pass
      const Mat3 rz = rotation_z(t);
      const BandMatrices d = method == RotationMethod::zxzxz ? zxzxz_of(rz, x90)
                                                             : sh::ivanic_ruedenberg(rz, lmax);
      double e = 0.0;
      for (int l = 0; l <= lmax; ++l) {
        for (int i = -l; i <= l; ++i) {
          for (int j = -l; j <= l; ++j) {
            double expect = 0.0;
            const int m = std::abs(j);
            if (i == j) expect = std::cos(m * t);
            if (i == -j && j > 0) expect = std::sin(m * t);
            if (i == -j && j < 0) expect = -std::sin(m * t);
            e = std::fmax(e, std::fabs(d(l, i, j) - expect));
          }
        }
      }
      INFO(sh::method_name(method) << " t " << t << " lmax " << lmax);
      // cos(m t) with m t rounded: the reference itself carries m |t| eps ~ 1e-13.
      CHECK(e <= kMatrixRounding);
    }
  }
}

TEST_CASE("zxzxz is orthogonal, a representation and satisfies the point identity to lmax 128",
          "[sh][rotation]") {
  std::mt19937_64 rng(2);
  for (int lmax : {2, 8, 32, 128}) {
    const sh::X90Table x90(lmax);
    const Mat3 r1 = random_rotation(rng), r2 = random_rotation(rng);
    const BandMatrices d1 = zxzxz_of(r1, x90);
    INFO("lmax " << lmax);
    CHECK(orthogonality(d1) <= kZxzxzOrthogonality);
    CHECK(point_identity_error(d1, r1, rng) <= kPointIdentity);
    if (lmax <= 32) {
      CHECK(max_diff(zxzxz_of(r1 * r2, x90), product(d1, zxzxz_of(r2, x90))) <= kMatrixRounding);
      CHECK(max_diff(zxzxz_of(Mat3::identity(), x90), BandMatrices(lmax)) <= 1e-15);
    } else {
      // At lmax 128 the group law on random vectors (cheaper than dense products):
      // D(R1 R2) f = D(R1) (D(R2) f).
      std::uniform_real_distribution<double> u(-1, 1);
      sh::ShCoeffs f(lmax, 3);
      for (double& v : f.data()) v = u(rng);
      const RotationPlan plan{RotationMethod::zxzxz, false};
      const sh::ShCoeffs a = sh::rotate(f, r1 * r2, plan);
      const sh::ShCoeffs b = sh::rotate(sh::rotate(f, r2, plan), r1, plan);
      double e = 0.0;
      for (std::size_t i = 0; i < f.data().size(); ++i) e = std::fmax(e, std::fabs(a.data()[i] - b.data()[i]));
      CHECK(e <= kMatrixRounding);
    }
  }
}

TEST_CASE("Ivanic-Ruedenberg is a representation where it is stable, and drifts beyond",
          "[sh][rotation]") {
  std::mt19937_64 rng(3);
  for (int lmax : {2, 8, 16, 32}) {
    const Mat3 r1 = random_rotation(rng), r2 = random_rotation(rng);
    const BandMatrices d1 = sh::ivanic_ruedenberg(r1, lmax), d2 = sh::ivanic_ruedenberg(r2, lmax);
    INFO("lmax " << lmax);
    CHECK(orthogonality(d1) <= kIrOrthogonality);
    CHECK(point_identity_error(d1, r1, rng) <= kPointIdentity);
    CHECK(max_diff(sh::ivanic_ruedenberg(r1 * r2, lmax), product(d1, d2)) <= kMatrixRounding);
    // The two methods agree where IR is stable.
    CHECK(max_diff(d1, zxzxz_of(r1, sh::X90Table(lmax))) <= kIrOrthogonality);
  }
  // The instability that motivates the policy: at lmax 128 IR is off by ~1e-5
  // (docs/numerics.md#rotation-accuracy), zxzxz is not.
  const Mat3 r = random_rotation(rng);
  CHECK(orthogonality(sh::ivanic_ruedenberg(r, 128)) > 1e-8);
  for (int lmax = 0; lmax <= sh::kMaxRotationLmax; lmax += 17) {
    for (std::int64_t vectors : {1, 3, 1000, 1000000}) {
      const RotationPlan plan = sh::choose_rotation_plan(lmax, vectors);
      if (lmax > sh::kIrStableLmax) CHECK(plan.method == RotationMethod::zxzxz);
    }
  }
}

TEST_CASE("gimbal cases: zxzxz from extracted angles equals IR from the matrix",
          "[sh][rotation]") {
  // docs/numerics.md#euler-extraction: 1e-15 at lmax 8 with the hybrid extraction, where the
  // textbook extraction is off by 4e-5 at beta = 1e-12; IR's own rounding at lmax 8 is up
  // to 4.6e-15 (numerics 5.3), so the comparison allows 1e-14.
  constexpr double kGimbal = 1e-14;
  const int lmax = 8;
  std::mt19937_64 rng(4);
  std::vector<Mat3> cases;
  for (double beta : {0.0, 1e-12, 1e-9, kPi - 1e-9, kPi}) {
    const Mat3 t = matrix_from_zyz({0.8, beta, -2.1});
    const Mat3 q = random_rotation(rng);
    cases.push_back(q * (transpose(q) * t));  // realistic rounding in every entry
    cases.push_back(t);
  }
  for (const char* spec : {"axes:x,z,-y", "axes:-x,-y,z", "axes:z,x,y", "axes:-y,x,z", "axes:-x,y,-z"}) {
    cases.push_back(parse_rotation(spec).matrix);
  }
  const sh::X90Table x90(lmax);
  for (const Mat3& m : cases) {
    const BandMatrices ir = sh::ivanic_ruedenberg(m, lmax);
    const BandMatrices zx = sh::zxzxz_band_matrices(x90, zyz_from_matrix(m), lmax);
    INFO("ir vs zxzxz " << max_diff(ir, zx));
    CHECK(max_diff(ir, zx) <= kGimbal);
  }
}

TEST_CASE("a rotated zonal lobe is the zonal lobe about the rotated axis", "[sh][rotation]") {
  // T7: the zonal function sum_l z_l Y_l0 about +z, moved to s = M z, has
  // f_lm = z_l sqrt(4 pi / (2l+1)) Y_lm(s) by the addition theorem.
  const int lmax = 128;
  std::mt19937_64 rng(5);
  const sh::Basis basis(lmax);
  std::vector<double> ys(static_cast<std::size_t>(basis.size()));
  for (int t = 0; t < 2; ++t) {
    const Mat3 m = random_rotation(rng);
    sh::ShCoeffs zonal(lmax, 1);
    for (int l = 0; l <= lmax; ++l) zonal(sh::sh_index(l, 0), 0) = std::cos(0.1 * l) / (1.0 + l);
    basis.eval(m * Vec3{0, 0, 1}, ys);
    for (const RotationPlan plan : {RotationPlan{RotationMethod::zxzxz, false},
                                    RotationPlan{RotationMethod::zxzxz, true}}) {
      const sh::ShCoeffs g = sh::rotate(zonal, m, plan);
      double e = 0.0;
      for (int l = 0; l <= lmax; ++l) {
        const double z = zonal(sh::sh_index(l, 0), 0);
        for (int mm = -l; mm <= l; ++mm) {
          const int i = sh::sh_index(l, mm);
          const double expect = z * std::sqrt(kFourPi / (2 * l + 1)) * ys[static_cast<std::size_t>(i)];
          e = std::fmax(e, std::fabs(g(i, 0) - expect));
        }
      }
      // docs/numerics.md#analytic-tests (T7) gives 1e-14 in double; |f_lm| <= |z_l| <= 1 here.
      CHECK(e <= 1e-14);
    }
  }
}

TEST_CASE("mirrors: D(M) = (-1)^l D(-M), and the point identity holds for both methods",
          "[sh][rotation]") {
  std::mt19937_64 rng(6);
  const int lmax = 16;
  const sh::X90Table x90(lmax);
  for (int t = 0; t < 3; ++t) {
    const Mat3 m = random_rotation(rng) * kMirrorZ;
    REQUIRE(determinant(m) < 0);
    const BandMatrices ir = sh::ivanic_ruedenberg(m, lmax);
    const BandMatrices zx = zxzxz_of(m, x90);
    CHECK(point_identity_error(ir, m, rng) <= kPointIdentity);
    CHECK(point_identity_error(zx, m, rng) <= kPointIdentity);
    CHECK(max_diff(ir, zx) <= kIrOrthogonality);
    const sh::ProperSplit s = sh::split_proper(m);
    CHECK(s.inversion);
    CHECK(determinant(s.rotation) > 0);
    const BandMatrices proper = sh::ivanic_ruedenberg(s.rotation, lmax);
    for (int l = 0; l <= lmax; ++l) {
      for (int a = -l; a <= l; ++a) {
        for (int b = -l; b <= l; ++b) CHECK(ir(l, a, b) == (l % 2 ? -1 : 1) * proper(l, a, b));
      }
    }
  }
}

TEST_CASE("the X90 table: its non-zero counts, IR, and the point identity at lmax 256",
          "[sh][rotation]") {
  // Non-zero counts measured by an independent implementation (docs/numerics.md#zxzxz).
  for (auto [lmax, nnz] : std::vector<std::pair<int, std::size_t>>{
           {2, 11}, {3, 24}, {4, 45}, {8, 247}, {16, 1645}, {32, 11989}}) {
    CHECK(sh::X90Table(lmax).nonzeros() == nnz);
  }
  const Mat3 rx90 = Mat3::from_rows({1, 0, 0}, {0, 0, -1}, {0, 1, 0});
  {
    const int lmax = 16;
    const sh::X90Table x90(lmax);
    const BandMatrices ir = sh::ivanic_ruedenberg(rx90, lmax);
    for (int i = 0; i < sh::num_coeffs(lmax); ++i) {
      const int l = sh::degree_of_index(i);
      const auto rs = x90.row_start();
      std::vector<double> row(static_cast<std::size_t>(2 * l + 1), 0.0);
      for (std::uint32_t k = rs[static_cast<std::size_t>(i)]; k < rs[static_cast<std::size_t>(i) + 1]; ++k) {
        row[x90.column()[k] - static_cast<std::uint32_t>(l * l)] = x90.value()[k];
      }
      for (int n = -l; n <= l; ++n) {
        // IR's rounding at lmax 16 (~1e-14) dominates; the table itself is exact to 1e-16.
        CHECK(std::fabs(row[static_cast<std::size_t>(n + l)] - ir(l, i - l * (l + 1), n)) <= kIrOrthogonality);
      }
    }
  }
  // High degree: sum_m X_mn Y_m(w) = Y_n(Rx(90)^T w), straight from the sparse rows.
  const int lmax = 256;
  const sh::X90Table x90(lmax);
  const sh::Basis basis(lmax);
  std::vector<double> y(static_cast<std::size_t>(basis.size())), yr(y.size()), s(y.size());
  std::mt19937_64 rng(8);
  double e = 0.0;
  for (int p = 0; p < 3; ++p) {
    const Vec3 w = random_dir(rng);
    basis.eval(w, y);
    basis.eval(transpose(rx90) * w, yr);
    std::fill(s.begin(), s.end(), 0.0);
    for (std::size_t i = 0; i < y.size(); ++i) {
      for (std::uint32_t k = x90.row_start()[i]; k < x90.row_start()[i + 1]; ++k) {
        s[x90.column()[k]] += x90.value()[k] * y[i];
      }
    }
    for (std::size_t i = 0; i < y.size(); ++i) e = std::fmax(e, std::fabs(s[i] - yr[i]));
  }
  // As kPointIdentity, with twice the terms and |Y| <= 6.4 at l = 256.
  CHECK(e <= 2 * kPointIdentity);
}

TEST_CASE("rotate(): every plan agrees, for any channel count, and R then R^T is the identity",
          "[sh][rotation]") {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int channels : {1, 3, 5}) {
    for (int lmax : {0, 1, 5, 20}) {
      sh::ShCoeffs c(lmax, channels);
      for (double& v : c.data()) v = u(rng);
      Mat3 m = random_rotation(rng);
      if (channels == 5) m = m * kMirrorZ;
      const sh::ShCoeffs a = sh::rotate(c, m, {RotationMethod::zxzxz, false});
      const sh::ShCoeffs b = sh::rotate(c, m, {RotationMethod::zxzxz, true});
      const sh::ShCoeffs d = sh::rotate(c, m, {RotationMethod::ivanic_ruedenberg, true});
      const sh::ShCoeffs back = sh::rotate(a, transpose(m), {RotationMethod::zxzxz, false});
      double ab = 0, ad = 0, ac = 0;
      for (std::size_t i = 0; i < c.data().size(); ++i) {
        ab = std::fmax(ab, std::fabs(a.data()[i] - b.data()[i]));
        ad = std::fmax(ad, std::fabs(a.data()[i] - d.data()[i]));
        ac = std::fmax(ac, std::fabs(back.data()[i] - c.data()[i]));
      }
      INFO("channels " << channels << " lmax " << lmax << ": zxzxz sparse vs dense " << ab
                       << ", vs IR " << ad << ", there and back " << ac);
      CHECK(ab <= kVectorRounding);
      CHECK(ad <= kIrOrthogonality);
      CHECK(ac <= kVectorRounding);
      // Per-band energy is invariant (T10).
      for (int l = 0; l <= lmax; ++l) {
        for (int ch = 0; ch < channels; ++ch) {
          double e0 = 0, e1 = 0;
          for (int mm = -l; mm <= l; ++mm) {
            e0 += c(sh::sh_index(l, mm), ch) * c(sh::sh_index(l, mm), ch);
            e1 += a(sh::sh_index(l, mm), ch) * a(sh::sh_index(l, mm), ch);
          }
          CHECK(std::fabs(e0 - e1) <= 1e-14 * (1 + e0));
        }
      }
    }
  }
  // Exact angles are used when given: the result equals the one from the matrix.
  sh::ShCoeffs c(12, 2);
  for (double& v : c.data()) v = u(rng);
  const RotationSpec spec = parse_rotation("zyz-deg:30,1e-10,-75");
  const sh::ShCoeffs a = sh::rotate(c, spec.matrix, {RotationMethod::zxzxz, false}, spec.zyz);
  const sh::ShCoeffs b = sh::rotate(c, spec.matrix, {RotationMethod::ivanic_ruedenberg, true});
  for (std::size_t i = 0; i < c.data().size(); ++i) CHECK(std::fabs(a.data()[i] - b.data()[i]) <= kIrOrthogonality);
}

TEST_CASE("dense band matrices equal the sparse rotation of the identity, across column blocks",
          "[sh][rotation][cancel]") {
  // zxzxz_band_matrices rotates the columns of each band in blocks of 64 (checking the stop
  // request between blocks); rotate_zxzxz rotates all channels of a band at once. Every
  // column goes through the same operations in the same order either way, so at lmax 80
  // (bands of up to 161 columns: three blocks) the two agree exactly, not to a tolerance.
  const int lmax = 80;
  const auto width = static_cast<std::size_t>(2 * lmax + 1);
  const sh::X90Table x90(lmax);
  const EulerZyz e{0.7, 1.9, -2.4};
  std::vector<double> coeffs(static_cast<std::size_t>(sh::num_coeffs(lmax)) * width, 0.0);
  for (int l = 0; l <= lmax; ++l) {
    for (int m = 0; m <= 2 * l; ++m) {
      coeffs[static_cast<std::size_t>(l * l + m) * width + static_cast<std::size_t>(m)] = 1.0;
    }
  }
  std::vector<double> scratch(sh::zxzxz_scratch_size(lmax, static_cast<int>(width)));
  REQUIRE(sh::rotate_zxzxz(x90, e, lmax, static_cast<int>(width), coeffs, scratch, {}));
  const BandMatrices d = sh::zxzxz_band_matrices(x90, e, lmax);
  std::size_t differ = 0;
  for (int l = 0; l <= lmax; ++l) {
    for (int m = -l; m <= l; ++m) {
      for (int n = -l; n <= l; ++n) {
        const double sparse =
            coeffs[static_cast<std::size_t>(sh::sh_index(l, m)) * width + static_cast<std::size_t>(n + l)];
        if (d(l, m, n) != sparse) ++differ;
      }
    }
  }
  CHECK(differ == 0);
}

TEST_CASE("the identity, the X90 table and dense band matrices stop when asked", "[sh][rotation][cancel]") {
  // Each is up to a gigabyte of work at lmax 512 and checks per band or column block.
  std::atomic<int> flag{SIGTERM};
  const CancelToken stop(flag);
  CHECK_THROWS_AS(BandMatrices(8, stop), Cancelled);
  CHECK_THROWS_AS(sh::X90Table(8, stop), Cancelled);
  const sh::X90Table x90(8);
  CHECK_THROWS_AS(sh::zxzxz_band_matrices(x90, EulerZyz{0.1, 0.2, 0.3}, 8, stop), Cancelled);
  flag = 0;
  CHECK(max_diff(BandMatrices(8, stop), BandMatrices(8)) == 0.0);
}

namespace {

/// Worst over `trials` random rotations of random vectors in [-1, 1] of the round trip
/// max |D(R^T) D(R) f - f| / max |f|.
double worst_round_trip(RotationMethod method, int lmax, int trials, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  const RotationPlan plan{method, method == RotationMethod::ivanic_ruedenberg};
  double worst = 0.0;
  for (int t = 0; t < trials; ++t) {
    const Mat3 r = random_rotation(rng);
    sh::ShCoeffs f(lmax, 1);
    for (double& v : f.data()) v = u(rng);
    const sh::ShCoeffs back = sh::rotate(sh::rotate(f, r, plan), transpose(r), plan);
    double e = 0.0, largest = 0.0;
    for (std::size_t i = 0; i < f.data().size(); ++i) {
      e = std::fmax(e, std::fabs(back.data()[i] - f.data()[i]));
      largest = std::fmax(largest, std::fabs(f.data()[i]));
    }
    worst = std::fmax(worst, e / largest);
  }
  return worst;
}

}  // namespace

TEST_CASE("Ivanic-Ruedenberg round trips stay within tolerance up to kIrStableLmax and not beyond",
          "[sh][rotation]") {
  // The stable range that `rotate --method ivanic-ruedenberg` is held to (sh/rotation.h):
  // kStableRoundTrip is twice IR's worst round trip at lmax 32 (1e-13 over 20 rotations),
  // and zxzxz, a stable method, stays 3 times below it at lmax 128.
  constexpr double kStableRoundTrip = 2e-13;
  REQUIRE(sh::kIrStableLmax == 32);
  std::mt19937_64 rng(11);
  CHECK(worst_round_trip(RotationMethod::ivanic_ruedenberg, sh::kIrStableLmax, 8, rng) <= kStableRoundTrip);
  CHECK(worst_round_trip(RotationMethod::ivanic_ruedenberg, 16, 8, rng) <= kStableRoundTrip);
  // Beyond the limit IR's error grows about x10 per 8 degrees (1.8e-12 at 48, 7e-11 at 64)
  // while zxzxz's does not.
  CHECK(worst_round_trip(RotationMethod::ivanic_ruedenberg, 48, 4, rng) > kStableRoundTrip);
  CHECK(worst_round_trip(RotationMethod::ivanic_ruedenberg, 64, 2, rng) > 10 * kStableRoundTrip);
  for (int lmax : {48, 64, 128}) {
    INFO("zxzxz at lmax " << lmax);
    CHECK(worst_round_trip(RotationMethod::zxzxz, lmax, 2, rng) <= kStableRoundTrip);
  }
}

TEST_CASE("rotate() of coefficients near the double limit is finite and exact, or refused",
          "[sh][rotation]") {
  // Rows of D have unit norm, so a band of norm below 1.8e308 rotates to values below it,
  // but sums and intermediate vectors on the way could overflow. With the scaling (sh::rotate),
  // the result is exactly 2^1000 times the rotation of the input scaled by 2^-1000 (an
  // unscaled rotation of moderate numbers; powers of two commute with rounding), and each
  // band keeps its energy (kVectorRounding relative).
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(-1, 1);
  for (const RotationPlan plan : {RotationPlan{RotationMethod::zxzxz, false}, RotationPlan{RotationMethod::zxzxz, true},
                                  RotationPlan{RotationMethod::ivanic_ruedenberg, true}}) {
    INFO(sh::method_name(plan.method) << (plan.dense ? " dense" : ""));
    sh::ShCoeffs c(6, 2);
    for (double& v : c.data()) v = u(rng);
    // Bands whose norm (which rotation keeps) is within the double range: 7e307 sqrt(5)
    // and at most 4e307 sqrt(11).
    for (int i = sh::sh_index(2, -2); i <= sh::sh_index(2, 2); ++i) c(i, 0) = 7e307 * (i % 2 ? 1 : -1);
    for (int i = sh::sh_index(5, -5); i <= sh::sh_index(5, 5); ++i) c(i, 1) = 4e307 * u(rng);
    const Mat3 m = random_rotation(rng);
    const sh::ShCoeffs g = sh::rotate(c, m, plan);
    sh::ShCoeffs small = c;
    for (double& v : small.data()) v = std::ldexp(v, -1000);
    const sh::ShCoeffs expect = sh::rotate(small, m, plan);
    for (std::size_t i = 0; i < g.data().size(); ++i) {
      REQUIRE(std::isfinite(g.data()[i]));
      if (std::fabs(c.data()[i]) < 1e300) continue;  // bands of moderate values scale by their own power
      CHECK(g.data()[i] == std::ldexp(expect.data()[i], 1000));
    }
    for (int ch = 0; ch < 2; ++ch) {
      const int l = ch == 0 ? 2 : 5;
      double e0 = 0, e1 = 0;
      for (int mm = -l; mm <= l; ++mm) {
        e0 += std::pow(std::ldexp(c(sh::sh_index(l, mm), ch), -1024), 2);
        e1 += std::pow(std::ldexp(g(sh::sh_index(l, mm), ch), -1024), 2);
      }
      CHECK(std::fabs(e1 - e0) <= kVectorRounding * e0);
    }
  }
  // Band 1 = (1.7e308, 1.7e308, 1.7e308) turned onto +z has z = 1.7e308 sqrt(3): beyond
  // the double range, which is refused as invalid input.
  sh::ShCoeffs c(1, 1);
  for (int i = 1; i <= 3; ++i) c(i, 0) = 1.7e308;
  // Band 1 holds (y, z, x); the rotation taking (1, 1, 1)/sqrt(3) to +z.
  const Vec3 a = normalize(Vec3{1, 1, 1});
  const Vec3 axis = normalize(cross(a, Vec3{0, 0, 1}));
  const Mat3 onto_z = matrix_from_axis_angle(axis, std::acos(a.z));
  try {
    sh::rotate(c, onto_z, {RotationMethod::zxzxz, false});
    FAIL("accepted");
  } catch (const Error& e) {
    CHECK(e.kind() == ErrorKind::invalid_input);
    CHECK_THAT(e.what(), Catch::Matchers::Contains("exceeds the double range"));
  }
}

}  // namespace t_unit_sh_rotation_test
