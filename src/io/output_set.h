// SPDX-License-Identifier: MIT
// Several output files that appear together or not at all, and image writing (PNG, EXR)
// through OpenImageIO.
//
// Each file is written in full to a uniquely named temporary file in its target folder
// (".NAME.tmp-XXXXXX", as io::write_file_atomically does); commit() renames them into
// place in the order they were added. Until then the targets are untouched, and destroying
// an uncommitted set removes every temporary file: a failure while computing or writing
// any output leaves no output and no temporary behind. (A failing rename during commit,
// which needs a vanished folder, can leave the earlier files renamed.)
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace shbake::io {

enum class ImageEncoding {
  png8,       ///< 8-bit PNG; pixels are display values in [0, 1] (clamped, rounded)
  exr_float,  ///< 32-bit float OpenEXR, zip compression; pixels as given
};

struct ImageData {
  int width = 0;
  int height = 0;
  std::vector<std::string> channels{"R", "G", "B"};  ///< "A" marks the alpha channel
  std::vector<float> pixels;  ///< channels.size() values per pixel, rows top to bottom
  ImageEncoding encoding = ImageEncoding::exr_float;
  /// String attributes written into the file (PNG text chunks, EXR header attributes).
  std::vector<std::pair<std::string, std::string>> metadata;
  /// PNG only: the colour space OpenImageIO records (e.g. "sRGB").
  std::string color_space;
};

class OutputSet {
 public:
  OutputSet() = default;
  ~OutputSet();
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;

  /// Stages `bytes` for `path`. Throws Error(io) naming the path and the step.
  void add_text(const std::string& path, std::string_view bytes);

  /// Stages an image for `path` (the format follows `image.encoding`; the name's extension
  /// should match). Throws Error(io) if it cannot be written, Error(internal) if the pixel
  /// count does not match the size.
  void add_image(const std::string& path, const ImageData& image);

  /// Renames every staged file into place. Throws Error(io) on failure.
  void commit();

 private:
  std::string stage(const std::string& path);
  std::vector<std::pair<std::string, std::string>> staged_;  // (temporary, target)
};

}  // namespace shbake::io
