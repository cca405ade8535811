// SPDX-License-Identifier: MIT
// Colour-conversion throughput (io/color.h) on a 4096 x 2048 map converted in 64-row strips
// as `shbake project` does, for each path: none (identity), matrix (double, ACEScg ->
// lin_rec709) and ocio (OpenColorIO's CPU processor, srgb_texture -> lin_rec709), with 1
// and 2 threads. Compare with bench_project's lmax-2 projection rate to see what a
// conversion adds to a bake.
//
// Error column: the largest error against an independent reference computed here in long
// double: the matrix product for the matrix path (relative to the largest channel of the
// texel), the IEC 61966-2-1 closed form for the sRGB path (absolute, values in [0, 1]).
//
// Usage: bench_color [--markdown]
#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "bench_util.h"
#include "io/color.h"

using namespace shbake;
using bench::fmt;
using bench::sci;

namespace {

constexpr int kWidth = 4096;
constexpr int kHeight = 2048;
constexpr int kStrip = 64;

io::ColorConversion conversion(const std::string& input) {
  io::ColorOptions o;
  o.input_space = input;
  return io::ColorContext(o).conversion(io::FileColor{}, "bench");
}

long double srgb_decode(long double v) {
  return v <= 0.04045L ? v / 12.92L : std::pow((v + 0.055L) / 1.055L, 2.4L);
}

}  // namespace

int main(int argc, char** argv) {
  const bool markdown = argc > 1 && std::strcmp(argv[1], "--markdown") == 0;
  const std::size_t n = static_cast<std::size_t>(kWidth) * kHeight * 3;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::vector<float> hdr(n), ldr(n);
  for (std::size_t i = 0; i < n; ++i) {
    // HDR: mostly sky-like values, some suns far above the half-float maximum, some
    // negative lobes; LDR: 8-bit codes.
    const float u = unit(rng);
    hdr[i] = u < 0.001f ? 1e6f * u : (u < 0.01f ? -u : 4.0f * u);
    ldr[i] = static_cast<float>(static_cast<int>(u * 255.0f)) / 255.0f;
  }

  bench::Table table({"path", "input -> working", "threads", "time s", "Mtexel/s", "max error",
                      "peak RSS MiB"});
  struct Case {
    const char* path;
    const char* input;
    const std::vector<float>* data;
  };
  const Case cases[] = {{"none", "lin_rec709", &hdr}, {"matrix", "ACEScg", &hdr},
                        {"ocio", "srgb_texture", &ldr}};
  std::vector<float> work(n);
  for (const Case& c : cases) {
    const io::ColorConversion conv = conversion(c.input);
    for (int threads : {1, 2}) {
      const Exec exec{threads};
      double t = 1e300;
      for (int repeat = 0; repeat < 3; ++repeat) {
        work = *c.data;  // not timed
        const double t0 = bench::now_seconds();
        const std::size_t strip = static_cast<std::size_t>(kStrip) * kWidth * 3;
        for (std::size_t s = 0; s < n; s += strip) {
          conv.apply(std::span<float>(work).subspan(s, std::min(strip, n - s)), exec);
        }
        t = std::min(t, bench::now_seconds() - t0);
      }
      double err = 0;
      const Mat3& m = conv.matrix();
      for (std::size_t i = 0; i < n; i += 3) {
        for (int k = 0; k < 3; ++k) {
          long double ref = 0;
          if (conv.kind() == io::ColorConversion::Kind::ocio) {
            ref = srgb_decode((*c.data)[i + static_cast<std::size_t>(k)]);
            err = std::fmax(err, static_cast<double>(std::fabs(work[i + static_cast<std::size_t>(k)] - ref)));
            continue;
          }
          long double scale = 0;
          for (int j = 0; j < 3; ++j) {
            const long double x = (*c.data)[i + static_cast<std::size_t>(j)];
            ref += static_cast<long double>(m(k, j)) * x;
            scale = std::fmax(scale, std::fabs(x));
          }
          if (scale > 0) {
            err = std::fmax(err, static_cast<double>(std::fabs(work[i + static_cast<std::size_t>(k)] - ref) / scale));
          }
        }
      }
      const bool nothing = conv.kind() == io::ColorConversion::Kind::none;
      table.add({c.path, std::string(c.input) + " -> " + conv.record().working,
                 std::to_string(threads), fmt(t),
                 nothing ? std::string("(no work)") : fmt(kWidth * kHeight / t / 1e6, 1),
                 sci(err), fmt(bench::peak_rss_mib(), 0)});
    }
  }
  table.print(markdown);
  return 0;
}
