// SPDX-License-Identifier: MIT
#include "io/image_reader.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <tuple>
#include <utility>

#include "core/error.h"
#include "io/exr_header_scan.h"
#include "io/files.h"
#include "io/image_source.h"
#include "io/oiio_module.h"

namespace shbake::io {
namespace {

// Missing, unreadable or not a regular file is an I/O problem, found before any decoder
// opens the file (opening a FIFO would block until someone writes to it).
void check_readable(const std::string& path) { check_input_file(path); }

constexpr int kStripRows = 64;

enum class FileKind { openexr, radiance, other };

FileKind sniff(const std::string& path) {
  std::array<unsigned char, 4> magic{};
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    throw Error(ErrorKind::io, path + ": cannot open input: " + std::strerror(errno));
  }
  const ssize_t got = ::read(fd, magic.data(), magic.size());
  ::close(fd);
  if (got == 4 && magic[0] == 0x76 && magic[1] == 0x2f && magic[2] == 0x31 && magic[3] == 0x01) {
    return FileKind::openexr;
  }
  if (got >= 2 && magic[0] == '#' && magic[1] == '?') return FileKind::radiance;
  return FileKind::other;
}

// The source and the decoder's name (ImageHeader::decoder).
std::pair<std::unique_ptr<ImageSource>, std::string> open_source(const std::string& path,
                                                                 const ReadOptions& options) {
  const Decoder decoder = options.decoder;
  std::unique_ptr<ImageSource> source;
  std::string name;
  const FileKind kind = sniff(path);
  // Before any decoder: OpenEXR (also inside OpenImageIO) allocates what attributes declare.
  if (kind == FileKind::openexr) check_exr_attribute_sizes(path, options.max_pixels);
  if (decoder != Decoder::openimageio) {
    switch (kind) {
      case FileKind::openexr:
        source = open_exr_source(path);
        name = "openexr";
        break;
      case FileKind::radiance:
        source = open_rgbe_source(path);
        name = "rgbe";
        break;
      case FileKind::other: break;
    }
  }
  if (!source && decoder == Decoder::native) {
    throw Error(ErrorKind::unsupported,
                path + ": reading header: not a file the native decoders read (OpenEXR without "
                       "deep, subsampled or UINT channels; Radiance RGBE with GAMMA=1 and "
                       "-Y H +X); --decoder native refuses to use OpenImageIO");
  }
  if (!source) {
    source = oiio_module("decoding " + path).open_source(path);
    name = "openimageio";
  }
  return {std::move(source), name};
}

bool is_alpha_name(const std::string& name) {
  return name == "A" || name == "a" || name == "Alpha" || name == "alpha";
}

}  // namespace

struct ImageReader::Impl {
  std::string path;
  ImageHeader header;
  std::unique_ptr<ImageSource> source;
  std::array<int, 3> source_channel{0, 1, 2};
  int first_channel = 0;  // channels [first_channel, end_channel) are read
  int end_channel = 3;
  int strip_rows = 64;
  std::vector<float> raw;  // one strip, channels [first_channel, end_channel)

  void map_channels(const SourcePart& part, const std::string& layer,
                    const std::vector<std::string>& part_names);
};

// Chooses source_channel (and records header.channel_mapping's inputs) as described in
// image_reader.h. `layer` is a channel prefix, or empty.
void ImageReader::Impl::map_channels(const SourcePart& part, const std::string& layer,
                                     const std::vector<std::string>& part_names) {
  ImageHeader& h = header;
  const std::vector<std::string>& names = h.channel_names;
  auto find = [&](const std::string& name) {
    const auto it = std::find(names.begin(), names.end(), name);
    return it == names.end() ? -1 : static_cast<int>(it - names.begin());
  };
  // Channel-prefix layers that hold R, G and B, in the order they first appear.
  for (const std::string& n : names) {
    const auto dot = n.rfind('.');
    if (dot == std::string::npos || dot == 0) continue;
    const std::string prefix = n.substr(0, dot);
    if (std::find(h.layers.begin(), h.layers.end(), prefix) == h.layers.end() &&
        find(prefix + ".R") >= 0 && find(prefix + ".G") >= 0 && find(prefix + ".B") >= 0) {
      h.layers.push_back(prefix);
    }
  }
  auto list = [](const std::vector<std::string>& v) {
    std::string out;
    for (const std::string& x : v) {
      if (x.empty()) continue;
      out += (out.empty() ? "" : ", ") + x;
    }
    return out.empty() ? std::string("none") : out;
  };

  if (!layer.empty()) {
    const int r = find(layer + ".R"), g = find(layer + ".G"), b = find(layer + ".B");
    std::vector<int> in_layer;
    for (int c = 0; c < h.nchannels; ++c) {
      const std::string& n = names[static_cast<std::size_t>(c)];
      if (n.rfind(layer + ".", 0) == 0 && !is_alpha_name(n.substr(layer.size() + 1))) {
        in_layer.push_back(c);
      }
    }
    if (r >= 0 && g >= 0 && b >= 0) {
      source_channel = {r, g, b};
    } else if (find(layer + ".Y") >= 0 || in_layer.size() == 1) {
      const int y = find(layer + ".Y") >= 0 ? find(layer + ".Y") : in_layer.front();
      source_channel = {y, y, y};
    } else {
      throw Error(ErrorKind::invalid_input,
                  path + ": reading header: no layer '" + layer + "' (parts: " +
                      list(part_names) + "; channel layers: " + list(h.layers) + ")");
    }
    h.layer = layer;
    return;
  }

  std::vector<int> colour;
  for (int c = 0; c < h.nchannels; ++c) {
    if (c != part.alpha_channel && !is_alpha_name(names[static_cast<std::size_t>(c)])) {
      colour.push_back(c);
    }
  }
  const int r = find("R"), g = find("G"), b = find("B");
  if (r >= 0 && g >= 0 && b >= 0) {
    source_channel = {r, g, b};
  } else if (find("Y") >= 0 || colour.size() == 1) {
    const int y = find("Y") >= 0 ? find("Y") : colour.front();
    source_channel = {y, y, y};
  } else if (h.layers.size() == 1) {
    const std::string& l = h.layers.front();
    source_channel = {find(l + ".R"), find(l + ".G"), find(l + ".B")};
    h.layer = l;
    h.warnings.push_back("no plain R, G, B channels; using layer " + l);
  } else if (h.layers.size() > 1) {
    throw Error(ErrorKind::invalid_input,
                path + ": reading header: the file holds several layers (" + list(h.layers) +
                    "); choose one with --layer");
  } else if (colour.size() >= 3) {
    source_channel = {colour[0], colour[1], colour[2]};
    h.warnings.push_back("no R, G, B channels; using " + names[static_cast<std::size_t>(colour[0])] +
                         ", " + names[static_cast<std::size_t>(colour[1])] + ", " +
                         names[static_cast<std::size_t>(colour[2])] + " as R, G, B");
  } else {
    throw Error(ErrorKind::invalid_input,
                path + ": reading header: cannot find colour channels (expected R,G,B, Y or a "
                       "single channel)");
  }
}

ImageReader::ImageReader(const std::string& path, const ReadOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.path = path;
  check_readable(path);
  std::string decoder;
  std::tie(s.source, decoder) = open_source(path, options);
  const std::vector<SourcePart>& parts = s.source->parts();
  const int count = static_cast<int>(parts.size());
  std::vector<std::string> part_names;
  for (const SourcePart& p : parts) part_names.push_back(p.name);
  if (options.subimage < 0 || options.subimage >= count) {
    throw Error(ErrorKind::invalid_input,
                path + ": subimage " + std::to_string(options.subimage) +
                    " does not exist (the file has " + std::to_string(count) + ")");
  }
  int subimage = options.subimage;
  bool layer_is_part = false;
  if (!options.layer.empty()) {
    const auto it = std::find(part_names.begin(), part_names.end(), options.layer);
    if (it != part_names.end()) {
      const int part = static_cast<int>(it - part_names.begin());
      if (options.subimage != 0 && options.subimage != part) {
        throw Error(ErrorKind::invalid_argument,
                    path + ": --layer " + options.layer + " is part " + std::to_string(part) +
                        ", but --subimage asks for " + std::to_string(options.subimage));
      }
      subimage = part;
      layer_is_part = true;
    }
  }
  const SourcePart& part = parts[static_cast<std::size_t>(subimage)];
  ImageHeader& h = s.header;
  h.width = part.width;
  h.height = part.height;
  h.nchannels = static_cast<int>(part.channel_names.size());
  h.subimage = subimage;
  h.subimage_count = count;
  h.subimage_name = part.name;
  if (layer_is_part) h.layer = options.layer;
  h.format_name = s.source->format_name();
  h.decoder = decoder;
  h.compression = part.compression;
  h.tiled = part.tiled;
  h.tile_width = part.tile_width;
  h.tile_height = part.tile_height;
  h.texture_format = part.texture_format;
  h.color_space = part.color_space;
  h.chromaticities = part.chromaticities;
  h.miplevel_count = part.miplevels;

  if (part.width < 1 || part.height < 1 || h.nchannels < 1) {
    throw Error(ErrorKind::invalid_input, path + ": reading header: empty image (" +
                                              std::to_string(part.width) + "x" +
                                              std::to_string(part.height) + ")");
  }
  if (part.depth > 1) {
    throw Error(ErrorKind::unsupported, path + ": reading header: volume images (depth " +
                                            std::to_string(part.depth) +
                                            ") are not environment maps");
  }
  const std::int64_t pixels = std::int64_t{part.width} * std::int64_t{part.height};
  if (pixels > options.max_pixels) {
    throw Error(ErrorKind::limit,
                path + ": reading header: " + std::to_string(part.width) + "x" +
                    std::to_string(part.height) + " is " + std::to_string(pixels) +
                    " pixels, more than --max-pixels " + std::to_string(options.max_pixels));
  }
  if (h.nchannels > 1024) {
    throw Error(ErrorKind::invalid_input, path + ": reading header: " +
                                              std::to_string(h.nchannels) +
                                              " channels is not a plausible image");
  }
  h.channel_names = part.channel_names;
  h.channel_types = part.channel_types;

  s.map_channels(part, layer_is_part ? std::string() : options.layer, part_names);
  for (std::size_t i = 0; i < 3; ++i) {
    if (i) h.channel_mapping += ',';
    h.rgb_sources[i] = h.channel_names[static_cast<std::size_t>(s.source_channel[i])];
    h.channel_mapping += h.rgb_sources[i];
  }
  s.first_channel = *std::min_element(s.source_channel.begin(), s.source_channel.end());
  s.end_channel = *std::max_element(s.source_channel.begin(), s.source_channel.end()) + 1;

  s.strip_rows = kStripRows;
  if (h.tiled) s.strip_rows = h.tile_height * std::max(1, kStripRows / h.tile_height);
  s.strip_rows = std::min(s.strip_rows, h.height);
}

ImageReader::~ImageReader() = default;

const std::string& ImageReader::path() const noexcept { return impl_->path; }
const ImageHeader& ImageReader::header() const noexcept { return impl_->header; }
int ImageReader::strip_rows() const noexcept { return impl_->strip_rows; }

void ImageReader::read_rgb_rows(int y0, int y1, std::span<float> out, RgbLayout layout) {
  Impl& s = *impl_;
  const ImageHeader& h = s.header;
  const auto width = static_cast<std::size_t>(h.width);
  const auto nch = static_cast<std::size_t>(s.end_channel - s.first_channel);
  const auto rows = static_cast<std::size_t>(y1 - y0);
  if (y0 < 0 || y1 > h.height || y0 >= y1 || y0 % s.strip_rows != 0 ||
      out.size() != 3 * width * rows) {
    throw Error(ErrorKind::internal, s.path + ": read_rgb_rows called with a bad strip");
  }
  const auto c0 = static_cast<std::size_t>(s.source_channel[0] - s.first_channel);
  const auto c1 = static_cast<std::size_t>(s.source_channel[1] - s.first_channel);
  const auto c2 = static_cast<std::size_t>(s.source_channel[2] - s.first_channel);
  // R, G, B stored as three adjacent channels in that order: read straight into `out` in
  // its layout; otherwise through `raw` and one pass that picks the channels.
  const bool direct = nch == 3 && c0 == 0 && c1 == 1 && c2 == 2;
  float* dst = out.data();
  if (!direct) {
    s.raw.resize(width * rows * nch);
    dst = s.raw.data();
  }
  s.source->read_rows(h.subimage, y0, y1, s.first_channel, s.end_channel,
                      std::span<float>(dst, width * rows * nch),
                      direct ? layout : RgbLayout::interleaved);
  if (direct) return;
  // Texel x's R, G, B at xs x, + cs, + 2 cs within its row of `out` (core/rgb_layout.h).
  const std::size_t xs = rgb_offset(layout, width, 1, 0), cs = rgb_offset(layout, width, 0, 1);
  const float* px = s.raw.data();
  for (std::size_t y = 0; y < rows; ++y) {
    float* row = out.data() + y * width * 3;
    for (std::size_t x = 0; x < width; ++x, px += nch) {
      float* texel = row + x * xs;
      texel[0] = px[c0];
      texel[cs] = px[c1];
      texel[2 * cs] = px[c2];
    }
  }
}

}  // namespace shbake::io
