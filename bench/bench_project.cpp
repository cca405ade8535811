// SPDX-License-Identifier: MIT
// Projection throughput (lat-long, the projector's default kernel: the row kernel of
// envmap/latlong_rows.h at lmax 2, per-texel above; bench_kernel compares the two): Mtexel/s for lmax 2, 8, 16 on a
// synthetic 4096 x 2048 map and on a real map, with 1 and 2 threads.
//
// Error column: on the synthetic map, the largest coefficient error against the known
// coefficients of the band-limited function it holds (the quadrature error, not rounding);
// on the real map, the largest difference between the 1-thread and the 2-thread result
// (0 means byte-identical). Peak RSS is the process's high-water mark after the row.
//
// Usage: bench_project [--markdown] [--quick]
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "bench_util.h"
#include "core/constants.h"
#include "envmap/latlong.h"
#include "envmap/project.h"
#include "io/image_reader.h"
#include "sh/basis.h"

using namespace shbake;
using bench::fmt;
using bench::sci;

namespace {

struct Map {
  std::string name;
  int width = 0;
  int height = 0;
  std::vector<float> rgb;
  std::vector<double> truth;  // known coefficients of channel 0 (lmax 16), empty if unknown
};

// A band-limited test function: sum of a few Y_lm with known weights, l <= 6.
Map synthetic(int w, int h) {
  Map m{"synthetic " + std::to_string(w) + "x" + std::to_string(h), w, h, {}, {}};
  const sh::Basis basis(16);
  m.truth.assign(static_cast<std::size_t>(basis.size()), 0.0);
  const std::pair<int, double> terms[] = {{0, 2.0}, {2, 0.5}, {3, -0.3}, {6, 0.4}, {8, 0.2}, {15, 0.1}, {24, -0.05}, {40, 0.03}};
  for (auto [i, c] : terms) m.truth[static_cast<std::size_t>(i)] = c;
  m.rgb.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3);
  const envmap::LatLongLayout layout(w, h);
  std::vector<Vec3> dirs(static_cast<std::size_t>(w));
  std::vector<double> omega(static_cast<std::size_t>(w)), y(static_cast<std::size_t>(basis.size()));
  for (int r = 0; r < h; ++r) {
    layout.row_geometry(r, dirs, omega);
    for (int x = 0; x < w; ++x) {
      basis.eval(dirs[static_cast<std::size_t>(x)], y);
      double v = 0;
      for (auto [i, c] : terms) v += c * y[static_cast<std::size_t>(i)];
      const std::size_t t = (static_cast<std::size_t>(r) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)) * 3;
      m.rgb[t] = m.rgb[t + 1] = m.rgb[t + 2] = static_cast<float>(v);
    }
  }
  return m;
}

Map load(const std::string& path, const std::string& name) {
  io::ImageReader reader(path, io::ReadOptions{});
  Map m{name, reader.header().width, reader.header().height, {}, {}};
  m.rgb.resize(static_cast<std::size_t>(m.width) * static_cast<std::size_t>(m.height) * 3);
  for (int y0 = 0; y0 < m.height; y0 += reader.strip_rows()) {
    const int y1 = std::min(m.height, y0 + reader.strip_rows());
    const std::size_t off = static_cast<std::size_t>(y0) * static_cast<std::size_t>(m.width) * 3;
    reader.read_rgb_rows(y0, y1, std::span<float>(m.rgb.data() + off, static_cast<std::size_t>(y1 - y0) * static_cast<std::size_t>(m.width) * 3));
  }
  return m;
}

sh::ShCoeffs project(const Map& m, int lmax, int threads) {
  const envmap::LatLongLayout layout(m.width, m.height);
  envmap::ProjectOptions opt;
  opt.lmax = lmax;
  opt.exec = Exec{threads};
  envmap::Projector p(layout, opt);
  p.add_rows({0, m.height, m.rgb});
  return p.result();
}

}  // namespace

int main(int argc, char** argv) {
  bool markdown = false, quick = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--markdown") == 0) markdown = true;
    if (std::strcmp(argv[i], "--quick") == 0) quick = true;
  }
  std::vector<Map> maps;
  maps.push_back(quick ? synthetic(1024, 512) : synthetic(4096, 2048));
  const std::string real = std::string(SHBAKE_BENCH_HDRI_DIR) + "/polyhaven-1k-hdr/sunrise.hdr";
  try {
    maps.push_back(load(real, "polyhaven sunrise.hdr 1024x512"));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_project: skipping the real map: %s\n", e.what());
  }

  bench::Table table({"map", "lmax", "threads", "time s", "Mtexel/s", "max error", "peak RSS MiB"});
  for (const Map& m : maps) {
    const double texels = static_cast<double>(m.width) * m.height;
    for (int lmax : {2, 8, 16}) {
      sh::ShCoeffs one(0, 3);
      for (int threads : {1, 2}) {
        sh::ShCoeffs c(0, 3);
        const double t = bench::best_time(quick ? 1 : 2, [&] { c = project(m, lmax, threads); });
        double err = 0;
        if (!m.truth.empty()) {
          for (int i = 0; i < c.size(); ++i) err = std::max(err, std::fabs(c(i, 0) - m.truth[static_cast<std::size_t>(i)]));
        } else if (threads == 1) {
          one = c;
        } else {
          for (int i = 0; i < c.size(); ++i) err = std::max(err, std::fabs(c(i, 0) - one(i, 0)));
        }
        table.add({m.name, std::to_string(lmax), std::to_string(threads), fmt(t, 3),
                   fmt(texels / t / 1e6, 1),
                   m.truth.empty() ? (threads == 1 ? "(reference)" : sci(err) + " vs 1 thread") : sci(err),
                   fmt(bench::peak_rss_mib(), 0)});
      }
    }
  }
  table.print(markdown);
  return 0;
}
