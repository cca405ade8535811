// SPDX-License-Identifier: MIT
// The decoding stage of project_map: the strips of one or more image files, in order, with
// decoding of the next strips overlapped with the caller's work on the current one.
//
// With `background` set, a reader thread decodes strip k+1, k+2, ... (io::ImageReader)
// into a fixed ring of `buffers` strip buffers while the caller works on strip k; it blocks
// when every buffer is full, so memory stays at `buffers` strips whatever the image size.
// Without it, next() decodes on the calling thread. Either way the caller sees the same
// strips with the same values in the same order, so everything computed from them is
// identical; only the decoding happens elsewhere (OpenImageIO's readers are used by one
// thread at a time: the reader thread after construction). Strips are decoded in the texel
// layout of StripQueueOptions::layout (core/rgb_layout.h).
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "core/rgb_layout.h"
#include "io/image_reader.h"

namespace shbake::bake {

struct StripQueueOptions {
  bool background = true;
  /// Strip buffers in the ring (at least 2 with a reader thread: one being decoded, one
  /// being worked on). Four let the reader decode the next DWAB chunk of 256 rows (four
  /// strips) while the caller is still on the previous one.
  int buffers = 4;
  /// The texel layout of every strip (core/rgb_layout.h).
  RgbLayout layout = RgbLayout::interleaved;
};

class StripQueue {
 public:
  struct Strip {
    std::size_t file = 0;  ///< index into the readers
    int y0 = 0;            ///< first row within that file
    int rows = 0;
    std::span<float> rgb;  ///< 3 * width * rows floats, writable in place
    RgbLayout layout = RgbLayout::interleaved;  ///< StripQueueOptions::layout
  };

  /// `readers` must outlive the queue and not be used by anyone else while it exists.
  StripQueue(std::span<io::ImageReader* const> readers, const StripQueueOptions& options);
  /// Stops the reader thread (after the strip it is decoding) and joins it.
  ~StripQueue();
  StripQueue(const StripQueue&) = delete;
  StripQueue& operator=(const StripQueue&) = delete;

  /// The next strip of the files in order, or nullopt after the last one. The strip's
  /// buffer stays valid until the following call. A decoding error (io::ImageReader's
  /// Error) is thrown by the call that would have returned the failed strip, after every
  /// strip before it was returned.
  std::optional<Strip> next();

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace shbake::bake
