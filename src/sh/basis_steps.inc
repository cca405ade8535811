// SPDX-License-Identifier: MIT
// The recurrence of sh/basis.h one step at a time: the sectoral seeds, the column steps
// (plain, polar p - u p, or split q + d), the binary exponent a column carries, and the
// azimuth factors. Every function works on LaneVec, kLaneCount directions side by side,
// and each lane performs exactly the double operations Basis::eval_recurrence performs
// for its direction, so every lane count gives the same bits. Shared by
// Basis::eval_recurrence (sh/basis.cpp, LaneVec = double) and the multi-direction
// evaluation (sh/evaluate_rows.inc, LaneVec = core/lanes8.inc's V8).
//
// Include inside a namespace that defines LaneVec, kLaneCount, lv_splat(double),
// lane(v, j), set_lane(v, j, x) and any_above(v, t) (|lane| > t for some lane).

constexpr int kScaleExp = 600;  // scale step 2^600
const double kScaleUp = std::ldexp(1.0, kScaleExp);
const double kScaleDown = std::ldexp(1.0, -kScaleExp);
constexpr double kSqrt2 = 1.41421356237309504880168872420969808;

// What the recurrence needs of kLaneCount directions (sh/basis.cpp explains u and the
// kinds). The block's directions are all of one DirKind.
struct Geometry {
  LaneVec z, z_sign, u, s, cos_phi, sin_phi;
};

inline Geometry geometry_of(const Vec3* dirs) noexcept {
  Geometry g{lv_splat(0.0), lv_splat(0.0), lv_splat(0.0), lv_splat(0.0), lv_splat(0.0), lv_splat(0.0)};
  for (int j = 0; j < kLaneCount; ++j) {
    const Vec3 d = dirs[j];
    const double s = std::hypot(d.x, d.y);
    set_lane(g.z, j, d.z);
    set_lane(g.z_sign, j, d.z < 0.0 ? -1.0 : 1.0);
    set_lane(g.u, j, s * s / (1.0 + std::fabs(d.z)));
    set_lane(g.s, j, s);
    set_lane(g.cos_phi, j, s > 0.0 ? d.x / s : 1.0);
    set_lane(g.sin_phi, j, s > 0.0 ? d.y / s : 0.0);
  }
  return g;
}

// z p as the recurrence forms it: z p, or sign(z) (p - u p) for |z| > 1/2.
template <DirKind K>
[[gnu::always_inline]] inline LaneVec times_z(const LaneVec& p, const Geometry& g) noexcept {
  if constexpr (K == DirKind::plain) {
    return g.z * p;
  } else {
    return g.z_sign * (p - g.u * p);
  }
}

// One column's two latest values (scaled by 2^-e, Exponent): seed(P̄_mm), start() for
// l = m + 1, step() for every later l. The split kind carries p = q + d (basis.cpp).
template <DirKind K>
struct Column {
  LaneVec prev, curr;
  LaneVec value() const noexcept { return curr; }
  LaneVec head() const noexcept { return curr; }  // the value the rescaling tests
  void seed(const LaneVec& pmm) noexcept { curr = pmm; }
  void start(double first, const Geometry& g) noexcept {
    prev = curr;
    curr = first * times_z<K>(curr, g);
  }
  [[gnu::always_inline]] void step(double a, double b, const Geometry& g) noexcept {
    const LaneVec next = a * (times_z<K>(curr, g) - b * prev);
    prev = curr;
    curr = next;
  }
  void scale_down(int j) noexcept {
    set_lane(curr, j, lane(curr, j) * kScaleDown);
    set_lane(prev, j, lane(prev, j) * kScaleDown);
  }
};

template <>
struct Column<DirKind::split> {
  LaneVec q_prev, q_curr, d_prev, d_curr;
  LaneVec value() const noexcept { return q_curr + d_curr; }
  LaneVec head() const noexcept { return q_curr; }
  void seed(const LaneVec& pmm) noexcept {
    q_curr = pmm;
    d_curr = lv_splat(0.0);
  }
  void start(double first, const Geometry& g) noexcept {
    const LaneVec pmm = q_curr;
    q_prev = pmm;
    d_prev = lv_splat(0.0);
    q_curr = first * g.z_sign * pmm;
    d_curr = -first * g.z_sign * g.u * pmm;
  }
  [[gnu::always_inline]] void step(double a, double b, const Geometry& g) noexcept {
    const LaneVec q_next = a * (g.z_sign * q_curr - b * q_prev);
    const LaneVec d_next = a * (g.z_sign * d_curr - b * d_prev - g.z_sign * g.u * (q_curr + d_curr));
    q_prev = q_curr;
    q_curr = q_next;
    d_prev = d_curr;
    d_curr = d_next;
  }
  void scale_down(int j) noexcept {
    set_lane(q_curr, j, lane(q_curr, j) * kScaleDown);
    set_lane(q_prev, j, lane(q_prev, j) * kScaleDown);
    set_lane(d_curr, j, lane(d_curr, j) * kScaleDown);
    set_lane(d_prev, j, lane(d_prev, j) * kScaleDown);
  }
};

// A column's binary exponent e per lane (0 or a negative multiple of 600) and the factors
// that scale a value back: P̄ = (p s1) s2, which is ldexp(p, e) exactly (s1 = 2^-600 for
// e < 0; s2 = 1, 2^-600 for e = -1200, 0 below, where |p| <= 2^601 leaves nothing; every
// product is exact or rounds once, as ldexp does).
struct Exponent {
  int e[kLaneCount];
  LaneVec s1, s2;
  bool zero;  // every lane at e = 0: values need no scaling and no test

  void set(int j, int ej) noexcept {
    e[j] = ej;
    set_lane(s1, j, ej == 0 ? 1.0 : kScaleDown);
    set_lane(s2, j, ej >= -kScaleExp ? 1.0 : (ej == -2 * kScaleExp ? kScaleDown : 0.0));
  }
  void reset(const int* seed_exp) noexcept {
    zero = true;
    for (int j = 0; j < kLaneCount; ++j) {
      set(j, seed_exp[j]);
      zero = zero && seed_exp[j] == 0;
    }
  }
  LaneVec apply(const LaneVec& p) const noexcept { return zero ? p : (p * s1) * s2; }
  // After a step: lanes still scaled whose value grew past 2^600 return towards scale.
  template <class Col>
  [[gnu::always_inline]] void check(Col& c) noexcept {
    if (zero || !any_above(c.head(), kScaleUp)) return;
    rescale(c);
  }
  template <class Col>
  [[gnu::noinline]] void rescale(Col& c) noexcept {
    zero = true;
    for (int j = 0; j < kLaneCount; ++j) {
      if (e[j] < 0 && std::fabs(lane(c.head(), j)) > kScaleUp) {
        c.scale_down(j);
        set(j, e[j] + kScaleExp);
      }
      zero = zero && e[j] == 0;
    }
  }
};

// The sectoral seeds P̄_mm = pmm 2^exp and cos m phi, sin m phi, order by order.
struct Seeds {
  LaneVec pmm, cos_m, sin_m;
  int exp[kLaneCount];

  Seeds() noexcept : pmm(lv_splat(kInvSqrtFourPi)), cos_m(lv_splat(1.0)), sin_m(lv_splat(0.0)) {
    for (int& e : exp) e = 0;
  }
  // From order m - 1 to m >= 1; seed = sqrt((2m+1)/(2m)).
  void advance(double seed, const Geometry& g) noexcept {
    pmm = pmm * (seed * g.s);
    for (int j = 0; j < kLaneCount; ++j) {
      const double p = lane(pmm, j);
      if (p != 0.0 && std::fabs(p) < kScaleDown) {
        set_lane(pmm, j, p * kScaleUp);
        exp[j] -= kScaleExp;
      }
    }
    const LaneVec c = cos_m * g.cos_phi - sin_m * g.sin_phi;
    sin_m = sin_m * g.cos_phi + cos_m * g.sin_phi;
    cos_m = c;
  }
  // Y_lm = fc P̄_lm, Y_l,-m = fs P̄_lm at order m.
  LaneVec fc(int m) const noexcept { return m == 0 ? lv_splat(1.0) : kSqrt2 * cos_m; }
  LaneVec fs() const noexcept { return kSqrt2 * sin_m; }
};
