// SPDX-License-Identifier: MIT
// `shbake project --lmax 2` end to end against only decoding the same EXR with
// OpenImageIO, measured in the same run (issue 7: at most 1.3x).
//
// For each file:
//  * decode: OpenImageIO's ImageInput reads MIP level 0 to float in strips of the height
//    shbake uses (64 rows, or a multiple of the tile height), the channels shbake reads,
//    nothing else: the cost of the pixels alone;
//  * in-process: bake::project_map at lmax 2 with the default options (open and header,
//    layout choice, colour setup, decoding overlapped with conditioning and projection,
//    the SHA-256 of the file, the records);
//  * decode process: this benchmark run as a process that only decodes (start-up and
//    loading OpenImageIO's libraries, then the decode above), the baseline for
//  * CLI: the shbake binary (start-up, the in-process work, writing the JSON). shbake
//    decodes EXR natively and does not load OpenImageIO for it (io/image_source.h).
// Each is the best of --repeats runs (default 5), interleaved, on a warm page cache.
// Ratios: in-process / decode and CLI / decode process. The decode process's start-up
// (about 0.2 s of CPU, mostly the dynamic linker resolving OpenImageIO's dependencies)
// dwarfs the decoding of a 1k map.
//
// Files: every lat-long EXR in ../shared/hdri (all 1k or smaller), and, because no larger
// real maps are available offline (see its README), maps derived from the real
// openexr-images/KernerEnvLatLong.exr by bilinear upsampling to 4096 x 2048 and
// 8192 x 4096, written as half-float scanline EXRs (ZIP, and DWAB for the 8k) into a
// temporary folder and removed afterwards. They are labelled "derived".
//
// Usage: bench_decode [--markdown] [--repeats N] [--no-derived] [--threads N] [FILE...]
//        bench_decode --decode-only FILE   (the decode process)
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include "bake/project_map.h"
#include "bench_util.h"

extern char** environ;

using namespace shbake;
namespace fs = std::filesystem;

namespace {

struct Input {
  std::string label;
  std::string path;
};

// Reads the pixels as shbake's reader would, without doing anything with them.
double decode_only(const std::string& path) {
  const double t0 = bench::now_seconds();
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  const OIIO::ImageSpec spec = in->spec();
  const int nch = std::min(spec.nchannels, 3);
  const int strip = spec.tile_height > 0 ? spec.tile_height * std::max(1, 64 / spec.tile_height) : 64;
  std::vector<float> buf(static_cast<std::size_t>(spec.width) * static_cast<std::size_t>(strip) *
                         static_cast<std::size_t>(nch));
  for (int y0 = 0; y0 < spec.height; y0 += strip) {
    const int y1 = std::min(spec.height, y0 + strip);
    const bool ok = spec.tile_width > 0
                        ? in->read_tiles(0, 0, spec.x, spec.x + spec.width, spec.y + y0, spec.y + y1, 0, 1, 0,
                                         nch, OIIO::TypeFloat, buf.data())
                        : in->read_scanlines(0, 0, spec.y + y0, spec.y + y1, 0, 0, nch, OIIO::TypeFloat, buf.data());
    if (!ok) throw std::runtime_error("reading " + path + ": " + in->geterror());
  }
  in->close();
  return bench::now_seconds() - t0;
}

double in_process(const std::string& path, int threads) {
  const double t0 = bench::now_seconds();
  bake::MapInput input;
  input.path = path;
  envmap::ProjectOptions options;
  options.lmax = 2;
  options.exec = Exec{threads};
  const bake::ProjectedMap map = bake::project_map(input, options);
  if (map.document.coeffs.size() != 9) throw std::runtime_error("project_map returned no coefficients");
  return bench::now_seconds() - t0;
}

double spawn(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);  // the layout note
  const double t0 = bench::now_seconds();
  pid_t pid = 0;
  if (posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ) != 0) {
    throw std::runtime_error("cannot run " + args[0]);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  const double seconds = bench::now_seconds() - t0;
  posix_spawn_file_actions_destroy(&actions);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) throw std::runtime_error(args[0] + " failed on " + args[2]);
  return seconds;
}

double cli(const std::string& path, const std::string& json, int threads) {
  return spawn({SHBAKE_BENCH_EXE, "project", path, "-o", json, "--lmax", "2", "--threads", std::to_string(threads)});
}

double decode_process(const std::string& self, const std::string& path) {
  return spawn({self, "--decode-only", path});
}

// Bilinear upsampling of a real lat-long map (wrapping in longitude), written strip by
// strip as a half-float scanline EXR.
void derive(const std::string& source, const std::string& path, int width, int height,
            const std::string& compression) {
  auto in = OIIO::ImageInput::open(source);
  if (!in) throw std::runtime_error("cannot open " + source);
  const OIIO::ImageSpec& s = in->spec();
  const int sw = s.width, sh = s.height;
  std::vector<float> src(static_cast<std::size_t>(sw) * static_cast<std::size_t>(sh) * 3);
  if (!in->read_image(0, 0, 0, 3, OIIO::TypeFloat, src.data())) throw std::runtime_error("reading " + source);
  auto out = OIIO::ImageOutput::create(path);
  OIIO::ImageSpec spec(width, height, 3, OIIO::TypeHalf);
  spec.attribute("compression", compression);
  if (!out || !out->open(path, spec)) throw std::runtime_error("cannot write " + path);
  const int strip = 64;
  std::vector<float> rows(static_cast<std::size_t>(width) * strip * 3);
  for (int y0 = 0; y0 < height; y0 += strip) {
    const int y1 = std::min(height, y0 + strip);
    for (int y = y0; y < y1; ++y) {
      const double fy = std::clamp((y + 0.5) * sh / height - 0.5, 0.0, sh - 1.0);
      const int ya = static_cast<int>(fy), yb = std::min(ya + 1, sh - 1);
      const double ty = fy - ya;
      for (int x = 0; x < width; ++x) {
        const double fx = (x + 0.5) * sw / width - 0.5;
        const int xa = static_cast<int>(std::floor(fx));
        const double tx = fx - xa;
        const int x0 = (xa % sw + sw) % sw, x1 = (xa + 1) % sw;
        for (int c = 0; c < 3; ++c) {
          auto at = [&](int xx, int yy) {
            return static_cast<double>(src[(static_cast<std::size_t>(yy) * static_cast<std::size_t>(sw) +
                                            static_cast<std::size_t>(xx)) * 3 + static_cast<std::size_t>(c)]);
          };
          const double v = (1 - ty) * ((1 - tx) * at(x0, ya) + tx * at(x1, ya)) +
                           ty * ((1 - tx) * at(x0, yb) + tx * at(x1, yb));
          rows[(static_cast<std::size_t>(y - y0) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 3 +
               static_cast<std::size_t>(c)] = static_cast<float>(v);
        }
      }
    }
    if (!out->write_scanlines(y0, y1, 0, OIIO::TypeFloat, rows.data())) {
      throw std::runtime_error("writing " + path + ": " + out->geterror());
    }
  }
  if (!out->close()) throw std::runtime_error("closing " + path);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::strcmp(argv[1], "--decode-only") == 0) {
    decode_only(argv[2]);
    return 0;
  }
  const std::string self = fs::canonical("/proc/self/exe").string();
  bool markdown = false, derived = true;
  int repeats = 5, threads = 0;
  std::vector<Input> inputs;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--markdown") == 0) {
      markdown = true;
    } else if (std::strcmp(argv[i], "--no-derived") == 0) {
      derived = false;
    } else if (std::strcmp(argv[i], "--repeats") == 0 && i + 1 < argc) {
      repeats = std::max(1, std::atoi(argv[++i]));
    } else if (std::strcmp(argv[i], "--threads") == 0 && i + 1 < argc) {
      threads = std::atoi(argv[++i]);
    } else {
      inputs.push_back({fs::path(argv[i]).filename().string(), argv[i]});
    }
  }
  const fs::path hdri = SHBAKE_BENCH_HDRI_DIR;
  const fs::path tmp = fs::temp_directory_path() / ("shbake-bench-decode-" + std::to_string(::getpid()));
  fs::create_directories(tmp);
  if (inputs.empty()) {
    for (const char* f : {"blender-studiolights/city.exr", "blender-studiolights/forest.exr",
                          "openexr-images/KernerEnvLatLong.exr", "openexr-images/StageEnvLatLong.exr",
                          "pbrt-v2/grace_latlong.exr"}) {
      if (fs::exists(hdri / f)) inputs.push_back({f, (hdri / f).string()});
    }
    const fs::path kerner = hdri / "openexr-images/KernerEnvLatLong.exr";
    if (derived && fs::exists(kerner)) {
      struct Derived {
        int w, h;
        const char* compression;
      };
      for (const Derived d : {Derived{4096, 2048, "zip"}, Derived{8192, 4096, "zip"}, Derived{8192, 4096, "dwab"}}) {
        const std::string name = "Kerner-" + std::to_string(d.w) + "x" + std::to_string(d.h) + "-" + d.compression + ".exr";
        const std::string path = (tmp / name).string();
        std::fprintf(stderr, "deriving %s\n", name.c_str());
        derive(kerner.string(), path, d.w, d.h, d.compression);
        inputs.push_back({"derived " + name, path});
      }
    }
  }
  const std::string json = (tmp / "out.json").string();
  const int resolved = resolve_threads(Exec{threads});
  bench::Table table({"file", "size", "threads", "decode s", "in-process s", "ratio",
                      "decode process s", "CLI s", "ratio"});
  for (const Input& in : inputs) {
    double dec = 1e300, proc = 1e300, dec_proc = 1e300, bin = 1e300;
    for (int r = 0; r < repeats; ++r) {
      dec = std::min(dec, decode_only(in.path));
      proc = std::min(proc, in_process(in.path, threads));
      dec_proc = std::min(dec_proc, decode_process(self, in.path));
      bin = std::min(bin, cli(in.path, json, threads));
    }
    auto spec_in = OIIO::ImageInput::open(in.path);
    const std::string size = std::to_string(spec_in->spec().width) + "x" + std::to_string(spec_in->spec().height);
    table.add({in.label, size, std::to_string(resolved), bench::fmt(dec, 3), bench::fmt(proc, 3),
               bench::fmt(proc / dec, 2), bench::fmt(dec_proc, 3), bench::fmt(bin, 3),
               bench::fmt(bin / dec_proc, 2)});
    std::fprintf(stderr, "%s done\n", in.label.c_str());
  }
  fs::remove_all(tmp);
  table.print(markdown);
  return 0;
}
