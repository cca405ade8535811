// SPDX-License-Identifier: MIT
// The multi-direction evaluation of sh/evaluate.h, compiled once per instruction set
// (core/isa_builds.inc) with the vectors of core/lanes8.inc: 8 directions of one DirKind
// side by side, each lane performing exactly the double operations of Basis::eval_recurrence
// and of the one-direction evaluate (no fused multiply-adds), so every build gives the
// bits of the one-direction path.
//
// Work order: the recurrence runs row by row (l outer, m inner, from m = l down to 0), each
// column m keeping its two latest values, its exponent and its azimuth factors in the
// state (O(lmax) per lane). The sum takes each row in index order: the sine parts
// (m = l .. 1) as the values come out, then m = 0, then the cosine parts (m = 1 .. l) from
// a row buffer, c_i Y_i added one at a time in ascending i per channel, as evaluate does.

using LaneVec = V8;
constexpr int kLaneCount = 8;
[[gnu::always_inline]] inline V8 lv_splat(double x) noexcept { return splat8(x); }
#include "sh/basis_steps.inc"

// Per order m, kUnits vectors of state: the column's values (prev, curr; for the split
// kind also d_prev, d_curr), fc, fs, and the exponent's s1, s2.
constexpr std::size_t kUnits = 8;
constexpr std::size_t kStride = kUnits * kLaneCount;
enum : std::size_t { kPrev = 0, kCurr = 1, kFc = 2, kFs = 3, kS1 = 4, kS2 = 5, kDPrev = 6, kDCurr = 7 };

struct Work {
  explicit Work(int lmax, int channels)
      : state(static_cast<std::size_t>(lmax + 1) * kStride),
        exps(static_cast<std::size_t>(lmax + 1) * kLaneCount), zero(static_cast<std::size_t>(lmax + 1)),
        row(static_cast<std::size_t>(lmax + 1) * kLaneCount),
        acc(static_cast<std::size_t>(channels) * kLaneCount) {}
  std::vector<double> state;
  std::vector<int> exps;
  std::vector<unsigned char> zero;  // Exponent::zero per order
  std::vector<double> row;          // the cosine parts of the current row
  std::vector<double> acc;          // the sums, channel-major, kLaneCount each
};

// Work's arrays as plain pointers, copied into the kernel's locals: load8 and store8 go
// through memcpy, which may alias anything reachable from memory, but not these.
struct View {
  double* state;
  int* exps;
  unsigned char* zero;
  double* row;
};
inline View view_of(Work& w) noexcept { return {w.state.data(), w.exps.data(), w.zero.data(), w.row.data()}; }

[[gnu::always_inline]] inline const double* unit(const double* st, std::size_t u) noexcept {
  return st + u * kLaneCount;
}
[[gnu::always_inline]] inline double* unit(double* st, std::size_t u) noexcept { return st + u * kLaneCount; }

template <DirKind K>
[[gnu::always_inline]] inline Column<K> load_column(const double* st) noexcept {
  if constexpr (K == DirKind::split) {
    return {load8(unit(st, kPrev)), load8(unit(st, kCurr)), load8(unit(st, kDPrev)), load8(unit(st, kDCurr))};
  } else {
    return {load8(unit(st, kPrev)), load8(unit(st, kCurr))};
  }
}
template <DirKind K>
[[gnu::always_inline]] inline void store_column(double* st, const Column<K>& c) noexcept {
  if constexpr (K == DirKind::split) {
    store8(unit(st, kPrev), c.q_prev);
    store8(unit(st, kCurr), c.q_curr);
    store8(unit(st, kDPrev), c.d_prev);
    store8(unit(st, kDCurr), c.d_curr);
  } else {
    store8(unit(st, kPrev), c.prev);
    store8(unit(st, kCurr), c.curr);
  }
}

inline Exponent load_exponent(View w, std::size_t m) noexcept {
  Exponent e;
  const double* st = w.state + m * kStride;
  for (int j = 0; j < kLaneCount; ++j) e.e[j] = w.exps[m * kLaneCount + static_cast<std::size_t>(j)];
  e.s1 = load8(unit(st, kS1));
  e.s2 = load8(unit(st, kS2));
  e.zero = w.zero[m] != 0;
  return e;
}
inline void store_exponent(View w, std::size_t m, const Exponent& e) noexcept {
  double* st = w.state + m * kStride;
  for (int j = 0; j < kLaneCount; ++j) w.exps[m * kLaneCount + static_cast<std::size_t>(j)] = e.e[j];
  store8(unit(st, kS1), e.s1);
  store8(unit(st, kS2), e.s2);
  w.zero[m] = e.zero ? 1 : 0;
}

// After a step of a column with scaled lanes whose value may have grown past 2^600
// (any_above): Exponent::check on the stored column and exponent. Out of line and rare.
template <DirKind K>
[[gnu::noinline]] void check_stored(View w, std::size_t m) noexcept {
  double* st = w.state + m * kStride;
  Column<K> c = load_column<K>(st);
  Exponent e = load_exponent(w, m);
  e.check(c);
  store_exponent(w, m, e);
  store_column(st, c);
}

// Exponent::apply of a stored column's current value, the test first.
template <DirKind K>
[[gnu::always_inline]] inline V8 stored_value(View w, std::size_t m, double* st, Column<K>& c) noexcept {
  if (w.zero[m]) return c.value();
  if (any_above(c.head(), kScaleUp)) {
    check_stored<K>(w, m);
    c = load_column<K>(st);
  }
  return (c.value() * load8(unit(st, kS1))) * load8(unit(st, kS2));
}

// Sums c(i, ch) Y_i, C channels in registers (C = 0: any count, in w.acc); finish()
// leaves them in w.acc.
template <int C>
struct DotSink {
  double* row;
  double* sums;  // Work::acc
  const double* coeffs;
  int channels;
  V8 acc[static_cast<std::size_t>(C > 0 ? C : 1)];

  DotSink(Work& w, const double* c, int n) noexcept
      : row(w.row.data()), sums(w.acc.data()), coeffs(c), channels(n) {
    for (V8& a : acc) a = splat8(0.0);
    std::fill(w.acc.begin(), w.acc.end(), 0.0);
  }
  [[gnu::always_inline]] void add(std::size_t i, const V8& y) noexcept {
    if constexpr (C > 0) {
      const double* k = coeffs + i * static_cast<std::size_t>(C);
      SHBAKE_UNROLL for (int ch = 0; ch < C; ++ch) acc[ch] = acc[ch] + k[ch] * y;
    } else {
      const double* k = coeffs + i * static_cast<std::size_t>(channels);
      for (int ch = 0; ch < channels; ++ch) {
        double* a = sums + static_cast<std::size_t>(ch) * kLaneCount;
        store8(a, load8(a) + k[ch] * y);
      }
    }
  }
  void finish() noexcept {
    if constexpr (C > 0) {
      for (int ch = 0; ch < C; ++ch) store8(sums + static_cast<std::size_t>(ch) * kLaneCount, acc[ch]);
    }
  }
  [[gnu::always_inline]] void value(int l, int m, const V8& y_sin, const V8& y_cos) noexcept {
    const std::size_t centre = static_cast<std::size_t>(l) * static_cast<std::size_t>(l + 1);
    const auto um = static_cast<std::size_t>(m);
    if (m == 0) {
      add(centre, y_cos);
      return;
    }
    add(centre - um, y_sin);
    store8(row + um * kLaneCount, y_cos);
  }
  [[gnu::always_inline]] void end_row(int l) noexcept {
    const std::size_t centre = static_cast<std::size_t>(l) * static_cast<std::size_t>(l + 1);
    for (int m = 1; m <= l; ++m) {
      const auto um = static_cast<std::size_t>(m);
      add(centre + um, load8(row + um * kLaneCount));
    }
  }
};

// Column m = l: the seed P̄_ll.
template <DirKind K, class Sink>
[[gnu::always_inline]] inline void seed_column(View w, int l, const Seeds& seeds, Sink& sink) noexcept {
  const auto ul = static_cast<std::size_t>(l);
  double* st = w.state + ul * kStride;
  const V8 fc = seeds.fc(l), fs = seeds.fs();
  store8(unit(st, kFc), fc);
  store8(unit(st, kFs), fs);
  Exponent e{};
  e.reset(seeds.exp);
  store_exponent(w, ul, e);
  Column<K> c{};
  c.seed(seeds.pmm);
  store_column(st, c);
  const V8 v = e.apply(seeds.pmm);
  sink.value(l, l, v * fs, v * fc);
}

// Column m = l - 1: P̄_l,l-1 = sqrt(2m+3) z P̄_mm.
template <DirKind K, class Sink>
[[gnu::always_inline]] inline void start_column(View w, int l, double first, const Geometry& g, Sink& sink) noexcept {
  const auto um = static_cast<std::size_t>(l - 1);
  double* st = w.state + um * kStride;
  Column<K> c = load_column<K>(st);
  c.start(first, g);
  store_column(st, c);
  const V8 v = w.zero[um] ? c.value() : load_exponent(w, um).apply(c.value());
  sink.value(l, l - 1, v * load8(unit(st, kFs)), v * load8(unit(st, kFc)));
}

// Columns m = l - 2 .. 0 of row l: one step each.
template <DirKind K, class Sink>
[[gnu::always_inline]] inline void step_columns(View w, int l, const double* a, const double* b, const Geometry& g,
                                                Sink& sink) noexcept {
  for (int m = l - 2; m >= 0; --m) {
    const auto um = static_cast<std::size_t>(m);
    double* st = w.state + um * kStride;
    Column<K> c = load_column<K>(st);
    c.step(a[um], b[um], g);
    store_column(st, c);
    const V8 v = stored_value<K>(w, um, st, c);
    sink.value(l, m, v * load8(unit(st, kFs)), v * load8(unit(st, kFc)));
  }
}

template <DirKind K, class Sink>
[[gnu::always_inline]] inline void rows(const Basis::Factors& f, int lmax, const Geometry& g, View w, Sink& sink) noexcept {
  Seeds seeds;
  for (int l = 0; l <= lmax; ++l) {
    const auto ul = static_cast<std::size_t>(l);
    if (l > 0) seeds.advance(f.seed[ul], g);
    seed_column<K>(w, l, seeds, sink);
    if (l >= 1) start_column<K>(w, l, f.first[ul - 1], g, sink);
    const std::size_t row = ul * (ul + 1) / 2;  // a_lm, b_lm of row l at row + m
    step_columns<K>(w, l, f.a + row, f.b + row, g, sink);
    sink.end_row(l);
  }
}

template <DirKind K, int C>
void run_block(const Basis::Factors& f, int lmax, const Geometry& g, Work& w, const double* coeffs,
               int channels) noexcept {
  DotSink<C> sink(w, coeffs, channels);
  rows<K>(f, lmax, g, view_of(w), sink);
  sink.finish();
}

template <DirKind K>
void run_block(const Basis::Factors& f, int lmax, const Geometry& g, Work& w, const double* coeffs,
               int channels) noexcept {
  if (channels == 1) {
    run_block<K, 1>(f, lmax, g, w, coeffs, channels);
  } else if (channels == 3) {
    run_block<K, 3>(f, lmax, g, w, coeffs, channels);
  } else {
    run_block<K, 0>(f, lmax, g, w, coeffs, channels);
  }
}

// dirs: blocks of kLaneCount directions of one kind; out[k * channels + ch].
void evaluate_blocks(const Basis::Factors& f, int lmax, DirKind kind, std::span<const Vec3> dirs,
                     const double* coeffs, int channels, std::span<double> out) {
  Work w(lmax, channels);
  const auto uc = static_cast<std::size_t>(channels);
  for (std::size_t k0 = 0; k0 + kLaneCount <= dirs.size(); k0 += kLaneCount) {
    const Geometry g = geometry_of(dirs.data() + k0);
    switch (kind) {
      case DirKind::plain: run_block<DirKind::plain>(f, lmax, g, w, coeffs, channels); break;
      case DirKind::polar: run_block<DirKind::polar>(f, lmax, g, w, coeffs, channels); break;
      case DirKind::split: run_block<DirKind::split>(f, lmax, g, w, coeffs, channels); break;
    }
    for (std::size_t j = 0; j < kLaneCount; ++j) {
      for (std::size_t ch = 0; ch < uc; ++ch) out[(k0 + j) * uc + ch] = w.acc[ch * kLaneCount + j];
    }
  }
}
