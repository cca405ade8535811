// SPDX-License-Identifier: MIT
// The shbake side of bench/peers (which runs this program, ducc0 and cmgen side by side):
//
//   bench_ducc map W H FILE
//     writes bench::synthetic_latlong(W, H) as raw float32 R, G, B (row-major, row 0 at
//     the top) for both sides to read;
//   bench_ducc project FILE W H LMAX THREADS AXES REPEATS OUT
//     reads FILE into memory, then times the separable integrator that project_map uses
//     (envmap/projection_method.h) on it, strips of 64 rows, in the frame AXES ("z,x,y" is
//     the grid frame, which ducc0 computes; "x,y,z" the default, with its rotation): the
//     projection without decoding. Writes the coefficients to OUT (raw float64, the
//     ShCoeffs layout: index-major, R, G, B) and prints one line
//       seconds=<best of REPEATS> cpu_seconds=<user + system time of that run, all threads>
//       peak_rss_mib=<this process, the map included> map_mib=<map>
//
//   bench_ducc stream FILE W H THREADS REPEATS
//     reads FILE into memory and times one streaming read of it (every float added into
//     8 double accumulators per part, 64 contiguous parts on THREADS threads): the least
//     any projection of the map from memory can take. Prints
//       seconds=<best of REPEATS> gb_per_s=<bytes read / seconds>
// (bench_map_exr writes the raw map as an OpenEXR for cmgen: OpenImageIO stays out of this
// program, whose peak RSS is one of the figures.)
//
// Each measurement runs in its own process so that its peak RSS is its own.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "envmap/projection_method.h"
#include "bench_util.h"
#include "core/axes.h"
#include "core/parallel.h"
#include "envmap/latlong.h"

using namespace shbake;

namespace {

int usage() {
  std::fprintf(stderr,
               "usage: bench_ducc map W H FILE\n"
               "       bench_ducc project FILE W H LMAX THREADS AXES REPEATS OUT\n"
               "       bench_ducc stream FILE W H THREADS REPEATS\n");
  return 1;
}

int write_map(int w, int h, const std::string& path) {
  const std::vector<float> rgb = bench::synthetic_latlong(w, h);
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(rgb.data()), static_cast<std::streamsize>(rgb.size() * sizeof(float)));
  return out ? 0 : 2;
}

std::vector<float> read_map(const std::string& path, int w, int h) {
  std::vector<float> rgb(std::size_t{3} * static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  std::ifstream in(path, std::ios::binary);
  in.read(reinterpret_cast<char*>(rgb.data()), static_cast<std::streamsize>(rgb.size() * sizeof(float)));
  if (!in) throw std::runtime_error("cannot read " + path);
  return rgb;
}

int stream(const std::string& path, int w, int h, int threads, int repeats) {
  const std::vector<float> rgb = read_map(path, w, h);
  constexpr std::size_t kParts = 64;
  const std::size_t per = (rgb.size() + kParts - 1) / kParts;
  const Exec exec{threads};
  double seconds = 1e300, total = 0.0;
  for (int r = 0; r < repeats; ++r) {
    std::vector<double> part(kParts, 0.0);
    const double t0 = bench::now_seconds();
    parallel_for(exec, kParts, [&](std::size_t k) {
      const std::size_t begin = std::min(rgb.size(), k * per), end = std::min(rgb.size(), begin + per);
      double acc[8] = {0, 0, 0, 0, 0, 0, 0, 0};
      std::size_t i = begin;
      for (; i + 8 <= end; i += 8) {
        for (std::size_t j = 0; j < 8; ++j) acc[j] += rgb[i + j];
      }
      for (; i < end; ++i) acc[0] += rgb[i];
      part[k] = ((acc[0] + acc[1]) + (acc[2] + acc[3])) + ((acc[4] + acc[5]) + (acc[6] + acc[7]));
    });
    seconds = std::min(seconds, bench::now_seconds() - t0);
    total = 0.0;
    for (const double v : part) total += v;
  }
  std::printf("seconds=%.6f gb_per_s=%.2f sum=%.6e\n", seconds,
              static_cast<double>(rgb.size() * sizeof(float)) / seconds / 1e9, total);
  return 0;
}

int project(const std::string& path, int w, int h, int lmax, int threads, const std::string& axes, int repeats,
            const std::string& out_path) {
  const std::vector<float> rgb = read_map(path, w, h);
  const envmap::LatLongLayout layout(w, h);
  envmap::ProjectOptions options;
  options.lmax = lmax;
  options.axes = Axes::parse(axes);
  options.exec = Exec{threads};
  sh::ShCoeffs result(0, 3);
  double seconds = 1e300, cpu = 0.0;
  for (int r = 0; r < repeats; ++r) {
    const double t0 = bench::now_seconds(), c0 = bench::cpu_seconds();
    const auto integrator = envmap::make_integrator(envmap::ProjectionMethod::separable, layout, options);
    const std::size_t row = std::size_t{3} * static_cast<std::size_t>(w);
    for (int y0 = 0; y0 < h; y0 += 64) {
      const int rows = std::min(64, h - y0);
      integrator->add_rows({y0, rows, std::span<const float>(rgb).subspan(row * static_cast<std::size_t>(y0),
                                                                          row * static_cast<std::size_t>(rows))});
    }
    result = integrator->result();
    const double t = bench::now_seconds() - t0;
    if (t < seconds) {
      seconds = t;
      cpu = bench::cpu_seconds() - c0;
    }
  }
  std::ofstream out(out_path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(result.data().data()), static_cast<std::streamsize>(result.data().size_bytes()));
  if (!out) return 2;
  std::printf("seconds=%.6f cpu_seconds=%.6f peak_rss_mib=%.1f map_mib=%.1f\n", seconds, cpu, bench::peak_rss_mib(),
              static_cast<double>(rgb.size() * sizeof(float)) / (1024.0 * 1024.0));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> a(argv + 1, argv + argc);
  if (a.size() == 4 && a[0] == "map") return write_map(std::atoi(a[1].c_str()), std::atoi(a[2].c_str()), a[3]);
  try {
    if (a.size() == 9 && a[0] == "project") {
      return project(a[1], std::atoi(a[2].c_str()), std::atoi(a[3].c_str()), std::atoi(a[4].c_str()),
                     std::atoi(a[5].c_str()), a[6], std::atoi(a[7].c_str()), a[8]);
    }
    if (a.size() == 6 && a[0] == "stream") {
      return stream(a[1], std::atoi(a[2].c_str()), std::atoi(a[3].c_str()), std::atoi(a[4].c_str()),
                    std::atoi(a[5].c_str()));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_ducc: %s\n", e.what());
    return 2;
  }
  return usage();
}
