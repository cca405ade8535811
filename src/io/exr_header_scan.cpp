// SPDX-License-Identifier: MIT
#include "io/exr_header_scan.h"

#include <array>
#include <cstdint>
#include <fstream>
#include <optional>

#include "core/error.h"

namespace shbake::io {
namespace {

constexpr std::uint32_t kMultiPartFlag = 0x1000;  // version field bit 12
constexpr int kMaxName = 256;                     // long names: 255 characters and \0

// A \0-terminated string of at most kMaxName bytes, or nullopt (end of file, too long).
std::optional<std::string> read_name(std::istream& in) {
  std::string s;
  for (int i = 0; i < kMaxName; ++i) {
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

}  // namespace

void check_exr_attribute_sizes(const std::string& path) {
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
      const std::streamoff left = file_size - in.tellg();
      if (size < 0 || size > left) {
        throw Error(ErrorKind::invalid_input,
                    path + ": reading header: not a readable OpenEXR file (attribute '" + *name +
                        "' of header " + std::to_string(header) + " declares " + std::to_string(size) +
                        " bytes, but only " + std::to_string(left) + " remain in the file)");
      }
      in.seekg(size, std::ios::cur);
    }
    if (!multipart || empty) return;
  }
}

}  // namespace shbake::io
