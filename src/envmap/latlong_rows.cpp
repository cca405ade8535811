// SPDX-License-Identifier: MIT
#include "envmap/latlong_rows.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "core/constants.h"
#include "core/error.h"
#include "envmap/latlong.h"
#include "sh/basis.h"
#include "sh/coeffs.h"
#include "sh/rotation.h"

namespace shbake::envmap {

// Everything the unit loop reads and writes.
struct detail::RowUnitArgs {
  const float* rgb;
  const float* next;  // the row to prefetch while this one runs, or null
  int width;
  int lmax;
  const double* tables;
  int stride;
  double* stage;
  double* sums;
};

namespace {

constexpr int kLanes = 8;   // partial sums per (k, channel): the vector width in doubles
constexpr int kGroup = 16;  // units per step of the vector loop; also the staged tail's size
constexpr int kCombos = 4;  // Ce, Co, Se, So (see SHBAKE_UNIT_COMBOS)
template <int L>
constexpr std::size_t kTerms = 2 * L + 1;  // Fourier terms k of lmax L

typedef float V16f __attribute__((vector_size(64)));
typedef double V8d __attribute__((vector_size(64)));
typedef double V16d __attribute__((vector_size(128)));

// cos and sin of pi n / w for -w < n <= w, exact at the multiples of pi/2.
struct CosSin {
  double c;
  double s;
};
CosSin cos_sin_pi_ratio(long n, long w) noexcept {
  if (n == 0) return {1.0, 0.0};
  if (n == w) return {-1.0, 0.0};
  if (2 * n == w) return {0.0, 1.0};
  if (2 * n == -w) return {0.0, -1.0};
  const double a = kPi * static_cast<double>(n) / static_cast<double>(w);
  return {std::cos(a), std::sin(a)};
}

using UnitArgs = detail::RowUnitArgs;

// How the texels of a row are grouped into units (latlong_rows.h): for even W, unit u holds
// texels a = u, b = W-1-u, c = W/2-1-u, d = W/2+u (c and d absent when they would repeat
// a and b); for odd W only a and b (b absent for the middle texel).
struct Units {
  int count;   // number of units
  int groups;  // units [0, groups) go through the vector loop, the rest (< kGroup) staged
  bool quads;  // W even
};
Units units_of(int width) noexcept {
  if (width % 2 == 0) {
    const int h = width / 2;
    return {(h + 1) / 2, h / 2 / kGroup * kGroup, true};
  }
  return {(width + 1) / 2, width / 2 / kGroup * kGroup, false};
}

// The four combinations of unit u's texels for one channel:
//   P1 = a + b, P2 = c + d, D1 = a - b, D2 = d - c,
//   Ce = P1 + P2, Co = P1 - P2, Se = D1 + D2, So = D1 - D2.
// With lon_a = phi: lon_b = -phi, lon_c = pi - phi, lon_d = phi - pi, so the unit adds
// Ce cos(m phi) + Se sin(m phi) for even m and Co cos(m phi) + So sin(m phi) for odd m.
#define SHBAKE_UNIT_COMBOS(T, a, b, c, d, ce, co, se, so) \
  const T p1 = (a) + (b), p2 = (c) + (d), d1 = (a) - (b), d2 = (d) - (c); \
  const T ce = p1 + p2, co = p1 - p2, se = d1 + d2, so = d1 - d2

// Channel CH of 16 texels (48 floats from p) as one vector, lane i holding texel i.
template <int CH>
[[gnu::always_inline]] inline void load_forward(const float* p, V16f* out) noexcept {
  V16f x0, x1, x2;
  std::memcpy(&x0, p, sizeof x0);
  std::memcpy(&x1, p + 16, sizeof x1);
  std::memcpy(&x2, p + 32, sizeof x2);
  if constexpr (CH == 0) {
    const V16f t = __builtin_shufflevector(x0, x1, 0, 3, 6, 9, 12, 15, 18, 21, 24, 27, 30, 0, 0, 0, 0, 0);
    *out = __builtin_shufflevector(t, x2, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 17, 20, 23, 26, 29);
  } else if constexpr (CH == 1) {
    const V16f t = __builtin_shufflevector(x0, x1, 1, 4, 7, 10, 13, 16, 19, 22, 25, 28, 31, 0, 0, 0, 0, 0);
    *out = __builtin_shufflevector(t, x2, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 18, 21, 24, 27, 30);
  } else {
    const V16f t = __builtin_shufflevector(x0, x1, 2, 5, 8, 11, 14, 17, 20, 23, 26, 29, 0, 0, 0, 0, 0, 0);
    *out = __builtin_shufflevector(t, x2, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 16, 19, 22, 25, 28, 31);
  }
}
// The same with lane i holding texel 15 - i.
template <int CH>
[[gnu::always_inline]] inline void load_reversed(const float* p, V16f* out) noexcept {
  V16f x0, x1, x2;
  std::memcpy(&x0, p, sizeof x0);
  std::memcpy(&x1, p + 16, sizeof x1);
  std::memcpy(&x2, p + 32, sizeof x2);
  if constexpr (CH == 0) {
    const V16f t = __builtin_shufflevector(x0, x1, 0, 0, 0, 0, 0, 30, 27, 24, 21, 18, 15, 12, 9, 6, 3, 0);
    *out = __builtin_shufflevector(t, x2, 29, 26, 23, 20, 17, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  } else if constexpr (CH == 1) {
    const V16f t = __builtin_shufflevector(x0, x1, 0, 0, 0, 0, 0, 31, 28, 25, 22, 19, 16, 13, 10, 7, 4, 1);
    *out = __builtin_shufflevector(t, x2, 30, 27, 24, 21, 18, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  } else {
    const V16f t = __builtin_shufflevector(x0, x1, 0, 0, 0, 0, 0, 0, 29, 26, 23, 20, 17, 14, 11, 8, 5, 2);
    *out = __builtin_shufflevector(t, x2, 31, 28, 25, 22, 19, 16, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  }
}

// float -> double (exact) of 16 lanes. Converting the whole vector lets GCC 12 use the
// 512-bit instruction where converting 8-lane halves does not.
[[gnu::always_inline]] inline void widen(const V16f* v, V8d* lo, V8d* hi) noexcept {
  const V16d w = __builtin_convertvector(*v, V16d);
  std::memcpy(lo, &w, sizeof *lo);
  std::memcpy(hi, reinterpret_cast<const char*>(&w) + sizeof *lo, sizeof *hi);
}

// Stages unit u (any unit, including those with absent texels, and padding past the end).
inline void stage_unit(const float* rgb, int width, const Units& units, int u, double* stage,
                       int i) noexcept {
  for (int ch = 0; ch < 3; ++ch) {
    double a = 0.0, b = 0.0, c = 0.0, d = 0.0;
    if (u < units.count) {
      a = static_cast<double>(rgb[3 * u + ch]);
      if (u < width / 2) b = static_cast<double>(rgb[3 * (width - 1 - u) + ch]);
      const int h = width / 2;
      if (units.quads && u < h / 2) {
        c = static_cast<double>(rgb[3 * (h - 1 - u) + ch]);
        d = static_cast<double>(rgb[3 * (h + u) + ch]);
      }
    }
    SHBAKE_UNIT_COMBOS(double, a, b, c, d, ce, co, se, so);
    double* out = stage + ch * kGroup + i;
    out[0] = ce;
    out[3 * kGroup] = co;
    out[6 * kGroup] = se;
    out[9 * kGroup] = so;
  }
}

// Adds the staged units [0, padded) to the sums: for m = 0 the sum of Ce, else
// cos(m phi) Ce|Co and sin(m phi) Se|So (even|odd m). sums holds kLanes partials per
// (k, channel) at (3 k + channel) * kLanes, with k = 0, 2m-1 (cos), 2m (sin).
template <int L>
[[gnu::always_inline]] inline void accumulate_staged(const double* stage, int padded,
                                                     const double* tables, std::ptrdiff_t stride,
                                                     double* sums) noexcept {
  V8d acc[kTerms<L>][3];
  std::memcpy(acc, sums, sizeof acc);
  for (int i = 0; i < padded; i += kLanes) {
    V8d in[kCombos][3];
#pragma GCC unroll 12
    for (int q = 0; q < kCombos * 3; ++q) {
      std::memcpy(&in[q / 3][q % 3], stage + q * kGroup + i, sizeof(V8d));
    }
#pragma GCC unroll 3
    for (int ch = 0; ch < 3; ++ch) acc[0][ch] += in[0][ch];
#pragma GCC unroll 8
    for (int m = 1; m <= L; ++m) {
      V8d tc, ts;
      std::memcpy(&tc, tables + static_cast<std::ptrdiff_t>(2 * (m - 1)) * stride + i, sizeof tc);
      std::memcpy(&ts, tables + static_cast<std::ptrdiff_t>(2 * m - 1) * stride + i, sizeof ts);
      const int odd = m % 2;
#pragma GCC unroll 3
      for (int ch = 0; ch < 3; ++ch) {
        acc[2 * m - 1][ch] += in[odd][ch] * tc;
        acc[2 * m][ch] += in[2 + odd][ch] * ts;
      }
    }
  }
  std::memcpy(sums, acc, sizeof acc);
}

// One channel of one half (8 units) of a group: the combinations, then their terms.
template <int L>
[[gnu::always_inline]] inline void add_terms(const V8d& a, const V8d& b, const V8d& c,
                                             const V8d& d, const double* tables,
                                             std::ptrdiff_t stride, V8d (*acc)[3],
                                             int ch) noexcept {
  SHBAKE_UNIT_COMBOS(V8d, a, b, c, d, ce, co, se, so);
  acc[0][ch] += ce;
#pragma GCC unroll 8
  for (int m = 1; m <= L; ++m) {
    V8d tc, ts;
    std::memcpy(&tc, tables + static_cast<std::ptrdiff_t>(2 * (m - 1)) * stride, sizeof tc);
    std::memcpy(&ts, tables + static_cast<std::ptrdiff_t>(2 * m - 1) * stride, sizeof ts);
    acc[2 * m - 1][ch] += (m % 2 ? co : ce) * tc;
    acc[2 * m][ch] += (m % 2 ? so : se) * ts;
  }
}

// Q: quads (even W); otherwise pairs, with c = d = 0.
template <int L, int CH, bool Q>
[[gnu::always_inline]] inline void group_channel(const float* pa, const float* pb,
                                                 const float* pc, const float* pd,
                                                 const double* tables, std::ptrdiff_t stride,
                                                 V8d (*acc)[3]) noexcept {
  V16f a, b, c = {}, d = {};
  load_forward<CH>(pa, &a);
  load_reversed<CH>(pb, &b);
  if constexpr (Q) {
    load_reversed<CH>(pc, &c);
    load_forward<CH>(pd, &d);
  }
  V8d va[2], vb[2], vc[2], vd[2];
  widen(&a, &va[0], &va[1]);
  widen(&b, &vb[0], &vb[1]);
  widen(&c, &vc[0], &vc[1]);
  widen(&d, &vd[0], &vd[1]);
  add_terms<L>(va[0], vb[0], vc[0], vd[0], tables, stride, acc, CH);
  add_terms<L>(va[1], vb[1], vc[1], vd[1], tables + kLanes, stride, acc, CH);
}

// Units [0, end) in whole groups of 16 with all their texels, read from the row and added
// straight to the sums (nothing is staged): per group, units g..g+7 and then g+8..g+15
// go to partials 0..7. Q as in group_channel.
template <int L, bool Q>
[[gnu::always_inline]] inline void fused_groups(const UnitArgs& u, int end) noexcept {
  V8d acc[kTerms<L>][3];
  std::memcpy(acc, u.sums, sizeof acc);
  const int h = u.width / 2;
  for (int g = 0; g < end; g += kGroup) {
    const float* pa = u.rgb + 3 * g;
    const float* pb = u.rgb + 3 * (u.width - kGroup - g);
    const float* pc = u.rgb + 3 * (h - kGroup - g);
    const float* pd = u.rgb + 3 * (h + g);
    if (u.next != nullptr) {
      // This group's share of the next row (as many floats as the group reads: 12 per
      // quad, 6 per pair, so the groups together cover that row once), one cache line of
      // 16 floats at a time, with a low-locality hint (prefetcht2) so that the lines do not
      // push this row's data out of L1. Reading a row's streams straight from memory does
      // not overlap with the arithmetic (measured: about 2x slower than from cache here).
      constexpr int kFloatsPerUnit = Q ? 12 : 6;
      for (int f = 0; f < kFloatsPerUnit * kGroup; f += 16) {
        __builtin_prefetch(u.next + kFloatsPerUnit * g + f, 0, 1);
      }
    }
    const double* tab = u.tables + g;
    group_channel<L, 0, Q>(pa, pb, pc, pd, tab, u.stride, acc);
    group_channel<L, 1, Q>(pa, pb, pc, pd, tab, u.stride, acc);
    group_channel<L, 2, Q>(pa, pb, pc, pd, tab, u.stride, acc);
  }
  std::memcpy(u.sums, acc, sizeof acc);
}

// The unit loop (see latlong_rows.h) for one lmax, inlined into one function per
// instruction set; the arithmetic is the same in each.
template <int L>
[[gnu::always_inline]] inline void unit_loop(const UnitArgs& u) noexcept {
  std::fill(u.sums, u.sums + 3 * (2 * L + 1) * kLanes, 0.0);
  const Units units = units_of(u.width);
  if (units.quads) {
    fused_groups<L, true>(u, units.groups);
  } else {
    fused_groups<L, false>(u, units.groups);
  }
  // The remaining units (fewer than kGroup), staged zero-padded to the lanes and added.
  const int rest = units.count - units.groups;
  if (rest > 0) {
    const int padded = (rest + kLanes - 1) / kLanes * kLanes;
    for (int i = 0; i < padded; ++i) {
      stage_unit(u.rgb, u.width, units, units.groups + i, u.stage, i);
    }
    accumulate_staged<L>(u.stage, padded, u.tables + units.groups, u.stride, u.sums);
  }
}

[[gnu::always_inline]] inline void unit_loop_any(const UnitArgs& u) noexcept {
  switch (u.lmax) {
    case 0: unit_loop<0>(u); break;
    case 1: unit_loop<1>(u); break;
    case 2: unit_loop<2>(u); break;
    case 3: unit_loop<3>(u); break;
    default: unit_loop<4>(u); break;
  }
}

void units_baseline(const UnitArgs& u) { unit_loop_any(u); }

#if defined(__x86_64__) && defined(__GNUC__)
#define SHBAKE_ROW_KERNEL_X86 1
[[gnu::target("avx2")]] void units_avx2(const UnitArgs& u) { unit_loop_any(u); }
[[gnu::target("avx512f,prefer-vector-width=512")]] void units_avx512(const UnitArgs& u) {
  unit_loop_any(u);
}
#endif

constexpr const char* kIsaNames[] = {"baseline", "avx2", "avx512"};

// The grid frame g = G d = (d_z, d_x, d_y) of latlong_rows.h, and d = G^T g.
constexpr Mat3 kGridToLayout = Mat3::from_rows({0, 1, 0}, {0, 0, 1}, {1, 0, 0});

}  // namespace

LatLongRowKernel::LatLongRowKernel(int width, int height, int lmax, const Mat3& frame, RowIsa isa)
    : width_(width), height_(height), lmax_(lmax),
      basis_(std::clamp(lmax, 0, kMaxRowKernelLmax)),
      to_frame_(std::clamp(lmax, 0, kMaxRowKernelLmax)) {
  if (width < 1 || height < 1 || lmax < 0 || lmax > kMaxRowKernelLmax) {
    throw Error(ErrorKind::invalid_argument,
                "lat-long row kernel needs a positive size and 0 <= lmax <= " +
                    std::to_string(kMaxRowKernelLmax) + ", got " + std::to_string(width) + "x" +
                    std::to_string(height) + " at lmax " + std::to_string(lmax));
  }
  loop_ = units_baseline;
  isa_ = 0;
#ifdef SHBAKE_ROW_KERNEL_X86
  if (isa == RowIsa::best && __builtin_cpu_supports("avx512f")) {
    loop_ = units_avx512;
    isa_ = 2;
  } else if (isa != RowIsa::baseline && __builtin_cpu_supports("avx2")) {
    loop_ = units_avx2;
    isa_ = 1;
  }
#else
  (void)isa;
#endif

  const Mat3 m = frame * kGridToLayout;
  identity_frame_ = m == Mat3::identity();
  if (!identity_frame_) to_frame_ = sh::ivanic_ruedenberg(m, lmax);

  const int units = units_of(width).count;
  table_stride_ = (units + kLanes - 1) / kLanes * kLanes;  // zero padding up to the lanes
  tables_.assign(static_cast<std::size_t>(2 * lmax) * static_cast<std::size_t>(table_stride_),
                 0.0);
  const long w = width;
  for (int mm = 1; mm <= lmax; ++mm) {
    double* cos_m = tables_.data() + static_cast<std::ptrdiff_t>(2 * (mm - 1)) * table_stride_;
    double* sin_m = cos_m + table_stride_;
    for (int j = 0; j < units; ++j) {
      // Unit j's first texel: m lon_j = pi n / W with n = m (W - 2j - 1), reduced to (-W, W].
      long n = (static_cast<long>(mm) * (w - 2 * j - 1)) % (2 * w);
      if (n > w) n -= 2 * w;
      const CosSin cs = cos_sin_pi_ratio(n, w);
      cos_m[j] = cs.c;
      sin_m[j] = cs.s;
    }
  }
}

std::string_view LatLongRowKernel::isa_name() const noexcept {
  return kIsaNames[static_cast<std::size_t>(isa_)];
}

double LatLongRowKernel::row_solid_angle(int y) const noexcept {
  return latlong_texel_solid_angle(y, width_, height_);
}

void LatLongRowKernel::add_row(int y, std::span<const float> rgb, std::span<double> out,
                               Scratch& s, std::span<const float> next) const {
  const auto kc = static_cast<std::size_t>(2 * lmax_ + 1);
  s.stage.resize(static_cast<std::size_t>(kCombos * 3 * kGroup));
  s.sums.resize(3 * kc * kLanes);
  s.legendre.resize(static_cast<std::size_t>(sh::num_coeffs(lmax_)));
  const UnitArgs args{rgb.data(), next.empty() ? nullptr : next.data(), width_, lmax_,
                      tables_.data(), table_stride_, s.stage.data(), s.sums.data()};
  loop_(args);

  // S_k,c: the 8 partial sums added in a fixed tree.
  double sum[3 * (2 * kMaxRowKernelLmax + 1)];
  for (std::size_t q = 0; q < 3 * kc; ++q) {
    const double* p = s.sums.data() + q * kLanes;
    sum[q] = ((p[0] + p[1]) + (p[2] + p[3])) + ((p[4] + p[5]) + (p[6] + p[7]));
  }

  // The row's Legendre factors: Y at the grid direction of azimuth 0 gives P̄_l0 and
  // sqrt(2) P̄_lm for m > 0 (and 0 for m < 0).
  const Vec3 meridian = latlong_to_dir(0.5, (y + 0.5) / height_);  // (0, sin lat, cos lat)
  basis_.eval({meridian.z, 0.0, meridian.y}, s.legendre);
  const double omega = row_solid_angle(y);
  for (int l = 0; l <= lmax_; ++l) {
    for (int m = -l; m <= l; ++m) {
      const auto i = static_cast<std::size_t>(sh::sh_index(l, m));
      const double f = omega * s.legendre[static_cast<std::size_t>(sh::sh_index(l, std::abs(m)))];
      // k = 0 for m = 0, 2m - 1 (cos) for m > 0, 2|m| (sin) for m < 0.
      const auto k = static_cast<std::size_t>(m == 0 ? 0 : (m > 0 ? 2 * m - 1 : -2 * m));
      for (std::size_t c = 0; c < 3; ++c) out[3 * i + c] += f * sum[3 * k + c];
    }
  }
}

void LatLongRowKernel::to_frame(std::span<const double> grid, std::span<double> out) const {
  if (identity_frame_) {
    std::copy(grid.begin(), grid.end(), out.begin());
  } else {
    sh::apply(to_frame_, lmax_, 3, grid, out);
  }
}

}  // namespace shbake::envmap
