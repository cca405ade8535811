// SPDX-License-Identifier: MIT
#include "io/output_set.h"

#include <OpenImageIO/imageio.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/error.h"

namespace shbake::io {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const std::string& path, const std::string& step, int err) {
  throw Error(ErrorKind::io, path + ": cannot write output: " + step + ": " + std::strerror(err));
}

void sync_file(const std::string& temp, const std::string& path) {
  const int fd = ::open(temp.c_str(), O_RDONLY);
  if (fd < 0) fail(path, "reopening to flush", errno);
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0) fail(path, "flushing", err);
}

std::string oiio_message(const OIIO::ImageOutput* out) {
  std::string msg = out ? out->geterror() : OIIO::geterror();
  if (msg.empty()) msg = OIIO::geterror();
  if (const auto nl = msg.find('\n'); nl != std::string::npos) msg = msg.substr(0, nl);
  return msg.empty() ? "unknown error" : msg;
}

}  // namespace

OutputSet::~OutputSet() {
  for (const auto& [temp, target] : staged_) std::remove(temp.c_str());
}

std::string OutputSet::stage(const std::string& path) {
  const fs::path target(path);
  std::error_code ec;
  if (fs::is_directory(target, ec)) {
    throw Error(ErrorKind::io, path + ": cannot write output: is a directory");
  }
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::string pattern = (dir / ("." + target.filename().string() + ".tmp-XXXXXX")).string();
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  const int fd = ::mkstemp(name.data());
  if (fd < 0) fail(path, "creating a temporary file in " + dir.string(), errno);
  staged_.emplace_back(name.data(), path);
  // mkstemp creates the file 0600; give it the mode a plain creat() would have.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  const int rc = ::fchmod(fd, 0666 & ~mask);
  const int err = errno;
  ::close(fd);
  if (rc != 0) fail(path, "setting permissions", err);
  return staged_.back().first;
}

void OutputSet::add_text(const std::string& path, std::string_view bytes) {
  const std::string temp = stage(path);
  const int fd = ::open(temp.c_str(), O_WRONLY | O_TRUNC);
  if (fd < 0) fail(path, "opening the temporary file", errno);
  const char* p = bytes.data();
  std::size_t left = bytes.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      fail(path, "writing", err);
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  const int rc = ::fsync(fd);
  const int err = errno;
  if (::close(fd) != 0 || rc != 0) fail(path, "flushing", rc != 0 ? err : errno);
}

void OutputSet::add_image(const std::string& path, const ImageData& image) {
  const int nch = static_cast<int>(image.channels.size());
  if (image.width < 1 || image.height < 1 || nch < 1 ||
      image.pixels.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) *
                                  static_cast<std::size_t>(nch)) {
    throw Error(ErrorKind::internal, path + ": image size does not match its pixels");
  }
  const std::string temp = stage(path);
  const bool png = image.encoding == ImageEncoding::png8;
  auto out = OIIO::ImageOutput::create(png ? "png" : "openexr");
  if (!out) throw Error(ErrorKind::io, path + ": cannot write output: " + oiio_message(nullptr));
  OIIO::ImageSpec spec(image.width, image.height, nch, png ? OIIO::TypeUInt8 : OIIO::TypeFloat);
  spec.channelnames = image.channels;
  spec.alpha_channel = -1;
  for (int c = 0; c < nch; ++c) {
    if (image.channels[static_cast<std::size_t>(c)] == "A") spec.alpha_channel = c;
  }
  if (png) {
    spec.attribute("oiio:UnassociatedAlpha", 1);
    if (!image.color_space.empty()) spec.attribute("oiio:ColorSpace", image.color_space);
  } else {
    spec.attribute("compression", "zip");
    // OpenImageIO stamps EXR files with the current time unless DateTime is set; outputs
    // carry no timestamps (formats/conventions.md, "Determinism").
    spec.attribute("DateTime", "");
  }
  for (const auto& [key, value] : image.metadata) spec.attribute(key, value);
  if (!out->open(temp, spec) || !out->write_image(OIIO::TypeFloat, image.pixels.data()) || !out->close()) {
    throw Error(ErrorKind::io, path + ": cannot write output: " + oiio_message(out.get()));
  }
  sync_file(temp, path);
}

void OutputSet::commit() {
  for (std::size_t i = 0; i < staged_.size(); ++i) {
    const auto& [temp, target] = staged_[i];
    if (std::rename(temp.c_str(), target.c_str()) != 0) {
      const int err = errno;
      staged_.erase(staged_.begin(), staged_.begin() + static_cast<std::ptrdiff_t>(i));
      fail(target, "renaming the temporary file into place", err);
    }
  }
  staged_.clear();
}

}  // namespace shbake::io
