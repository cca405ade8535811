// SPDX-License-Identifier: MIT
#include "sh/sphere_min.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/constants.h"
#include "core/error.h"
#include "sh/basis.h"
#include "sh/evaluate.h"

namespace shbake::sh {
namespace {

constexpr int kSeedsPerChannel = 6;     // grid points refined per channel
constexpr double kFinalStep = 1e-10;    // radians
// Moves one refinement may make. A well-posed minimum takes a few dozen; a nearly flat
// valley (the minimum of a zonal function is a whole ring, tilted by 1e-12 of quadrature
// asymmetry) would otherwise be crawled along in steps of ~1e-6 rad, 1e8 evaluations,
// for a value that changes by rounding only.
constexpr int kMaxMoves = 2000;

void check_lmax(int lmax) {
  if (lmax > kMaxMinimumLmax) {
    throw Error(ErrorKind::unsupported,
                "the minimum over the sphere is searched for lmax <= " +
                    std::to_string(kMaxMinimumLmax) + ", not " + std::to_string(lmax));
  }
}

// Azimuth tables cos(m phi_c), sin(m phi_c) for every column c and 1 <= m <= lmax.
struct Columns {
  int count = 0;
  int lmax = 0;
  std::vector<double> cos_m;  // [c * (lmax + 1) + m]
  std::vector<double> sin_m;
  Columns(int cols, int lm) : count(cols), lmax(lm) {
    const auto n = static_cast<std::size_t>(cols) * static_cast<std::size_t>(lm + 1);
    cos_m.resize(n);
    sin_m.resize(n);
    for (int c = 0; c < cols; ++c) {
      const double phi = kTwoPi * (c + 0.5) / cols;
      for (int m = 0; m <= lm; ++m) {
        const std::size_t k = static_cast<std::size_t>(c) * static_cast<std::size_t>(lm + 1) +
                              static_cast<std::size_t>(m);
        cos_m[k] = std::cos(m * phi);
        sin_m[k] = std::sin(m * phi);
      }
    }
  }
};

Vec3 grid_dir(int r, int rows, double phi) {
  const double theta = kPi * (r + 0.5) / rows;
  return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

// Per-row azimuthal coefficients a_m (index m + lmax, m in -lmax..lmax) of one channel with
// band weights w: a_m = sum_l w_l f_lm Y_lm(theta, 0) (for m < 0 the Y of +|m| at phi 0).
void row_coefficients(const ShCoeffs& f, int ch, const std::vector<double>& y0,
                      const std::vector<double>& w, std::vector<double>& a) {
  const int lmax = f.lmax();
  std::fill(a.begin(), a.end(), 0.0);
  for (int l = 0; l <= lmax; ++l) {
    const double wl = w[static_cast<std::size_t>(l)];
    a[static_cast<std::size_t>(lmax)] += wl * f(sh_index(l, 0), ch) * y0[static_cast<std::size_t>(sh_index(l, 0))];
    for (int m = 1; m <= l; ++m) {
      const double y = wl * y0[static_cast<std::size_t>(sh_index(l, m))];
      a[static_cast<std::size_t>(lmax + m)] += f(sh_index(l, m), ch) * y;
      a[static_cast<std::size_t>(lmax - m)] += f(sh_index(l, -m), ch) * y;
    }
  }
}

double row_value(const Columns& cols, int c, const std::vector<double>& a) {
  const int lmax = cols.lmax;
  const std::size_t base = static_cast<std::size_t>(c) * static_cast<std::size_t>(lmax + 1);
  double v = a[static_cast<std::size_t>(lmax)];
  for (int m = 1; m <= lmax; ++m) {
    v += a[static_cast<std::size_t>(lmax + m)] * cols.cos_m[base + static_cast<std::size_t>(m)] +
         a[static_cast<std::size_t>(lmax - m)] * cols.sin_m[base + static_cast<std::size_t>(m)];
  }
  return v;
}

struct GridPoint {
  double value = std::numeric_limits<double>::infinity();
  int row = 0;
  int col = 0;
};

// For each row, each weight set and each channel: the row's lowest point.
// points[(r * K + k) * channels + ch].
std::vector<GridPoint> row_minima(const ShCoeffs& f, const std::vector<std::vector<double>>& weights,
                                  const Exec& exec, int rows) {
  const int lmax = f.lmax();
  const int nch = f.channels();
  const auto k_count = weights.size();
  const Columns cols(2 * rows, lmax);
  const Basis basis(lmax);
  std::vector<GridPoint> points(static_cast<std::size_t>(rows) * k_count * static_cast<std::size_t>(nch));
  parallel_for(exec, static_cast<std::size_t>(rows), [&](std::size_t r) {
    std::vector<double> y0(static_cast<std::size_t>(basis.size()));
    basis.eval(grid_dir(static_cast<int>(r), rows, 0.0), y0);
    std::vector<double> a(static_cast<std::size_t>(2 * lmax + 1));
    for (std::size_t k = 0; k < k_count; ++k) {
      for (int ch = 0; ch < nch; ++ch) {
        row_coefficients(f, ch, y0, weights[k], a);
        GridPoint best;
        for (int c = 0; c < cols.count; ++c) {
          const double v = row_value(cols, c, a);
          if (v < best.value) best = {v, static_cast<int>(r), c};
        }
        points[(r * k_count + k) * static_cast<std::size_t>(nch) + static_cast<std::size_t>(ch)] = best;
      }
    }
  });
  return points;
}

// Compass search on the sphere from `start` for channel ch. Up to 4 kMaxMoves evaluations
// of all of f: seconds at lmax 128, so the stop request is polled per evaluation.
SphereMinimum refine(const ShCoeffs& f, int ch, const Basis& basis, Vec3 start, double step,
                     const CancelToken& cancel) {
  std::vector<double> scratch(static_cast<std::size_t>(basis.size()));
  std::vector<double> out(static_cast<std::size_t>(f.channels()));
  CancelPoll poll(cancel, static_cast<std::size_t>(f.size()) * static_cast<std::size_t>(f.channels() + 1));
  auto value = [&](Vec3 d) {
    poll.step();
    evaluate(f, basis, d, scratch, out);
    return out[static_cast<std::size_t>(ch)];
  };
  Vec3 d = start;
  double best = value(d);
  int moves = 0;
  while (step > kFinalStep && moves < kMaxMoves) {
    // Tangent basis at d.
    const Vec3 helper = std::fabs(d.z) < 0.9 ? Vec3{0, 0, 1} : Vec3{1, 0, 0};
    const Vec3 u = normalize(cross(helper, d));
    const Vec3 v = cross(d, u);
    bool moved = false;
    for (const Vec3 t : {u, -1.0 * u, v, -1.0 * v}) {
      const Vec3 cand = normalize(d + step * t);
      const double val = value(cand);
      if (val < best) {
        best = val;
        d = cand;
        moved = true;
        ++moves;
        break;
      }
    }
    if (!moved) step *= 0.5;
  }
  return {best, d};
}

}  // namespace

SphereMinimum refine_minimum(const ShCoeffs& f, int channel, const Basis& basis, Vec3 start, double step,
                             const CancelToken& cancel) {
  return refine(f, channel, basis, start, step, cancel);
}

int minimum_grid_rows(int lmax) noexcept { return std::max(48, 3 * (lmax + 1)); }

std::vector<std::vector<double>> grid_minima(const ShCoeffs& f,
                                             const std::vector<std::vector<double>>& weights,
                                             const Exec& exec) {
  check_lmax(f.lmax());
  const int rows = minimum_grid_rows(f.lmax());
  const auto points = row_minima(f, weights, exec, rows);
  const auto nch = static_cast<std::size_t>(f.channels());
  std::vector<std::vector<double>> result(weights.size(),
                                          std::vector<double>(nch, std::numeric_limits<double>::infinity()));
  for (std::size_t r = 0; r < static_cast<std::size_t>(rows); ++r) {
    for (std::size_t k = 0; k < weights.size(); ++k) {
      for (std::size_t ch = 0; ch < nch; ++ch) {
        result[k][ch] = std::min(result[k][ch], points[(r * weights.size() + k) * nch + ch].value);
      }
    }
  }
  return result;
}

std::vector<SphereMinimum> sphere_minimum(const ShCoeffs& f, const Exec& exec) {
  check_lmax(f.lmax());
  const int rows = minimum_grid_rows(f.lmax());
  const std::vector<std::vector<double>> unit{std::vector<double>(static_cast<std::size_t>(f.lmax()) + 1, 1.0)};
  const auto points = row_minima(f, unit, exec, rows);
  const int nch = f.channels();
  const Basis basis(f.lmax());
  const double spacing = kPi / rows;
  std::vector<SphereMinimum> result(static_cast<std::size_t>(nch));
  for (int ch = 0; ch < nch; ++ch) {
    std::vector<GridPoint> seeds;
    for (int r = 0; r < rows; ++r) {
      seeds.push_back(points[static_cast<std::size_t>(r) * static_cast<std::size_t>(nch) + static_cast<std::size_t>(ch)]);
    }
    std::stable_sort(seeds.begin(), seeds.end(),
                     [](const GridPoint& a, const GridPoint& b) { return a.value < b.value; });
    seeds.resize(std::min<std::size_t>(seeds.size(), kSeedsPerChannel));
    SphereMinimum best{std::numeric_limits<double>::infinity(), {}};
    for (const GridPoint& s : seeds) {
      const Vec3 start = grid_dir(s.row, rows, kTwoPi * (s.col + 0.5) / (2 * rows));
      const SphereMinimum m = refine(f, ch, basis, start, spacing, exec.cancel);
      if (m.value < best.value) best = m;
    }
    result[static_cast<std::size_t>(ch)] = best;
  }
  return result;
}

}  // namespace shbake::sh
