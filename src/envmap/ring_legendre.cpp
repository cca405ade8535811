// SPDX-License-Identifier: MIT
#include "envmap/ring_legendre.h"

#include <cmath>
#include <cstring>
#include <utility>

#include "core/constants.h"
#include "core/isa.h"
#include "core/lanes8_headers.h"

namespace shbake::envmap {
namespace {

// A value below 2^-kDropExp is carried scaled by 2^600 per step (and dropped from the
// sums); a scaled value above 2^(600 - kDropExp) returns to scale.
constexpr int kScaleStep = 600;
constexpr int kDropExp = 60;
const double kUp = std::ldexp(1.0, kScaleStep);
const double kDown = std::ldexp(1.0, -kScaleStep);
const double kLow = std::ldexp(1.0, -kDropExp);
const double kHigh = std::ldexp(1.0, kScaleStep - kDropExp);

// a_lm and b_lm of P̄'s recurrence (l >= m + 2), always by these expressions.
double recurrence_a(int l, int m) noexcept {
  const double dl = l, dm = m;
  return std::sqrt((4.0 * dl * dl - 1.0) / ((dl - dm) * (dl + dm)));
}
double recurrence_b(int l, int m) noexcept {
  const double dl = l, dm = m;
  return std::sqrt(((dl - 1.0 - dm) * (dl - 1.0 + dm)) / (4.0 * (dl - 1.0) * (dl - 1.0) - 1.0));
}

// x = x 2^e normalised to a mantissa in [0.5, 1) with the exponent in e.
void normalise(double& x, long& e) noexcept {
  int k = 0;
  x = std::frexp(x, &k);
  e += k;
}

// P̄_mm(s) = K_m s^m in the representation of the kernel: mant 2^exp with exp = 0 when the
// value is at least kLow, else a negative multiple of kScaleStep and mant in
// [kLow, kHigh). s^m by binary powering with normalisation (about 2 log2(m) roundings).
double seed_at(const LegendreTables& t, int m, double s, int& exp) noexcept {
  double base = s, result = 1.0;
  long base_e = 0, result_e = 0;
  normalise(base, base_e);
  for (int k = m; k > 0; k >>= 1) {
    if (k & 1) {
      result *= base;
      result_e += base_e;
      normalise(result, result_e);
    }
    base *= base;
    base_e *= 2;
    normalise(base, base_e);
  }
  result *= t.sectoral(m);
  normalise(result, result_e);  // result in [0.5, 1): the value is below 2^result_e
  exp = 0;
  while (result_e <= -kDropExp) {
    result_e += kScaleStep;
    exp -= kScaleStep;
  }
  return std::ldexp(result, static_cast<int>(result_e));
}

// The kernel, once per instruction set.
#define SHBAKE_ISA_KERNEL "envmap/ring_legendre_kernel.inc"
#include "core/isa_builds.inc"
#undef SHBAKE_ISA_KERNEL

// log2 |P̄_lmax,m(z)| (-inf at 0) by the recurrence, with a running binary exponent.
double log2_top(const LegendreTables& t, int m, double z, double s) noexcept {
  const int lmax = t.lmax();
  int e = 0;
  double p = seed_at(t, m, s, e);
  if (m == lmax) return std::log2(p) + e;
  double prev = p;
  p = t.first(m) * z * p;
  for (int l = m + 2; l <= lmax; ++l) {
    const double next = recurrence_a(l, m) * (z * p - recurrence_b(l, m) * prev);
    prev = p;
    p = next;
    if (std::fabs(p) > kUp) {
      p *= kDown;
      prev *= kDown;
      e += kScaleStep;
    }
  }
  return std::log2(std::fabs(p)) + e;
}

}  // namespace

int ring_live_until(const LegendreTables& tables, double z, double s) {
  const int lmax = tables.lmax();
  const double dead = -kDropExp;
  int lo = static_cast<int>(std::ceil((lmax + 1) * s)) + 1;  // evanescent at lmax from here
  if (lo > lmax) return lmax + 1;
  if (log2_top(tables, lmax, z, s) >= dead) return lmax + 1;
  if (log2_top(tables, lo, z, s) < dead) return lo;
  int hi = lmax;  // value(lo) >= dead > value(hi)
  while (hi - lo > 1) {
    const int mid = lo + (hi - lo) / 2;
    (log2_top(tables, mid, z, s) < dead ? hi : lo) = mid;
  }
  return hi;
}

LegendreTables::LegendreTables(int lmax, const Exec& exec) : lmax_(lmax) {
  const auto n = static_cast<std::size_t>(lmax) + 1;
  offset_.resize(n + 1, 0);
  sums_.resize(n + 1, 0);
  for (int m = 0; m <= lmax; ++m) {
    const auto um = static_cast<std::size_t>(m);
    offset_[um + 1] = offset_[um] + static_cast<std::size_t>(std::max(0, lmax - m - 1));
    sums_[um + 1] = sums_[um] + 6 * static_cast<std::size_t>(lmax - m + 1);
  }
  alpha_ = RawBuffer<double>(offset_[n]);
  scale_ = RawBuffer<double>(sums_[n] / 6);
  seed_.assign(n, 0.0);
  sectoral_.assign(n, 0.0);
  first_.assign(n, 0.0);
  for (int m = 0; m <= lmax; ++m) {
    const auto um = static_cast<std::size_t>(m);
    if (m > 0) seed_[um] = std::sqrt((2.0 * m + 1.0) / (2.0 * m));
    sectoral_[um] = m == 0 ? kInvSqrtFourPi : sectoral_[um - 1] * seed_[um];
    first_[um] = std::sqrt(2.0 * m + 3.0);
  }
  // Orders in blocks of about equal work (order m has lmax - m + 1 degrees).
  constexpr std::size_t kBlocks = 16;
  parallel_for(exec, kBlocks, [&](std::size_t block) {
    const auto m_at = [&](std::size_t k) {
      return static_cast<int>(std::lround((lmax + 1) * (1.0 - std::sqrt(1.0 - static_cast<double>(k) / kBlocks))));
    };
    for (int m = m_at(block); m < m_at(block + 1); ++m) {
      const auto um = static_cast<std::size_t>(m);
      double* alpha = alpha_.data() + offset_[um];
      double* d = scale_.data() + sums_[um] / 6;
      d[0] = 1.0;
      if (m < lmax) d[1] = 1.0;
      for (int l = m + 2; l <= lmax; ++l) {
        const auto i = static_cast<std::size_t>(l - m);
        const double a = recurrence_a(l, m);
        d[i] = a * recurrence_b(l, m) * d[i - 2];
        alpha[i - 2] = a * d[i - 1] / d[i];
      }
    }
  });
}

void accumulate_ring_legendre(const LegendreTables& tables, const RingChunk& chunk, int m0,
                              int m1, std::span<const int> bin_of_m, std::span<double> sums,
                              IsaChoice isa) {
  if (m0 >= m1 || chunk.rings == 0) return;
  switch (resolve_isa(isa)) {
#ifdef SHBAKE_ISA_X86
    case IsaBuild::avx512: avx512::kernel(tables, chunk, m0, m1, bin_of_m, sums); return;
    case IsaBuild::avx2: avx2::kernel(tables, chunk, m0, m1, bin_of_m, sums); return;
#else
    case IsaBuild::avx512:
    case IsaBuild::avx2:
#endif
    case IsaBuild::baseline: break;
  }
  baseline::kernel(tables, chunk, m0, m1, bin_of_m, sums);
}

}  // namespace shbake::envmap
