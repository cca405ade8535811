// SPDX-License-Identifier: MIT
#include "io/image_reader.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cstddef>
#include <cstring>
#include <system_error>
#include <utility>

#include "core/error.h"
#include "core/text.h"
#include "io/channel_choice.h"
#include "io/exr_header_scan.h"
#include "io/files.h"
#include "io/image_source.h"
#include "io/oiio_module.h"
#include "io/rgbe_header.h"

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

struct OpenedSource {
  std::unique_ptr<ImageSource> source;
  std::string decoder;     // ImageHeader::decoder
  RgbeHeaderFacts radiance;  // the Radiance header's facts (defaults for other files)
};

OpenedSource open_source(const std::string& path, const ReadOptions& options) {
  const Decoder decoder = options.decoder;
  std::unique_ptr<ImageSource> source;
  std::string name;
  RgbeHeaderFacts radiance;
  const FileKind kind = sniff(path);
  // Read by neither decoder's header fields (OpenImageIO 2.4 ignores them): scanned here,
  // before either decoder, and applied by ImageReader for both.
  if (kind == FileKind::radiance) radiance = scan_rgbe_header(path);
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
                       "UINT channels or ripmaps; Radiance RGBE or XYZE with GAMMA=1); "
                       "--decoder native refuses to use OpenImageIO");
  }
  if (!source) {
    source = oiio_module("decoding " + path).open_source(path);
    name = "openimageio";
  }
  return {std::move(source), name, std::move(radiance)};
}

std::string number_text(double v) {
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, end) : std::to_string(v);
}

// The note for values divided by `d` (R, G, B) because of the header lines `lines`.
std::string divisor_note(const std::array<double, 3>& d, const std::vector<std::string>& lines) {
  std::string by = number_text(d[0]);
  if (d[1] != d[0] || d[2] != d[0]) {
    by += ", " + number_text(d[1]) + ", " + number_text(d[2]) + " (R, G, B)";
  }
  std::string from;
  for (const std::string& l : lines) from += (from.empty() ? "'" : ", '") + printable(l) + "'";
  return "stored values divided by " + by + " to undo the Radiance header's " + from +
         " (the original radiance, as the format defines it)";
}

// Divides the R, G, B texels of rows of `width` in `layout` by `d`, in double, rounded
// once to float.
void divide_rgb(std::span<float> rgb, std::size_t width, RgbLayout layout,
                const std::array<double, 3>& d) {
  const std::size_t xs = rgb_offset(layout, width, 1, 0), cs = rgb_offset(layout, width, 0, 1);
  const std::size_t rows = rgb.size() / (3 * width);
  for (std::size_t y = 0; y < rows; ++y) {
    float* row = rgb.data() + y * width * 3;
    for (std::size_t x = 0; x < width; ++x) {
      for (std::size_t c = 0; c < 3; ++c) {
        float& v = row[x * xs + c * cs];
        v = static_cast<float>(static_cast<double>(v) / d[c]);
      }
    }
  }
}

// The divisor OpenImageIO normalises an integer channel type by, or 0 for floating point.
std::uint64_t integer_divisor(const std::string& type) {
  if (type == "uint8") return 255;
  if (type == "int8") return 127;
  if (type == "uint16") return 65535;
  if (type == "int16") return 32767;
  if (type == "uint" || type == "uint32") return 4294967295u;
  if (type == "int" || type == "int32") return 2147483647;
  return 0;
}

// What is done to the stored rows of an orientation (1..8) to give the picture.
const char* orientation_name(int o) {
  static constexpr const char* kNames[] = {
      "", "used as stored", "flipped left-right", "turned 180 degrees", "flipped top-bottom",
      "transposed", "turned 90 degrees clockwise", "transposed across the other diagonal",
      "turned 90 degrees counter-clockwise"};
  return kNames[o];
}

// Where the texels of display rows lie in a buffer of stored rows (`nch` floats per
// texel): texel (x, y) of the picture at base + x dx + y dy texels, for an orientation of
// SourcePart (EXIF numbering) and stored rows of sw x sh texels.
struct StoredWalk {
  std::ptrdiff_t base = 0;
  std::ptrdiff_t dx = 1;
  std::ptrdiff_t dy = 0;
};

StoredWalk stored_walk(int orientation, std::ptrdiff_t sw, std::ptrdiff_t sh) {
  const std::ptrdiff_t last_row = (sh - 1) * sw, last_col = sw - 1;
  switch (orientation) {
    case 2: return {last_col, -1, sw};
    case 3: return {last_row + last_col, -1, -sw};
    case 4: return {last_row, 1, -sw};
    case 5: return {0, sw, 1};
    case 6: return {last_row, -sw, 1};
    case 7: return {last_row + last_col, -sw, -1};
    case 8: return {last_col, sw, -1};
    default: return {0, 1, sw};
  }
}

}  // namespace

struct ImageReader::Impl {
  std::string path;
  ImageHeader header;
  std::unique_ptr<ImageSource> source;
  std::array<int, 3> source_channel{0, 1, 2};
  int first_channel = 0;  // channels [first_channel, end_channel) are read
  int end_channel = 3;
  int stored_width = 0;   // the source's rows (header width and height are the picture's)
  int stored_height = 0;
  int source_strip = 64;  // strip height for reading stored rows (tile-aligned)
  int strip_rows = 64;
  bool luminance_chroma = false;
  Vec3 luminance_weights;
  bool divide = false;       // header.value_divisor is not {1, 1, 1}
  std::vector<float> raw;    // stored rows, channels [first_channel, end_channel)
  bool whole_read = false;   // raw holds every stored row (orientations 3..8)
  CancelToken cancel;        // checked per strip of the whole read

  void take_channels(const SourcePart& part, ChannelChoice choice, const RgbeHeaderFacts& radiance);
  void choose_strips(const SourcePart& part);
  void read_stored(int y0, int y1, float* dst, RgbLayout layout);
  void read_whole();
};

// Strip heights from the part's storage: a multiple of the tile height for tiled parts
// (validated: a tile description comes from the file), 64 rows otherwise.
void ImageReader::Impl::choose_strips(const SourcePart& part) {
  source_strip = kStripRows;
  if (part.tiled) {
    if (part.tile_width < 1 || part.tile_height < 1) {
      throw Error(ErrorKind::invalid_input,
                  path + ": reading header: tiles of " + std::to_string(part.tile_width) + "x" +
                      std::to_string(part.tile_height) + " texels are not a tiling");
    }
    source_strip = part.tile_height >= kStripRows
                       ? part.tile_height
                       : part.tile_height * (kStripRows / part.tile_height);
  }
  source_strip = std::min(source_strip, stored_height);
  strip_rows = header.orientation <= 2 ? source_strip : std::min(kStripRows, header.height);
}

void ImageReader::Impl::read_stored(int y0, int y1, float* dst, RgbLayout layout) {
  const auto n = static_cast<std::size_t>(stored_width) * static_cast<std::size_t>(y1 - y0) *
                 static_cast<std::size_t>(end_channel - first_channel);
  source->read_rows(header.subimage, y0, y1, first_channel, end_channel,
                    std::span<float>(dst, n), layout);
}

// Every stored row into raw, strip by strip (checking `cancel` between them), once.
void ImageReader::Impl::read_whole() {
  if (whole_read) return;
  const auto row = static_cast<std::size_t>(stored_width) *
                   static_cast<std::size_t>(end_channel - first_channel);
  // Grown strip by strip within one allocation: zeroing gigabytes at once would be a second
  // without a check.
  raw.clear();
  raw.reserve(row * static_cast<std::size_t>(stored_height));
  for (int y0 = 0; y0 < stored_height; y0 += source_strip) {
    cancel.check();
    const int y1 = std::min(stored_height, y0 + source_strip);
    raw.resize(row * static_cast<std::size_t>(y1));
    read_stored(y0, y1, raw.data() + row * static_cast<std::size_t>(y0), RgbLayout::interleaved);
  }
  whole_read = true;
}

namespace {

// The part to read: options.subimage, or the part named by options.layer (then
// layer_is_part).
int choose_part(const std::string& path, const ReadOptions& options, const std::vector<std::string>& part_names,
                bool& layer_is_part) {
  const int count = static_cast<int>(part_names.size());
  if (options.subimage < 0 || options.subimage >= count) {
    throw Error(ErrorKind::invalid_input,
                path + ": subimage " + std::to_string(options.subimage) +
                    " does not exist (the file has " + std::to_string(count) + ")");
  }
  int subimage = options.subimage;
  layer_is_part = false;
  if (!options.layer.empty()) {
    const auto it = std::find(part_names.begin(), part_names.end(), options.layer);
    if (it != part_names.end()) {
      const int part = static_cast<int>(it - part_names.begin());
      if (options.subimage != 0 && options.subimage != part) {
        throw Error(ErrorKind::invalid_argument,
                    path + ": --layer " + printable(options.layer) + " is part " +
                        std::to_string(part) + ", but --subimage asks for " +
                        std::to_string(options.subimage));
      }
      subimage = part;
      layer_is_part = true;
    }
  }
  return subimage;
}

// Refuses a part that is not a plain image of a plausible size.
void check_part(const std::string& path, const SourcePart& part, int subimage, const ReadOptions& options) {
  if (part.deep) {
    throw Error(ErrorKind::unsupported,
                path + ": reading header: part " + std::to_string(subimage) +
                    (part.name.empty() ? "" : " ('" + printable(part.name) + "')") +
                    " holds deep data (several samples per texel), which is not supported; "
                    "flatten it to a plain image first (e.g. oiiotool IN --flatten -o OUT.exr)");
  }
  const auto nchannels = static_cast<int>(part.channel_names.size());
  if (part.width < 1 || part.height < 1 || nchannels < 1) {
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
  if (nchannels > 1024) {
    throw Error(ErrorKind::invalid_input, path + ": reading header: " +
                                              std::to_string(nchannels) +
                                              " channels is not a plausible image");
  }
}

// The header fields the part states (before the channel choice).
void describe_part(ImageHeader& h, const SourcePart& part, const ImageSource& source) {
  h.orientation = part.orientation;
  if (h.orientation < 1 || h.orientation > 8) {
    h.warnings.push_back("Orientation " + std::to_string(part.orientation) +
                         " is not one of the 8 EXIF orientations; the rows are used as stored");
    h.orientation = 1;
  }
  const bool transposed = h.orientation >= 5;
  h.width = transposed ? part.height : part.width;
  h.height = transposed ? part.width : part.height;
  h.nchannels = static_cast<int>(part.channel_names.size());
  h.subimage_name = part.name;
  h.format_name = source.format_name();
  h.compression = part.compression;
  h.tiled = part.tiled;
  h.tile_width = part.tile_width;
  h.tile_height = part.tile_height;
  h.texture_format = part.texture_format;
  h.color_space = part.color_space;
  h.chromaticities = part.chromaticities;
  if (!h.chromaticities.empty()) h.chromaticities_source = "chromaticities attribute";
  h.miplevel_count = part.miplevels;
  h.linear_unstated_primaries = part.linear_unstated_primaries;
  h.channel_names = part.channel_names;
  h.channel_types = part.channel_types;
}

}  // namespace

// The channels read as R, G, B, and what follows from them (model, divisors, notes).
void ImageReader::Impl::take_channels(const SourcePart& part, ChannelChoice choice, const RgbeHeaderFacts& radiance) {
  ImageHeader& h = header;
  source_channel = choice.source;
  h.layers = std::move(choice.layers);
  if (!choice.layer.empty()) h.layer = choice.layer;
  h.channel_model = choice.model;
  h.warnings.insert(h.warnings.end(), choice.warnings.begin(), choice.warnings.end());
  h.notes = std::move(choice.notes);
  if (h.channel_model == "xyz") h.color_space = "XYZ";
  // PRIMARIES describe RGB data; XYZE files are CIE XYZ whatever the header says.
  if (!radiance.primaries.empty() && h.channel_model != "xyz") {
    h.chromaticities = radiance.primaries;
    h.chromaticities_source = "PRIMARIES header line";
  }
  luminance_chroma = h.channel_model == "luminance-chroma";
  if (luminance_chroma) luminance_weights = io::luminance_weights(part.chromaticities);
  for (std::size_t i = 0; i < 3; ++i) {
    if (i) h.channel_mapping += ',';
    h.rgb_sources[i] = h.channel_names[static_cast<std::size_t>(source_channel[i])];
    h.channel_mapping += h.rgb_sources[i];
  }
  const std::string& type = h.channel_types[static_cast<std::size_t>(source_channel[0])];
  h.integer_divisor = integer_divisor(type);
  if (h.integer_divisor == 4294967295u) {
    h.warnings.push_back("channels " + printable(h.channel_mapping) +
                         " are 32-bit unsigned integers (object IDs or counts, not radiance?): "
                         "read as u / 4294967295, as OpenImageIO normalises them");
  }
  if (h.orientation != 1) {
    h.notes.push_back("stored rows " + std::string(orientation_name(h.orientation)) +
                      " (Orientation " + std::to_string(h.orientation) + ") to give the " +
                      std::to_string(h.width) + "x" + std::to_string(h.height) +
                      " picture they describe");
  }
  for (std::size_t i = 0; i < 3; ++i) {
    const auto c = static_cast<std::size_t>(source_channel[i]);
    h.value_divisor[i] = c < 3 ? radiance.divisor[c] : 1.0;
  }
  divide = h.value_divisor != std::array<double, 3>{1.0, 1.0, 1.0};
  if (divide) h.notes.push_back(divisor_note(h.value_divisor, radiance.scale_lines));
  first_channel = *std::min_element(source_channel.begin(), source_channel.end());
  end_channel = *std::max_element(source_channel.begin(), source_channel.end()) + 1;
}

ImageReader::ImageReader(const std::string& path, const ReadOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.path = path;
  s.cancel = options.cancel;
  check_readable(path);
  OpenedSource opened = open_source(path, options);
  s.source = std::move(opened.source);
  const std::vector<SourcePart>& parts = s.source->parts();
  std::vector<std::string> part_names;
  for (const SourcePart& p : parts) part_names.push_back(p.name);
  bool layer_is_part = false;
  const int subimage = choose_part(path, options, part_names, layer_is_part);
  const SourcePart& part = parts[static_cast<std::size_t>(subimage)];
  check_part(path, part, subimage, options);
  ImageHeader& h = s.header;
  describe_part(h, part, *s.source);
  s.stored_width = part.width;
  s.stored_height = part.height;
  h.subimage = subimage;
  h.subimage_count = static_cast<int>(parts.size());
  if (layer_is_part) h.layer = options.layer;
  h.decoder = opened.decoder;
  s.take_channels(part, choose_channels(path, part, layer_is_part ? std::string() : options.layer, part_names),
                  opened.radiance);
  s.choose_strips(part);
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
  // R, G, B stored as three adjacent channels in that order, rows as displayed: read
  // straight into `out` in its layout; otherwise through `raw` and one pass that picks the
  // channels and walks the stored rows in the picture's order.
  const bool direct = h.orientation == 1 && nch == 3 && c0 == 0 && c1 == 1 && c2 == 2;
  if (direct) {
    s.read_stored(y0, y1, out.data(), layout);
  } else {
    StoredWalk walk;
    if (h.orientation <= 2) {
      s.raw.resize(width * rows * nch);
      s.read_stored(y0, y1, s.raw.data(), RgbLayout::interleaved);
      walk = stored_walk(h.orientation, s.stored_width, static_cast<std::ptrdiff_t>(rows));
    } else {
      s.read_whole();
      walk = stored_walk(h.orientation, s.stored_width, s.stored_height);
      walk.base += walk.dy * y0;
    }
    // Texel x's R, G, B at xs x, + cs, + 2 cs within its row of `out` (core/rgb_layout.h).
    const std::size_t xs = rgb_offset(layout, width, 1, 0), cs = rgb_offset(layout, width, 0, 1);
    const auto step = static_cast<std::ptrdiff_t>(nch);
    for (std::size_t y = 0; y < rows; ++y) {
      float* row = out.data() + y * width * 3;
      const float* px = s.raw.data() + (walk.base + walk.dy * static_cast<std::ptrdiff_t>(y)) * step;
      for (std::size_t x = 0; x < width; ++x, px += walk.dx * step) {
        float* texel = row + x * xs;
        texel[0] = px[c0];
        texel[cs] = px[c1];
        texel[2 * cs] = px[c2];
      }
    }
  }
  if (s.luminance_chroma) to_rgb_from_luminance_chroma(out, width, layout, s.luminance_weights);
  if (s.divide) divide_rgb(out, width, layout, h.value_divisor);
}

}  // namespace shbake::io
