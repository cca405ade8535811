// SPDX-License-Identifier: MIT
#include "bake/strip_queue.h"

#include <algorithm>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>

#include "core/buffer.h"

namespace shbake::bake {
namespace {

struct StripDesc {
  std::size_t file;
  int y0;
  int y1;
};

}  // namespace

// Strip i lives in buffer i % N. The reader may decode strip i once the caller has
// released strip i - N (released > i - N); the caller may take strip i once it is decoded
// (decoded > i) or has failed (failed_at == i). All counters are guarded by `mutex`, which
// also orders every buffer's writes before its reads.
struct StripQueue::State {
  std::vector<io::ImageReader*> readers;
  std::vector<StripDesc> strips;
  bool background;
  RgbLayout layout;
  std::size_t ring;
  std::vector<Buffer<float>> buffers;  // core/buffer.h: aligned, huge pages for the row kernel

  std::mutex mutex;
  std::condition_variable reader_wait;
  std::condition_variable caller_wait;
  std::size_t decoded = 0;
  std::size_t released = 0;
  std::size_t failed_at = SIZE_MAX;
  std::exception_ptr error;
  bool stop = false;

  std::size_t next = 0;  // strip the caller takes next (caller's thread only)
  std::thread thread;

  std::span<float> decode(std::size_t i) {
    const StripDesc& s = strips[i];
    io::ImageReader& r = *readers[s.file];
    Buffer<float>& buf = buffers[i % ring];
    buf.resize(std::size_t{3} * static_cast<std::size_t>(r.header().width) *
               static_cast<std::size_t>(s.y1 - s.y0));
    r.read_rgb_rows(s.y0, s.y1, buf, layout);
    return buf;
  }

  void run_reader() {
    for (std::size_t i = 0; i < strips.size(); ++i) {
      {
        std::unique_lock lock(mutex);
        reader_wait.wait(lock, [&] { return stop || released + ring > i; });
        if (stop) return;
      }
      try {
        decode(i);
      } catch (...) {
        const std::lock_guard lock(mutex);
        error = std::current_exception();
        failed_at = i;
        caller_wait.notify_one();
        return;
      }
      const std::lock_guard lock(mutex);
      decoded = i + 1;
      caller_wait.notify_one();
    }
  }
};

StripQueue::StripQueue(std::span<io::ImageReader* const> readers, const StripQueueOptions& options)
    : state_(std::make_unique<State>()) {
  State& s = *state_;
  s.readers.assign(readers.begin(), readers.end());
  for (std::size_t k = 0; k < s.readers.size(); ++k) {
    const int height = s.readers[k]->header().height, strip = s.readers[k]->strip_rows();
    for (int y0 = 0; y0 < height; y0 += strip) s.strips.push_back({k, y0, std::min(height, y0 + strip)});
  }
  s.background = options.background && s.strips.size() > 1;
  s.layout = options.layout;
  s.ring = s.background ? static_cast<std::size_t>(std::max(2, options.buffers)) : 1;
  s.buffers.resize(s.ring);
  if (s.background) s.thread = std::thread([&s] { s.run_reader(); });
}

StripQueue::~StripQueue() {
  State& s = *state_;
  if (!s.thread.joinable()) return;
  {
    const std::lock_guard lock(s.mutex);
    s.stop = true;
  }
  s.reader_wait.notify_one();
  s.thread.join();
}

std::optional<StripQueue::Strip> StripQueue::next() {
  State& s = *state_;
  const std::size_t i = s.next;
  if (i >= s.strips.size()) return std::nullopt;
  const StripDesc& d = s.strips[i];
  std::span<float> rgb;
  if (s.background) {
    std::unique_lock lock(s.mutex);
    s.released = i;  // the strip returned last time (i - 1) is done with
    s.reader_wait.notify_one();
    s.caller_wait.wait(lock, [&] { return s.decoded > i || s.failed_at == i; });
    if (s.decoded <= i) std::rethrow_exception(s.error);
    rgb = s.buffers[i % s.ring];
  } else {
    rgb = s.decode(i);
  }
  s.next = i + 1;
  return Strip{d.file, d.y0, d.y1 - d.y0, rgb, s.layout};
}

}  // namespace shbake::bake
