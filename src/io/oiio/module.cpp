// SPDX-License-Identifier: MIT
// Entry point of libshbake-oiio.so (see io/oiio_module.h).
#include "core/version.h"
#include "io/oiio/oiio_impl.h"
#include "io/oiio_module.h"

extern "C" __attribute__((visibility("default"))) const shbake::io::OiioModuleApi*
shbake_oiio_module() {
  static const shbake::io::OiioModuleApi api{shbake::io::kOiioModuleAbi, shbake::kToolVersion,
                                             &shbake::io::oiio::open_source,
                                             &shbake::io::oiio::encode_image};
  return &api;
}
