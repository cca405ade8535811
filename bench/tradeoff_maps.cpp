// SPDX-License-Identifier: MIT
#include "tradeoff_maps.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "envmap/quality_projection.h"
#include "bench_util.h"
#include "core/constants.h"
#include "core/parallel.h"
#include "envmap/cube.h"
#include "envmap/latlong.h"
#include "envmap/probe.h"
#include "sh/evaluate.h"
#include "sh/irradiance.h"

namespace shbake::bench {
namespace {

constexpr int kStripRows = 64;

std::unique_ptr<envmap::Layout> clone_layout(const envmap::Layout& l) {
  if (dynamic_cast<const envmap::LatLongLayout*>(&l)) {
    return std::make_unique<envmap::LatLongLayout>(l.width(), l.height());
  }
  if (const auto* c = dynamic_cast<const envmap::CubeLayout*>(&l)) {
    return std::make_unique<envmap::CubeLayout>(c->arrangement(), c->face_size(), c->convention());
  }
  if (dynamic_cast<const envmap::ProbeLayout*>(&l)) {
    const auto kind = l.name() == "angular" ? envmap::ProbeKind::angular : envmap::ProbeKind::mirrorball;
    return std::make_unique<envmap::ProbeLayout>(kind, l.width());
  }
  throw std::runtime_error("bench_tradeoff: unexpected layout " + std::string(l.name()));
}

template <class Reference>
IrradianceError relative_errors(const sh::ShCoeffs& a, const TrueIrradiance& t, Reference&& reference) {
  const sh::ShCoeffs ea = sh::irradiance_from_radiance(a);
  IrradianceError out;
  double sum = 0;
  int count = 0;
  for (std::size_t k = 0; k < t.normals.size(); ++k) {
    const std::vector<double> va = sh::evaluate(ea, t.normals[k]);
    const std::array<double, 3> vr = reference(k);
    for (std::size_t c = 0; c < 3; ++c) {
      if (!(t.e[k][c] > 0.0)) {
        ++out.skipped;
        continue;
      }
      const double rel = std::fabs(va[c] - vr[c]) / t.e[k][c];
      out.max = std::max(out.max, rel);
      sum += rel;
      ++count;
    }
  }
  out.mean = count > 0 ? sum / count : 0.0;
  return out;
}

}  // namespace

Decoded decode(const MapFile& m) {
  bake::MapInput in;
  in.path = m.path;
  in.layout = m.layout;
  Decoded d;
  bake::scan_map(in, [&](const envmap::Layout& layout, int, int, std::span<const float> rgb) {
    if (!d.layout) d.layout = clone_layout(layout);
    d.rgb.insert(d.rgb.end(), rgb.begin(), rgb.end());
  });
  return d;
}

StageRun run_stage(const Decoded& d, int lmax, const envmap::QualityOptions& quality, int repeats) {
  envmap::ProjectOptions opt;
  opt.lmax = lmax;
  StageRun out;
  const auto w = static_cast<std::size_t>(d.layout->width());
  const int h = d.layout->height();
  for (int r = 0; r < repeats; ++r) {
    const std::size_t base = heap_now();
    reset_heap_peak();
    const double t0 = now_seconds();
    envmap::QualityIntegrator p(envmap::ProjectionMethod::automatic, *d.layout, opt, quality, "map");
    for (int y0 = 0; y0 < h; y0 += kStripRows) {
      const int rows = std::min(kStripRows, h - y0);
      p.add_rows({y0, rows, std::span<const float>(d.rgb).subspan(static_cast<std::size_t>(y0) * w * 3,
                                                                 static_cast<std::size_t>(rows) * w * 3)});
    }
    sh::ShCoeffs c = p.result();
    const double t = now_seconds() - t0;
    if (r == 0 || t < out.seconds) out.seconds = t;
    out.heap_mib = std::max(out.heap_mib, static_cast<double>(heap_peak() - base) / (1 << 20));
    const envmap::ProjectionSummary plan = p.summary();
    out.grid = plan.reduced ? "latlong" : "source";
    out.grid_width = plan.grid_width;
    out.grid_height = plan.grid_height;
    out.coeffs = std::move(c);
  }
  return out;
}

std::vector<Vec3> fibonacci(int n) {
  std::vector<Vec3> dirs;
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / n, r = std::sqrt(1.0 - z * z);
    dirs.push_back({r * std::cos(golden * i), r * std::sin(golden * i), z});
  }
  return dirs;
}

TrueIrradiance true_irradiance(const Decoded& d, const std::vector<Vec3>& normals) {
  const auto w = static_cast<std::size_t>(d.layout->width());
  std::vector<Vec3> dirs;
  std::vector<double> omega;
  std::vector<Vec3> rd(w);
  std::vector<double> ro(w);
  for (int y = 0; y < d.layout->height(); ++y) {
    d.layout->row_geometry(y, rd, ro);
    dirs.insert(dirs.end(), rd.begin(), rd.end());
    omega.insert(omega.end(), ro.begin(), ro.end());
  }
  TrueIrradiance t{normals, std::vector<std::array<double, 3>>(normals.size())};
  parallel_for(Exec{}, normals.size(), [&](std::size_t k) {
    std::array<double, 3> e{};
    for (std::size_t i = 0; i < dirs.size(); ++i) {
      const double c = dot(normals[k], dirs[i]);
      if (c <= 0.0 || omega[i] == 0.0) continue;
      const double wgt = c * omega[i];
      for (std::size_t ch = 0; ch < 3; ++ch) e[ch] += wgt * static_cast<double>(d.rgb[3 * i + ch]);
    }
    t.e[k] = e;
  });
  std::array<double, 3> mean{}, least{1e300, 1e300, 1e300};
  for (const auto& e : t.e) {
    for (std::size_t c = 0; c < 3; ++c) {
      mean[c] += e[c] / static_cast<double>(t.e.size());
      least[c] = std::min(least[c], e[c]);
    }
  }
  t.min_over_mean = 1e300;
  for (std::size_t c = 0; c < 3; ++c) t.min_over_mean = std::min(t.min_over_mean, least[c] / mean[c]);
  return t;
}

double coeff_error(const sh::ShCoeffs& a, const sh::ShCoeffs& ref) {
  double worst = 0;
  for (int c = 0; c < 3; ++c) {
    const double scale = std::fabs(ref(0, c));
    for (int i = 0; i < ref.size(); ++i) worst = std::max(worst, std::fabs(a(i, c) - ref(i, c)) / scale);
  }
  return worst;
}

IrradianceError irradiance_error(const sh::ShCoeffs& a, const sh::ShCoeffs& b, const TrueIrradiance& t) {
  const sh::ShCoeffs eb = sh::irradiance_from_radiance(b);
  return relative_errors(a, t, [&](std::size_t k) {
    const std::vector<double> v = sh::evaluate(eb, t.normals[k]);
    return std::array<double, 3>{v[0], v[1], v[2]};
  });
}

IrradianceError irradiance_error_vs_true(const sh::ShCoeffs& a, const TrueIrradiance& t) {
  return relative_errors(a, t, [&](std::size_t k) { return t.e[k]; });
}

}  // namespace shbake::bench
