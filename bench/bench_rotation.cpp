// SPDX-License-Identifier: MIT
// SH rotation cost and accuracy for each method (src/sh/rotation.h), lmax 2 .. 128.
//
// Columns, all for one rotation of one coefficient vector (1 channel) in double:
//  * X90 build: the one-time table of zxzxz (long double recurrence), per lmax.
//  * IR build: dense band matrices by Ivanic-Ruedenberg, per rotation.
//  * zxzxz dense build: the same matrices by zxzxz (columns rotated as vectors).
//  * zxzxz apply: one vector rotated from the table and the ZYZ angles.
//  * dense apply: one vector times prebuilt band matrices.
//  * RGB ... us/vec: the two applies on 3 interleaved channels (an RGB file), per vector.
//  * dense pays from: vectors sharing one rotation (RGB interleaved) from which IR build +
//    dense applies beat zxzxz applies (n/a when dense apply is not cheaper, or above IR's
//    stable range).
//  * accuracy: max |D D^T - I| of each method's matrices and the point-identity error
//    max |sum_m D_mn Y_m(w) - Y_n(R^T w)| over random w (worst of 3 rotations).
// Times are the best of several repeats, in microseconds.
//
// Usage: bench_rotation [--markdown] [--quick]
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "bench_util.h"
#include "core/rotation.h"
#include "sh/basis.h"
#include "sh/rotation.h"

using namespace shbake;
using bench::fmt;
using bench::sci;

namespace {

double orthogonality(const sh::BandMatrices& d) {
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

double point_error(const sh::BandMatrices& d, const Mat3& r, std::mt19937_64& rng) {
  const sh::Basis basis(d.lmax());
  std::vector<double> y(static_cast<std::size_t>(basis.size())), yr(y.size());
  std::normal_distribution<double> g;
  double e = 0.0;
  for (int p = 0; p < 3; ++p) {
    const Vec3 w = normalize(Vec3{g(rng), g(rng), g(rng)});
    basis.eval(w, y);
    basis.eval(transpose(r) * w, yr);
    for (int l = 0; l <= d.lmax(); ++l) {
      for (int n = -l; n <= l; ++n) {
        double s = 0.0;
        for (int m = -l; m <= l; ++m) s += d(l, m, n) * y[static_cast<std::size_t>(sh::sh_index(l, m))];
        e = std::fmax(e, std::fabs(s - yr[static_cast<std::size_t>(sh::sh_index(l, n))]));
      }
    }
  }
  return e;
}

/// Best time per call in microseconds, repeating f until about `budget` seconds are spent.
template <class F>
double micros(F&& f, double budget) {
  double best = 1e300;
  int calls = 1;
  double spent = 0.0;
  while (spent < budget) {
    const double t0 = bench::now_seconds();
    for (int i = 0; i < calls; ++i) f();
    const double dt = bench::now_seconds() - t0;
    spent += dt;
    best = std::min(best, dt / calls);
    if (dt < budget / 20) calls *= 2;
  }
  return best * 1e6;
}

volatile double g_sink = 0.0;  // keeps results alive

}  // namespace

int main(int argc, char** argv) {
  bool markdown = false, quick = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--markdown") == 0) markdown = true;
    if (std::strcmp(argv[i], "--quick") == 0) quick = true;
  }
  const double budget = quick ? 0.02 : 0.25;
  std::mt19937_64 rng(1);
  std::normal_distribution<double> g;

  bench::Table table({"lmax", "coeffs", "X90 build us", "IR build us", "zxzxz dense build us",
                      "zxzxz apply us", "dense apply us", "RGB zxzxz us/vec", "RGB dense us/vec",
                      "dense pays from", "IR |DD^T-I|",
                      "zxzxz |DD^T-I|", "IR point err", "zxzxz point err", "peak RSS MiB"});
  for (int lmax : {2, 4, 8, 16, 32, 64, 128}) {
    const int n = sh::num_coeffs(lmax);
    const Mat3 r = matrix_from_quaternion(g(rng), g(rng), g(rng), g(rng));
    const EulerZyz e = zyz_from_matrix(r);
    const double t_x90 = micros([&] { g_sink = sh::X90Table(lmax).value()[0]; }, budget);
    const sh::X90Table x90(lmax);
    const double t_ir = micros([&] { g_sink = sh::ivanic_ruedenberg(r, lmax).values()[0]; }, budget);
    const double t_zd = micros([&] { g_sink = sh::zxzxz_band_matrices(x90, e, lmax).values()[0]; }, budget);
    std::vector<double> f(static_cast<std::size_t>(n)), out(f.size());
    for (double& v : f) v = g(rng);
    std::vector<double> work = f;
    std::vector<double> scratch(sh::zxzxz_scratch_size(lmax, 1));
    const double t_za = micros([&] {
      std::copy(f.begin(), f.end(), work.begin());
      sh::rotate_zxzxz(x90, e, lmax, 1, work, scratch);
      g_sink = work[0];
    }, budget);
    const sh::BandMatrices dense = sh::ivanic_ruedenberg(r, lmax);
    const double t_da = micros([&] {
      sh::apply(dense, lmax, 1, f, out);
      g_sink = out[0];
    }, budget);
    // The same with 3 interleaved channels (an RGB file), per vector.
    std::vector<double> f3(3 * f.size()), w3(f3.size()), o3(f3.size());
    for (double& v : f3) v = g(rng);
    std::vector<double> scratch3(sh::zxzxz_scratch_size(lmax, 3));
    const double t_za3 = micros([&] {
      std::copy(f3.begin(), f3.end(), w3.begin());
      sh::rotate_zxzxz(x90, e, lmax, 3, w3, scratch3);
      g_sink = w3[0];
    }, budget) / 3;
    const double t_da3 = micros([&] {
      sh::apply(dense, lmax, 3, f3, o3);
      g_sink = o3[0];
    }, budget) / 3;
    std::string pays = "n/a";
    if (lmax <= sh::kIrStableLmax && t_da3 < t_za3) {
      pays = std::to_string(static_cast<long>(std::ceil(t_ir / (t_za3 - t_da3))));
    }
    double ir_orth = 0, zx_orth = 0, ir_pt = 0, zx_pt = 0;
    for (int k = 0; k < 3; ++k) {
      const Mat3 q = matrix_from_quaternion(g(rng), g(rng), g(rng), g(rng));
      const sh::BandMatrices di = sh::ivanic_ruedenberg(q, lmax);
      const sh::BandMatrices dz = sh::zxzxz_band_matrices(x90, zyz_from_matrix(q), lmax);
      ir_orth = std::fmax(ir_orth, orthogonality(di));
      zx_orth = std::fmax(zx_orth, orthogonality(dz));
      ir_pt = std::fmax(ir_pt, point_error(di, q, rng));
      zx_pt = std::fmax(zx_pt, point_error(dz, q, rng));
    }
    table.add({std::to_string(lmax), std::to_string(n), fmt(t_x90, 2), fmt(t_ir, 2), fmt(t_zd, 2),
               fmt(t_za, 3), fmt(t_da, 3), fmt(t_za3, 3), fmt(t_da3, 3), pays, sci(ir_orth), sci(zx_orth), sci(ir_pt), sci(zx_pt),
               fmt(bench::peak_rss_mib(), 0)});
  }
  table.print(markdown);
  const Mat3 r = matrix_from_quaternion(0.3, -0.2, 0.9, 0.1);
  const double t_e = micros([&] { g_sink = zyz_from_matrix(r).alpha; }, budget);
  std::printf("\nZYZ extraction from a matrix (hybrid, gimbal-safe): %s us per rotation\n", fmt(t_e, 3).c_str());
  return 0;
}
