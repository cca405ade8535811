// SPDX-License-Identifier: MIT
// The kernel of envmap/ring_legendre.h, compiled once per instruction set
// (core/isa_builds.inc), with the vectors of core/lanes8.inc. Every copy performs the same
// IEEE double operations on the same lanes in the same order (the sums' fused
// multiply-adds written out as fma8, which rounds once in every build; the compiler fuses
// nothing), only the instructions differ.
//
// Work order for one order m: the rings' seeds P̄_mm, then l = m .. lmax in the outer
// loop, four degrees per pass, and the blocks of kRingLanes rings in the inner one, each
// block's two recurrence values in registers through the pass. The chunk's recurrence
// values (two arrays), its z or u and the 12 data arrays of the bin of m (written by
// RingChunk::fill_bin just before) stay in L1; the six block sums of each degree of a
// pass live in registers across the blocks and are reduced once per degree.

static_assert(kRingLanes == 8);

// Block states for the sums: every ring at exponent 0, some, or none.
enum : unsigned char { kAllLive = 0, kSomeLive = 1, kNoneLive = 2 };

struct Work {
  explicit Work(int rings)
      : mant(static_cast<std::size_t>(rings)), pa(static_cast<std::size_t>(rings)),
        pb(static_cast<std::size_t>(rings)), live(static_cast<std::size_t>(rings)),
        seed_exp(static_cast<std::size_t>(rings)), exp(static_cast<std::size_t>(rings)),
        state(static_cast<std::size_t>(rings / kRingLanes)),
        polar(static_cast<std::size_t>(rings / kRingLanes)), bin(12 * static_cast<std::size_t>(rings)) {}
  std::vector<double> mant;    // seed P̄_mm = mant 2^seed_exp
  std::vector<double> pa, pb;  // recurrence values (scaled by 2^-exp)
  std::vector<double> live;    // 1 where exp = 0, else 0
  std::vector<int> seed_exp, exp;
  std::vector<unsigned char> state;  // per block: kAllLive, kSomeLive or kNoneLive
  std::vector<unsigned char> polar;  // per block: z p formed as p - u p
  Buffer<double> bin;  // the current order's data (RingChunk::fill_bin), 64-byte aligned for load8
};

// Block k's state from its rings' exponents.
void set_state(Work& w, std::size_t k) noexcept {
  int alive = 0;
  for (int j = 0; j < kRingLanes; ++j) {
    const std::size_t r = k * kRingLanes + static_cast<std::size_t>(j);
    w.live[r] = w.exp[r] == 0 ? 1.0 : 0.0;
    alive += w.exp[r] == 0 ? 1 : 0;
  }
  w.state[k] = alive == kRingLanes ? kAllLive : (alive == 0 ? kNoneLive : kSomeLive);
}

// The values of a block at two consecutive degrees.
struct Pair {
  V8 now, before;
};

// Scaled rings of block k whose new value exceeds kHigh: both values back to scale by
// 2^600. Out of line and rare (the hot loop tests the block with any_above first).
[[gnu::noinline]] Pair rescale(Work& w, std::size_t k, Pair v) noexcept {
  for (int j = 0; j < kRingLanes; ++j) {
    const std::size_t r = k * kRingLanes + static_cast<std::size_t>(j);
    if (w.exp[r] < 0 && std::fabs(lane(v.now, j)) > kHigh) {
      set_lane(v.now, j, lane(v.now, j) * kDown);
      set_lane(v.before, j, lane(v.before, j) * kDown);
      w.exp[r] += kScaleStep;
    }
  }
  set_state(w, k);
  return v;
}

// The six block sums of one degree (named, not an array, so that GCC keeps them in
// registers): acc_i += p G_i for the block at g.
struct Sums {
  V8 s0, s1, s2, s3, s4, s5;
};
[[gnu::always_inline]] inline void add_block(Sums& a, const V8& p, const double* g, std::size_t n) noexcept {
  a.s0 = fma8(p, load8(g), a.s0);
  a.s1 = fma8(p, load8(g + n), a.s1);
  a.s2 = fma8(p, load8(g + 2 * n), a.s2);
  a.s3 = fma8(p, load8(g + 3 * n), a.s3);
  a.s4 = fma8(p, load8(g + 4 * n), a.s4);
  a.s5 = fma8(p, load8(g + 5 * n), a.s5);
}
[[gnu::always_inline]] inline void add_sums(const Sums& a, double* out) noexcept {
  out[0] += lane_sum(a.s0);
  out[1] += lane_sum(a.s1);
  out[2] += lane_sum(a.s2);
  out[3] += lane_sum(a.s3);
  out[4] += lane_sum(a.s4);
  out[5] += lane_sum(a.s5);
}

// Degree l = m: the seeds themselves.
void seed_degree(const RingChunk& c, const Work& w, int m, std::size_t blocks, const double* g, double* out) noexcept {
  const auto n = static_cast<std::size_t>(c.rings);
  const V8 zero = splat8(0.0);
  Sums acc{zero, zero, zero, zero, zero, zero};
  for (std::size_t k = 0; k < blocks; ++k) {
    if (m >= c.live_until[k]) continue;
    const std::size_t o = k * kRingLanes;
    if (w.state[k] == kAllLive) add_block(acc, load8(w.pb.data() + o), g + o, n);
    if (w.state[k] == kSomeLive) add_block(acc, load8(w.pb.data() + o) * load8(w.live.data() + o), g + o, n);
  }
  add_sums(acc, out);
}

// D consecutive degrees of one block: each step new = alpha_i t(now) - before (the scaled
// recurrence of ring_legendre.h) with t(p) = z p, one multiply and one fused multiply-add,
// or p - u p (kPolar), formed as q - q u with q = alpha_i p; then the block's sums of
// degree i, from G of parity i mod 2 (g0 for even i, g1 for odd). kSlow: the block has
// scaled rings, tested after every step and masked in the sums.
template <int D, bool kPolar, bool kSlow>
[[gnu::always_inline]] inline void block_steps(Work& w, std::size_t k, Pair& v, const V8& zu, const double* alpha,
                                               const double* g0, const double* g1, std::size_t n,
                                               Sums* acc) noexcept {
  SHBAKE_UNROLL for (int i = 0; i < D; ++i) {
    const V8 q = alpha[i] * v.now;
    v = Pair{kPolar ? fma8(-q, zu, q) - v.before : fma8(q, zu, -v.before), v.now};
    const double* g = i % 2 ? g1 : g0;
    if constexpr (kSlow) {
      if (w.state[k] != kAllLive && any_above(v.now, kHigh)) v = rescale(w, k, v);
      if (w.state[k] == kAllLive) add_block(acc[i], v.now, g, n);
      if (w.state[k] == kSomeLive) add_block(acc[i], v.now * load8(w.live.data() + k * kRingLanes), g, n);
    } else {
      add_block(acc[i], v.now, g, n);
    }
  }
}

// A run of blocks from k on that are all live and of one kind (kPolar), the sums in acc:
// the same steps as in degrees() in the same order, in a loop that calls nothing, so that
// the 6 D sums stay in registers. Returns the first block after the run.
template <int D, bool kPolar>
[[gnu::noinline]] std::size_t fast_run(const RingChunk& c, Work& w, int m, std::size_t k, std::size_t blocks,
                                       const double* alpha, const double* g0, const double* g1,
                                       Sums* sums) noexcept {
  const auto n = static_cast<std::size_t>(c.rings);
  Sums acc[static_cast<std::size_t>(D)];
  SHBAKE_UNROLL for (int i = 0; i < D; ++i) acc[i] = sums[i];
  double* pa = w.pa.data();
  double* pb = w.pb.data();
  const double* zu = kPolar ? c.u : c.z;
  for (; k < blocks; ++k) {
    if (m >= c.live_until[k] || w.state[k] != kAllLive || (w.polar[k] != 0) != kPolar) break;
    const std::size_t o = k * kRingLanes;
    Pair v{load8(pb + o), load8(pa + o)};
    block_steps<D, kPolar, false>(w, k, v, load8(zu + o), alpha, g0 + o, g1 + o, n, acc);
    store8(pb + o, v.now);
    store8(pa + o, v.before);
  }
  SHBAKE_UNROLL for (int i = 0; i < D; ++i) sums[i] = acc[i];
  return k;
}

// Degrees l .. l+D-1 for every block (D = 1 or 4, registers permitting), the recurrence
// values in pb (latest) and pa (the one before) on entry and exit; alpha holds the D
// steps' factors, g0 the data of degree l's parity and g1 of the other, out 6 D sums.
template <int D>
[[gnu::always_inline]] inline void degrees(const RingChunk& c, Work& w, int m, std::size_t blocks, const double* alpha,
                                           const double* g0, const double* g1, double* out) noexcept {
  const auto n = static_cast<std::size_t>(c.rings);
  const V8 zero = splat8(0.0);
  Sums acc[static_cast<std::size_t>(D)];
  SHBAKE_UNROLL for (int i = 0; i < D; ++i) acc[i] = Sums{zero, zero, zero, zero, zero, zero};
  double* pa = w.pa.data();
  double* pb = w.pb.data();
  for (std::size_t k = 0; k < blocks; ++k) {
    if (m >= c.live_until[k]) continue;
    const bool polar = w.polar[k] != 0, slow = w.state[k] != kAllLive;
    if (!slow) {
      k = (polar ? fast_run<D, true> : fast_run<D, false>)(c, w, m, k, blocks, alpha, g0, g1, acc) - 1;
      continue;
    }
    const std::size_t o = k * kRingLanes;
    Pair v{load8(pb + o), load8(pa + o)};
    const V8 zu = load8((polar ? c.u : c.z) + o);
    if (polar) block_steps<D, true, true>(w, k, v, zu, alpha, g0 + o, g1 + o, n, acc);
    if (!polar) block_steps<D, false, true>(w, k, v, zu, alpha, g0 + o, g1 + o, n, acc);
    store8(pb + o, v.now);
    store8(pa + o, v.before);
  }
  SHBAKE_UNROLL for (int i = 0; i < D; ++i) add_sums(acc[i], out + 6 * i);
}

void kernel(const LegendreTables& t, const RingChunk& c, int m0, int m1,
            std::span<const int> bin_of_m, std::span<double> out) {
  const int lmax = t.lmax();
  const auto n = static_cast<std::size_t>(c.rings);
  Work w(c.rings);
  for (std::size_t k = 0; k < n / kRingLanes; ++k) {
    bool polar = false;
    for (int j = 0; j < kRingLanes; ++j) polar = polar || c.z[k * kRingLanes + static_cast<std::size_t>(j)] > 0.5;
    w.polar[k] = polar ? 1 : 0;
  }
  for (std::size_t r = 0; r < n; ++r) w.mant[r] = seed_at(t, m0, c.s[r], w.seed_exp[r]);
  for (int m = m0; m < m1; ++m) {
    if (m > m0) {
      const double f = t.seed(m);
      for (std::size_t r = 0; r < n; ++r) {
        w.mant[r] *= f * c.s[r];
        if (w.mant[r] < kLow) {
          w.mant[r] *= kUp;
          w.seed_exp[r] -= kScaleStep;
        }
      }
    }
    for (std::size_t r = 0; r < n; ++r) {
      w.pa[r] = 0.0;
      w.pb[r] = w.mant[r];
      w.exp[r] = w.seed_exp[r];
    }
    for (std::size_t k = 0; k < n / kRingLanes; ++k) set_state(w, k);
    c.fill_bin(bin_of_m[static_cast<std::size_t>(m)], w.bin);
    const double* even = w.bin.data();
    const double* odd = even + 6 * n;
    double* sums = out.data() + t.sums_offset(m);
    // Blocks from the last one live at order m on are skipped by the loop bound (live_until
    // falls from the equator towards the pole), any other dead one inside the loop.
    std::size_t blocks = n / kRingLanes;
    while (blocks > 0 && m >= c.live_until[blocks - 1]) --blocks;
    seed_degree(c, w, m, blocks, even, sums);
    if (m == lmax) continue;
    // l = m + 1: P̄_m+1,m = sqrt(2m+3) t(P̄_mm), the general step with alpha = sqrt(2m+3)
    // (pa is 0; the scale is 1 at l = m and m + 1).
    const double first = t.first(m);
    degrees<1>(c, w, m, blocks, &first, odd, even, sums + 6);
    int l = m + 2;
    for (; l + 3 <= lmax; l += 4) {
      const std::size_t i = static_cast<std::size_t>(l - m - 2);
      degrees<4>(c, w, m, blocks, t.alpha(m) + i, (l - m) % 2 ? odd : even, (l - m) % 2 ? even : odd,
                 sums + 6 * static_cast<std::size_t>(l - m));
    }
    for (; l <= lmax; ++l) {
      const std::size_t i = static_cast<std::size_t>(l - m - 2);
      degrees<1>(c, w, m, blocks, t.alpha(m) + i, (l - m) % 2 ? odd : even, (l - m) % 2 ? even : odd,
                 sums + 6 * static_cast<std::size_t>(l - m));
    }
  }
}
