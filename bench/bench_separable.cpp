// SPDX-License-Identifier: MIT
// Separable lat-long projection against the per-texel projection, in the same run, on a
// synthetic 4096 x 2048 map, through the integrators project_map uses
// (envmap/projection_method.h) in the default frame (--axes x,y,z): the separable time
// includes its rotation from the grid frame.
//
// Columns: wall time of each method, speed-up, the relative difference
// max |separable - per-texel| / max |per-texel| over every coefficient and channel (the
// accuracy requirement is 1e-10), and the process's peak RSS after the row (the map itself
// is 96 MiB of it). The map mixes a smooth function, a sharp lobe and hash noise, so every
// coefficient is non-zero.
//
// The crossover table (--crossover) times both methods from lmax 0 on a 2048 x 1024 map:
// the lowest lmax from which separable is faster is envmap::kSeparableMinLmax.
//
// Usage: bench_separable [--markdown] [--quick] [--crossover] [--threads N]
//   --quick  1024 x 512 instead of 4096 x 2048
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "envmap/projection_method.h"
#include "bench_util.h"
#include "envmap/latlong.h"

using namespace shbake;
using bench::fmt;
using bench::sci;

namespace {

sh::ShCoeffs run(envmap::ProjectionMethod method, int w, int h, int lmax, int threads,
                 const std::vector<float>& rgb) {
  const envmap::LatLongLayout layout(w, h);
  envmap::ProjectOptions options;
  options.lmax = lmax;
  options.exec = Exec{threads};
  const auto integrator = envmap::make_integrator(method, layout, options);
  const int strip = 64;
  for (int y0 = 0; y0 < h; y0 += strip) {
    const int rows = std::min(strip, h - y0);
    const std::size_t row_floats = std::size_t{3} * static_cast<std::size_t>(w);
    integrator->add_rows({y0, rows, std::span<const float>(rgb).subspan(row_floats * static_cast<std::size_t>(y0),
                                                                        row_floats * static_cast<std::size_t>(rows))});
  }
  return integrator->result();
}

double relative_difference(const sh::ShCoeffs& a, const sh::ShCoeffs& b) {
  double worst = 0.0, scale = 0.0;
  for (std::size_t i = 0; i < a.data().size(); ++i) {
    worst = std::max(worst, std::fabs(a.data()[i] - b.data()[i]));
    scale = std::max(scale, std::fabs(b.data()[i]));
  }
  return worst / scale;
}

}  // namespace

int main(int argc, char** argv) {
  bool markdown = false, quick = false, crossover = false;
  int threads = 0;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--markdown") == 0) markdown = true;
    if (std::strcmp(argv[i], "--quick") == 0) quick = true;
    if (std::strcmp(argv[i], "--crossover") == 0) crossover = true;
    if (std::strcmp(argv[i], "--threads") == 0 && i + 1 < argc) threads = std::atoi(argv[++i]);
  }
  const int resolved = resolve_threads(Exec{threads});
  using envmap::ProjectionMethod;

  if (crossover) {
    const int w = 2048, h = 1024;
    const std::vector<float> rgb = bench::synthetic_latlong(w, h);
    bench::Table table({"map", "lmax", "threads", "per-texel s", "separable s", "speed-up"});
    for (int lmax = 0; lmax <= 10; ++lmax) {
      const double slow = bench::best_time(2, [&] { run(ProjectionMethod::per_texel, w, h, lmax, threads, rgb); });
      const double fast = bench::best_time(2, [&] { run(ProjectionMethod::separable, w, h, lmax, threads, rgb); });
      table.add({std::to_string(w) + "x" + std::to_string(h), std::to_string(lmax), std::to_string(resolved),
                 fmt(slow, 3), fmt(fast, 3), fmt(slow / fast, 2)});
    }
    table.print(markdown);
    return 0;
  }

  const int w = quick ? 1024 : 4096, h = quick ? 512 : 2048;
  const std::vector<float> rgb = bench::synthetic_latlong(w, h);
  bench::Table table({"map", "lmax", "threads", "per-texel s", "separable s", "speed-up",
                      "max rel. difference", "peak RSS MiB"});
  for (int lmax : {8, 16, 32, 64, 128}) {
    const bool per_texel = lmax <= 64;
    sh::ShCoeffs slow_c(0, 3), fast_c(0, 3);
    double slow = 0.0;
    if (per_texel) {
      const double t0 = bench::now_seconds();
      slow_c = run(ProjectionMethod::per_texel, w, h, lmax, threads, rgb);
      slow = bench::now_seconds() - t0;
    }
    const double t0 = bench::now_seconds();
    fast_c = run(ProjectionMethod::separable, w, h, lmax, threads, rgb);
    const double fast = bench::now_seconds() - t0;
    table.add({std::to_string(w) + "x" + std::to_string(h), std::to_string(lmax), std::to_string(resolved),
               per_texel ? fmt(slow, 2) : "-", fmt(fast, 3), per_texel ? fmt(slow / fast, 1) + "x" : "-",
               per_texel ? sci(relative_difference(fast_c, slow_c)) : "-", fmt(bench::peak_rss_mib(), 0)});
    std::fprintf(stderr, "lmax %d done\n", lmax);
  }
  table.print(markdown);
  return 0;
}
