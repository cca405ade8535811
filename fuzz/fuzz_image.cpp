// SPDX-License-Identifier: MIT
// libFuzzer target: arbitrary bytes through the project's image loader (io::ImageReader)
// with the native decoders only (--decoder native: OpenEXR, Radiance RGBE), a small
// --max-pixels and every strip read. Inputs without an OpenEXR or Radiance magic number are
// skipped; OpenImageIO, which is not this project's code, is never used. A shbake::Error is the expected outcome
// of bad input; anything else escaping, a crash, a hang or a sanitizer report is a defect.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <unistd.h>

#include "core/error.h"
#include "io/image_reader.h"

namespace {

// 64 Kpixel: enough for every seed, small enough that absurd sizes are refused at once.
constexpr std::int64_t kMaxPixels = std::int64_t{1} << 16;

bool native_magic(const std::uint8_t* data, std::size_t size) {
  const bool exr = size >= 4 && data[0] == 0x76 && data[1] == 0x2f && data[2] == 0x31 &&
                   data[3] == 0x01;
  const bool rgbe = size >= 2 && data[0] == '#' && data[1] == '?';
  return exr || rgbe;
}

// One file per process, rewritten for every input.
const std::string& scratch_path() {
  static const std::string path = [] {
    const char* dir = std::getenv("TMPDIR");
    std::string templ = std::string(dir && *dir ? dir : "/tmp") + "/shbake-fuzz-image-XXXXXX";
    const int fd = ::mkstemp(templ.data());
    if (fd < 0) std::abort();
    ::close(fd);
    return templ;
  }();
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (!native_magic(data, size)) return 0;
  const std::string& path = scratch_path();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
  try {
    shbake::io::ReadOptions options;
    options.max_pixels = kMaxPixels;
    options.decoder = shbake::io::Decoder::native;
    shbake::io::ImageReader reader(path, options);
    const auto& h = reader.header();
    std::vector<float> strip;
    for (int y0 = 0; y0 < h.height; y0 += reader.strip_rows()) {
      const int y1 = std::min(h.height, y0 + reader.strip_rows());
      strip.resize(static_cast<std::size_t>(3) * static_cast<std::size_t>(h.width) *
                   static_cast<std::size_t>(y1 - y0));
      reader.read_rgb_rows(y0, y1, strip);
    }
  } catch (const shbake::Error& e) {
    if (e.kind() == shbake::ErrorKind::internal) std::abort();
  }
  return 0;
}
