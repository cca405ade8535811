// SPDX-License-Identifier: MIT
// The batched real FFT against a direct O(n^2) DFT in long double (a second algorithm,
// 11 more bits), for lengths with every kind of factor: powers of 2 and 4, 3, 5, the
// generic odd radix (7, 11, 13, 61), primes and products with a large prime factor
// (Bluestein), odd and even, and the tiny 1, 2, 3.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "core/error.h"
#include "core/real_fft.h"

namespace t_unit_core_real_fft_test {

using shbake::kFftBatch;
using shbake::RealFft;

namespace {

constexpr long double kPiL = 3.141592653589793238462643383279502884L;

// Lane b: a different mix of noise, a pure tone and a step, scaled by 10^b so that a lane
// leaking into another would show.
std::vector<double> batch_input(int n) {
  std::vector<double> in(static_cast<std::size_t>(n) * kFftBatch);
  std::uint64_t state = 0x2545f4914f6cdd1dull + static_cast<std::uint64_t>(n);
  for (int j = 0; j < n; ++j) {
    for (int b = 0; b < kFftBatch; ++b) {
      state = state * 6364136223846793005ull + 1442695040888963407ull;
      const double noise = static_cast<double>(state >> 11) * 0x1p-53 - 0.5;
      const double tone = std::cos(2.0 * M_PI * (b + 1) * j / n);
      const double step = j < n / 3 ? 1.0 : 0.0;
      in[static_cast<std::size_t>(j) * kFftBatch + static_cast<std::size_t>(b)] =
          std::pow(10.0, b) * (noise + (b % 2 ? tone : step));
    }
  }
  return in;
}

struct Check {
  double rms_error = 0.0;  // ||X - ref||_2 / (sqrt(n) ||x||_2), worst lane
  double scale = 0.0;      // the bound it is held to
};

Check check_length(int n) {
  const RealFft fft(n);
  RealFft::Workspace work(fft);
  const std::vector<double> in = batch_input(n);
  const auto bins = static_cast<std::size_t>(fft.bins());
  std::vector<double> re(bins * kFftBatch), im(bins * kFftBatch);
  fft.forward(in, re, im, work);
  // cos and sin of 2 pi q / n, q < n: the angle of x_j in X_k is reduced exactly to q = j k mod n.
  std::vector<long double> ct(static_cast<std::size_t>(n)), st(static_cast<std::size_t>(n));
  for (int q = 0; q < n; ++q) {
    ct[static_cast<std::size_t>(q)] = std::cos(2.0L * kPiL * q / n);
    st[static_cast<std::size_t>(q)] = std::sin(2.0L * kPiL * q / n);
  }
  Check c;
  for (int b = 0; b < kFftBatch; ++b) {
    long double norm2 = 0.0L, err2 = 0.0L;
    for (int j = 0; j < n; ++j) {
      const long double x = in[static_cast<std::size_t>(j) * kFftBatch + static_cast<std::size_t>(b)];
      norm2 += x * x;
    }
    for (std::size_t k = 0; k < bins; ++k) {
      long double sr = 0.0L, si = 0.0L;
      std::size_t q = 0;
      for (int j = 0; j < n; ++j) {
        const long double x = in[static_cast<std::size_t>(j) * kFftBatch + static_cast<std::size_t>(b)];
        sr += x * ct[q];
        si -= x * st[q];
        q += k;
        if (q >= static_cast<std::size_t>(n)) q -= static_cast<std::size_t>(n);
      }
      const long double dr = re[k * kFftBatch + static_cast<std::size_t>(b)] - sr;
      const long double di = im[k * kFftBatch + static_cast<std::size_t>(b)] - si;
      // bins 1 .. (n-1)/2 stand for two values each (X_k and X_{n-k} = conj X_k)
      const bool twice = k != 0 && 2 * k != static_cast<std::size_t>(n);
      err2 += (twice ? 2 : 1) * (dr * dr + di * di);
    }
    const double rel = static_cast<double>(std::sqrt(err2 / (static_cast<long double>(n) * norm2)));
    c.rms_error = std::max(c.rms_error, rel);
  }
  // Higham's bound for the Cooley-Tukey family: rms error <= c log2(n) eps with a small
  // constant; c = 2 here, and three times that for Bluestein's two transforms of length
  // m <= 6n plus its chirp products. The measured values sit 3 to 20 times below.
  const double eps = 0x1p-53;
  const double logn = std::max(1.0, std::log2(static_cast<double>(n)));
  const bool bluestein = fft.method().find("bluestein") != std::string::npos;
  c.scale = (bluestein ? 6.0 * (logn + 3.0) : 2.0 * logn) * eps;
  return c;
}

}  // namespace

TEST_CASE("real FFT equals a direct DFT in long double for every kind of length", "[fft]") {
  for (int n : {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 15, 16, 17, 22, 25, 26, 30, 32,
                49, 61, 64, 97, 100, 122, 127, 128, 210, 243, 256, 360, 500, 625, 1000, 1009,
                1024, 1331, 2018, 2048, 2310, 4093, 4096}) {
    const RealFft fft(n);
    const Check c = check_length(n);
    INFO("n = " << n << " (" << fft.method() << "): rms error " << c.rms_error << ", bound " << c.scale);
    CHECK(c.rms_error <= c.scale);
  }
}

TEST_CASE("real FFT chooses Bluestein only for large prime factors", "[fft]") {
  CHECK(RealFft(4096).method() == "real, split from complex 2048: radix 4,4,4,4,4,2");
  CHECK(RealFft(2 * 31).method() == "real, split from complex 31: radix 31");  // generic odd radix
  CHECK(RealFft(61).method() == "complex 61: bluestein 125 (radix 5,5,5)");
  CHECK(RealFft(4093).method().find("bluestein") != std::string::npos);  // prime
  CHECK(RealFft(2 * 1009).method().find("bluestein") != std::string::npos);
}

TEST_CASE("real FFT lanes are independent of each other", "[fft]") {
  // Lane 3 of a batch holding other data, against the same sequence in lane 0 of a batch of
  // zeros: the same bytes (each lane sees the same operations).
  const int n = 360;
  const RealFft fft(n);
  RealFft::Workspace work(fft);
  const std::vector<double> full = batch_input(n);
  std::vector<double> alone(full.size(), 0.0);
  for (int j = 0; j < n; ++j) alone[static_cast<std::size_t>(j) * kFftBatch] = full[static_cast<std::size_t>(j) * kFftBatch + 3];
  const auto bins = static_cast<std::size_t>(fft.bins());
  std::vector<double> re1(bins * kFftBatch), im1(bins * kFftBatch), re2(bins * kFftBatch), im2(bins * kFftBatch);
  fft.forward(full, re1, im1, work);
  fft.forward(alone, re2, im2, work);
  for (std::size_t k = 0; k < bins; ++k) {
    CHECK(std::memcmp(&re1[k * kFftBatch + 3], &re2[k * kFftBatch], sizeof(double)) == 0);
    CHECK(std::memcmp(&im1[k * kFftBatch + 3], &im2[k * kFftBatch], sizeof(double)) == 0);
  }
}

TEST_CASE("real FFT refuses lengths out of range", "[fft]") {
  CHECK_THROWS_AS(RealFft(0), shbake::Error);
  CHECK_THROWS_AS(RealFft(-4), shbake::Error);
}

}  // namespace t_unit_core_real_fft_test
