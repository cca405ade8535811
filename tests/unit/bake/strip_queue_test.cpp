// SPDX-License-Identifier: MIT
// The decoding stage with and without its reader thread, against OpenImageIO's whole-image
// read_image (tests/support/maps.h, independent of the strip reader): same strips, same
// values, same order; errors after the strips before them; no hang when the caller stops.
#include <catch2/catch.hpp>

#include <cstring>
#include <memory>

#include "bake/strip_queue.h"
#include "core/error.h"
#include "io/image_reader.h"
#include "support/maps.h"
#include "support/temp_dir.h"

namespace t_unit_bake_strip_queue_test {

using shbake::bake::StripQueue;
using shbake::bake::StripQueueOptions;
using shbake::io::ImageReader;
namespace t = shbake::test;

namespace {

std::vector<float> pattern(int w, int h, int seed) {
  std::vector<float> v(std::size_t{3} * static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<float>((i * 7 + static_cast<std::size_t>(seed)) % 101) / 4.0f;
  return v;
}

struct Seen {
  std::vector<std::size_t> files;
  std::vector<int> starts;
  std::vector<std::vector<float>> values;  // per file, concatenated strips
};

Seen drain(const std::vector<std::string>& paths, const StripQueueOptions& options) {
  std::vector<std::unique_ptr<ImageReader>> owned;
  std::vector<ImageReader*> readers;
  for (const auto& p : paths) {
    owned.push_back(std::make_unique<ImageReader>(p, shbake::io::ReadOptions{}));
    readers.push_back(owned.back().get());
  }
  StripQueue queue(readers, options);
  Seen seen;
  seen.values.resize(paths.size());
  while (const auto s = queue.next()) {
    seen.files.push_back(s->file);
    seen.starts.push_back(s->y0);
    REQUIRE(s->rgb.size() == std::size_t{3} * static_cast<std::size_t>(readers[s->file]->header().width) *
                                 static_cast<std::size_t>(s->rows));
    REQUIRE(s->layout == options.layout);
    if (s->layout == shbake::RgbLayout::interleaved) {
      seen.values[s->file].insert(seen.values[s->file].end(), s->rgb.begin(), s->rgb.end());
    } else {  // planar rows: R[w], G[w], B[w] per row, put back in interleaved order
      const auto w = static_cast<std::size_t>(readers[s->file]->header().width);
      for (std::size_t y = 0; y < static_cast<std::size_t>(s->rows); ++y) {
        for (std::size_t x = 0; x < w; ++x) {
          for (std::size_t c = 0; c < 3; ++c) seen.values[s->file].push_back(s->rgb[3 * w * y + c * w + x]);
        }
      }
    }
    s->rgb[0] = -1.0f;  // the buffer is the caller's until the next call
  }
  return seen;
}

}  // namespace

TEST_CASE("strip queue returns every strip of every file in order, with or without its thread",
          "[bake][strips]") {
  t::TempDir dir;
  // 300 rows: strips of 64 rows, the last one 44; a second, tiled file of another size.
  const std::string a = dir.file("a.exr"), b = dir.file("b.exr");
  t::write_image(a, 37, 300, pattern(37, 300, 1));
  t::WriteOptions tiled;
  tiled.tile = 16;
  t::write_image(b, 20, 150, pattern(20, 150, 2), tiled);
  int wa = 0, ha = 0, wb = 0, hb = 0;
  const std::vector<float> va = t::read_image_rgb(a, wa, ha), vb = t::read_image_rgb(b, wb, hb);
  const auto planar = shbake::RgbLayout::planar_rows;
  for (const StripQueueOptions& options :
       {StripQueueOptions{false, 1}, StripQueueOptions{true, 2}, StripQueueOptions{true, 3},
        StripQueueOptions{false, 1, planar}, StripQueueOptions{true, 3, planar}}) {
    INFO("background " << options.background << ", buffers " << options.buffers << ", "
                       << shbake::rgb_layout_name(options.layout));
    const Seen seen = drain({a, b}, options);
    CHECK(seen.values[0] == va);
    CHECK(seen.values[1] == vb);
    CHECK(seen.files == std::vector<std::size_t>{0, 0, 0, 0, 0, 1, 1, 1});
    CHECK(seen.starts == std::vector<int>{0, 64, 128, 192, 256, 0, 64, 128});
  }
}

TEST_CASE("strip queue reports a decoding error after the strips before it", "[bake][strips]") {
  t::TempDir dir;
  const std::string whole = dir.file("whole.exr"), cut = dir.file("cut.exr");
  t::WriteOptions opt;
  opt.compression = "none";  // bytes map to rows, so cutting the file keeps its first strips
  t::write_image(whole, 64, 512, pattern(64, 512, 3), opt);
  const std::string bytes = t::read_bytes(whole);
  t::write_bytes(cut, bytes.substr(0, bytes.size() * 2 / 3));
  for (bool background : {false, true}) {
    INFO("background " << background);
    ImageReader reader(cut, {});
    ImageReader* readers[] = {&reader};
    StripQueue queue(readers, {background, 3});
    int good = 0;
    auto take_all = [&] {
      while (queue.next()) ++good;
    };
    CHECK_THROWS_AS(take_all(), shbake::Error);
    // Two thirds of 8 strips are intact: the first 5 arrive before the error.
    CHECK(good == 5);
  }
}

TEST_CASE("strip queue stops its reader when the caller stops early", "[bake][strips]") {
  t::TempDir dir;
  const std::string a = dir.file("a.exr");
  t::write_image(a, 16, 640, pattern(16, 640, 4));
  for (int taken : {0, 1, 4}) {
    ImageReader reader(a, {});
    ImageReader* readers[] = {&reader};
    StripQueue queue(readers, {true, 2});
    for (int k = 0; k < taken; ++k) REQUIRE(queue.next());
  }  // destructors join the reader thread; a hang or a race fails here (tsan)
  SUCCEED();
}

}  // namespace t_unit_bake_strip_queue_test
