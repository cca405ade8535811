// SPDX-License-Identifier: MIT
// Y = D(Ry(90)) or Y^T on one band (sh/rotation_banded.h), compiled once per instruction
// set (core/isa_builds.inc) with the vectors of core/lanes8.inc. Every copy performs the
// same IEEE double operations in the same order (element-wise vector operations, the dot
// products' fused multiply-adds as fma8, rounded once in every build, lane sums in a fixed
// tree), so all give the same bits.
//
// Columns n are stored split by parity (even n first, then odd, each run padded with zero
// columns to a multiple of 16), so that the cos row m (columns n = l + m mod 2) and the sin
// row m (the other parity) are contiguous runs. Columns are independent in the recurrence,
// so the band is worked through in blocks of kColumnBlock columns, all rows m = l .. 0 per
// block, the block's rows and inputs staying in L1; each row's two dot products receive the
// blocks of their run in ascending order.

constexpr std::size_t kColumnBlock = 256;

// Row m from rows m+1 (cur) and m+2 (prev): new_i = (a two_n_i) cur_i - b prev_i with one
// rounding for the product with cur_i and the difference, into prev, for i in [0, n) (n a
// multiple of 16); with NC > 0, also out_c += sum_i new_i x_c,i for the channels
// x_c = x + c stride, by lanes: two sums per channel (columns i mod 16 < 8 and >= 8, so
// that two additions are in flight), added before the lane tree. One pass, so that each
// new value is used while in a register.
template <std::size_t NC>
[[gnu::always_inline]] inline void advance(double a, double b, const double* two_n, const double* cur, double* prev,
                                           std::size_t n, const double* x, std::size_t stride, double* out) noexcept {
  V8 lo[NC ? NC : 1], hi[NC ? NC : 1];
  SHBAKE_UNROLL for (std::size_t c = 0; c < NC; ++c) lo[c] = hi[c] = splat8(0.0);
  for (std::size_t i = 0; i < n; i += 16) {
    const V8 v0 = fma8(a * load8(two_n + i), load8(cur + i), -(b * load8(prev + i)));
    const V8 v1 = fma8(a * load8(two_n + i + 8), load8(cur + i + 8), -(b * load8(prev + i + 8)));
    store8(prev + i, v0);
    store8(prev + i + 8, v1);
    SHBAKE_UNROLL for (std::size_t c = 0; c < NC; ++c) {
      lo[c] = fma8(v0, load8(x + c * stride + i), lo[c]);
      hi[c] = fma8(v1, load8(x + c * stride + i + 8), hi[c]);
    }
  }
  SHBAKE_UNROLL for (std::size_t c = 0; c < NC; ++c) out[c] += lane_sum(lo[c] + hi[c]);
}

// out_c += sum_i v_i x_c,i as above, without a step (the first row, and channels beyond
// the fused ones).
template <std::size_t NC>
[[gnu::always_inline]] inline void dots(const double* v, const double* x, std::size_t stride, std::size_t n,
                                        double* out) noexcept {
  V8 lo[NC], hi[NC];
  SHBAKE_UNROLL for (std::size_t c = 0; c < NC; ++c) lo[c] = hi[c] = splat8(0.0);
  for (std::size_t i = 0; i < n; i += 16) {
    const V8 v0 = load8(v + i), v1 = load8(v + i + 8);
    SHBAKE_UNROLL for (std::size_t c = 0; c < NC; ++c) {
      lo[c] = fma8(v0, load8(x + c * stride + i), lo[c]);
      hi[c] = fma8(v1, load8(x + c * stride + i + 8), hi[c]);
    }
  }
  SHBAKE_UNROLL for (std::size_t c = 0; c < NC; ++c) out[c] += lane_sum(lo[c] + hi[c]);
}

constexpr double kInvSqrt2 = 0.707106781186547524400844362104849039;

// One band's working arrays, columns at pos(col) (even columns first, then odd, each run
// padded to a multiple of 16): the recurrence's rows (cur, prev) seeded with the mantissas
// of Delta^l_l,n, their exponents (exps), 2n, the inputs of the cos rows (orig x) and sin
// rows (orig y) and the same scaled by 2^exps (xs, ys), and the rows' dot products (gc, gs).
struct Band {
  int l = 0;
  std::size_t nc = 0, n = 0, pe = 0, cols = 0;
  std::vector<double> two_n, rows, xs, ys, orig, gc, gs;
  std::vector<int> exps;
  std::vector<std::size_t> small;  // columns of a block still far below the double range

  std::size_t pos(int col) const noexcept {
    return col % 2 == 0 ? static_cast<std::size_t>(col / 2) : pe + static_cast<std::size_t>(col / 2);
  }
  void scale_inputs(std::size_t p) {
    for (std::size_t c = 0; c < nc; ++c) {
      xs[c * cols + p] = std::ldexp(orig[c * cols + p], exps[p]);
      ys[c * cols + p] = std::ldexp(orig[(nc + c) * cols + p], exps[p]);
    }
  }
};

Band load_band(int l, const long double* seed, std::size_t nc, const double* block) {
  Band w;
  w.l = l;
  w.nc = nc;
  w.n = static_cast<std::size_t>(l) + 1;
  const std::size_t ne = (w.n + 1) / 2, no = w.n / 2;  // even and odd columns
  const std::size_t pe = (ne + 15) / 16 * 16, po = (no + 15) / 16 * 16, cols = pe + po;
  w.pe = pe;
  w.cols = cols;
  w.two_n.assign(cols, 0.0);
  w.rows.assign(2 * cols, 0.0);
  w.xs.assign(nc * cols, 0.0);
  w.ys.assign(nc * cols, 0.0);
  w.orig.assign(2 * nc * cols, 0.0);
  w.gc.assign(w.n * nc, 0.0);
  w.gs.assign(w.n * nc, 0.0);
  w.exps.assign(cols, 0);
  for (int col = 0; col <= l; ++col) {
    const std::size_t p = w.pos(col);
    w.two_n[p] = 2.0 * col;
    int e = 0;
    w.rows[p] = static_cast<double>(std::frexp(seed[col], &e));
    w.exps[p] = e;
    for (std::size_t c = 0; c < nc; ++c) {
      const double x = block[static_cast<std::size_t>(l + col) * nc + c];
      w.orig[c * cols + p] = col == 0 ? x * kInvSqrt2 : x;
      w.orig[(nc + c) * cols + p] = col == 0 ? 0.0 : block[static_cast<std::size_t>(l - col) * nc + c];
    }
  }
  for (std::size_t p = 0; p < cols; ++p) w.scale_inputs(p);
  return w;
}

// Rows m = l .. 0 of the columns [b0, b1) (within one run), their dot products added to
// gc and gs.
void run_block(Band& w, std::size_t b0, std::size_t b1) {
  const int l = w.l;
  const std::size_t nc = w.nc, cols = w.cols;
  const double big = std::ldexp(1.0, 600), down = std::ldexp(1.0, -600);
  const bool even_run = b0 < w.pe;
  double* cur = w.rows.data();
  double* prev = w.rows.data() + cols;
  w.small.clear();
  for (std::size_t p = b0; p < b1; ++p) {
    if (w.exps[p] < -900) w.small.push_back(p);
  }
  for (int m = l; m >= 0; --m) {
    // Row m of this block: cos row when its run has the parity l + m, else sin row (none
    // at m = 0).
    const bool cos_row = even_run == ((l + m) % 2 == 0);
    const bool used = cos_row || m > 0;
    const double* x = (cos_row ? w.xs.data() : w.ys.data()) + b0;
    double* out = (cos_row ? w.gc.data() : w.gs.data()) + static_cast<std::size_t>(m) * nc;
    if (m < l) {
      const double q = static_cast<double>(l - m) * static_cast<double>(l + m + 1);
      const double a = 1.0 / std::sqrt(q);
      const double b = m + 2 <= l ? std::sqrt(static_cast<double>(l - m - 1) * static_cast<double>(l + m + 2) / q) : 0.0;
      if (used && nc == 3) {
        advance<3>(a, b, w.two_n.data() + b0, cur + b0, prev + b0, b1 - b0, x, cols, out);
      } else {
        advance<0>(a, b, w.two_n.data() + b0, cur + b0, prev + b0, b1 - b0, x, cols, out);
      }
      std::swap(cur, prev);
    }
    if (used && (nc != 3 || m == l)) {
      for (std::size_t c = 0; c < nc; ++c) dots<1>(cur + b0, x + c * cols, cols, b1 - b0, out + c);
    }
    if ((l - m) % 16 == 0 && !w.small.empty()) {
      std::size_t kept = 0;
      for (const std::size_t p : w.small) {
        if (std::fabs(cur[p]) > big || std::fabs(prev[p]) > big) {
          cur[p] *= down;
          prev[p] *= down;
          w.exps[p] += 600;
          w.scale_inputs(p);
        }
        if (w.exps[p] < -900) w.small[kept++] = p;
      }
      w.small.resize(kept);
    }
  }
}

// block (2l+1 rows of nc values, row m + l) <- Y block or Y^T block, in place. `seed`
// holds Delta^l_l,n, n = 0..l.
void band_y(int l, const long double* seed, bool transpose, std::size_t nc, double* block) {
  Band w = load_band(l, seed, nc, block);
  std::vector<std::pair<std::size_t, std::size_t>> blocks;  // [b0, b1), tiling each run
  for (std::size_t b0 = 0; b0 < w.pe; b0 += kColumnBlock) blocks.emplace_back(b0, std::min(b0 + kColumnBlock, w.pe));
  for (std::size_t b0 = w.pe; b0 < w.cols; b0 += kColumnBlock) {
    blocks.emplace_back(b0, std::min(b0 + kColumnBlock, w.cols));
  }
  for (const auto& [b0, b1] : blocks) run_block(w, b0, b1);
  const double sign = l % 2 ? -1.0 : 1.0;
  const double cos_scale = transpose ? 2.0 : 2.0 * sign;
  const double sin_scale = transpose ? 2.0 : -2.0 * sign;
  for (std::size_t m = 0; m < w.n; ++m) {
    for (std::size_t c = 0; c < nc; ++c) {
      const double g = cos_scale * w.gc[m * nc + c];
      block[(static_cast<std::size_t>(l) + m) * nc + c] = m == 0 ? g * kInvSqrt2 : g;
      if (m > 0) block[(static_cast<std::size_t>(l) - m) * nc + c] = sin_scale * w.gs[m * nc + c];
    }
  }
}
