// SPDX-License-Identifier: MIT
// Synthetic environment maps for tests: rendered in memory at texel centres and written
// to files with OpenImageIO.
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "core/vec3.h"

namespace shbake::test {

using Rgb = std::array<double, 3>;

/// Texel-centre direction of lat-long texel (x, y), written out here from
/// formats/conventions.md independently of the library's envmap/latlong.cpp.
Vec3 latlong_texel_dir(int x, int y, int width, int height);

/// W x H x 3 floats with f evaluated at lat-long texel centres.
std::vector<float> render_latlong(int width, int height, const std::function<Rgb(Vec3)>& f);

struct WriteOptions {
  std::vector<std::string> channels{"R", "G", "B"};
  bool half = false;
  int tile = 0;  ///< tile size, 0 for scanline
  std::string compression = "zip";
  std::string envmap;  ///< "latlong" or "cube" to set the EXR envmap attribute
};

/// Writes an image (channels.size() floats per texel) with OpenImageIO; format from the
/// file extension. Throws std::runtime_error on failure.
void write_image(const std::string& path, int width, int height, const std::vector<float>& data,
                 const WriteOptions& options = {});

/// Writes a width x height image one row at a time, fill(y, row) filling row y
/// (channels.size() floats per texel): maps too large to hold in memory (16384 x 8192).
/// Scanline files only (options.tile must be 0). Throws std::runtime_error on failure.
void write_image_rows(const std::string& path, int width, int height,
                      const std::function<void(int y, std::vector<float>& row)>& fill,
                      const WriteOptions& options = {});

/// Reads a whole R,G,B image with OpenImageIO's read_image (independent of the library's
/// strip reader). Throws std::runtime_error on failure.
std::vector<float> read_image_rgb(const std::string& path, int& width, int& height);

/// Writes `bytes` to a file verbatim.
void write_bytes(const std::string& path, const std::string& bytes);
std::string read_bytes(const std::string& path);

}  // namespace shbake::test
