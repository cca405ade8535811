// SPDX-License-Identifier: MIT
#include "envmap/latlong_rows.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <utility>

#if defined(__x86_64__) && defined(__GNUC__)
#define SHBAKE_ROW_KERNEL_X86 1
#include <immintrin.h>
#endif

#include "core/constants.h"
#include "core/error.h"
#include "envmap/latlong.h"
#include "sh/basis.h"
#include "sh/coeffs.h"
#include "sh/rotation.h"

namespace shbake::envmap {

// Everything the unit loop reads and writes, for 1 or 2 rows.
struct detail::RowUnitArgs {
  int rows;                // 1 or 2
  RgbLayout layout;        // of both rows
  const float* rgb[2];     // the rows
  const float* next[2];    // the rows to prefetch while these run, or null
  double* sums[2];         // each row's partial sums
  int width;
  int lmax;
  const double* tables;    // see group_tables
  double* stage;           // the staged tail of one row
};

namespace {

constexpr int kLanes = 8;   // partial sums per (k, channel): the vector width in doubles
constexpr int kGroup = 16;  // units per step of the vector loop; also the staged tail's size
constexpr int kCombos = 4;  // Ce, Co, Se, So (see SHBAKE_UNIT_COMBOS)
constexpr int kBlock = 2;   // groups per block of the vector loop (its data stays in L1)
template <int L>
constexpr std::size_t kTerms = 2 * L + 1;  // Fourier terms k of lmax L

typedef double V8d __attribute__((vector_size(64)));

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

// The tables of the group of units [g, g + kGroup) (g a multiple of kGroup): for
// k = 0 .. 2L - 1 (cos(m phi) at k = 2m - 2, sin(m phi) at k = 2m - 1) the values of its
// units at [k * kGroup, (k + 1) * kGroup). One group's tables are contiguous (2L kGroup
// doubles), so its 2L streams do not compete for the same L1 sets as tables a power of two
// apart would.
template <int L>
[[gnu::always_inline]] inline const double* group_tables(const double* tables, int g) noexcept {
  return tables + static_cast<std::ptrdiff_t>(g) * (2 * L);
}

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

// The unit loop, one copy per instruction set (latlong_rows_units.inc).
namespace baseline {
#define SHBAKE_UNITS_ISA 0
#include "envmap/latlong_rows_units.inc"
#undef SHBAKE_UNITS_ISA
}  // namespace baseline

// Each copy is compiled for its instruction set by a pragma over its namespace: GCC's
// target pragma (with prefer-vector-width so that GCC uses 512-bit registers), or Clang's
// attribute pragma (Clang has neither GCC's target pragma nor that option, and needs no
// hint).
#ifdef SHBAKE_ROW_KERNEL_X86
#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx2,fma"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx2,fma")
#endif
namespace avx2 {
#define SHBAKE_UNITS_ISA 1
#include "envmap/latlong_rows_units.inc"
#undef SHBAKE_UNITS_ISA
}  // namespace avx2
#if defined(__clang__)
#pragma clang attribute pop
#pragma clang attribute push(__attribute__((target("avx512f,avx512vl"))), apply_to = function)
#else
#pragma GCC pop_options
#pragma GCC push_options
#pragma GCC target("avx512f,avx512vl,prefer-vector-width=512")
#endif
namespace avx512 {
#define SHBAKE_UNITS_ISA 2
#include "envmap/latlong_rows_units.inc"
#undef SHBAKE_UNITS_ISA
}  // namespace avx512
#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC pop_options
#endif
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
  loop_ = baseline::units;
  isa_ = 0;
#ifdef SHBAKE_ROW_KERNEL_X86
  if (isa == RowIsa::best && __builtin_cpu_supports("avx512f") &&
      __builtin_cpu_supports("avx512vl")) {
    loop_ = avx512::units;
    isa_ = 2;
  } else if (isa != RowIsa::baseline && __builtin_cpu_supports("avx2") &&
             __builtin_cpu_supports("fma")) {
    loop_ = avx2::units;
    isa_ = 1;
  }
#else
  (void)isa;
#endif

  const Mat3 m = frame * kGridToLayout;
  identity_frame_ = m == Mat3::identity();
  if (!identity_frame_) to_frame_ = sh::ivanic_ruedenberg(m, lmax);

  // group_tables' layout, zero-padded to whole groups.
  const int units = units_of(width).count;
  const int groups = (units + kGroup - 1) / kGroup;
  tables_.assign(static_cast<std::size_t>(groups) * static_cast<std::size_t>(2 * lmax * kGroup), 0.0);
  const long w = width;
  for (int j = 0; j < units; ++j) {
    double* group = tables_.data() + static_cast<std::ptrdiff_t>(j / kGroup) * (2 * lmax * kGroup);
    for (int mm = 1; mm <= lmax; ++mm) {
      // Unit j's first texel: m lon_j = pi n / W with n = m (W - 2j - 1), reduced to (-W, W].
      long n = (static_cast<long>(mm) * (w - 2 * j - 1)) % (2 * w);
      if (n > w) n -= 2 * w;
      const CosSin cs = cos_sin_pi_ratio(n, w);
      group[(2 * mm - 2) * kGroup + j % kGroup] = cs.c;
      group[(2 * mm - 1) * kGroup + j % kGroup] = cs.s;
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
                               Scratch& s, std::span<const float> next, RgbLayout layout) const {
  const Row row{y, rgb, out, next};
  add_rows({&row, 1}, s, layout);
}

void LatLongRowKernel::add_rows(std::span<const Row> rows, Scratch& s, RgbLayout layout) const {
  const auto kc = static_cast<std::size_t>(2 * lmax_ + 1);
  const std::size_t row_sums = 3 * kc * kLanes;
  s.stage.resize(static_cast<std::size_t>(kCombos * 3 * kGroup));
  s.sums.resize(2 * row_sums);
  s.legendre.resize(static_cast<std::size_t>(sh::num_coeffs(lmax_)));
  for (std::size_t first = 0; first < rows.size(); first += 2) {
    const std::size_t count = std::min<std::size_t>(2, rows.size() - first);
    UnitArgs args{static_cast<int>(count), layout, {}, {}, {}, width_, lmax_, tables_.data(),
                  s.stage.data()};
    for (std::size_t r = 0; r < count; ++r) {
      const Row& row = rows[first + r];
      args.rgb[r] = row.rgb.data();
      args.next[r] = row.next.empty() ? nullptr : row.next.data();
      args.sums[r] = s.sums.data() + r * row_sums;
    }
    loop_(args);
    for (std::size_t r = 0; r < count; ++r) {
      finish_row(rows[first + r].y, {args.sums[r], row_sums}, rows[first + r].out, s);
    }
  }
}

void LatLongRowKernel::finish_row(int y, std::span<const double> sums, std::span<double> out,
                                  Scratch& s) const {
  const auto kc = static_cast<std::size_t>(2 * lmax_ + 1);
  // S_k,c: the 8 partial sums added in a fixed tree.
  double sum[3 * (2 * kMaxRowKernelLmax + 1)];
  for (std::size_t q = 0; q < 3 * kc; ++q) {
    const double* p = sums.data() + q * kLanes;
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
