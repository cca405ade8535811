// SPDX-License-Identifier: MIT
#include "envmap/latlong_transform.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "core/buffer.h"
#include "core/error.h"
#include "core/real_fft.h"
#include "envmap/latlong.h"

namespace shbake::envmap {
namespace {

constexpr double kSqrt2 = 1.41421356237309504880168872420969808;
constexpr int kMaxFourierTasks = 16;

// Task boundaries over the orders 0..lmax of about equal work (order m costs about
// lmax - m + 2 degrees), from lmax alone.
std::vector<int> order_split(int lmax) {
  const int tasks = std::clamp((lmax + 1) / 32, 1, 64);
  double total = 0.0;
  for (int m = 0; m <= lmax; ++m) total += lmax - m + 2;
  std::vector<int> bounds{0};
  double done = 0.0;
  for (int m = 0; m <= lmax; ++m) {
    done += lmax - m + 2;
    const auto k = static_cast<double>(bounds.size());
    if (static_cast<int>(bounds.size()) < tasks && done >= total * k / tasks) bounds.push_back(m + 1);
  }
  if (bounds.back() != lmax + 1) bounds.push_back(lmax + 1);
  return bounds;
}

}  // namespace

struct LatLongTransform::State {
  int width;
  int height;
  int lmax;
  LatLongTransformOptions options;
  int bins;         // Fourier bins kept: min(lmax, W/2) + 1
  int half;         // upper-half rows that wait for a mirror row: H / 2
  int pairs;        // ring pairs: H - half (the equator of an odd height is one)
  int chunk_rings;  // ring slots of a chunk, a multiple of kRingLanes
  RealFft fft;
  LegendreTables tables;
  std::vector<int> bin_of_m;
  std::vector<unsigned char> conj_of_m;
  std::vector<int> split;
  // Large arrays are left uninitialised and first written by the parallel stages
  // (core/buffer.h, RawBuffer): scatter writes every row's bins before fill_bin reads
  // them, and the first chunk's tasks zero their own orders' sums.
  RawBuffer<double> upper;  // half x bins x 6: dOmega X of channels 0..2, re then im
  RawBuffer<double> lower;  // chunk_rings x bins x 6: the same for the chunk's lower rows
  std::vector<double> z, u, s;
  std::vector<int> live_until;  // per block of the chunk (RingChunk::live_until)
  RawBuffer<double> sums;  // m-major (accumulate_ring_legendre)
  // One per Fourier task: the FFT's workspace and a batch in and out.
  struct Task {
    explicit Task(const RealFft& f)
        : fft(f), in(static_cast<std::size_t>(f.size()) * kFftBatch),
          re(static_cast<std::size_t>(f.bins()) * kFftBatch), im(re.size()) {}
    RealFft::Workspace fft;
    Buffer<double> in, re, im;
  };
  std::vector<std::unique_ptr<Task>> work;
  int next_row = 0;
  int chunk_first = 0;  // first pair of the current chunk

  State(int w, int h, int l, const LatLongTransformOptions& o)
      : width(w), height(h), lmax(l), options(o), bins(std::min(l, w / 2) + 1), half(h / 2),
        pairs(h - h / 2), chunk_rings(std::min(kChunkPairs, (pairs + kRingLanes - 1) / kRingLanes * kRingLanes)),
        fft(w, o.isa), tables(l, o.exec) {}

  int chunk_end() const noexcept { return std::min(chunk_first + chunk_rings, pairs); }
  void begin_chunk();
  void fourier(int y0, int y1, std::span<const float> rgb);
  void scatter(int y, int c, const double* re, const double* im, int lane);
  void chunk_geometry();
  void fill_bin(int k, std::span<double> out) const;
  void sum_chunk();
};

LatLongTransform::LatLongTransform(int width, int height, int lmax,
                                   const LatLongTransformOptions& options) {
  if (width < 1 || height < 1) {
    throw Error(ErrorKind::invalid_argument, "lat-long transform needs a positive size, got " +
                                                 std::to_string(width) + "x" + std::to_string(height));
  }
  (void)sh::ShCoeffs(lmax, 1);  // validates lmax with the library's message
  state_ = std::make_unique<State>(width, height, lmax, options);
  State& s = *state_;
  const auto bins = static_cast<std::size_t>(s.bins);
  const auto rings = static_cast<std::size_t>(s.chunk_rings);
  s.bin_of_m.resize(static_cast<std::size_t>(lmax) + 1);
  s.conj_of_m.resize(static_cast<std::size_t>(lmax) + 1);
  for (int m = 0; m <= lmax; ++m) {
    int k = m % width;
    const bool conj = 2 * k > width;
    if (conj) k = width - k;
    s.bin_of_m[static_cast<std::size_t>(m)] = k;
    s.conj_of_m[static_cast<std::size_t>(m)] = conj ? 1 : 0;
  }
  s.split = order_split(lmax);
  s.upper = RawBuffer<double>(static_cast<std::size_t>(s.half) * bins * 6);
  s.lower = RawBuffer<double>(rings * bins * 6);
  s.z.assign(rings, 0.0);
  s.u.assign(rings, 1.0);
  s.s.assign(rings, 1.0);
  s.live_until.assign(rings / kRingLanes, 0);
  s.sums = RawBuffer<double>(s.tables.sums_size());
  // Fourier tasks: one per thread, at most kMaxFourierTasks (each holds about 4 W
  // batch elements of 64 bytes; a strip of 64 rows has 24 batches).
  const int tasks = std::min(resolve_threads(options.exec), kMaxFourierTasks);
  for (int t = 0; t < tasks; ++t) s.work.push_back(std::make_unique<State::Task>(s.fft));
  s.begin_chunk();
}

LatLongTransform::~LatLongTransform() = default;

// Slots beyond the last pair of a partial chunk: a finite ring (fill_bin gives it zero data).
void LatLongTransform::State::begin_chunk() {
  const int used = chunk_end() - chunk_first;
  for (auto r = static_cast<std::size_t>(used); r < static_cast<std::size_t>(chunk_rings); ++r) {
    z[r] = 0.0;
    u[r] = 1.0;
    s[r] = 1.0;
  }
}

// Row y, channel c of a transformed batch (lane `lane`), weighted by the row's solid angle,
// into `upper` (rows of the upper half, which wait for their mirror rows) or `lower` (the
// current chunk's lower rows and the equator), bins contiguous.
void LatLongTransform::State::scatter(int y, int c, const double* re, const double* im, int lane) {
  const double w = latlong_texel_solid_angle(y, width, height);
  const auto uc = static_cast<std::size_t>(c);
  const auto nb = static_cast<std::size_t>(bins);
  const auto row = static_cast<std::size_t>(y < half ? y : y - half - chunk_first);
  double* dst = (y < half ? upper.data() : lower.data()) + row * nb * 6;
  for (std::size_t k = 0; k < nb; ++k) {
    dst[k * 6 + uc] = w * re[k * kFftBatch + static_cast<std::size_t>(lane)];
    dst[k * 6 + 3 + uc] = w * im[k * kFftBatch + static_cast<std::size_t>(lane)];
  }
}

// The complete chunk's ring geometry and the order from which each block is skipped
// (blocks in parallel: each is independent).
void LatLongTransform::State::chunk_geometry() {
  const int used = chunk_end() - chunk_first;
  for (int r = 0; r < used; ++r) {
    // The pair's north ring (the row itself at the equator), as sh::Basis sees it.
    const int mirror = height - 1 - (half + chunk_first + r);
    const Vec3 d = latlong_to_dir(0.5, (mirror + 0.5) / height);
    const auto ur = static_cast<std::size_t>(r);
    z[ur] = d.y;
    s[ur] = d.z;
    u[ur] = d.z * d.z / (1.0 + d.y);
  }
  // Rings run from the equator towards the pole, so a block's first ring has its largest s.
  parallel_for(options.exec, live_until.size(), [&](std::size_t k) {
    const std::size_t r = k * kRingLanes;
    live_until[k] = static_cast<int>(r) < used ? ring_live_until(tables, z[r], s[r]) : 0;
  });
}

// Bin k of the complete chunk: S = F_north + F_south and D = F_north - F_south in the
// layout of RingChunk::fill_bin (12 runs over the rings, zero for padding rings). At the
// equator (the pair's two rows are one) S = D = F.
void LatLongTransform::State::fill_bin(int k, std::span<double> out) const {
  const int used = chunk_end() - chunk_first;
  const auto rings = static_cast<std::size_t>(chunk_rings);
  const auto nb = static_cast<std::size_t>(bins);
  const auto uk = static_cast<std::size_t>(k);
  for (int r = 0; r < used; ++r) {
    const int y = half + chunk_first + r, mirror = height - 1 - y;
    const double* south = lower.data() + (static_cast<std::size_t>(r) * nb + uk) * 6;
    const double* north = mirror == y ? nullptr : upper.data() + (static_cast<std::size_t>(mirror) * nb + uk) * 6;
    const auto ur = static_cast<std::size_t>(r);
    for (std::size_t i = 0; i < 6; ++i) {
      const double a = north != nullptr ? north[i] : south[i];
      const double b = north != nullptr ? south[i] : 0.0;
      out[i * rings + ur] = a + b;
      out[(6 + i) * rings + ur] = a - b;
    }
  }
  for (std::size_t a = 0; a < 12; ++a) {
    std::fill(out.begin() + static_cast<std::ptrdiff_t>(a * rings + static_cast<std::size_t>(used)),
              out.begin() + static_cast<std::ptrdiff_t>((a + 1) * rings), 0.0);
  }
}

// Rows [y0, y1), all in the upper half or all in the current chunk.
void LatLongTransform::State::fourier(int y0, int y1, std::span<const float> rgb) {
  const auto w = static_cast<std::size_t>(width);
  const int sequences = 3 * (y1 - y0);
  const int batches = (sequences + kFftBatch - 1) / kFftBatch;
  const int tasks = std::min(batches, static_cast<int>(work.size()));
  parallel_for(options.exec, static_cast<std::size_t>(tasks), [&](std::size_t t) {
    Task& task = *work[t];
    Buffer<double>& in = task.in;
    const int first = static_cast<int>(t) * batches / tasks;
    const int last = (static_cast<int>(t) + 1) * batches / tasks;
    for (int b = first; b < last; ++b) {
      // The batch's sequences side by side, one 64-byte line of `in` per texel column
      // (a lane past the last sequence reads zeros: stride 0 over one zero).
      constexpr float kZero = 0.0f;
      std::array<const float*, kFftBatch> src{};
      std::array<std::size_t, kFftBatch> step{};
      for (int lane = 0; lane < kFftBatch; ++lane) {
        const int q = b * kFftBatch + lane;
        const auto ul = static_cast<std::size_t>(lane);
        src[ul] = q < sequences ? rgb.data() + static_cast<std::size_t>(q / 3) * w * 3 + static_cast<std::size_t>(q % 3)
                                : &kZero;
        step[ul] = q < sequences ? 3 : 0;
      }
      for (std::size_t j = 0; j < w; ++j) {
        double* column = in.data() + j * kFftBatch;
        for (std::size_t lane = 0; lane < kFftBatch; ++lane) column[lane] = static_cast<double>(src[lane][step[lane] * j]);
      }
      fft.forward(in, task.re, task.im, task.fft);
      for (int lane = 0; lane < kFftBatch; ++lane) {
        const int q = b * kFftBatch + lane;
        if (q < sequences) scatter(y0 + q / 3, q % 3, task.re.data(), task.im.data(), lane);
      }
    }
  });
}

void LatLongTransform::State::sum_chunk() {
  chunk_geometry();
  const RingChunk c{chunk_rings, z.data(), u.data(), s.data(),
                    [this](int k, std::span<double> out) { fill_bin(k, out); }, live_until.data()};
  parallel_for(options.exec, split.size() - 1, [&](std::size_t i) {
    const std::span<double> all(sums.data(), sums.size());
    if (chunk_first == 0) {
      const std::size_t begin = tables.sums_offset(split[i]), end = tables.sums_offset(split[i + 1]);
      std::fill(all.begin() + static_cast<std::ptrdiff_t>(begin), all.begin() + static_cast<std::ptrdiff_t>(end), 0.0);
    }
    accumulate_ring_legendre(tables, c, split[i], split[i + 1], bin_of_m, all, options.isa);
  });
}

void LatLongTransform::add_rows(const Strip& strip) {
  const int y0 = strip.y0, rows = strip.rows;
  const std::span<const float> rgb = strip.rgb;
  State& s = *state_;
  const auto w = static_cast<std::size_t>(s.width);
  if (strip.layout != RgbLayout::interleaved) {
    throw Error(ErrorKind::internal, std::string("LatLongTransform::add_rows: strips must be interleaved, got ") +
                                         rgb_layout_name(strip.layout));
  }
  if (y0 != s.next_row || rows < 1 || y0 + rows > s.height ||
      rgb.size() != 3 * w * static_cast<std::size_t>(rows)) {
    throw Error(ErrorKind::internal, "LatLongTransform::add_rows: strip at row " +
                                         std::to_string(y0) + " does not follow row " +
                                         std::to_string(s.next_row));
  }
  const int end = y0 + rows;
  int y = y0;
  while (y < end) {
    const int chunk_last = s.half + s.chunk_end();  // one past the chunk's last row
    const int stop = std::min(end, y < s.half ? s.half : chunk_last);
    s.fourier(y, stop, rgb.subspan(static_cast<std::size_t>(y - y0) * w * 3,
                                   static_cast<std::size_t>(stop - y) * w * 3));
    y = stop;
    if (y == chunk_last) {
      s.sum_chunk();
      s.chunk_first = s.chunk_end();
      if (s.chunk_first < s.pairs) s.begin_chunk();
    }
  }
  s.next_row = end;
}

bool LatLongTransform::complete() const noexcept { return state_->next_row == state_->height; }

sh::ShCoeffs LatLongTransform::result() const {
  const State& s = *state_;
  if (!complete()) {
    throw Error(ErrorKind::internal, "LatLongTransform::result: only " +
                                         std::to_string(s.next_row) + " of " +
                                         std::to_string(s.height) + " rows were added");
  }
  // C_l,+-m = sqrt(2) {Re, Im} of e^{i m phi_0} A_lm (A conjugated where the bin was folded).
  // Every value is written once, by the order blocks of the sums in parallel (reading
  // each order's sums in sequence).
  sh::ShCoeffs out(s.lmax, 3, sh::unwritten);
  const auto data = out.data();
  const std::int64_t w = s.width;
  parallel_for(s.options.exec, s.split.size() - 1, [&](std::size_t block) {
    for (int m = s.split[block]; m < s.split[block + 1]; ++m) {
      const std::int64_t turn = (static_cast<std::int64_t>(m) * (w - 1)) % (2 * w);
      const UnitRoot phase = unit_root(-turn, 2 * w);  // e^{+2 pi i turn / (2W)}
      const bool conj = s.conj_of_m[static_cast<std::size_t>(m)] != 0;
      const double* sums = s.sums.data() + s.tables.sums_offset(m);
      const double* scale = s.tables.scale(m);  // the sums are of P̄_lm / d_lm
      for (int l = m; l <= s.lmax; ++l) {
        const auto pos = static_cast<std::size_t>(l * (l + 1) + m) * 3;
        const auto neg = static_cast<std::size_t>(l * (l + 1) - m) * 3;
        const double* a = sums + 6 * static_cast<std::size_t>(l - m);
        const double d = scale[l - m];
        for (std::size_t c = 0; c < 3; ++c) {
          if (m == 0) {
            data[pos + c] = d * a[c];
            continue;
          }
          const double ar = d * a[c], ai = d * (conj ? -a[3 + c] : a[3 + c]);
          data[pos + c] = kSqrt2 * (phase.re * ar - phase.im * ai);
          data[neg + c] = kSqrt2 * (phase.re * ai + phase.im * ar);
        }
      }
    }
  });
  return out;
}

}  // namespace shbake::envmap
