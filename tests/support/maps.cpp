// SPDX-License-Identifier: MIT
#include "support/maps.h"

#include <OpenImageIO/imageio.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace shbake::test {

Vec3 latlong_texel_dir(int x, int y, int width, int height) {
  const long double pi = 3.141592653589793238462643383279502884L;
  const long double u = (x + 0.5L) / width;
  const long double v = (y + 0.5L) / height;
  const long double lon = 2.0L * pi * (0.5L - u);
  const long double lat = pi * (0.5L - v);
  return {static_cast<double>(std::sin(lon) * std::cos(lat)), static_cast<double>(std::sin(lat)),
          static_cast<double>(std::cos(lon) * std::cos(lat))};
}

std::vector<float> render_latlong(int width, int height, const std::function<Rgb(Vec3)>& f) {
  std::vector<float> img(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const Rgb v = f(latlong_texel_dir(x, y, width, height));
      const std::size_t t = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                             static_cast<std::size_t>(x)) * 3;
      for (std::size_t c = 0; c < 3; ++c) img[t + c] = static_cast<float>(v[c]);
    }
  }
  return img;
}

namespace {

// The spec both writers use: channels, pixel type, compression and the envmap attribute.
OIIO::ImageSpec make_spec(int width, int height, const WriteOptions& options) {
  const int nch = static_cast<int>(options.channels.size());
  OIIO::ImageSpec spec(width, height, nch, options.half ? OIIO::TypeHalf : OIIO::TypeFloat);
  spec.channelnames = options.channels;
  spec.alpha_channel = -1;
  spec.attribute("compression", options.compression);
  if (options.envmap == "latlong") spec.attribute("textureformat", "LatLong Environment");
  if (options.envmap == "cube") spec.attribute("textureformat", "CubeFace Environment");
  return spec;
}

}  // namespace

void write_image(const std::string& path, int width, int height, const std::vector<float>& data,
                 const WriteOptions& options) {
  auto out = OIIO::ImageOutput::create(path);
  if (!out) throw std::runtime_error("cannot create a writer for " + path);
  OIIO::ImageSpec spec = make_spec(width, height, options);
  for (int c = 0; c < spec.nchannels; ++c) {
    if (options.channels[static_cast<std::size_t>(c)] == "A") spec.alpha_channel = c;
  }
  if (options.tile > 0) {
    spec.tile_width = options.tile;
    spec.tile_height = options.tile;
  }
  if (!out->open(path, spec) ||
      !out->write_image(OIIO::TypeFloat, data.data()) || !out->close()) {
    throw std::runtime_error("writing " + path + ": " + out->geterror());
  }
}

void write_image_rows(const std::string& path, int width, int height,
                      const std::function<void(int y, std::vector<float>& row)>& fill,
                      const WriteOptions& options) {
  if (options.tile > 0) throw std::runtime_error("write_image_rows writes scanline files only");
  auto out = OIIO::ImageOutput::create(path);
  if (!out) throw std::runtime_error("cannot create a writer for " + path);
  const int nch = static_cast<int>(options.channels.size());
  const OIIO::ImageSpec spec = make_spec(width, height, options);
  if (!out->open(path, spec)) throw std::runtime_error("writing " + path + ": " + out->geterror());
  std::vector<float> row(static_cast<std::size_t>(width) * static_cast<std::size_t>(nch));
  for (int y = 0; y < height; ++y) {
    fill(y, row);
    if (!out->write_scanline(y, 0, OIIO::TypeFloat, row.data())) {
      throw std::runtime_error("writing " + path + ": " + out->geterror());
    }
  }
  if (!out->close()) throw std::runtime_error("writing " + path + ": " + out->geterror());
}

std::vector<float> read_image_rgb(const std::string& path, int& width, int& height) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.nchannels < 3) throw std::runtime_error(path + " has fewer than 3 channels");
  width = spec.width;
  height = spec.height;
  std::vector<float> rgb(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3);
  if (!in->read_image(0, 0, 0, 3, OIIO::TypeFloat, rgb.data())) {
    throw std::runtime_error("reading " + path + ": " + in->geterror());
  }
  return rgb;
}

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream f(path, std::ios::binary);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!f) throw std::runtime_error("cannot write " + path);
}

std::string read_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot read " + path);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

}  // namespace shbake::test
