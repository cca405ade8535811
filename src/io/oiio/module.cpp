// SPDX-License-Identifier: MIT
// Entry point of libshbake-oiio.so (see io/oiio_module.h).
#include <OpenImageIO/imageio.h>

#include "core/version.h"
#include "io/oiio/oiio_impl.h"
#include "io/oiio_module.h"

extern "C" __attribute__((visibility("default"))) const shbake::io::OiioModuleApi*
shbake_oiio_module() {
  // OpenImageIO and the OpenEXR inside it decode and encode on the calling thread: no
  // thread pool of their own, whose workers would ignore --threads and outlive the run.
  static const bool single_threaded = [] {
    OIIO::attribute("threads", 1);
    OIIO::attribute("exr_threads", -1);
    return true;
  }();
  (void)single_threaded;
  static const shbake::io::OiioModuleApi api{shbake::io::kOiioModuleAbi, shbake::kToolVersion,
                                             &shbake::io::oiio::open_source,
                                             &shbake::io::oiio::encode_image};
  return &api;
}
