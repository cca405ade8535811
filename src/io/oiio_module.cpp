// SPDX-License-Identifier: MIT
#include "io/oiio_module.h"

#include <dlfcn.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <system_error>
#include <vector>

#include "core/error.h"
#include "core/version.h"

namespace shbake::io {
namespace {

struct Loaded {
  const OiioModuleApi* api = nullptr;
  std::string error;
};

// Where the module is looked for, in order: beside the running executable (lib/shbake/
// of an installation, lib/ of the build), then the bare name, which dlopen resolves through
// the run path of the calling object and LD_LIBRARY_PATH. The explicit paths come first
// because the calling object is not always the executable: AddressSanitizer intercepts
// dlopen, so the run path consulted becomes libasan's, which has none.
std::vector<std::string> candidates() {
  std::vector<std::string> out;
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const std::filesystem::path base = exe.parent_path().parent_path() / "lib";
    for (const auto& dir : {base / "shbake", base}) {
      const std::filesystem::path file = dir / kOiioModuleFile;
      if (std::filesystem::is_regular_file(file, ec)) out.push_back(file.string());
    }
  }
  out.emplace_back(kOiioModuleFile);
  return out;
}

Loaded load() {
  Loaded r;
  void* handle = nullptr;
  std::string why;  // the first failure: a module that exists but does not load says why
  for (const std::string& file : candidates()) {
    handle = ::dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle) break;
    const char* e = ::dlerror();
    if (why.empty()) why = e ? e : "unknown";
  }
  if (!handle) {
    r.error = std::string("cannot load ") + kOiioModuleFile + " (" + why + ")";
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
