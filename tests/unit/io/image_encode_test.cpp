// SPDX-License-Identifier: MIT
// io::encode_image through the OpenImageIO module (src/io/image_encode.h): a stop request
// ends the encoding with Cancelled (thrown by the host: the module only abandons the image),
// not with an encoding error; without one the same call gives the file's bytes.
#include <catch2/catch.hpp>

#include <atomic>
#include <csignal>
#include <string>

#include "core/cancel.h"
#include "io/image_encode.h"

namespace t_unit_io_image_encode_test {

using namespace shbake;

TEST_CASE("encoding an image stops when asked and gives an OpenEXR file otherwise", "[io][cancel]") {
  io::ImageData image;
  image.width = 64;
  image.height = 32;
  image.channels = {"R", "G", "B"};
  image.encoding = io::ImageEncoding::exr_float;
  image.pixels.assign(64 * 32 * 3, 0.5f);
  std::atomic<int> flag{SIGTERM};
  image.cancel = CancelToken(flag);
  CHECK_THROWS_AS(io::encode_image("mem.exr", image), Cancelled);
  flag = 0;
  const std::string bytes = io::encode_image("mem.exr", image);
  REQUIRE(bytes.size() > 4);
  CHECK(bytes.substr(0, 4) == std::string("\x76\x2f\x31\x01", 4));  // the OpenEXR magic number
}

}  // namespace t_unit_io_image_encode_test
