// SPDX-License-Identifier: MIT
#include "io/oiio_module.h"

#include <dlfcn.h>

#include <cstring>

#include "core/error.h"
#include "core/version.h"

namespace shbake::io {
namespace {

struct Loaded {
  const OiioModuleApi* api = nullptr;
  std::string error;
};

Loaded load() {
  Loaded r;
  void* handle = ::dlopen(kOiioModuleFile, RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* why = ::dlerror();
    r.error = std::string("cannot load ") + kOiioModuleFile + " (" + (why ? why : "unknown") + ")";
    return r;
  }
  using Entry = const OiioModuleApi* (*)();
  void* symbol = ::dlsym(handle, kOiioModuleEntry);
  if (!symbol) {
    r.error = std::string(kOiioModuleFile) + " has no entry point " + kOiioModuleEntry;
    return r;
  }
  Entry entry = nullptr;
  static_assert(sizeof(entry) == sizeof(symbol));
  std::memcpy(&entry, &symbol, sizeof(entry));
  const OiioModuleApi* api = entry();
  if (!api || api->abi != kOiioModuleAbi || !api->tool_version ||
      std::strcmp(api->tool_version, kToolVersion) != 0 || !api->open_source ||
      !api->encode_image) {
    r.error = std::string(kOiioModuleFile) + " belongs to another shbake build (expected " +
              kToolVersion + ", interface " + std::to_string(kOiioModuleAbi) + ")";
    return r;
  }
  r.api = api;
  return r;
}

}  // namespace

const OiioModuleApi& oiio_module(const std::string& purpose) {
  static const Loaded loaded = load();
  if (!loaded.api) {
    throw Error(ErrorKind::unsupported,
                purpose + ": needs OpenImageIO, but " + loaded.error +
                    "; OpenEXR and Radiance .hdr files are read without it");
  }
  return *loaded.api;
}

}  // namespace shbake::io
