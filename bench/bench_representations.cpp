// SPDX-License-Identifier: MIT
// Irradiance representations on every map: floats per channel against irradiance error,
// and which representation is the cheapest that meets 1 %, 5 % and 10 %.
//
// Maps: every .exr and .hdr of ../shared/hdri (all groups), the repository's data/hdri
// (those not already read from the shared folder) and data/sample/studio.exr. Per map,
// bake::measure_representations (what `shbake irradiance --representations` runs) measures
// every candidate of sh::default_representations(4, with "+sun") against the map's own
// brute-force irradiance at 8192 normals: per candidate the worst channel's max and RMS
// relative error (|E - E_ref| / max(E_ref, 1e-3 peak)), the max error over the peak, and
// the least E (negative: the representation predicts negative light somewhere). "+sun"
// candidates exist only for maps with a compact source.
//
// Tables: per representation, the median, 90th percentile and largest error over the maps
// for each metric and the share of maps with E < 0; the windows and the non-negative fit at
// lmax 2 (the --window options) with their ringing (least E / peak) and the change they
// make (RMS change / peak, sh::IrradianceRepresentation::rms_change); then, per metric and budget, how many
// maps each representation is the cheapest for (bake::choose_representation: fewest floats
// meeting the budget) and how many none meets. Floats per channel count what an engine
// stores (a "+sun" light: direction and colour, 2 a channel; maps have 1 to a few). Outputs in --out DIR: representations.csv
// (every map and candidate) and representations.png (floats per channel against the median
// error, one panel per metric).
//
// Usage: bench_representations [--markdown] [--out DIR] [--group G]...
//   --group  only the maps of this folder of ../shared/hdri (repeatable; the repository's
//            maps are then left out)
// The command of docs/performance.md#representations: cmake --preset release && cmake --build
// --preset release -j2 --target bench_representations && build/release/bench/bench_representations
// --markdown --out bench/results | tee bench/results/representations.md
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "bake/representations.h"
#include "bench_util.h"
#include "plot_png.h"
#include "sh/representation.h"
#include "map_files.h"

using namespace shbake;
using namespace shbake::bench;
namespace fs = std::filesystem;

namespace {

const std::vector<std::string> kGroups{"blender-studiolights", "openexr-images",         "pbrt-v2",
                                       "polyhaven-1k-hdr",     "polyhaven-512-dwab-exr", "probulator"};
const std::vector<sh::ErrorMetric> kMetrics{sh::ErrorMetric::rms_relative, sh::ErrorMetric::max_over_peak,
                                            sh::ErrorMetric::max_relative};
const std::vector<double> kBudgets{0.01, 0.05, 0.10};

const char* metric_name(sh::ErrorMetric m) {
  switch (m) {
    case sh::ErrorMetric::max_relative: return "max-relative";
    case sh::ErrorMetric::rms_relative: return "rms-relative";
    case sh::ErrorMetric::max_over_peak: return "max-over-peak";
  }
  return "?";
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  return v[std::min(k, v.size() - 1)];
}

std::vector<MapFile> all_maps(const std::vector<std::string>& groups, bool with_repo) {
  std::vector<MapFile> maps;
  std::set<std::string> names;
  const fs::path shared(SHBAKE_BENCH_HDRI_DIR);
  for (const std::string& g : groups) {
    if (!fs::is_directory(shared / g)) continue;
    for (MapFile& m : map_files(shared, {g})) {
      names.insert(m.name);
      maps.push_back(std::move(m));
    }
  }
  if (!with_repo) return maps;
  const fs::path repo(SHBAKE_BENCH_SOURCE_DIR);
  for (const std::string& g : kGroups) {
    if (!fs::is_directory(repo / "data/hdri" / g)) continue;
    for (MapFile& m : map_files(repo / "data/hdri", {g})) {
      if (names.insert(m.name).second) maps.push_back(std::move(m));
    }
  }
  maps.push_back({(repo / "data/sample/studio.exr").string(), "sample/studio.exr"});
  return maps;
}

struct Stats {
  std::vector<double> floats;  // per map: floats() / channels (a "+sun" light adds 2 a channel)
  std::map<sh::ErrorMetric, std::vector<double>> errors;
  int negative = 0;
  std::vector<double> least;   // per map: the least E / peak over the channels (ringing below 0)
  std::vector<double> change;  // per map, lN with a modifier: the largest RMS change / peak
};

// The --window of each l2 row of the window table (l2+nonneg is --window nonnegative-fit:
// the same fit at lmax 2, where every band is one an irradiance has).
const std::vector<std::pair<std::string, std::string>> kWindowRows{
    {"l2", "none"},         {"l2+nonneg", "nonnegative-fit"}, {"l2+nonneg-window", "nonnegative"},
    {"l2+hann", "hann"},    {"l2+lanczos", "lanczos"},        {"l2+sinc4", "sinc4"}};

// The floats per channel over the maps: one number, or the range (lights vary per map).
std::string floats_text(const Stats& s) {
  const double lo = quantile(s.floats, 0.0), hi = quantile(s.floats, 1.0);
  return lo == hi ? fmt(lo, 0) : fmt(lo, 0) + "-" + fmt(hi, 0);
}

}  // namespace

int main(int argc, char** argv) {
  bool markdown = false;
  std::string out_dir;
  std::vector<std::string> groups;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--markdown") {
      markdown = true;
    } else if (a == "--out" && i + 1 < argc) {
      out_dir = argv[++i];
    } else if (a == "--group" && i + 1 < argc) {
      groups.emplace_back(argv[++i]);
    } else {
      std::fprintf(stderr, "usage: bench_representations [--markdown] [--out DIR] [--group G]...\n");
      return 1;
    }
  }
  const bool with_repo = groups.empty();
  if (groups.empty()) groups = kGroups;
  if (out_dir.empty()) out_dir = (fs::temp_directory_path() / "shbake-bench-representations").string();
  fs::create_directories(out_dir);
  const std::vector<MapFile> maps = all_maps(groups, with_repo);
  const std::vector<sh::RepresentationSpec> candidates = sh::default_representations(4, true);
  const double t0 = now_seconds();

  std::vector<std::string> order;  // candidate names in the table's order
  for (const auto& c : candidates) order.push_back(sh::representation_name(c));
  std::map<std::string, Stats> stats;
  // choices[metric][budget][name or "none"] = maps
  std::map<sh::ErrorMetric, std::map<double, std::map<std::string, int>>> choices;
  std::ofstream csv(out_dir + "/representations.csv");
  csv << "map,representation,floats_per_channel,max_relative,rms_relative,max_over_peak,minimum_over_peak\n";
  for (const MapFile& m : maps) {
    bake::MapInput input;
    input.path = m.path;
    input.layout = m.layout;
    bake::RepresentationsOptions options;
    const io::RepresentationsReport report = bake::measure_representations(input, candidates, options);
    for (const io::MeasuredRepresentation& row : report.rows) {
      Stats& s = stats[row.name];
      const double per_channel = static_cast<double>(row.representation.floats()) / row.representation.channels;
      s.floats.push_back(per_channel);
      double least = 1e300;
      for (std::size_t c = 0; c < row.error.minimum.size(); ++c) {
        least = std::min(least, row.error.minimum[c] / std::max(row.error.peak[c], 1e-300));
      }
      s.negative += least < 0.0 ? 1 : 0;
      s.least.push_back(least);
      double change = 0.0;
      for (std::size_t c = 0; c < row.representation.rms_change.size() && c < row.error.peak.size(); ++c) {
        change = std::max(change, row.representation.rms_change[c] / std::max(row.error.peak[c], 1e-300));
      }
      s.change.push_back(change);
      csv << m.name << "," << row.name << "," << per_channel;
      for (const sh::ErrorMetric metric : {sh::ErrorMetric::max_relative, sh::ErrorMetric::rms_relative,
                                           sh::ErrorMetric::max_over_peak}) {
        s.errors[metric].push_back(row.error.worst(metric));
        csv << "," << row.error.worst(metric);
      }
      csv << "," << least << "\n";
    }
    for (const sh::ErrorMetric metric : kMetrics) {
      for (const double budget : kBudgets) {
        const bake::RepresentationChoice c = bake::choose_representation(report, budget, metric);
        ++choices[metric][budget][c.met ? report.rows[c.index].name : std::string("none")];
      }
    }
    std::fprintf(stderr, "bench_representations: %s done (%zu candidates)\n", m.name.c_str(), report.rows.size());
  }

  std::printf("Irradiance representations on %zu maps (worst channel; relative errors use the floor 1e-3 "
              "of the peak; \"+sun\" only on maps with a compact source), %.0f s\n\n",
              maps.size(), now_seconds() - t0);
  Table per({"representation", "floats/ch", "maps", "rms-rel median", "rms-rel p90", "rms-rel max",
             "max/peak median", "max/peak p90", "max-rel median", "max-rel p90", "maps with E < 0"});
  for (const std::string& name : order) {
    const auto it = stats.find(name);
    if (it == stats.end()) continue;
    const Stats& s = it->second;
    const auto& rms = s.errors.at(sh::ErrorMetric::rms_relative);
    const auto& peak = s.errors.at(sh::ErrorMetric::max_over_peak);
    const auto& rel = s.errors.at(sh::ErrorMetric::max_relative);
    per.add({name, floats_text(s), std::to_string(rms.size()), sci(quantile(rms, 0.5)),
             sci(quantile(rms, 0.9)), sci(quantile(rms, 1.0)), sci(quantile(peak, 0.5)), sci(quantile(peak, 0.9)),
             sci(quantile(rel, 0.5)), sci(quantile(rel, 0.9)),
             std::to_string(s.negative) + " (" + fmt(100.0 * s.negative / static_cast<double>(rms.size()), 0) + " %)"});
  }
  per.print(markdown);

  std::printf("\nWindows and the non-negative fit at lmax 2 (shbake irradiance --window): error, minimum, "
              "ringing (the deepest negative lobe, least E / peak over the maps) and the change each makes "
              "(RMS over the sphere / peak, worst channel)\n\n");
  Table windows({"--window", "representation", "rms-rel median", "max/peak median", "max/peak max",
                 "maps with E < 0", "least E / peak", "RMS change / peak median", "RMS change / peak max"});
  for (const auto& [name, window] : kWindowRows) {
    if (!stats.count(name)) continue;
    const Stats& s = stats.at(name);
    const auto& peak = s.errors.at(sh::ErrorMetric::max_over_peak);
    windows.add({window, name, sci(quantile(s.errors.at(sh::ErrorMetric::rms_relative), 0.5)),
                 sci(quantile(peak, 0.5)), sci(quantile(peak, 1.0)),
                 std::to_string(s.negative) + " (" + fmt(100.0 * s.negative / static_cast<double>(peak.size()), 0) + " %)",
                 sci(quantile(s.least, 0.0)), sci(quantile(s.change, 0.5)), sci(quantile(s.change, 1.0))});
  }
  windows.print(markdown);

  for (const sh::ErrorMetric metric : kMetrics) {
    std::printf("\nCheapest representation meeting the budget (%s): maps per representation\n\n", metric_name(metric));
    std::vector<std::string> header{"representation", "floats/ch"};
    for (const double b : kBudgets) header.push_back(fmt(100.0 * b, 0) + " %");
    Table t(header);
    std::vector<std::string> names = order;
    names.push_back("none");
    for (const std::string& name : names) {
      std::vector<std::string> row{name, name == "none" ? "-" : floats_text(stats[name])};
      int total = 0;
      for (const double b : kBudgets) {
        const int n = choices[metric][b][name];
        total += n;
        row.push_back(n == 0 ? "-" : std::to_string(n));
      }
      if (total > 0) t.add(row);
    }
    t.print(markdown);
  }

  std::vector<Panel> panels;
  const std::array<float, 3> colours[3] = {{0.1f, 0.3f, 0.8f}, {0.8f, 0.3f, 0.1f}, {0.2f, 0.6f, 0.2f}};
  for (const sh::ErrorMetric metric : kMetrics) {
    Panel p;
    p.title = std::string("median ") + metric_name(metric) + " over " + std::to_string(maps.size()) + " maps";
    p.x_label = "floats per channel";
    p.y_label = metric_name(metric);
    p.x_min = 1.0;
    p.x_max = 100.0;
    p.y_min = 1e-3;
    p.y_max = 10.0;
    p.y_lines = {{0.01, "1 %"}, {0.05, "5 %"}, {0.10, "10 %"}};
    for (int sun = 0; sun < 2; ++sun) {
      Series s;
      s.label = sun ? "+sun" : "without sun";
      s.colour = colours[sun];
      s.marker = sun ? Marker::square : Marker::circle;
      s.line = false;
      for (const std::string& name : order) {
        if ((name.find("+sun") != std::string::npos) != (sun == 1) || !stats.count(name)) continue;
        const double e = quantile(stats[name].errors[metric], 0.5);
        s.points.push_back({quantile(stats[name].floats, 0.5), std::clamp(e, p.y_min, p.y_max)});
        s.point_labels.push_back(name);
      }
      p.series.push_back(std::move(s));
    }
    panels.push_back(std::move(p));
  }
  write_plot_png(out_dir + "/representations.png", panels, 700, 560);
  std::printf("\nrepresentations.csv and representations.png written to %s\n", out_dir.c_str());
  return 0;
}
