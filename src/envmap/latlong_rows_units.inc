// SPDX-License-Identifier: MIT
// The unit loop of the lat-long row kernel (latlong_rows.h), included by latlong_rows.cpp
// once per instruction set, each time in its own namespace and under its own
// `#pragma GCC target`, with SHBAKE_UNITS_ISA = 0 (baseline), 1 (AVX2 + FMA) or 2
// (AVX-512F + VL). Every copy performs the same IEEE double operations on the same lanes
// in the same order; only the instructions that carry them out differ.
//
// Work order (latlong_rows.cpp has the unit layout and the tables): the units of a row go
// in blocks of kBlock groups of 16 units; each block is summed one channel at a time, so
// that a channel's 2 L + 1 accumulators stay in registers (those of three channels at
// lmax 4 would not fit), while the block's tables, read from L2 for the first channel,
// are in L1 for the next two (and so are its texels when they are interleaved; planar rows
// give each channel its own texels). Each of the 8 partial sums (lanes) of a
// term receives its units (those u with u mod 8 = lane) in increasing order.

// Vectors of kN doubles, the width of the instruction set: the 8 partial sums (lanes) of a
// term are handled kN at a time, in kLanes / kN slices, so that one channel's
// accumulators fit in the registers of each build (AVX2: 16 of 4 doubles; SSE2: 16 of 2).
#if SHBAKE_UNITS_ISA == 2
constexpr int kN = 8;
typedef double VD __attribute__((vector_size(64)));
typedef float VF __attribute__((vector_size(32)));
#elif SHBAKE_UNITS_ISA == 1
constexpr int kN = 4;
typedef double VD __attribute__((vector_size(32)));
typedef float VF __attribute__((vector_size(16)));
#else
constexpr int kN = 2;
typedef double VD __attribute__((vector_size(16)));
#endif
constexpr int kSlices = kLanes / kN;

// acc = x * y + acc rounded once (a fused multiply-add) on every lane: the AVX copies
// with their FMA instructions, the baseline with std::fma (correctly rounded everywhere,
// the hardware instruction where the CPU has one), so all copies give the same bits.
// Against a separate multiply and add: one instruction instead of two in the loop's
// busiest part, and one rounding fewer. The cost is in the baseline build on x86-64,
// where SSE2 has no fused multiply-add: there std::fma is a call into libm and the loop
// runs about 7 times slower (61 against 433 Mtexel/s at lmax 4); it is picked only on
// CPUs without AVX2 and FMA (x86 from before 2013). AArch64 has the instruction.
[[gnu::always_inline]] inline void fma_unit(const VD& x, const VD& y, VD& acc) noexcept {
#if SHBAKE_UNITS_ISA == 2
  acc = _mm512_fmadd_pd(x, y, acc);
#elif SHBAKE_UNITS_ISA == 1
  acc = _mm256_fmadd_pd(x, y, acc);
#else
  acc = VD{std::fma(x[0], y[0], acc[0]), std::fma(x[1], y[1], acc[1])};
#endif
}

// The same for the 8 lanes of the staged tail.
[[gnu::always_inline]] inline void fma_lanes(const V8d& x, const V8d& y, V8d& acc) noexcept {
#if SHBAKE_UNITS_ISA == 2
  acc = _mm512_fmadd_pd(x, y, acc);
#else
  for (int j = 0; j < kLanes; ++j) acc[j] = std::fma(x[j], y[j], acc[j]);
#endif
}

// Where lane j of channel CH of kN texels (3 kN floats y0, y1, y2 of kN each) comes
// from: float e = 3 j + CH, or 3 (kN - 1 - j) + CH if reversed. A first shuffle picks
// the floats of y0 and y1 (e < 2 kN), a second the rest from y2 (AVX2; the AVX-512 build
// picks all from y0 y1 and y2 in one).
constexpr int lane_float(int j, int ch, bool reversed) noexcept {
  return 3 * (reversed ? kN - 1 - j : j) + ch;
}
constexpr int pick01(int j, int ch, bool reversed) noexcept {
  return lane_float(j, ch, reversed) < 2 * kN ? lane_float(j, ch, reversed) : 0;
}
constexpr int pick2(int j, int ch, bool reversed) noexcept {
  return lane_float(j, ch, reversed) < 2 * kN ? j : kN + lane_float(j, ch, reversed) - 2 * kN;
}

#if SHBAKE_UNITS_ISA != 0
// Channel CH of the kN interleaved texels at p, lane j holding texel j (or kN - 1 - j).
template <int CH, bool Reversed, int... J>
[[gnu::always_inline]] inline void load_interleaved(const float* p, VF& r) noexcept {
#if SHBAKE_UNITS_ISA == 2
  // One two-source permute of 16 + 8 floats (vpermt2ps on zmm) instead of two on ymm:
  // 10 to 14% more throughput at lmax 4 from L2 (one thread, and two processes), the same
  // within noise at lmax 0 to 3. The upper half of the widened y2 is never picked.
  typedef float VF16 __attribute__((vector_size(64)));
  VF16 y01;
  VF y2;
  std::memcpy(&y01, p, sizeof y01);
  std::memcpy(&y2, p + 2 * kN, sizeof y2);
  const VF16 y2w = __builtin_shufflevector(y2, y2, 0, 1, 2, 3, 4, 5, 6, 7, -1, -1, -1, -1, -1, -1, -1, -1);
  const VF16 r16 = __builtin_shufflevector(y01, y2w, lane_float(J, CH, Reversed)..., (J - J - 1)...);
  r = __builtin_shufflevector(r16, r16, J...);
#else
  VF y0, y1, y2;
  std::memcpy(&y0, p, sizeof y0);
  std::memcpy(&y1, p + kN, sizeof y1);
  std::memcpy(&y2, p + 2 * kN, sizeof y2);
  const VF t = __builtin_shufflevector(y0, y1, pick01(J, CH, Reversed)...);
  r = __builtin_shufflevector(t, y2, pick2(J, CH, Reversed)...);
#endif
}
#endif

// Channel CH of the kN texels at p as doubles (exact), lane j holding texel j, or texel
// kN - 1 - j if Reversed. Interleaved (P false): p points at the first texel's R, G, B.
// Planar rows (P true): p points at the first texel's value of channel CH, the kN values
// contiguous, so one load and, for the reversed streams, one permute.
template <int CH, bool Reversed, bool P, int... J>
[[gnu::always_inline]] inline void load_texels(const float* p, VD* out,
                                               std::integer_sequence<int, J...>) noexcept {
#if SHBAKE_UNITS_ISA == 0
  if constexpr (P) {
    *out = VD{static_cast<double>(p[Reversed ? kN - 1 - J : J])...};
  } else {
    *out = VD{static_cast<double>(p[lane_float(J, CH, Reversed)])...};
  }
#else
  VF r;
  if constexpr (P) {
    VF v;
    std::memcpy(&v, p, sizeof v);
    if constexpr (Reversed) {
      r = __builtin_shufflevector(v, v, (kN - 1 - J)...);
    } else {
      r = v;
    }
  } else {
    load_interleaved<CH, Reversed, J...>(p, r);
  }
#if SHBAKE_UNITS_ISA == 2
  // The builtin behind _mm512_cvtps_pd with a defined pass-through operand (the
  // intrinsic's undefined one trips -Wmaybe-uninitialized in GCC 12); GCC 12 lowers the
  // generic __builtin_convertvector of 8 lanes to four 128-bit conversions here.
  // All 8 lanes: the mask parameter is a char in GCC's builtin, an unsigned char in Clang's.
#ifdef __clang__
  constexpr unsigned char kAllLanes = 0xFF;
#else
  constexpr char kAllLanes = -1;
#endif
  *out = __builtin_ia32_cvtps2pd512_mask(r, VD{}, kAllLanes, _MM_FROUND_CUR_DIRECTION);
#else
  *out = __builtin_convertvector(r, VD);
#endif
#endif
}
template <int CH, bool Reversed, bool P>
[[gnu::always_inline]] inline void load_texels(const float* p, VD* out) noexcept {
  load_texels<CH, Reversed, P>(p, out, std::make_integer_sequence<int, kN>{});
}

// Stages unit u (any unit, including those with absent texels, and padding past the end).
inline void stage_unit(const float* rgb, RgbLayout layout, int width, const Units& units, int u,
                       double* stage, int i) noexcept {
  const auto w = static_cast<std::size_t>(width);
  const auto at = [&](int x, int ch) {
    return static_cast<double>(rgb[rgb_offset(layout, w, static_cast<std::size_t>(x),
                                              static_cast<std::size_t>(ch))]);
  };
  for (int ch = 0; ch < 3; ++ch) {
    double a = 0.0, b = 0.0, c = 0.0, d = 0.0;
    if (u < units.count) {
      a = at(u, ch);
      if (u < width / 2) b = at(width - 1 - u, ch);
      const int h = width / 2;
      if (units.quads && u < h / 2) {
        c = at(h - 1 - u, ch);
        d = at(h + u, ch);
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
// (k, channel) at (3 k + channel) * kLanes, with k = 0, 2m-1 (cos), 2m (sin); tables as
// group_tables gives them.
template <int L>
[[gnu::always_inline]] inline void accumulate_staged(const double* stage, int padded,
                                                     const double* tables, double* sums) noexcept {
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
      std::memcpy(&tc, tables + (2 * m - 2) * kGroup + i, sizeof tc);
      std::memcpy(&ts, tables + (2 * m - 1) * kGroup + i, sizeof ts);
      const int odd = m % 2;
#pragma GCC unroll 3
      for (int ch = 0; ch < 3; ++ch) {
        fma_lanes(in[odd][ch], tc, acc[2 * m - 1][ch]);
        fma_lanes(in[2 + odd][ch], ts, acc[2 * m][ch]);
      }
    }
  }
  std::memcpy(sums, acc, sizeof acc);
}

// One channel of kN units of R rows (a[r], b[r], c[r], d[r] the texels of row r): per
// row the combinations of SHBAKE_UNIT_COMBOS (the staged tail's additions, in the same
// order), then their terms with the tables of these units by fused multiply-adds, each
// table vector loaded once for all R rows. Row r's operations and their order do not
// depend on R. Earlier builds multiplied and added separately and issued some of these
// additions as x * 1 + y on the multiply-add pipes to balance the two; with the products
// fused, plain additions are faster (AVX-512, one thread, 4096x2048 at lmax 4, three runs
// each: 878 to 914 Mtexel/s against 844 to 902 with the additions on the multiply-add
// pipes and 827 to 870 before the products were fused).
template <int L, std::size_t R>
[[gnu::always_inline]] inline void add_terms(const VD (&a)[R], const VD (&b)[R],
                                             const VD (&c)[R], const VD (&d)[R],
                                             const double* tables, VD (&acc)[R][kTerms<L>]) noexcept {
  VD ce[R], co[R], se[R], so[R];
#pragma GCC unroll 2
  for (std::size_t r = 0; r < R; ++r) {
    SHBAKE_UNIT_COMBOS(VD, a[r], b[r], c[r], d[r], e_cos, o_cos, e_sin, o_sin);
    ce[r] = e_cos;
    co[r] = o_cos;
    se[r] = e_sin;
    so[r] = o_sin;
    acc[r][0] += e_cos;
  }
#pragma GCC unroll 8
  for (int m = 1; m <= L; ++m) {
    VD tc, ts;
    std::memcpy(&tc, tables + (2 * m - 2) * kGroup, sizeof tc);
    std::memcpy(&ts, tables + (2 * m - 1) * kGroup, sizeof ts);
#pragma GCC unroll 2
    for (std::size_t r = 0; r < R; ++r) {
      fma_unit(m % 2 ? co[r] : ce[r], tc, acc[r][2 * m - 1]);
      fma_unit(m % 2 ? so[r] : se[r], ts, acc[r][2 * m]);
    }
  }
}

// Channel CH of the groups [g0, g1) (whole groups, all texels present) of rows
// u.rgb[0 .. R), one slice of kN lanes at a time: per group, units g..g+7 and then
// g+8..g+15 go to partials 0..7. Q: quads (even W); otherwise pairs, c = d = 0. Each
// group step also prefetches its part of the next rows' share of this group (see
// fused_groups).
template <int L, int CH, bool Q, bool P, std::size_t R>
[[gnu::always_inline]] inline void channel_block(const UnitArgs& u, int g0, int g1) noexcept {
  const int h = u.width / 2;
  for (int slice = 0; slice < kSlices; ++slice) {
    const int o = slice * kN;  // the slice's first lane
    VD acc[R][kTerms<L>];
    for (std::size_t r = 0; r < R; ++r) {
      for (std::size_t k = 0; k < kTerms<L>; ++k) {
        std::memcpy(&acc[r][k], u.sums[r] + (3 * k + CH) * kLanes + static_cast<std::size_t>(o),
                    sizeof(VD));
      }
    }
    for (int g = g0; g < g1; g += kGroup) {
      // Part CH kSlices + slice of 3 kSlices of each next row's floats [F g, F (g + 16)),
      // F = 12 floats per quad and 6 per pair: over all groups, channels and slices,
      // the whole next row once, spread evenly, one cache line of 16 floats at a time.
      constexpr int kShare = (Q ? 12 : 6) * kGroup, kParts = 3 * kSlices;
      const int part = CH * kSlices + slice;
      for (std::size_t r = 0; r < R; ++r) {
        if (u.next[r] == nullptr) continue;
        const float* next = u.next[r] + (Q ? 12 : 6) * g;
        for (int f = kShare * part / kParts; f < kShare * (part + 1) / kParts; f += 16) {
          __builtin_prefetch(next + f, 0, 1);
        }
      }
      const double* t = group_tables<L>(u.tables, g) + o;
#pragma GCC unroll 2
      for (int half = 0; half < 2; ++half) {
        const int v = g + half * kLanes + o;  // units v .. v + kN - 1
        VD a[R], b[R], c[R], d[R];
        for (std::size_t r = 0; r < R; ++r) {
          // Texel x of the row at base + s x: interleaved, its R, G, B (s = 3); planar
          // rows, its value of channel CH (s = 1).
          constexpr int s = P ? 1 : 3;
          const float* base = P ? u.rgb[r] + CH * u.width : u.rgb[r];
          load_texels<CH, false, P>(base + s * v, &a[r]);
          load_texels<CH, true, P>(base + s * (u.width - kN - v), &b[r]);
          if constexpr (Q) {
            load_texels<CH, true, P>(base + s * (h - kN - v), &c[r]);
            load_texels<CH, false, P>(base + s * (h + v), &d[r]);
          } else {
            c[r] = VD{};
            d[r] = VD{};
          }
        }
        add_terms<L, R>(a, b, c, d, t + half * kLanes, acc);
      }
    }
    for (std::size_t r = 0; r < R; ++r) {
      for (std::size_t k = 0; k < kTerms<L>; ++k) {
        std::memcpy(u.sums[r] + (3 * k + CH) * kLanes + static_cast<std::size_t>(o), &acc[r][k],
                    sizeof(VD));
      }
    }
  }
}

// Units [0, end) in whole groups of R rows, read from the rows and added straight to the
// sums, in blocks of kBlock groups, one channel at a time. While the rows run, the next
// rows (u.next) are prefetched a cache line at a time with a low-locality hint
// (prefetcht2), spread over the whole block loop. Reading a row's four streams (two of
// them descending) from memory overlaps poorly with the arithmetic (measured, one
// thread, 4096-wide rows on AMD Zen 4: a row from memory took 1.8 (lmax 4) to 2.7
// (lmax 0) times as long as the same row from L2 without the prefetch, 1.6 to 2 times
// with it; prefetcht0 or prefetchnta, prefetching every second or fourth line, in bursts
// per block or the current row a few groups ahead were slower, and so were copying the
// row to a buffer in one linear pass first or copying the next row while this one runs).
// Also slower (AVX-512, 4096-wide rows, one and two threads, A/B against this loop in
// one process, round-robin, best of 21, on a loaded machine): pairing each unit u with
// its mirror W/4 - 1 - u when W % 8 == 0 (longitude 3 pi/2 - phi, so one table vector
// serves both and even-m combinations are added before the multiply: a quarter fewer
// products, half the table loads), 27 to 35% more time at lmax 0 to 2 and within -1 to
// +6% at lmax 3 and 4 (3% less from L2 at lmax 4); forming cos and sin of 3 phi and 4 phi
// in registers from the m = 1, 2 tables instead of loading them, 8 to 24% more at lmax 3
// and 4 in the quietest run (mixed in noisier ones). Blocks of 2 groups (kBlock) rather
// than 4 or 8: once the tables were cache-line aligned (core/buffer.h) and the map on huge
// pages, the kernel from memory with two threads ran 15 to 20% faster at lmax 3 and 4
// with blocks of 2 than of 4 (bench_kernel, three runs each, alternating; the same within
// noise at lmax 0 to 2, and 2 to 4% slower from L2 on one thread); blocks of 8 were slower
// still, and blocks of 1 no better than 2. Prefetching the next block's four streams into
// L1 on top (prefetcht0) was no better. Also slower (quiet machine, two runs each):
// taking each block by phases of the interleaved floats instead of by channels (lane j of
// phase K = float 8 K + j of 8 units: the forward texels need no shuffle, the reversed
// two instead of six per channel, a third of the texel loads, the same sums bit for bit)
// with the tables spread to the floats (three times as large, 192 KiB per 4096-wide row
// at lmax 4, read from L2): 8 to 10% less throughput at lmax 2 to 4 (before the tables
// were aligned). Two channels per pass at lmax 3 and 4, each table vector loaded once for
// both: 6% slower at lmax 4 (their accumulators spill), the same at lmax 3. Planar rows
// (P; core/rgb_layout.h): one load per 8 texels and channel and a permute only for the
// two descending streams, instead of a two-source permute per channel. bench_kernel,
// AVX-512, two threads, three runs of each layout alternating: 4096x2048 15 to 39% more
// throughput at lmax 4 and 0 to 45% at lmax 0 to 3; 8192x4096 -3 to +22% (both layouts
// above 59% of the streaming sum there). Deinterleaving a row first would take as many
// permutes as picking the channels does, so the decoders write planar strips for this
// loop (bake/project_map.h).
template <int L, bool Q, bool P, std::size_t R>
[[gnu::always_inline]] inline void fused_groups(const UnitArgs& u, int end) noexcept {
  for (int g0 = 0; g0 < end; g0 += kBlock * kGroup) {
    const int g1 = std::min(end, g0 + kBlock * kGroup);
    channel_block<L, 0, Q, P, R>(u, g0, g1);
    channel_block<L, 1, Q, P, R>(u, g0, g1);
    channel_block<L, 2, Q, P, R>(u, g0, g1);
  }
}

// The unit loop for one lmax and u.rows rows. Two rows go through the vector loop
// together when one channel's accumulators of both rows, their combinations and the
// shuffle indices fit in the registers without spills (AVX-512, 32 registers of 8
// doubles, at lmax <= 2), so that each table vector is loaded once for both rows
// (measured, AVX-512, one and two threads, same run: 11 to 20% less time at lmax 0, 6 to
// 12% at lmax 1, 2 to 9% at lmax 2; at lmax 3 and 4 the pairs spill and were 2 to 10%
// slower).
// Otherwise the rows go one after the other. Either way each row gets the same
// operations in the same order, so the result does not depend on the pairing.
template <int L>
constexpr bool kPairRows = kN == 8 && L <= 2;

template <int L, bool P>
[[gnu::always_inline]] inline void unit_loop(const UnitArgs& u) noexcept {
  for (int r = 0; r < u.rows; ++r) std::fill(u.sums[r], u.sums[r] + 3 * (2 * L + 1) * kLanes, 0.0);
  const Units units = units_of(u.width);
  if (u.rows == 2 && kPairRows<L>) {
    if (units.quads) {
      fused_groups<L, true, P, 2>(u, units.groups);
    } else {
      fused_groups<L, false, P, 2>(u, units.groups);
    }
  } else {
    for (int r = 0; r < u.rows; ++r) {
      UnitArgs one = u;
      one.rgb[0] = u.rgb[r];
      one.next[0] = u.next[r];
      one.sums[0] = u.sums[r];
      if (units.quads) {
        fused_groups<L, true, P, 1>(one, units.groups);
      } else {
        fused_groups<L, false, P, 1>(one, units.groups);
      }
    }
  }
  // The remaining units (fewer than kGroup) of each row, staged zero-padded to the lanes
  // and added.
  const int rest = units.count - units.groups;
  if (rest > 0) {
    const int padded = (rest + kLanes - 1) / kLanes * kLanes;
    for (int r = 0; r < u.rows; ++r) {
      for (int i = 0; i < padded; ++i) {
        stage_unit(u.rgb[r], u.layout, u.width, units, units.groups + i, u.stage, i);
      }
      accumulate_staged<L>(u.stage, padded, group_tables<L>(u.tables, units.groups), u.sums[r]);
    }
  }
}

template <bool P>
void units_of_layout(const UnitArgs& u) noexcept {
  switch (u.lmax) {
    case 0: unit_loop<0, P>(u); break;
    case 1: unit_loop<1, P>(u); break;
    case 2: unit_loop<2, P>(u); break;
    case 3: unit_loop<3, P>(u); break;
    default: unit_loop<4, P>(u); break;
  }
}

void units(const UnitArgs& u) noexcept {
  if (u.layout == RgbLayout::planar_rows) {
    units_of_layout<true>(u);
  } else {
    units_of_layout<false>(u);
  }
}
