// SPDX-License-Identifier: MIT
#include "io/exr_header_scan.h"

#include <array>
#include <cstdint>
#include <fstream>
#include <limits>
#include <optional>
#include <utility>

#include "core/error.h"

namespace shbake::io {
namespace {

constexpr std::uint32_t kMultiPartFlag = 0x1000;  // version field bit 12

// A name as OpenEXR reads it (Xdr::read with Name::MAX_LENGTH, whatever the long-names
// flag): at most 255 bytes and a \0; nullopt at the end of the file or if it is longer
// (OpenEXR then refuses the file).
std::optional<std::string> read_name(std::istream& in) {
  std::string s;
  for (int i = 0; i < 256; ++i) {
    const int c = in.get();
    if (c == std::char_traits<char>::eof()) return std::nullopt;
    if (c == 0) return s;
    s.push_back(static_cast<char>(c));
  }
  return std::nullopt;
}

std::optional<std::uint32_t> read_u32(std::istream& in) {
  std::array<unsigned char, 4> b{};
  if (!in.read(reinterpret_cast<char*>(b.data()), 4)) return std::nullopt;
  return std::uint32_t{b[0]} | std::uint32_t{b[1]} << 8 | std::uint32_t{b[2]} << 16 |
         std::uint32_t{b[3]} << 24;
}

// Bytes that OpenEXR 3.1 reads for the value of a fixed-size type whatever the declared
// size says (TypedAttribute<T>::readValueFrom reads the type's fields), or 0.
int fixed_value_size(const std::string& type) {
  static constexpr std::pair<const char*, int> kSizes[] = {
      {"box2i", 16}, {"box2f", 16}, {"v2i", 8}, {"v2f", 8}, {"v2d", 16}, {"v3i", 12},
      {"v3f", 12}, {"v3d", 24}, {"int", 4}, {"float", 4}, {"double", 8}, {"compression", 1},
      {"lineOrder", 1}, {"envmap", 1}, {"deepImageState", 1}, {"m33f", 36}, {"m33d", 72},
      {"m44f", 64}, {"m44d", 128}, {"tiledesc", 9}, {"rational", 8}, {"timecode", 8},
      {"keycode", 28}, {"chromaticities", 32}};
  for (const auto& [name, bytes] : kSizes) {
    if (type == name) return bytes;
  }
  return 0;
}

// a * b in decimal (a, b >= 0), or "a x b" if the product does not fit in 64 bits.
std::string product_text(std::int64_t a, std::int64_t b) {
  if (b == 0 || a <= std::numeric_limits<std::int64_t>::max() / b) return std::to_string(a * b);
  return std::to_string(a) + " x " + std::to_string(b);
}

}  // namespace

void check_exr_attribute_sizes(const std::string& path, std::int64_t max_pixels) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return;  // the decoder reports it
  const std::streamoff file_size = in.tellg();
  in.seekg(4);  // past the magic number
  const std::optional<std::uint32_t> version = read_u32(in);
  if (!version) return;
  const bool multipart = (*version & kMultiPartFlag) != 0;
  for (int header = 0;; ++header) {
    bool empty = true;
    for (;;) {
      const std::optional<std::string> name = read_name(in);
      if (!name) return;
      if (name->empty()) break;  // end of this header
      empty = false;
      const std::optional<std::string> type = read_name(in);
      const std::optional<std::uint32_t> raw = type ? read_u32(in) : std::nullopt;
      if (!raw) return;
      const auto size = static_cast<std::int32_t>(*raw);
      const auto refuse = [&](const std::string& declared, std::streamoff left) {
        throw Error(ErrorKind::invalid_input,
                    path + ": reading header: not a readable OpenEXR file (attribute '" + *name +
                        "' of header " + std::to_string(header) + " declares " + declared +
                        " bytes, but only " + std::to_string(left) + " remain in the file)");
      };
      const std::streamoff left = file_size - in.tellg();
      if (size < 0 || size > left) refuse(std::to_string(size), left);
      // Go on where OpenEXR goes on: past what it reads of the value, which for the types
      // it knows is not always the declared size.
      if (*type == "box2i" && *name == "dataWindow") {
        // The image's size: OpenEXR sizes its line buffers by it when the file is opened,
        // before ImageReader could apply --max-pixels.
        std::array<std::int64_t, 4> box{};
        for (std::int64_t& v : box) {
          const std::optional<std::uint32_t> raw_v = read_u32(in);
          if (!raw_v) return;
          v = static_cast<std::int32_t>(*raw_v);
        }
        const std::int64_t w = box[2] - box[0] + 1, h = box[3] - box[1] + 1;  // <= 2^32 each
        if (w > 0 && h > 0 && w > max_pixels / h) {
          throw Error(ErrorKind::limit, path + ": reading header: " + std::to_string(w) + "x" +
                                            std::to_string(h) + " is " + product_text(w, h) +
                                            " pixels, more than --max-pixels " + std::to_string(max_pixels));
        }
      } else if (*type == "tiledesc") {
        // The tile size: OpenEXR allocates a tile's buffers when the file is opened.
        const std::optional<std::uint32_t> tw = read_u32(in);
        const std::optional<std::uint32_t> th = tw ? read_u32(in) : std::nullopt;
        if (!th) return;
        if (*tw > 0 && *th > 0 && std::int64_t{*tw} > max_pixels / std::int64_t{*th}) {
          throw Error(ErrorKind::limit, path + ": reading header: tiles of " + std::to_string(*tw) + "x" +
                                            std::to_string(*th) + " are " + product_text(*tw, *th) +
                                            " pixels each, more than --max-pixels " + std::to_string(max_pixels));
        }
        in.seekg(1, std::ios::cur);  // the level and rounding modes
      } else if (const int fixed = fixed_value_size(*type); fixed > 0) {
        in.seekg(fixed, std::ios::cur);
      } else if (*type == "chlist") {
        for (;;) {  // channels until an empty name: a name and 16 bytes each
          const std::optional<std::string> channel = read_name(in);
          if (!channel) return;
          if (channel->empty()) break;
          in.seekg(16, std::ios::cur);
        }
      } else if (*type == "preview") {
        // Width and height, then 4 bytes per pixel, allocated before they are read.
        const std::optional<std::uint32_t> w = read_u32(in);
        const std::optional<std::uint32_t> h = w ? read_u32(in) : std::nullopt;
        if (!h) return;
        const std::streamoff rest = file_size - in.tellg();
        if (*w > 0 && *h > 0 && std::int64_t{*w} > rest / 4 / std::int64_t{*h}) {
          refuse(product_text(4 * std::int64_t{*w}, *h), rest);  // the pixels' bytes
        }
        in.seekg(4 * std::int64_t{*w} * std::int64_t{*h}, std::ios::cur);
      } else if (*type == "stringvector") {
        // Strings of an int32 length each, until the declared size is read; each is
        // allocated at its length before it is read.
        for (std::int64_t read = 0; read < size;) {
          const std::optional<std::uint32_t> length = read_u32(in);
          if (!length) return;
          const auto n = static_cast<std::int32_t>(*length);
          const std::streamoff rest = file_size - in.tellg();
          if (n < 0 || n > rest) refuse(std::to_string(n), rest);
          in.seekg(n, std::ios::cur);
          read += 4 + std::int64_t{n};
        }
      } else {
        in.seekg(size, std::ios::cur);
      }
      if (!in) return;
    }
    if (!multipart || empty) return;
  }
}

}  // namespace shbake::io
