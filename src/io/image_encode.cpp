// SPDX-License-Identifier: MIT
#include "io/image_encode.h"

#include "io/oiio_module.h"

namespace shbake::io {

std::string encode_image(const std::string& path, const ImageData& image) {
  return oiio_module("encoding " + path).encode_image(path, image);
}

}  // namespace shbake::io
