// SPDX-License-Identifier: MIT
#include "cmgen_compare.h"

#include <OpenImageIO/imageio.h>

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "bench_util.h"
#include "envmap/latlong.h"
#include "io/coeff_json.h"
#include "io/files.h"
#include "sh/basis.h"

extern char** environ;

namespace shbake::bench {
namespace {

// The convention check passes below this (max |L_cmgen - L_known| / L_00 on the map of
// known coefficients): cmgen's resampling explains about 1e-3 (its nearest-pixel lookup at
// u (W - 1) rather than u W turns the map by up to one source pixel, 6e-3 rad, and its solid
// angles are float); a wrong convention changes at least one coefficient by 0.17 of L_00
// on that map (one odd-m sign: 2 x 0.6 / 6; the x mirror: 2 x 0.5 / 6; a 1/pi: 0.68).
constexpr double kConventionTolerance = 1e-2;

struct Proc {
  double seconds = 0;
  double cpu_seconds = 0;  // user + system time of the child (wait4)
  double peak_mib = 0;
  int status = -1;
  std::string out;  // standard output
};

double vm_hwm_mib(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;  // kB
  }
  return 0.0;
}

// Runs args (args[0] found on $PATH), stdout to `out_file`, stderr discarded; peak RSS is
// the child's VmHWM polled every 2 ms (bench_memory explains why not wait4's ru_maxrss).
Proc run_once(const std::vector<std::string>& args, const std::string& out_file) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
  const double t0 = now_seconds();
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw std::runtime_error("cannot run " + args[0]);
  Proc p;
  int status = 0;
  rusage usage{};
  while (wait4(pid, &status, WNOHANG, &usage) == 0) {
    p.peak_mib = std::max(p.peak_mib, vm_hwm_mib(pid));
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  p.seconds = now_seconds() - t0;
  p.cpu_seconds = static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
                  1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
  p.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  p.out = io::read_text_file(out_file);
  return p;
}

// Best wall time of `repeats` runs (stopping at a failure); peak RSS the largest seen.
Proc run_best(const std::vector<std::string>& args, const std::string& out_file, int repeats) {
  Proc best;
  double peak = 0;
  for (int r = 0; r < repeats; ++r) {
    Proc p = run_once(args, out_file);
    peak = std::max(peak, p.peak_mib);
    if (p.status != 0) return p;
    if (r == 0 || p.seconds < best.seconds) best = std::move(p);
  }
  best.peak_mib = peak;
  return best;
}

// cmgen's nine "(r, g, b); // Llm" lines in shbake's basis: L_lm = (-1)^m L_cmgen (header).
std::optional<sh::ShCoeffs> parse_cmgen(const std::string& text) {
  sh::ShCoeffs c(2, 3);
  int i = 0;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line) && i < 9) {
    double r = 0, g = 0, b = 0;
    if (std::sscanf(line.c_str(), " ( %lf , %lf , %lf )", &r, &g, &b) != 3) continue;
    const int l = sh::degree_of_index(i), m = i - l * (l + 1);
    const double sign = (m % 2 == 0) ? 1.0 : -1.0;
    c(i, 0) = sign * r;
    c(i, 1) = sign * g;
    c(i, 2) = sign * b;
    ++i;
  }
  if (i != 9) return std::nullopt;
  return c;
}

void write_float_exr(const std::string& path, int width, int height, const std::vector<float>& rgb) {
  auto out = OIIO::ImageOutput::create(path);
  OIIO::ImageSpec spec(width, height, 3, OIIO::TypeDesc::FLOAT);
  spec.attribute("compression", "zip");
  if (!out || !out->open(path, spec) || !out->write_image(OIIO::TypeDesc::FLOAT, rgb.data()) || !out->close()) {
    throw std::runtime_error("cannot write " + path);
  }
}

// A 1024 x 512 lat-long holding known coefficients c (lmax 2, every one different and
// non-zero, channels scaled 1, 1.5, 2), given to cmgen: its converted result must match c.
bool check_cmgen_convention(const std::string& tmp) {
  const double c[9] = {6.0, 0.8, -1.1, 1.4, 0.5, -0.7, 0.9, 0.6, -0.4};
  const int w = 1024, h = 512;
  const envmap::LatLongLayout layout(w, h);
  const sh::Basis basis(2);
  std::vector<float> rgb;
  std::vector<Vec3> dirs(w);
  std::vector<double> om(w);
  std::vector<double> y(9);
  for (int row = 0; row < h; ++row) {
    layout.row_geometry(row, dirs, om);
    for (int x = 0; x < w; ++x) {
      basis.eval(dirs[static_cast<std::size_t>(x)], y);
      double v = 0;
      for (std::size_t i = 0; i < 9; ++i) v += c[i] * y[i];
      for (int k = 0; k < 3; ++k) rgb.push_back(static_cast<float>(v * (1.0 + 0.5 * k)));
    }
  }
  const std::string exr = tmp + "/convention.exr";
  write_float_exr(exr, w, h, rgb);
  const Proc p = run_once({"cmgen", "--sh=3", "--sh-window=no", exr}, tmp + "/cmgen.txt");
  std::filesystem::remove(exr);
  const auto got = parse_cmgen(p.out);
  if (p.status != 0 || !got) {
    std::printf("cmgen failed on the synthetic map (exit %d): comparison skipped\n\n", p.status);
    return false;
  }
  double worst = 0;
  for (int i = 0; i < 9; ++i) {
    for (int k = 0; k < 3; ++k) {
      const double scale = 1.0 + 0.5 * k;
      worst = std::max(worst, std::fabs((*got)(i, k) - c[i] * scale) / (c[0] * scale));
    }
  }
  std::printf("cmgen convention check (1024x512 map of known lmax-2 coefficients): "
              "max |L - L_known| / L_00 = %s, tolerance %s%s\n\n", sci(worst).c_str(),
              sci(kConventionTolerance).c_str(), worst < kConventionTolerance ? "" : ": FAILED, comparison skipped");
  return worst < kConventionTolerance;
}

struct Tool {
  std::string name;
  double wall = 0, cpu = 0, peak = 0, coeff = 0;
  IrradianceError irr{}, irr_true{};  // worst map (max), mean over maps (mean)
  int maps = 0;
  std::vector<std::pair<double, double>> points{};  // (wall time, irr err) per map
};

void add(Tool& t, const Proc& p, double coeff, const IrradianceError& irr, const IrradianceError& irr_true,
         double floor_error) {
  t.wall += p.seconds;
  t.cpu += p.cpu_seconds;
  t.peak = std::max(t.peak, p.peak_mib);
  t.coeff = std::max(t.coeff, coeff);
  t.irr.max = std::max(t.irr.max, irr.max);
  t.irr.mean += irr.mean;
  t.irr_true.max = std::max(t.irr_true.max, irr_true.max);
  t.irr_true.mean += irr_true.mean;
  t.maps += 1;
  t.points.push_back({p.seconds, std::max(irr.max, floor_error)});
}

}  // namespace

bool have_program(const std::string& name) {
  const char* path = std::getenv("PATH");
  if (!path) return false;
  std::stringstream ss(path);
  std::string dir;
  while (std::getline(ss, dir, ':')) {
    if (access((std::filesystem::path(dir) / name).c_str(), X_OK) == 0) return true;
  }
  return false;
}

bool compare_with_cmgen(const CmgenSettings& s, std::vector<Panel>& panels) {
  if (!have_program("cmgen")) {
    std::printf("cmgen not found (Debian package libfilament-tools): comparison skipped\n");
    return false;
  }
  const std::filesystem::path tmp_path =
      std::filesystem::temp_directory_path() / ("shbake-tradeoff-" + std::to_string(getpid()));
  std::filesystem::create_directories(tmp_path);
  const std::string tmp = tmp_path.string();
  if (!check_cmgen_convention(tmp)) {
    std::filesystem::remove_all(tmp_path);
    return false;
  }
  // Start-up alone, timed again beside every map (on a loaded machine one burst would
  // decide it) and the best kept.
  Proc shbake_start = run_best({s.shbake_exe, "--version"}, tmp + "/stdout.txt", s.repeats);
  Proc cmgen_start = run_best({"cmgen", "--help"}, tmp + "/stdout.txt", s.repeats);
  int start_runs = s.repeats;

  std::vector<Tool> tools = {{"shbake project --lmax 2"}, {"cmgen --sh=3 --sh-window=no"}, {"cmgen, shbake's texels"}};
  Table per_map({"map", "shbake s", "cmgen s", "cmgen / shbake", "cmgen coeff err", "cmgen irr err",
                 "cmgen irr err, same texels", "E_2 vs true E: shbake", "E_2 vs true E: cmgen"});
  std::ofstream csv(s.out_dir + "/cmgen.csv");
  csv << "map,tool,wall_s,cpu_s,peak_rss_mib,coeff_err,irr_err_max,irr_err_mean,irr_vs_true_max,irr_vs_true_mean\n";
  std::vector<double> ratios;
  int better = 0;
  const std::vector<MapFile> maps = map_files(s.root, {"polyhaven-1k-hdr"});
  for (const MapFile& m : maps) {
    const Decoded d = decode(m);
    const TrueIrradiance truth = true_irradiance(d, s.normals);
    const sh::ShCoeffs reference = run_stage(d, 2, envmap::QualityOptions{}, 1).coeffs;
    const std::string json = tmp + "/out.json", exr = tmp + "/same.exr";
    std::vector<Proc> procs;
    std::vector<std::optional<sh::ShCoeffs>> coeffs;
    for (const auto& [args, best] : {std::pair{std::vector<std::string>{s.shbake_exe, "--version"}, &shbake_start},
                                     std::pair{std::vector<std::string>{"cmgen", "--help"}, &cmgen_start}}) {
      const Proc p = run_once(args, tmp + "/stdout.txt");
      if (p.seconds < best->seconds) *best = p;
    }
    ++start_runs;
    procs.push_back(run_best({s.shbake_exe, "project", m.path, "-o", json, "--lmax", "2"}, tmp + "/stdout.txt", s.repeats));
    coeffs.push_back(procs.back().status == 0
                         ? std::optional(io::parse_coeff_json(io::read_text_file(json), json).coeffs)
                         : std::nullopt);
    procs.push_back(run_best({"cmgen", "--sh=3", "--sh-window=no", m.path}, tmp + "/cmgen.txt", s.repeats));
    coeffs.push_back(parse_cmgen(procs.back().out));
    write_float_exr(exr, d.layout->width(), d.layout->height(), d.rgb);
    procs.push_back(run_once({"cmgen", "--sh=3", "--sh-window=no", exr}, tmp + "/cmgen.txt"));
    coeffs.push_back(parse_cmgen(procs.back().out));
    std::filesystem::remove(exr);
    std::vector<double> ce(3, 0.0);
    std::vector<IrradianceError> irr(3), irr_true(3);
    for (std::size_t k = 0; k < tools.size(); ++k) {
      if (!coeffs[k]) throw std::runtime_error(tools[k].name + " failed on " + m.path);
      ce[k] = coeff_error(*coeffs[k], reference);
      irr[k] = irradiance_error(*coeffs[k], reference, truth);
      irr_true[k] = irradiance_error_vs_true(*coeffs[k], truth);
      add(tools[k], procs[k], ce[k], irr[k], irr_true[k], s.floor_error);
      // Quoted: "cmgen, shbake's texels" holds a comma.
      csv << m.name << ",\"" << tools[k].name << "\"," << procs[k].seconds << "," << procs[k].cpu_seconds << ","
          << procs[k].peak_mib << "," << ce[k] << "," << irr[k].max << "," << irr[k].mean << ","
          << irr_true[k].max << "," << irr_true[k].mean << "\n";
    }
    const double ratio = procs[1].seconds / procs[0].seconds;
    ratios.push_back(ratio);
    better += ratio > 1.0 && irr[0].max <= irr[1].max ? 1 : 0;
    per_map.add({m.name.substr(m.name.find('/') + 1), fmt(procs[0].seconds, 3), fmt(procs[1].seconds, 3),
                 fmt(ratio, 2) + "x", sci(ce[1]), sci(irr[1].max), sci(irr[2].max), sci(irr_true[0].max),
                 sci(irr_true[1].max)});
    std::fprintf(stderr, "bench_tradeoff: cmgen %s done\n", m.name.c_str());
  }
  std::filesystem::remove_all(tmp_path);

  std::printf("shbake vs cmgen per map, polyhaven-1k-hdr (wall times best of %d; errors of the lmax 2 "
              "coefficients: irr err against shbake's reference projection, E_2 vs true E against the "
              "map's own irradiance)\n\n", s.repeats);
  per_map.print(s.markdown);
  std::sort(ratios.begin(), ratios.end());
  std::printf("\nSummary over the %zu maps (wall and CPU: totals; errors: worst map, and in brackets the "
              "mean over maps of each map's mean)\n\n", maps.size());
  Table summary({"tool", "wall s", "CPU s", "peak RSS MiB", "coeff err", "irr err max (mean)",
                 "E_2 vs true E max (mean)"});
  for (const Tool& t : tools) {
    const double n = std::max(t.maps, 1);
    summary.add({t.name, t.name.find("texels") != std::string::npos ? "(one run)" : fmt(t.wall, 2),
                 t.name.find("texels") != std::string::npos ? "" : fmt(t.cpu, 2), fmt(t.peak, 0), sci(t.coeff),
                 sci(t.irr.max) + " (" + sci(t.irr.mean / n) + ")",
                 sci(t.irr_true.max) + " (" + sci(t.irr_true.mean / n) + ")"});
  }
  summary.print(s.markdown);
  std::printf("\nwall-time ratio cmgen / shbake: %.2fx over all maps; per map min %.2fx, median %.2fx, max %.2fx; "
              "shbake faster at equal or lower irradiance error on %d of %zu maps\n",
              tools[1].wall / tools[0].wall, ratios.front(), ratios[ratios.size() / 2], ratios.back(), better,
              maps.size());
  std::printf("process start-up alone (best of %d runs spread over the maps): shbake --version %.3f s, "
              "cmgen --help %.3f s\n", start_runs, shbake_start.seconds, cmgen_start.seconds);
  const double n = static_cast<double>(maps.size());
  const double shbake_work = tools[0].wall - n * shbake_start.seconds, cmgen_work = tools[1].wall - n * cmgen_start.seconds;
  if (shbake_work > 0 && cmgen_work > 0) {
    std::printf("without each tool's process start-up: shbake %.2f s, cmgen %.2f s over all maps, "
                "cmgen / shbake %.2fx\n", shbake_work, cmgen_work, cmgen_work / shbake_work);
  } else {
    std::printf("without each tool's process start-up: not separable in this run (start-up timed longer than "
                "a whole run; the machine was too busy)\n");
  }

  Panel p;
  p.title = "lmax 2, " + std::to_string(maps.size()) + " Poly Haven 1k maps: shbake project vs cmgen";
  p.x_label = "wall time per map (s, whole process, best of " + std::to_string(s.repeats) + ")";
  p.y_label = "irradiance error vs exact lmax-2 projection";
  const std::array<float, 3> colours[] = {{0.3f, 0.3f, 0.3f}, {0.47f, 0.67f, 0.19f}};
  const Marker markers[] = {Marker::triangle, Marker::cross};
  double xmin = 1e300, xmax = 0, ymax = 0;
  for (std::size_t k = 0; k < 2; ++k) {
    Series series;
    series.label = tools[k].name + (k == 0 ? " (exact: error 0, drawn at the floor)" : "");
    series.colour = colours[k];
    series.marker = markers[k];
    series.line = false;
    series.points = tools[k].points;
    for (const auto& [x, y] : series.points) {
      xmin = std::min(xmin, x);
      xmax = std::max(xmax, x);
      ymax = std::max(ymax, y);
    }
    p.series.push_back(series);
  }
  p.x_min = xmin / 1.3;
  p.x_max = xmax * 1.3;
  p.y_min = s.floor_error;
  p.y_max = std::max(ymax * 3, 1e-2);
  p.y_lines.push_back({s.target, "0.1 %"});
  panels.push_back(p);
  return true;
}

}  // namespace shbake::bench
