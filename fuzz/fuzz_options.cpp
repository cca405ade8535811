// SPDX-License-Identifier: MIT
// libFuzzer target: option values a user types. The first byte picks the parser: --axes
// (Axes::parse), --rotate (parse_rotation), --input-colorspace / --working-colorspace
// (io::ColorContext with the built-in OpenColorIO config). Bad values must end in a
// shbake::Error; a parsed rotation must be orthogonal (checked here: a closed property).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "core/axes.h"
#include "core/error.h"
#include "core/rotation.h"
#include "io/color.h"

namespace {

// |R^T R - I| entries above this mean the parser built a non-rotation: parse_rotation
// orthonormalises in double, so a few ulps of 1 is all a correct result can be off.
constexpr double kOrthogonality = 1e-9;

void check_orthogonal(const shbake::Mat3& m) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      double dot = 0.0;
      for (int k = 0; k < 3; ++k) dot += m(k, i) * m(k, j);
      if (std::fabs(dot - (i == j ? 1.0 : 0.0)) > kOrthogonality) std::abort();
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1 || size > 256) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    switch (data[0] % 4) {
      case 0: (void)shbake::Axes::parse(text); break;
      case 1: check_orthogonal(shbake::parse_rotation(text).matrix); break;
      case 2: {
        shbake::io::ColorOptions options;
        options.input_space = std::string(text);
        const shbake::io::ColorContext context(options);
        break;
      }
      default: {
        shbake::io::ColorOptions options;
        options.working_space = std::string(text);
        const shbake::io::ColorContext context(options);
        break;
      }
    }
  } catch (const shbake::Error& e) {
    if (e.kind() == shbake::ErrorKind::internal) std::abort();
  }
  return 0;
}
