// SPDX-License-Identifier: MIT
// OpenColorIO's side of io/color.h (internal to src/io): what the colour context
// (color.cpp), the conversion of texels (color_apply.cpp) and the built-in config
// (color_builtin.cpp) share.
#pragma once

#include <OpenColorIO/OpenColorIO.h>

#include "core/mat3.h"
#include "io/color.h"

namespace shbake::io {

namespace OCIO = OCIO_NAMESPACE;

struct ColorConversion::Cpu {
  OCIO::ConstCPUProcessorRcPtr processor;
};

namespace color_ocio {

/// The OCIO transform out = m * in on R, G, B (no offset, alpha untouched).
OCIO::MatrixTransformRcPtr matrix_transform(const Mat3& m);

/// shbake's built-in config (io/color.h), validated.
OCIO::ConstConfigRcPtr build_builtin_config();

}  // namespace color_ocio
}  // namespace shbake::io
