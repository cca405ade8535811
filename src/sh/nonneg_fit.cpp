// SPDX-License-Identifier: MIT
#include "sh/nonneg_fit.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/constants.h"
#include "core/error.h"
#include "sh/basis.h"
#include "sh/sphere_min.h"
#include "sh/sphere_samples.h"

namespace shbake::sh {
namespace {

double dot_n(const double* a, const double* b, std::size_t n) noexcept {
  double s = 0.0;
  for (std::size_t i = 0; i < n; ++i) s += a[i] * b[i];
  return s;
}

/// min |A_P s - y| for the columns rows[k] (k in passive), by modified Gram-Schmidt with one
/// reorthogonalisation. A column that is dependent on the earlier ones to 1e-12 of its
/// length gets s = 0.
std::vector<double> passive_least_squares(std::span<const double> rows, std::size_t n,
                                          const std::vector<std::size_t>& passive, const std::vector<double>& y) {
  const std::size_t p = passive.size();
  std::vector<double> q(n * p, 0.0), r(p * p, 0.0);
  std::vector<char> kept(p, 0);
  for (std::size_t j = 0; j < p; ++j) {
    double* qj = q.data() + j * n;
    const double* a = rows.data() + passive[j] * n;
    std::copy(a, a + n, qj);
    const double norm_a = std::sqrt(dot_n(a, a, n));
    for (int pass = 0; pass < 2; ++pass) {
      for (std::size_t i = 0; i < j; ++i) {
        if (!kept[i]) continue;
        const double* qi = q.data() + i * n;
        const double c = dot_n(qi, qj, n);
        for (std::size_t t = 0; t < n; ++t) qj[t] -= c * qi[t];
        r[i * p + j] += c;
      }
    }
    const double norm = std::sqrt(dot_n(qj, qj, n));
    if (norm <= 1e-12 * norm_a) continue;
    for (std::size_t t = 0; t < n; ++t) qj[t] /= norm;
    r[j * p + j] = norm;
    kept[j] = 1;
  }
  std::vector<double> s(p, 0.0);
  for (std::size_t jj = p; jj-- > 0;) {
    if (!kept[jj]) continue;
    double v = dot_n(q.data() + jj * n, y.data(), n);
    for (std::size_t k = jj + 1; k < p; ++k) {
      if (kept[k]) v -= r[jj * p + k] * s[k];
    }
    s[jj] = v / r[jj * p + jj];
  }
  return s;
}

// The solver's state: the multipliers of the rows, the passive set (rows with a positive
// multiplier, in the order they joined), and rows left out until another joins.
struct ActiveSet {
  std::vector<std::size_t> passive;
  std::vector<char> in_passive, skip;
};

// y - sum over the passive rows of lambda_k rows[k].
void residual(std::span<const double> rows, std::size_t n, const std::vector<std::size_t>& passive,
              const std::vector<double>& lambda, const std::vector<double>& y, std::vector<double>& res) {
  res = y;
  for (std::size_t k : passive) {
    const double* b = rows.data() + k * n;
    for (std::size_t t = 0; t < n; ++t) res[t] -= lambda[k] * b[t];
  }
}

// The row outside the passive set most aligned with the residual, above `tol`; `count`
// when there is none (the projection is optimal).
std::size_t most_violated(std::span<const double> rows, std::size_t n, std::size_t count, const ActiveSet& set,
                          const std::vector<double>& res, double tol) {
  std::size_t best = count;
  double best_w = tol;
  for (std::size_t k = 0; k < count; ++k) {
    if (set.in_passive[k] || set.skip[k]) continue;
    const double w = dot_n(rows.data() + k * n, res.data(), n);
    if (w > best_w) {
      best_w = w;
      best = k;
    }
  }
  return best;
}

// Steps the passive multipliers towards s until the first reaches 0; drops it (and any
// other that reached 0 on the way).
void step_towards(std::vector<double>& lambda, ActiveSet& set, const std::vector<double>& s) {
  std::vector<std::size_t>& passive = set.passive;
  double alpha = 2.0;
  std::size_t blocking = 0;
  for (std::size_t j = 0; j < passive.size(); ++j) {
    if (s[j] > 0.0) continue;
    const double l = lambda[passive[j]];
    const double a = l > 0.0 ? l / (l - s[j]) : 0.0;
    if (a < alpha) {
      alpha = a;
      blocking = j;
    }
  }
  std::vector<std::size_t> kept;
  for (std::size_t j = 0; j < passive.size(); ++j) {
    double& l = lambda[passive[j]];
    l += alpha * (s[j] - l);
    if (j == blocking || l <= 0.0) {
      l = 0.0;
      set.in_passive[passive[j]] = 0;
    } else {
      kept.push_back(passive[j]);
    }
  }
  passive = kept;
}

}  // namespace

ConeProjection project_onto_cone(std::span<const double> e, std::span<const double> rows) {
  const std::size_t n = e.size();
  if (n == 0 || rows.size() % n != 0) {
    throw Error(ErrorKind::invalid_argument, "project_onto_cone: " + std::to_string(rows.size()) +
                                                 " row values for " + std::to_string(n) + " unknowns");
  }
  const std::size_t count = rows.size() / n;
  ConeProjection out;
  out.multipliers.assign(count, 0.0);
  std::vector<double>& lambda = out.multipliers;
  const std::vector<double> y = [&] {
    std::vector<double> v(n);
    for (std::size_t i = 0; i < n; ++i) v[i] = -e[i];
    return v;
  }();
  double row_norm = 0.0;
  for (std::size_t k = 0; k < count; ++k) {
    row_norm = std::max(row_norm, std::sqrt(dot_n(rows.data() + k * n, rows.data() + k * n, n)));
  }
  const double tol = 1e-13 * row_norm * std::sqrt(dot_n(y.data(), y.data(), n));
  ActiveSet set{{}, std::vector<char>(count, 0), std::vector<char>(count, 0)};
  std::vector<std::size_t>& passive = set.passive;
  std::vector<double> res = y;  // y - A lambda
  const long limit = 3 * static_cast<long>(count) + 100;
  for (;;) {
    const std::size_t best = most_violated(rows, n, count, set, res, tol);
    if (best == count) break;
    passive.push_back(best);
    set.in_passive[best] = 1;
    bool first = true;
    for (;;) {
      if (++out.iterations > limit) {
        throw Error(ErrorKind::internal, "project_onto_cone: no convergence after " + std::to_string(limit) +
                                             " iterations");
      }
      const std::vector<double> s = passive_least_squares(rows, n, passive, y);
      if (first && s.back() <= 0.0) {
        // Numerically dependent on the passive set: leave it out until another joins.
        passive.pop_back();
        set.in_passive[best] = 0;
        set.skip[best] = 1;
        break;
      }
      first = false;
      if (std::all_of(s.begin(), s.end(), [](double v) { return v > 0.0; })) {
        for (std::size_t j = 0; j < passive.size(); ++j) lambda[passive[j]] = s[j];
        std::fill(set.skip.begin(), set.skip.end(), 0);
        break;
      }
      step_towards(lambda, set, s);
      if (passive.empty()) break;
    }
    residual(rows, n, passive, lambda, y, res);
  }
  residual(rows, n, passive, lambda, y, res);
  out.x.resize(n);
  for (std::size_t i = 0; i < n; ++i) out.x[i] = -res[i];
  return out;
}

}  // namespace shbake::sh

namespace shbake::sh {
namespace {

constexpr double kY00 = 0.28209479177387814347;  // 1 / (2 sqrt(pi))

double channel_minimum(const std::vector<double>& x, int lmax, const Exec& exec, Vec3* where = nullptr) {
  ShCoeffs c(lmax, 1);
  for (int i = 0; i < c.size(); ++i) c(i, 0) = x[static_cast<std::size_t>(i)];
  const SphereMinimum m = sphere_minimum(c, exec).front();
  if (where) *where = m.direction;
  return m.value;
}

/// The coefficient indices the fit may change, ascending.
std::vector<std::size_t> free_indices(int lmax, FitBands bands) {
  std::vector<std::size_t> out;
  for (int l = 0; l <= lmax; ++l) {
    if (bands == FitBands::irradiance && l > 1 && l % 2 == 1) continue;
    for (int m = -l; m <= l; ++m) out.push_back(static_cast<std::size_t>(sh_index(l, m)));
  }
  return out;
}

/// The entries `free` of a full-length vector.
void gather(std::span<const double> full, const std::vector<std::size_t>& free, std::span<double> out) {
  for (std::size_t j = 0; j < free.size(); ++j) out[j] = full[free[j]];
}

/// Dips below 0 of the channel x between the constraint normals: every local minimum of x
/// on the check grid (lower than its four neighbours along the row and the column) below
/// `seed_below` is refined by compass search (sh/sphere_min.h); the refined minima below 0,
/// in grid order.
std::vector<SphereMinimum> dips(const std::vector<double>& x, int lmax, const SphereSamples& check,
                                const Basis& basis, double seed_below, const Exec& exec) {
  ShCoeffs c(lmax, 1);
  for (int i = 0; i < c.size(); ++i) c(i, 0) = x[static_cast<std::size_t>(i)];
  const std::size_t rows = static_cast<std::size_t>(check.rows), cols = 2 * rows;
  std::vector<double> v(check.size());
  parallel_for(exec, rows, [&](std::size_t r) {
    std::vector<double> y(static_cast<std::size_t>(basis.size()));
    for (std::size_t k = r * cols; k < (r + 1) * cols; ++k) {
      basis.eval(check.dirs[k], y);
      double sum = 0.0;
      for (std::size_t i = 0; i < y.size(); ++i) sum += x[i] * y[i];
      v[k] = sum;
    }
  });
  std::vector<std::size_t> seeds;
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t col = 0; col < cols; ++col) {
      const std::size_t k = r * cols + col;
      if (!(v[k] < seed_below)) continue;
      const bool lowest = v[k] <= v[r * cols + (col + 1) % cols] && v[k] <= v[r * cols + (col + cols - 1) % cols] &&
                          (r == 0 || v[k] <= v[k - cols]) && (r + 1 == rows || v[k] <= v[k + cols]);
      if (lowest) seeds.push_back(k);
    }
  }
  const double step = kPi / static_cast<double>(rows);
  std::vector<SphereMinimum> refined(seeds.size());
  parallel_for(exec, seeds.size(), [&](std::size_t j) {
    refined[j] = refine_minimum(c, 0, basis, check.dirs[seeds[j]], step, exec.cancel);
  });
  std::erase_if(refined, [](const SphereMinimum& m) { return !(m.value < 0.0); });
  return refined;
}

struct ChannelFit {
  std::vector<double> x;  ///< full length, held coefficients 0
  double min_after = 0.0;
  int active = 0;
  int rounds = 0;
};

/// grid_rows: the free entries of the basis at the samples, free.size() a row.
ChannelFit fit_channel(const std::vector<double>& e, int lmax, const std::vector<std::size_t>& free,
                       const std::vector<double>& grid_rows, const SphereSamples& check, const Basis& basis,
                       const NonNegativeFitOptions& options, const Exec& exec) {
  const double mean = e[0] * kY00;
  const double delta = mean > 0.0 ? options.margin * mean : 0.0;
  // x = x' + delta / Y00 e_0 turns Y . x >= delta into Y . x' >= 0 (index 0 is always free).
  const double lift = delta / kY00;
  std::vector<double> shifted(free.size());
  gather(e, free, shifted);
  shifted[0] -= lift;
  std::vector<double> rows = grid_rows;
  std::vector<double> y(e.size()), y_free(free.size());
  ChannelFit out;
  out.x.assign(e.size(), 0.0);
  for (out.rounds = 1;; ++out.rounds) {
    const ConeProjection p = project_onto_cone(shifted, rows);
    for (std::size_t j = 0; j < free.size(); ++j) out.x[free[j]] = p.x[j];
    out.x[0] += lift;
    out.active = static_cast<int>(std::count_if(p.multipliers.begin(), p.multipliers.end(),
                                                [](double l) { return l > 0.0; }));
    Vec3 where;
    out.min_after = channel_minimum(out.x, lmax, exec, &where);
    std::vector<SphereMinimum> found = dips(out.x, lmax, check, basis, 2.0 * delta, exec);
    if (out.min_after < 0.0) found.push_back({out.min_after, where});
    for (const SphereMinimum& m : found) out.min_after = std::min(out.min_after, m.value);
    if (found.empty() || out.rounds >= options.max_rounds) break;
    for (const SphereMinimum& m : found) {
      basis.eval(m.direction, y);
      gather(y, free, y_free);
      rows.insert(rows.end(), y_free.begin(), y_free.end());
    }
  }
  if (out.min_after < 0.0) {
    // A dip the samples and added directions did not remove: raise the constant term by it.
    // Twice the dip, so that rounding of the raised function cannot leave it below 0.
    out.x[0] += -2.0 * out.min_after / kY00;
    out.min_after = channel_minimum(out.x, lmax, exec);
    for (const SphereMinimum& m : dips(out.x, lmax, check, basis, 2.0 * delta, exec)) {
      out.min_after = std::min(out.min_after, m.value);
    }
  }
  return out;
}

void check_held_bands(const ShCoeffs& e, const std::vector<std::size_t>& free) {
  std::vector<char> is_free(static_cast<std::size_t>(e.size()), 0);
  for (std::size_t i : free) is_free[i] = 1;
  for (int i = 0; i < e.size(); ++i) {
    if (is_free[static_cast<std::size_t>(i)]) continue;
    for (int c = 0; c < e.channels(); ++c) {
      if (e(i, c) != 0.0) {
        throw Error(ErrorKind::invalid_argument, "non-negative fit of irradiance bands: coefficient " +
                                                     std::to_string(i) + " of a band with A_l = 0 is not 0");
      }
    }
  }
}

}  // namespace

NonNegativeFit nonnegative_fit(const ShCoeffs& e, const NonNegativeFitOptions& options, const Exec& exec) {
  if (e.lmax() > kMaxNonNegativeFitLmax) {
    throw Error(ErrorKind::unsupported, "the non-negative fit is available up to lmax " +
                                            std::to_string(kMaxNonNegativeFitLmax) + ", not " +
                                            std::to_string(e.lmax()));
  }
  if (!(options.margin >= 0.0 && options.margin < 1.0) || options.max_rounds < 1) {
    throw Error(ErrorKind::invalid_argument, "non-negative fit: margin must be in [0, 1) and rounds >= 1");
  }
  if (options.check_rows < options.sample_rows) {
    throw Error(ErrorKind::invalid_argument, "non-negative fit: the check grid must be at least as fine as the samples");
  }
  const std::vector<std::size_t> free = free_indices(e.lmax(), options.bands);
  check_held_bands(e, free);
  const SphereSamples samples = sphere_samples(options.sample_rows);
  const SphereSamples check = sphere_samples(options.check_rows);
  const Basis basis(e.lmax());
  const std::size_t n = static_cast<std::size_t>(basis.size()), nf = free.size();
  std::vector<double> full_rows(samples.size() * n), grid_rows(samples.size() * nf);
  parallel_for(exec, samples.size(), [&](std::size_t k) {
    const std::span<double> row = std::span(full_rows).subspan(k * n, n);
    basis.eval(samples.dirs[k], row);
    gather(row, free, std::span(grid_rows).subspan(k * nf, nf));
  });

  NonNegativeFit out;
  out.coeffs = e;
  for (const SphereMinimum& m : sphere_minimum(e, exec)) out.min_before.push_back(m.value);
  out.min_after = out.min_before;
  const auto channels = static_cast<std::size_t>(e.channels());
  out.rms_change.assign(channels, 0.0);
  out.active.assign(channels, 0);
  out.rounds.assign(channels, 0);
  for (std::size_t c = 0; c < channels; ++c) {
    if (out.min_before[c] >= 0.0) continue;
    out.needed = true;
    std::vector<double> ec(n);
    for (std::size_t i = 0; i < n; ++i) ec[i] = e(static_cast<int>(i), static_cast<int>(c));
    const ChannelFit fit = fit_channel(ec, e.lmax(), free, grid_rows, check, basis, options, exec);
    double change = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      out.coeffs(static_cast<int>(i), static_cast<int>(c)) = fit.x[i];
      change += (fit.x[i] - ec[i]) * (fit.x[i] - ec[i]);
    }
    out.rms_change[c] = std::sqrt(change / kFourPi);
    out.min_after[c] = fit.min_after;
    out.active[c] = fit.active;
    out.rounds[c] = fit.rounds;
  }
  return out;
}

}  // namespace shbake::sh
