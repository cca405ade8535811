// SPDX-License-Identifier: MIT
// The speed/accuracy trade of a reduced integration grid, measured; and shbake against
// Filament's cmgen.
//
// Part 1, quality: every map of the chosen folders of ../shared/hdri (default all six, 59
// files) is decoded once into memory as `shbake project` reads it, then projected from
// memory by the projection stage of `shbake project` (envmap::QualityIntegrator, strips of 64
// rows, all threads) at each setting and lmax in {2, 4, 8, 16, 32}. The settings: reference
// (every texel), and the grids of the draft and balanced presets, max(4 (lmax + 1), 64) and
// max(12 (lmax + 1), 128) rows, given as max_resolution (the presets are not offered,
// envmap/quality.h, because of what this measures). Per map, setting and lmax:
//   time      best of --repeats runs (1 at lmax >= 16), decoding excluded; the settings
//             take turns (round-robin), so load bursts fall on all of them;
//   heap      the stage's peak heap growth (this program counts every operator new);
//   coeff err max over channels and coefficients of |L - L_ref| / |L_00,ref|, L_ref the
//             reference's result at the same lmax;
//   irr err   over 400 Fibonacci normals n and the channels, |E(n) - E_ref(n)| / E_true(n):
//             E and E_ref the irradiance of L and L_ref (sum A_l L_lm Y_lm(n)), E_true the
//             map's own irradiance (sum over every texel of L max(0, n.d) dOmega, positive
//             where an SH reconstruction may not be); its maximum and its mean.
// Tables: the Poly Haven 1k maps (all 1024 x 512, so times per map compare), the worst case
// over every map read, and per source layout (envmap::Layout::name: latlong, strip-v,
// mirrorball, ...) the settings side by side: time per map, speed-up over reference (total
// over the layout's maps) and worst error, with what the compiled-in default (auto)
// resolves to; then each grid's worst speed-up over lmax > 4 against the bars a preset
// had to meet on every layout (issue 20: draft 3x, balanced 1.5x).
//
// Part 2 (cmgen_compare.h): `shbake project --lmax 2` against `cmgen --sh=3` on the 18
// Poly Haven 1k maps, end to end.
//
// Outputs in --out DIR (default: a new folder under the system temp folder): tradeoff.csv
// (one row per map, quality and lmax), cmgen.csv (one row per map and tool) and
// tradeoff.png (error against time, log-log).
//
// Usage: bench_tradeoff [--markdown] [--out DIR] [--repeats N] [--quick] [--no-cmgen]
//                       [--cmgen-only] [--group DIR]... [--lmax N]...
//   --quick  the Poly Haven 1k maps only, lmax 2, 4, 8, one repeat
//   --cmgen-only  part 2 alone (cmgen.csv and its plot, cmgen.png)
//   --group  only the maps of this folder of ../shared/hdri (repeatable)
//   --lmax   only these degrees (repeatable); the default choice then covers only them
// The command of docs/performance.md#tradeoff: cmake --preset release && cmake --build --preset release -j2 --target
// shbake bench_tradeoff && build/release/bench/bench_tradeoff --markdown --out bench/results
// | tee bench/results/tradeoff.md
#include <malloc.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <new>
#include <string>
#include <vector>

#include "bench_util.h"
#include "cmgen_compare.h"
#include "envmap/cube.h"
#include "envmap/latlong.h"
#include "envmap/quality.h"
#include "plot_png.h"
#include "tradeoff_maps.h"

// ---- Heap accounting: every operator new of this program is counted. --------------------
namespace {
std::atomic<std::size_t> g_heap_now{0};
std::atomic<std::size_t> g_heap_peak{0};
void count_alloc(void* p) {
  const std::size_t now = g_heap_now += malloc_usable_size(p);
  std::size_t peak = g_heap_peak.load();
  while (now > peak && !g_heap_peak.compare_exchange_weak(peak, now)) {
  }
}
}  // namespace

void* operator new(std::size_t n) {
  void* p = std::malloc(n == 0 ? 1 : n);
  if (p == nullptr) throw std::bad_alloc();
  count_alloc(p);
  return p;
}
void* operator new[](std::size_t n) { return operator new(n); }
// These replace the global operators, so malloc and free are the matching pair; GCC 12,
// inlining the replacement delete into a container's deallocate, sees free() meet a
// pointer from operator new and warns (-Wmismatched-new-delete) about its own inlining.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void operator delete(void* p) noexcept {
  if (p == nullptr) return;
  g_heap_now -= malloc_usable_size(p);
  std::free(p);
}
#pragma GCC diagnostic pop
void operator delete[](void* p) noexcept { operator delete(p); }
void operator delete(void* p, std::size_t) noexcept { operator delete(p); }
void operator delete[](void* p, std::size_t) noexcept { operator delete(p); }

namespace shbake::bench {
std::size_t heap_now() noexcept { return g_heap_now.load(); }
std::size_t heap_peak() noexcept { return g_heap_peak.load(); }
void reset_heap_peak() noexcept { g_heap_peak = g_heap_now.load(); }
}  // namespace shbake::bench

using namespace shbake;
using namespace shbake::bench;

namespace {

constexpr int kNormals = 400;
constexpr double kTarget = 1e-3;       // the 0.1 % irradiance bar of the default quality
constexpr double kFloorError = 1e-7;   // where an error of 0 is drawn on the log plot
const char* const kHeadlineGroup = "polyhaven-1k-hdr";

// The settings measured: the grids of the draft and balanced presets, which the tool does
// not offer (envmap/quality.h) because these measurements do not pay for them, run through
// max_resolution (the same grid, the same 8-texel rule and memory cap); and the reference.
enum class Setting { draft, balanced, reference };
const Setting kQualities[] = {Setting::draft, Setting::balanced, Setting::reference};

std::string quality_str(Setting q) {
  return q == Setting::draft ? "draft" : q == Setting::balanced ? "balanced" : "reference";
}

// draft: max(4 (lmax + 1), 64) rows; balanced: max(12 (lmax + 1), 128).
envmap::QualityOptions options_for(Setting q, int lmax) {
  envmap::QualityOptions o;
  o.quality = envmap::Quality::reference;
  if (q == Setting::draft) o.max_resolution = std::max(4 * (lmax + 1), 64);
  if (q == Setting::balanced) o.max_resolution = std::max(12 * (lmax + 1), 128);
  return o;
}

struct Row {
  std::string map;
  bool headline = false;  // one of the Poly Haven 1k maps
  std::string layout;     // the source layout's name (envmap::Layout::name)
  Setting quality{};
  int lmax = 0;
  StageRun run{};
  double coeff_err = 0;
  IrradianceError irr{};
};

struct Aggregate {
  double time_sum = 0, heap = 0, coeff = 0, irr_max = 0, irr_mean_sum = 0;
  std::string worst_map, grid;
  int maps = 0, reduced = 0;
  void add(const Row& r) {
    time_sum += r.run.seconds;
    heap = std::max(heap, r.run.heap_mib);
    coeff = std::max(coeff, r.coeff_err);
    if (r.irr.max >= irr_max) {
      irr_max = r.irr.max;
      worst_map = r.map;
    }
    irr_mean_sum += r.irr.mean;
    maps += 1;
    reduced += r.run.grid == "latlong" ? 1 : 0;
    if (grid.empty()) {
      grid = r.run.grid == "latlong" ? std::to_string(r.run.grid_width) + "x" + std::to_string(r.run.grid_height)
                                     : "source";
    }
  }
};

using Key = std::pair<int, int>;  // (quality, lmax)

// The bars of issue 20 a preset must meet against reference, on every layout, to be kept:
// draft 3 times and balanced 1.5 times as fast.
constexpr double kDraftBar = 3.0;
constexpr double kBalancedBar = 1.5;

Panel error_panel(const std::string& title, const std::string& y_label, const std::vector<int>& lmaxes,
                  std::map<Key, Aggregate>& agg, bool coefficients) {
  Panel p;
  p.title = title;
  p.x_label = "time per map (ms, projection stage from memory)";
  p.y_label = y_label;
  const std::array<float, 3> colours[] = {{0.85f, 0.33f, 0.1f}, {0.0f, 0.45f, 0.74f}, {0.3f, 0.3f, 0.3f}};
  const Marker markers[] = {Marker::circle, Marker::square, Marker::triangle};
  double tmin = 1e300, tmax = 0, emax = 0;
  for (int qi = 0; qi < 3; ++qi) {
    Series s;
    s.label = quality_str(kQualities[qi]) +
              (qi == 2 ? " (error 0: drawn at the floor)" : " (where its grid is used)");
    s.colour = colours[qi];
    s.marker = markers[qi];
    for (int lmax : lmaxes) {
      const Aggregate& a = agg[{static_cast<int>(kQualities[qi]), lmax}];
      if (qi != 2 && a.reduced == 0) continue;  // the reference itself: drawn once, below
      const double t = 1e3 * a.time_sum / a.maps;
      const double e = qi == 2 ? kFloorError : std::max(coefficients ? a.coeff : a.irr_max, kFloorError);
      s.points.push_back({t, e});
      s.point_labels.push_back("lmax " + std::to_string(lmax));
      tmin = std::min(tmin, t);
      tmax = std::max(tmax, t);
      emax = std::max(emax, e);
    }
    p.series.push_back(s);
  }
  p.x_min = tmin / 1.5;
  p.x_max = tmax * 1.5;
  p.y_min = kFloorError;
  p.y_max = std::max(emax * 3, 1e-2);
  if (!coefficients) p.y_lines.push_back({kTarget, "0.1 %"});
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  const double started = now_seconds();
  bool markdown = false, quick = false, cmgen = true, cmgen_only = false;
  int repeats = 3;
  std::string out_dir;
  std::vector<std::string> groups;
  std::vector<int> lmax_list;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--markdown") markdown = true;
    else if (a == "--quick") quick = true;
    else if (a == "--no-cmgen") cmgen = false;
    else if (a == "--cmgen-only") cmgen_only = true;
    else if (a == "--repeats" && i + 1 < argc) repeats = std::max(1, std::atoi(argv[++i]));
    else if (a == "--out" && i + 1 < argc) out_dir = argv[++i];
    else if (a == "--group" && i + 1 < argc) groups.push_back(argv[++i]);
    else if (a == "--lmax" && i + 1 < argc) lmax_list.push_back(std::atoi(argv[++i]));
    else {
      std::fprintf(stderr, "usage: bench_tradeoff [--markdown] [--out DIR] [--repeats N] [--quick] [--no-cmgen] "
                           "[--cmgen-only] [--group DIR]... [--lmax N]...\n");
      return 1;
    }
  }
  if (quick) repeats = 1;
  const std::filesystem::path root = SHBAKE_BENCH_HDRI_DIR;
  if (!std::filesystem::exists(root)) {
    std::fprintf(stderr, "bench_tradeoff: %s not found\n", root.c_str());
    return 1;
  }
  if (out_dir.empty()) {
    out_dir = (std::filesystem::temp_directory_path() / ("shbake-tradeoff-" + std::to_string(getpid()) + "-out")).string();
  }
  std::filesystem::create_directories(out_dir);
  if (groups.empty()) {
    groups = quick ? std::vector<std::string>{kHeadlineGroup}
                   : std::vector<std::string>{"blender-studiolights", "polyhaven-1k-hdr", "polyhaven-512-dwab-exr",
                                              "openexr-images", "pbrt-v2", "probulator"};
  }
  const std::vector<int> lmaxes = !lmax_list.empty() ? lmax_list
                                  : quick             ? std::vector<int>{2, 4, 8}
                                                      : std::vector<int>{2, 4, 8, 16, 32};
  const std::vector<Vec3> normals = fibonacci(kNormals);
  if (cmgen_only) {
    std::vector<Panel> panels;
    CmgenSettings s{root, SHBAKE_BENCH_EXE, normals, repeats, out_dir, markdown, kFloorError, kTarget};
    if (!compare_with_cmgen(s, panels)) return 1;
    write_plot_png(out_dir + "/cmgen.png", panels, 760, 600);
    std::printf("\nwrote %s/cmgen.csv and %s/cmgen.png; bench_tradeoff ran %.0f s\n", out_dir.c_str(),
                out_dir.c_str(), now_seconds() - started);
    return 0;
  }

  // Part 1.
  std::vector<Row> rows;
  std::map<std::pair<std::string, int>, std::string> auto_choice;  // (layout, lmax) -> what auto resolves to
  std::vector<std::string> notes;
  const std::vector<MapFile> maps = map_files(root, groups);
  std::ofstream csv(out_dir + "/tradeoff.csv");
  csv << "map,layout,width,height,quality,lmax,grid,grid_width,grid_height,time_s,heap_mib,coeff_err,"
         "irr_err_max,irr_err_mean,true_irradiance_min_over_mean\n";
  for (const MapFile& m : maps) {
    const Decoded d = decode(m);
    const TrueIrradiance truth = true_irradiance(d, normals);
    for (int lmax : lmaxes) {
      // Round-robin: every repeat runs each setting once and each keeps its fastest run, so
      // a burst of load or a cold cache hits no setting alone.
      const int reps = lmax >= 16 ? 1 : repeats;
      StageRun runs[3];
      for (int rep = 0; rep < reps; ++rep) {
        for (int qi = 0; qi < 3; ++qi) {
          StageRun one = run_stage(d, lmax, options_for(kQualities[qi], lmax), 1);
          if (rep == 0 || one.seconds < runs[qi].seconds) {
            one.heap_mib = std::max(one.heap_mib, runs[qi].heap_mib);
            runs[qi] = std::move(one);
          }
        }
      }
      const StageRun& reference = runs[2];
      auto_choice[{std::string(d.layout->name()), lmax}] =
          std::string(envmap::quality_name(envmap::resolve_quality(envmap::kDefaultQuality, *d.layout, lmax)));
      for (int qi = 0; qi < 3; ++qi) {
        const Setting q = kQualities[qi];
        Row r{m.name, m.name.rfind(kHeadlineGroup, 0) == 0, std::string(d.layout->name()), q, lmax};
        r.run = runs[qi];
        r.coeff_err = coeff_error(r.run.coeffs, reference.coeffs);
        r.irr = irradiance_error(r.run.coeffs, reference.coeffs, truth);
        if (r.irr.skipped > 0 && lmax == lmaxes.front() && q == kQualities[0]) {
          notes.push_back(m.name + ": true irradiance <= 0 at " + std::to_string(r.irr.skipped) +
                          " of the normal x channel pairs (negative texels); left out of its errors");
        }
        csv << m.name << "," << d.layout->name() << "," << d.layout->width() << "," << d.layout->height() << ","
            << quality_str(q) << "," << lmax << "," << r.run.grid << "," << r.run.grid_width << ","
            << r.run.grid_height << "," << r.run.seconds << "," << r.run.heap_mib << "," << r.coeff_err << ","
            << r.irr.max << "," << r.irr.mean << "," << truth.min_over_mean << "\n";
        rows.push_back(std::move(r));
      }
    }
    std::fprintf(stderr, "bench_tradeoff: %s done\n", m.name.c_str());
  }
  csv.close();

  std::map<Key, Aggregate> headline, all;
  std::map<std::string, std::map<Key, Aggregate>> by_layout;
  bool have_headline = false;
  for (const Row& r : rows) {
    const Key k{static_cast<int>(r.quality), r.lmax};
    all[k].add(r);
    by_layout[r.layout][k].add(r);
    if (r.headline) {
      headline[k].add(r);
      have_headline = true;
    }
  }
  if (!have_headline) headline = all;
  const std::size_t headline_maps = headline.begin()->second.maps;
  std::printf("Quality settings on %s (%zu maps): projection stage from memory, decoding excluded; times "
              "best of %d (1 at lmax >= 16), averaged over the maps; errors against the reference quality\n\n",
              have_headline ? "polyhaven-1k-hdr, 1024x512" : "the maps read", headline_maps, repeats);
  Table t1({"quality", "lmax", "grid", "time ms/map", "speed-up", "heap MiB", "coeff err", "irr err max",
            "irr err mean"});
  for (int lmax : lmaxes) {
    const double ref_time = headline[{static_cast<int>(Setting::reference), lmax}].time_sum;
    for (Setting q : kQualities) {
      const Aggregate& a = headline[{static_cast<int>(q), lmax}];
      const bool ref = q == Setting::reference;
      t1.add({quality_str(q), std::to_string(lmax), a.grid, fmt(1e3 * a.time_sum / a.maps, 1),
              fmt(ref_time / a.time_sum, 1) + "x", fmt(a.heap, 1), ref ? "0" : sci(a.coeff),
              ref ? "0" : sci(a.irr_max), ref ? "0" : sci(a.irr_mean_sum / a.maps)});
    }
  }
  t1.print(markdown);

  std::printf("\nWorst case over all %zu maps read (%zu folders)\n\n", maps.size(), groups.size());
  Table t2({"quality", "lmax", "maps on the grid", "coeff err", "irr err max", "worst map", "irr err mean"});
  for (int lmax : lmaxes) {
    for (Setting q : {Setting::draft, Setting::balanced}) {
      const Aggregate& a = all[{static_cast<int>(q), lmax}];
      t2.add({quality_str(q), std::to_string(lmax), std::to_string(a.reduced) + " of " + std::to_string(a.maps),
              sci(a.coeff), sci(a.irr_max), a.irr_max > 0 ? a.worst_map : "", sci(a.irr_mean_sum / a.maps)});
    }
  }
  t2.print(markdown);
  for (const std::string& n : notes) std::printf("note: %s\n", n.c_str());

  // Per layout, side by side: each preset's time against the reference's on the same maps
  // in the same run, its speed-up and its worst irradiance error; then its worst speed-up
  // over the degrees above kExactLmax (at and below it every setting runs the same code).
  std::printf("\nPer layout, side by side (one run): time per map (mean over the layout's maps), speed-up over "
              "reference (its total time / the setting's) and worst irradiance error; auto: what the "
              "compiled-in default resolves to\n\n");
  Table t3({"layout", "maps", "lmax", "reference ms", "draft ms", "draft speed-up", "draft irr err", "balanced ms",
            "balanced speed-up", "balanced irr err", "auto"});
  std::map<std::string, std::pair<double, double>> worst_speedup;  // layout -> (draft, balanced), min over lmax
  for (auto& [layout, agg] : by_layout) {
    for (int lmax : lmaxes) {
      const Aggregate& ref = agg[{static_cast<int>(Setting::reference), lmax}];
      const Aggregate& dr = agg[{static_cast<int>(Setting::draft), lmax}];
      const Aggregate& ba = agg[{static_cast<int>(Setting::balanced), lmax}];
      const double sd = ref.time_sum / dr.time_sum, sb = ref.time_sum / ba.time_sum;
      if (lmax > envmap::kExactLmax) {
        auto [it, fresh] = worst_speedup.try_emplace(layout, sd, sb);
        if (!fresh) it->second = {std::min(it->second.first, sd), std::min(it->second.second, sb)};
      }
      t3.add({layout, std::to_string(ref.maps), std::to_string(lmax), fmt(1e3 * ref.time_sum / ref.maps, 1),
              fmt(1e3 * dr.time_sum / dr.maps, 1), fmt(sd, 2) + "x", sci(dr.irr_max),
              fmt(1e3 * ba.time_sum / ba.maps, 1), fmt(sb, 2) + "x", sci(ba.irr_max), auto_choice[{layout, lmax}]});
    }
  }
  t3.print(markdown);
  std::printf("\nThe bars: draft >= %.1fx and balanced >= %.1fx as fast as reference at every lmax above %d\n\n",
              kDraftBar, kBalancedBar, envmap::kExactLmax);
  Table t4({"layout", "draft worst speed-up", "draft meets its bar", "balanced worst speed-up",
            "balanced meets its bar"});
  for (const auto& [layout, w] : worst_speedup) {
    t4.add({layout, fmt(w.first, 2) + "x", w.first >= kDraftBar ? "yes" : "no", fmt(w.second, 2) + "x",
            w.second >= kBalancedBar ? "yes" : "no"});
  }
  t4.print(markdown);
  std::printf("\n");

  std::vector<Panel> panels;
  const std::string set = have_headline ? std::to_string(headline_maps) + " Poly Haven 1k maps"
                                        : std::to_string(headline_maps) + " maps";
  panels.push_back(error_panel("quality x lmax, " + set + ": irradiance", "worst irradiance error vs reference",
                               lmaxes, headline, false));
  panels.push_back(error_panel("quality x lmax, " + set + ": coefficients", "worst coefficient error / L00",
                               lmaxes, headline, true));
  for (auto& [layout, agg] : by_layout) {
    if (layout == "latlong") continue;
    const int n = agg.begin()->second.maps;
    panels.push_back(error_panel("quality x lmax, " + std::to_string(n) + " " + layout + " maps: irradiance",
                                 "worst irradiance error vs reference", lmaxes, agg, false));
  }

  // Part 2.
  if (cmgen) {
    CmgenSettings s;
    s.root = root;
    s.shbake_exe = SHBAKE_BENCH_EXE;
    s.normals = normals;
    s.repeats = repeats;
    s.out_dir = out_dir;
    s.markdown = markdown;
    s.floor_error = kFloorError;
    s.target = kTarget;
    cmgen = compare_with_cmgen(s, panels);
  }
  write_plot_png(out_dir + "/tradeoff.png", panels, 760, 600);
  std::printf("\nwrote %s/tradeoff.csv%s and %s/tradeoff.png; bench_tradeoff ran %.0f s\n", out_dir.c_str(),
              cmgen ? (", " + out_dir + "/cmgen.csv").c_str() : "", out_dir.c_str(), now_seconds() - started);
  return 0;
}
