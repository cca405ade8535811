// SPDX-License-Identifier: MIT
// Peak memory of `shbake project` (and `shbake info`) on huge maps of several layouts: the
// benchmark writes half-float EXRs under /tmp strip by strip (so it stays small itself),
// runs the real binary on each and reports its peak RSS, wall time and
// the largest coefficient error against the known coefficients of the function the map
// holds, f = 1 + 0.5 y + 0.25 x z (L00 = 2 sqrt(pi), L1,-1 = 0.5 sqrt(4 pi / 3),
// L2,1 = 0.5 sqrt(pi / 15), all others 0; the error is quadrature plus half rounding).
//
// Peak RSS is the child's VmHWM from /proc/<pid>/status, polled every 2 ms while it runs:
// the high-water mark of its own address space after exec. (wait4's ru_maxrss would also
// count the spawning benchmark's own memory, which Linux carries across exec.) About
// 130 MiB of it is the shared libraries OpenImageIO loads at start-up, as for
// `shbake --version`.
//
// What it shows: peak RSS does not grow with the image's height for any layout, and a
// 16384 x 8192 lat-long at lmax 2 stays far below the 400 MiB budget.
//
// Usage: bench_memory [--markdown] [--quick] [--keep] [--dir DIR]
//   --quick  only the two lat-long maps 2048x1024 and 8192x4096
//   --keep   keep the generated files (default: removed after use)
#include <OpenImageIO/imageio.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <chrono>
#include <fstream>
#include <thread>

#include <spawn.h>
#include <sys/wait.h>

#include "bench_util.h"
#include "core/constants.h"
#include "envmap/cube.h"
#include "envmap/latlong.h"
#include "envmap/probe.h"
#include "io/coeff_json.h"
#include "io/files.h"

extern char** environ;

using namespace shbake;

namespace {

struct MapSpec {
  std::string layout;  // as given to --layout
  int width, height;
};

std::unique_ptr<envmap::Layout> make_layout(const MapSpec& m) {
  if (m.layout == "latlong") return std::make_unique<envmap::LatLongLayout>(m.width, m.height);
  if (m.layout == "angular") return std::make_unique<envmap::ProbeLayout>(envmap::ProbeKind::angular, m.width);
  const auto a = m.layout == "strip-v" ? envmap::CubeArrangement::strip_v : envmap::CubeArrangement::cross_h;
  return std::make_unique<envmap::CubeLayout>(a, envmap::CubeLayout::face_size_for(a, m.width, m.height),
                                              envmap::CubeConvention::openexr);
}

double test_function(Vec3 d) { return 1.0 + 0.5 * d.y + 0.25 * d.x * d.z; }

std::vector<double> known_coefficients() {
  std::vector<double> c(9, 0.0);
  c[0] = 2.0 * std::sqrt(kPi);
  c[1] = 0.5 * std::sqrt(4.0 * kPi / 3.0);
  c[7] = 0.25 / (0.5 * std::sqrt(15.0 / kPi));
  return c;
}

// Writes the map strip by strip: memory is one strip of floats.
void generate(const MapSpec& m, const std::string& path) {
  const auto layout = make_layout(m);
  auto out = OIIO::ImageOutput::create(path);
  OIIO::ImageSpec spec(m.width, m.height, 3, OIIO::TypeHalf);
  spec.attribute("compression", "zip");
  if (!out || !out->open(path, spec)) throw std::runtime_error("cannot write " + path);
  const auto w = static_cast<std::size_t>(m.width);
  const int strip = 64;
  std::vector<float> rows(w * 3 * strip);
  std::vector<Vec3> dirs(w);
  std::vector<double> omega(w);
  for (int y0 = 0; y0 < m.height; y0 += strip) {
    const int y1 = std::min(m.height, y0 + strip);
    for (int y = y0; y < y1; ++y) {
      layout->row_geometry(y, dirs, omega);
      for (std::size_t x = 0; x < w; ++x) {
        const auto v = static_cast<float>(omega[x] > 0 ? test_function(dirs[x]) : 0.0);
        float* p = &rows[(static_cast<std::size_t>(y - y0) * w + x) * 3];
        p[0] = p[1] = p[2] = v;
      }
    }
    if (!out->write_scanlines(y0, y1, 0, OIIO::TypeFloat, rows.data())) {
      throw std::runtime_error("writing " + path + ": " + out->geterror());
    }
  }
  if (!out->close()) throw std::runtime_error("closing " + path);
}

struct Run {
  double seconds = 0;
  double peak_mib = 0;
  int status = -1;
};

// The VmHWM line of /proc/<pid>/status in MiB, or 0 once the process is gone.
double vm_hwm_mib(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;  // kB
  }
  return 0.0;
}

Run run(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const double t0 = bench::now_seconds();
  pid_t pid = 0;
  if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) {
    throw std::runtime_error("cannot run " + args[0]);
  }
  Run r;
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    r.peak_mib = std::max(r.peak_mib, vm_hwm_mib(pid));
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  r.seconds = bench::now_seconds() - t0;
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  bool markdown = false, quick = false, keep = false;
  std::string dir = "/tmp";
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--markdown") == 0) markdown = true;
    if (std::strcmp(argv[i], "--quick") == 0) quick = true;
    if (std::strcmp(argv[i], "--keep") == 0) keep = true;
    if (std::strcmp(argv[i], "--dir") == 0 && i + 1 < argc) dir = argv[++i];
  }
  std::vector<MapSpec> maps{{"latlong", 2048, 1024}, {"latlong", 8192, 4096}};
  if (!quick) {
    maps.push_back({"latlong", 16384, 8192});
    maps.push_back({"strip-v", 2048, 12288});
    maps.push_back({"cross-h", 8192, 6144});
    maps.push_back({"angular", 8192, 8192});
  }
  const std::vector<double> truth = known_coefficients();
  bench::Table table({"map", "layout", "Mpixel", "command", "threads", "generate s", "time s",
                      "Mtexel/s", "max error", "peak RSS MiB"});
  for (const MapSpec& m : maps) {
    const std::string name = std::to_string(m.width) + "x" + std::to_string(m.height);
    const std::string path = dir + "/shbake-bench-memory-" + m.layout + "-" + name + ".exr";
    const std::string json = dir + "/shbake-bench-memory.json";
    const double g0 = bench::now_seconds();
    generate(m, path);
    const double generate_s = bench::now_seconds() - g0;
    const double mpixel = static_cast<double>(m.width) * m.height / 1e6;
    for (int threads : {1, 2}) {
      const Run r = run({SHBAKE_BENCH_EXE, "project", path, "-o", json, "--lmax", "2",
                         "--layout", m.layout, "--threads", std::to_string(threads)});
      double err = -1;
      if (r.status == 0) {
        const io::CoeffDocument doc = io::parse_coeff_json(io::read_text_file(json), json);
        err = 0;
        for (int i = 0; i < doc.coeffs.size(); ++i) {
          err = std::max(err, std::fabs(doc.coeffs(i, 0) - truth[static_cast<std::size_t>(i)]));
        }
      }
      table.add({"f, half EXR", m.layout, bench::fmt(mpixel, 1), "project --lmax 2", std::to_string(threads),
                 threads == 1 ? bench::fmt(generate_s, 1) : "", bench::fmt(r.seconds, 2), bench::fmt(mpixel / r.seconds, 1),
                 r.status == 0 ? bench::sci(err) : "exit " + std::to_string(r.status), bench::fmt(r.peak_mib, 0)});
    }
    const Run i = run({SHBAKE_BENCH_EXE, "info", path, "--layout", m.layout, "-o", json});
    table.add({"f, half EXR", m.layout, bench::fmt(mpixel, 1), "info", "1", "", bench::fmt(i.seconds, 2),
               bench::fmt(mpixel / i.seconds, 1), i.status == 0 ? "" : "exit " + std::to_string(i.status),
               bench::fmt(i.peak_mib, 0)});
    std::filesystem::remove(json);
    if (!keep) std::filesystem::remove(path);
  }
  table.print(markdown);
  return 0;
}
