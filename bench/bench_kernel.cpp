// SPDX-License-Identifier: MIT
// Low-lmax projection against the memory-bandwidth limit (issue 7, deliverable 1).
//
// For each in-memory float RGB lat-long buffer (4096x2048 and 8192x4096; --quick: 2048x1024,
// which fits a 32 MiB L3 and so is a smoke test only) and each thread count (1 and all
// hardware threads), in the same run and on the same buffer, repeated round-robin (every
// repeat runs each item once; each item keeps its fastest run):
//   * stream: a plain streaming sum of every float of the buffer, the fastest of two
//     variants (8-lane double sums; 16-lane float sums), both with 4 independent
//     accumulators per lane and built for AVX-512/AVX2/baseline like the kernel, split
//     into the same 64 contiguous parts over the same threads. Its GB/s is what this
//     machine can read; the kernel's "ratio" is its GB/s over this one.
//   * latlong-rows lmax 0..4: envmap::Projector with the default kernel (the row kernel,
//     envmap/latlong_rows.h), the whole buffer given as one strip.
//   * row kernel build X (direct): the baseline, AVX2 and default builds of the row
//     kernel's unit loop at lmax 4, called row by row on one thread (no Projector).
//   * per-texel lmax 0..4: the same projector forced to ProjectionMethod::per_texel (the old
//     general path, the reference), timed once.
// GB/s counts the buffer's bytes (12 per texel). CPU/wall is the process CPU time over the
// wall time of the fastest run (see timed()). "max error" is
// max_i |c_i - ref_i| / max_i |ref_i| over all coefficients and channels against the
// per-texel result of the same lmax. "= 1 thread" says whether the result is byte-identical
// to the 1-thread run. Peak RSS is the process's high-water mark so far (it includes the
// buffer itself).
//
// The buffer is allocated as the tool allocates its strip buffers (core/buffer.h: cache-line
// aligned, advised transparent huge pages), or with --pages normal as a plain std::vector
// (16-byte aligned, 4 KiB pages); the line after the table says how much of each buffer
// the system put on huge pages. Its texels are laid out as the tool decodes strips for the
// row kernel (planar rows, core/rgb_layout.h), or with --layout interleaved as R, G, B per
// texel; the same texel values either way, so the sums and errors are the same.
//
// Usage: bench_kernel [--markdown] [--quick] [--pages huge|normal]
//                     [--layout planar-rows|interleaved]
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <span>
#include <string>
#include <vector>

#include "bench_util.h"
#include "core/buffer.h"
#include "core/parallel.h"
#include "core/rgb_layout.h"
#include "envmap/latlong.h"
#include "envmap/latlong_rows.h"
#include "envmap/project.h"

using namespace shbake;
using bench::fmt;
using bench::sci;

namespace {

typedef float V8f __attribute__((vector_size(32)));
typedef float V16f __attribute__((vector_size(64)));
typedef double V8d __attribute__((vector_size(64)));

[[gnu::always_inline]] inline double sum_double_body(const float* p, std::size_t n) {
  V8d a0 = {}, a1 = {}, a2 = {}, a3 = {};
  std::size_t i = 0;
  for (; i + 32 <= n; i += 32) {
    V8f f0, f1, f2, f3;
    std::memcpy(&f0, p + i, sizeof f0);
    std::memcpy(&f1, p + i + 8, sizeof f1);
    std::memcpy(&f2, p + i + 16, sizeof f2);
    std::memcpy(&f3, p + i + 24, sizeof f3);
    a0 += __builtin_convertvector(f0, V8d);
    a1 += __builtin_convertvector(f1, V8d);
    a2 += __builtin_convertvector(f2, V8d);
    a3 += __builtin_convertvector(f3, V8d);
  }
  const V8d a = (a0 + a1) + (a2 + a3);
  double s = 0.0;
  for (int k = 0; k < 8; ++k) s += a[k];
  for (; i < n; ++i) s += p[i];
  return s;
}

[[gnu::always_inline]] inline double sum_float_body(const float* p, std::size_t n) {
  V16f a0 = {}, a1 = {}, a2 = {}, a3 = {};
  std::size_t i = 0;
  for (; i + 64 <= n; i += 64) {
    V16f f0, f1, f2, f3;
    std::memcpy(&f0, p + i, sizeof f0);
    std::memcpy(&f1, p + i + 16, sizeof f1);
    std::memcpy(&f2, p + i + 32, sizeof f2);
    std::memcpy(&f3, p + i + 48, sizeof f3);
    a0 += f0;
    a1 += f1;
    a2 += f2;
    a3 += f3;
  }
  const V16f a = (a0 + a1) + (a2 + a3);
  double s = 0.0;
  for (int k = 0; k < 16; ++k) s += a[k];
  for (; i < n; ++i) s += p[i];
  return s;
}

using SumFn = double (*)(const float*, std::size_t);
double sum_double_base(const float* p, std::size_t n) { return sum_double_body(p, n); }
double sum_float_base(const float* p, std::size_t n) { return sum_float_body(p, n); }
#if defined(__x86_64__) && defined(__GNUC__)
[[gnu::target("avx2")]] double sum_double_avx2(const float* p, std::size_t n) { return sum_double_body(p, n); }
[[gnu::target("avx2")]] double sum_float_avx2(const float* p, std::size_t n) { return sum_float_body(p, n); }
[[gnu::target("avx512f")]] double sum_double_avx512(const float* p, std::size_t n) { return sum_double_body(p, n); }
[[gnu::target("avx512f")]] double sum_float_avx512(const float* p, std::size_t n) { return sum_float_body(p, n); }
#endif

struct SumVariant {
  const char* name;
  SumFn fn;
};

std::vector<SumVariant> sum_variants() {
#if defined(__x86_64__) && defined(__GNUC__)
  if (__builtin_cpu_supports("avx512f")) {
    return {{"double lanes, avx512", sum_double_avx512}, {"float lanes, avx512", sum_float_avx512}};
  }
  if (__builtin_cpu_supports("avx2")) {
    return {{"double lanes, avx2", sum_double_avx2}, {"float lanes, avx2", sum_float_avx2}};
  }
#endif
  return {{"double lanes, baseline", sum_double_base}, {"float lanes, baseline", sum_float_base}};
}

// The streaming sum over `parts` contiguous parts on exec's threads, added in part order.
double stream_sum(std::span<const float> buf, SumFn fn, const Exec& exec) {
  constexpr std::size_t kParts = 64;
  std::vector<double> part(kParts, 0.0);
  const std::size_t n = buf.size();
  parallel_for(exec, kParts, [&](std::size_t k) {
    const std::size_t a = n * k / kParts, b = n * (k + 1) / kParts;
    part[k] = fn(buf.data() + a, b - a);
  });
  double s = 0.0;
  for (double v : part) s += v;
  return s;
}

// The map's storage: huge-page advised (as the tool's strip buffers) or plain pages.
enum class Pages { huge, normal };
struct MapBuffer {
  Buffer<float> huge;
  std::vector<float> normal;
  std::span<float> rgb;
};

// Kilobytes of the process's anonymous memory on transparent huge pages, or -1.
long anon_huge_kib() {
  std::ifstream rollup("/proc/self/smaps_rollup");
  for (std::string line; std::getline(rollup, line);) {
    if (line.rfind("AnonHugePages:", 0) == 0) return std::stol(line.substr(14));
  }
  return -1;
}

// Deterministic content: a smooth sky, noise and a small bright sun (values 0 .. ~5e4).
void make_map(int w, int h, Pages pages, RgbLayout layout, MapBuffer& buf) {
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3;
  if (pages == Pages::huge) {
    buf.huge.assign(n, 0.0f);
    buf.rgb = buf.huge;
  } else {
    buf.normal.assign(n, 0.0f);
    buf.rgb = buf.normal;
  }
  const std::span<float> rgb = buf.rgb;
  std::uint32_t state = 12345u;
  for (int y = 0; y < h; ++y) {
    const double sky = 0.5 + 0.5 * std::cos(3.14159265358979 * (y + 0.5) / h);
    for (int x = 0; x < w; ++x) {
      const std::size_t row = static_cast<std::size_t>(y) * static_cast<std::size_t>(w) * 3;
      const auto at = [&](int c) -> float& {
        return rgb[row + rgb_offset(layout, static_cast<std::size_t>(w), static_cast<std::size_t>(x),
                                    static_cast<std::size_t>(c))];
      };
      for (int c = 0; c < 3; ++c) {
        state ^= state << 13;
        state ^= state >> 17;
        state ^= state << 5;
        const double noise = static_cast<double>(state >> 8) / 16777216.0;
        at(c) = static_cast<float>(sky * (1.0 + 0.3 * c) + 0.2 * noise);
      }
      const int dx = x - w / 3, dy = y - h / 4;
      if (dx * dx + dy * dy < 9) at(0) = at(1) = at(2) = 5e4f;
    }
  }
}

sh::ShCoeffs project(std::span<const float> rgb, RgbLayout texels, int w, int h, int lmax,
                     int threads, envmap::ProjectionMethod method, std::string* name = nullptr) {
  const envmap::LatLongLayout layout(w, h);
  envmap::ProjectOptions opt;
  opt.lmax = lmax;
  opt.exec = Exec{threads};
  opt.method = method;
  envmap::Projector p(layout, opt);
  p.add_rows({0, h, rgb, texels});
  if (name != nullptr) *name = p.kernel_name();
  return p.result();
}

double relative_error(const sh::ShCoeffs& a, const sh::ShCoeffs& ref) {
  double diff = 0.0, scale = 0.0;
  for (std::size_t i = 0; i < ref.data().size(); ++i) {
    diff = std::max(diff, std::fabs(a.data()[i] - ref.data()[i]));
    scale = std::max(scale, std::fabs(ref.data()[i]));
  }
  return scale > 0.0 ? diff / scale : diff;
}

// The fastest of `repeats` runs: its wall time and the process CPU time it used. CPU/wall
// near the thread count means the run had its cores; far below, it waited for them
// (the machine was busy) and the time says more about the load than about the code.
struct Timing {
  double wall = 1e300;
  double cpu = 0.0;
};
double process_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
template <class F>
Timing timed(int repeats, F&& f) {
  Timing best;
  for (int r = 0; r < repeats; ++r) {
    const double c0 = process_cpu_seconds(), t0 = bench::now_seconds();
    f();
    const double wall = bench::now_seconds() - t0, cpu = process_cpu_seconds() - c0;
    if (wall < best.wall) best = {wall, cpu};
  }
  return best;
}

bool bitwise_equal(const sh::ShCoeffs& a, const sh::ShCoeffs& b) {
  return a.data().size() == b.data().size() &&
         std::memcmp(a.data().data(), b.data().data(), a.data().size_bytes()) == 0;
}

}  // namespace

int main(int argc, char** argv) {
  bool markdown = false, quick = false;
  Pages pages = Pages::huge;
  RgbLayout layout = RgbLayout::planar_rows;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--markdown") == 0) markdown = true;
    if (std::strcmp(argv[i], "--quick") == 0) quick = true;
    if (std::strcmp(argv[i], "--layout") == 0 && i + 1 < argc) {
      ++i;
      if (std::strcmp(argv[i], "interleaved") == 0) {
        layout = RgbLayout::interleaved;
      } else if (std::strcmp(argv[i], "planar-rows") != 0) {
        std::fprintf(stderr, "bench_kernel: --layout takes planar-rows or interleaved, not %s\n", argv[i]);
        return 2;
      }
    }
    if (std::strcmp(argv[i], "--pages") == 0 && i + 1 < argc) {
      ++i;
      if (std::strcmp(argv[i], "normal") == 0) {
        pages = Pages::normal;
      } else if (std::strcmp(argv[i], "huge") != 0) {
        std::fprintf(stderr, "bench_kernel: --pages takes huge or normal, not %s\n", argv[i]);
        return 2;
      }
    }
  }
  const int repeats = quick ? 3 : 9;
  const int all = resolve_threads(Exec{});
  std::vector<int> thread_counts{1};
  if (all > 1) thread_counts.push_back(all);
  std::vector<std::pair<int, int>> sizes{{4096, 2048}, {8192, 4096}};
  if (quick) sizes = {{2048, 1024}};

  bench::Table table({"map", "threads", "kernel", "lmax", "time s", "CPU/wall", "Mtexel/s",
                      "GB/s", "ratio to stream", "max error", "= 1 thread", "peak RSS MiB"});
  std::vector<std::string> ratios, page_notes;
  for (auto [w, h] : sizes) {
    MapBuffer buffer;
    const long huge_before = anon_huge_kib();
    make_map(w, h, pages, layout, buffer);
    const std::span<const float> rgb = buffer.rgb;
    const long huge_after = anon_huge_kib();
    const double texels = static_cast<double>(w) * h;
    const double bytes = static_cast<double>(rgb.size() * sizeof(float));
    const std::string map = std::to_string(w) + "x" + std::to_string(h);
    page_notes.push_back(map + ": " +
                         (huge_before < 0 ? std::string("unknown")
                                          : fmt(static_cast<double>(huge_after - huge_before) / 1024.0, 0)) +
                         " of " + fmt(bytes / 1048576.0, 0) + " MiB");
    std::vector<sh::ShCoeffs> reference, one_thread;
    std::vector<Timing> reference_time;
    for (int lmax = 0; lmax <= envmap::kMaxRowKernelLmax; ++lmax) {
      reference_time.push_back(timed(1, [&] {
        reference.push_back(project(rgb, layout, w, h, lmax, all, envmap::ProjectionMethod::per_texel));
      }));
    }
    for (int threads : thread_counts) {
      const Exec exec{threads};
      // Round-robin: each repeat runs every stream variant and every lmax once, so that a
      // change in the machine's load hits all of them alike; each keeps its fastest run.
      const std::vector<SumVariant> variants = sum_variants();
      const int kernels = envmap::kMaxRowKernelLmax + 1;
      std::vector<Timing> stream_time(variants.size()), kernel_time(static_cast<std::size_t>(kernels));
      std::vector<double> stream_value(variants.size());
      std::vector<sh::ShCoeffs> result(static_cast<std::size_t>(kernels), sh::ShCoeffs(0, 3));
      std::string name;
      const auto keep = [](Timing& best, const Timing& t) {
        if (t.wall < best.wall) best = t;
      };
      for (int r = 0; r < repeats; ++r) {
        for (std::size_t v = 0; v < variants.size(); ++v) {
          keep(stream_time[v], timed(1, [&] { stream_value[v] = stream_sum(rgb, variants[v].fn, exec); }));
        }
        for (int lmax = 0; lmax < kernels; ++lmax) {
          const auto l = static_cast<std::size_t>(lmax);
          keep(kernel_time[l], timed(1, [&] {
            result[l] = project(rgb, layout, w, h, lmax, threads, envmap::ProjectionMethod::automatic, &name);
          }));
        }
      }
      double stream_gbs = 0.0;
      for (std::size_t v = 0; v < variants.size(); ++v) {
        const double t = stream_time[v].wall;
        stream_gbs = std::max(stream_gbs, bytes / t / 1e9);
        table.add({map, std::to_string(threads), std::string("stream (") + variants[v].name + ")", "-",
                   fmt(t, 4), fmt(stream_time[v].cpu / t, 2), fmt(texels / t / 1e6, 0),
                   fmt(bytes / t / 1e9, 2), "-", "sum " + sci(stream_value[v]), "-",
                   fmt(bench::peak_rss_mib(), 0)});
      }
      for (int lmax = 0; lmax < kernels; ++lmax) {
        const auto l = static_cast<std::size_t>(lmax);
        const sh::ShCoeffs& c = result[l];
        const double t = kernel_time[l].wall;
        if (threads == 1) one_thread.push_back(c);
        const double gbs = bytes / t / 1e9;
        const std::string ratio = fmt(100.0 * gbs / stream_gbs, 0) + "%";
        if (threads == all) ratios.push_back(map + " lmax " + std::to_string(lmax) + ": " + ratio);
        table.add({map, std::to_string(threads), name, std::to_string(lmax), fmt(t, 4),
                   fmt(kernel_time[l].cpu / t, 2), fmt(texels / t / 1e6, 0), fmt(gbs, 2), ratio,
                   sci(relative_error(c, reference[l])),
                   threads == 1 ? "-" : (bitwise_equal(c, one_thread[l]) ? "yes" : "NO"),
                   fmt(bench::peak_rss_mib(), 0)});
      }
    }
    // The instruction-set builds of the row kernel at lmax 4, one thread, rows in order.
    for (envmap::RowIsa isa : {envmap::RowIsa::baseline, envmap::RowIsa::avx2, envmap::RowIsa::best}) {
      const envmap::LatLongRowKernel kernel(w, h, 4, Mat3::identity(), isa);
      std::vector<double> grid(75), out(75);
      const Timing tm = timed(repeats, [&] {
        envmap::LatLongRowKernel::Scratch scratch;
        std::fill(grid.begin(), grid.end(), 0.0);
        const std::size_t row = static_cast<std::size_t>(w) * 3;
        for (int y = 0; y < h; ++y) {
          const std::span<const float> r(rgb.data() + static_cast<std::size_t>(y) * row, row);
          kernel.add_row(y, r, grid, scratch,
                         y + 1 < h ? std::span<const float>(r.data() + row, row) : std::span<const float>{},
                         layout);
        }
        kernel.to_frame(grid, out);
      });
      const double t = tm.wall;
      sh::ShCoeffs c(4, 3);
      std::copy(out.begin(), out.end(), c.data().begin());
      const std::string name = "row kernel build " + std::string(kernel.isa_name()) + " (direct)";
      table.add({map, "1", name, "4", fmt(t, 4), fmt(tm.cpu / t, 2), fmt(texels / t / 1e6, 0),
                 fmt(bytes / t / 1e9, 2),
                 "-", sci(relative_error(c, reference[4])), "-", fmt(bench::peak_rss_mib(), 0)});
    }
    for (int lmax = 0; lmax <= envmap::kMaxRowKernelLmax; ++lmax) {
      const Timing tm = reference_time[static_cast<std::size_t>(lmax)];
      const double t = tm.wall;
      const double gbs = bytes / t / 1e9;
      table.add({map, std::to_string(all), "per-texel (reference)", std::to_string(lmax),
                 fmt(t, 3), fmt(tm.cpu / t, 2), fmt(texels / t / 1e6, 1), fmt(gbs, 3), "-", "0 (is the reference)",
                 "-", fmt(bench::peak_rss_mib(), 0)});
    }
  }
  table.print(markdown);
  std::printf("\ntexel layout: %s", rgb_layout_name(layout));
  std::printf("\nbuffer pages: %s; on transparent huge pages: ",
              pages == Pages::huge ? "huge (advised MADV_HUGEPAGE)" : "normal (4 KiB)");
  for (std::size_t i = 0; i < page_notes.size(); ++i) std::printf("%s%s", i ? "; " : "", page_notes[i].c_str());
  std::printf("\nrow kernel throughput / streaming sum, %d threads: ", all);
  for (std::size_t i = 0; i < ratios.size(); ++i) std::printf("%s%s", i ? "; " : "", ratios[i].c_str());
  std::printf("\n");
  return 0;
}
