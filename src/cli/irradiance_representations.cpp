// SPDX-License-Identifier: MIT
#include "cli/irradiance_representations.h"

#include <cstdio>
#include <filesystem>

#include "bake/representations.h"
#include "cli/choice.h"
#include "cli/output_options.h"
#include "cli/ranges.h"
#include "core/error.h"
#include "core/version.h"
#include "io/files.h"
#include "io/representation_json.h"
#include "io/representation_shader.h"

namespace shbake::cli {
namespace {

std::string shader_path(const RepresentationRun& run) {
  if (!run.shader_output.empty()) return run.shader_output;
  if (run.output == "-") throw Error(ErrorKind::invalid_argument, "--shader with -o -: give --shader-output FILE");
  std::filesystem::path p(run.output);
  p.replace_extension(*run.shader == io::ShaderLanguage::glsl ? ".glsl" : ".hlsl");
  return p.string();
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

}  // namespace

void add_representation_options(CLI::App& app, RepresentationArgs& args) {
  CLI::Option* one = app.add_option("--representation", args.name,
                                    "Write one irradiance representation (l0..l8, l1-hazel, zh3, zh3-hallucinated, "
                                    "ambient-cube; +sun; for lN +nonneg or a window) with its measured error")
                         ->type_name("NAME");
  CLI::Option* table = app.add_flag("--representations", args.table,
                                    "Measure every representation against the map's brute-force irradiance: JSON "
                                    "to -o, a short table on stdout");
  CLI::Option* budget = app.add_option("--max-irradiance-error", args.budget,
                                       "Write the representation with the fewest floats whose irradiance error "
                                       "(--error-metric) is at most E (exit 5 if none is)")
                            ->check(number_in(0.0, 1e6, Bound::open))
                            ->type_name("E");
  CLI::Option* metric = add_choice(app, "--error-metric", args.metric,
                                   {{"max-over-peak", sh::ErrorMetric::max_over_peak},
                                    {"max-relative", sh::ErrorMetric::max_relative},
                                    {"rms-relative", sh::ErrorMetric::rms_relative}},
                                   "What --max-irradiance-error bounds (worst channel): max |E - E_ref| / peak "
                                   "(default), or max or RMS of |E - E_ref| / max(E_ref, 1e-3 peak)");
  metric->needs(budget);
  one->excludes(table)->excludes(budget);
  table->excludes(budget);
}

bool representation_mode(const RepresentationArgs& args) noexcept {
  return !args.name.empty() || args.table || args.budget.has_value();
}

void run_representations(const RepresentationArgs& args, const RepresentationRun& run, const Diagnostics& diag) {
  const char* mode = !args.name.empty() ? "--representation" : args.table ? "--representations" : "--max-irradiance-error";
  if (!run.conflicting.empty()) {
    throw Error(ErrorKind::invalid_argument, std::string(mode) + " writes its own format; " + run.conflicting.front() +
                                                 " does not apply to it");
  }
  if (io::file_looks_like_json(run.input.path)) {
    throw Error(ErrorKind::invalid_argument, run.input.path + ": " + mode +
                                                 " measures against the map's own irradiance; give the environment "
                                                 "map, not a coefficient file");
  }
  std::vector<sh::RepresentationSpec> candidates;
  if (!args.name.empty()) {
    candidates.push_back(sh::parse_representation(args.name));
  } else {
    candidates = sh::default_representations(std::max(run.lmax, 2), true);
  }
  if (run.shader && args.table) throw Error(ErrorKind::invalid_argument, "--shader goes with one representation, not --representations");
  if (run.shader) {
    // Snippets hold lN up to l2: refuse a named lN above it now, leave it out of a budget's candidates.
    const auto too_high = [](const sh::RepresentationSpec& s) {
      return s.basis == sh::RepresentationBasis::sh && s.lmax > io::kMaxShaderRepresentationLmax;
    };
    if (!args.name.empty() && too_high(candidates.front())) {
      throw Error(ErrorKind::invalid_argument, "--shader: snippets hold lN up to l" +
                                                   std::to_string(io::kMaxShaderRepresentationLmax) + ", not " + args.name);
    }
    std::erase_if(candidates, too_high);
  }
  std::string snippet_path;
  if (run.shader) {
    snippet_path = shader_path(run);
    claim_output(diag, "the shader snippet", snippet_path);
  }
  record_map_inputs(diag, run.input);
  bake::RepresentationsOptions options;
  options.axes = run.axes;
  options.exec = run.exec;
  options.exec.cancel = diag.cancel;
  options.sun = run.sun;
  int lmax = 2;
  for (const auto& c : candidates) {
    if (c.basis == sh::RepresentationBasis::sh) lmax = std::max(lmax, c.lmax);
  }
  record_lmax(diag, lmax);
  const io::RepresentationsReport report = bake::measure_representations(run.input, candidates, options);
  for (const auto& w : report.warnings) diag.warn(w);
  for (const auto& n : report.notes) diag.note(n);
  if (report.rows.empty()) {
    throw Error(ErrorKind::invalid_input, run.input.path + ": " + args.name +
                                              ": the map has no compact source to extract (see --sun-threshold)");
  }

  if (args.table) {
    write_output(diag, run.output, io::format_representations_json(report));
    if (run.output != "-") write_output(diag, "-", io::format_representations_text(report));
    return;
  }
  std::size_t index = 0;
  if (args.budget) {
    index = bake::require_budget(report, *args.budget, args.metric);
    const auto& chosen = report.rows[index];
    diag.note("chose " + chosen.name + ": irradiance error (" + std::string(sh::error_metric_name(args.metric)) + ") " +
              num(chosen.error.worst(args.metric)) + " <= " +
              num(*args.budget) + " with " + std::to_string(chosen.representation.floats()) + " floats");
  }
  std::vector<io::OutputFile> files;
  const std::string primary = io::format_representation_json(report, index, args.budget, args.metric);
  if (run.shader) {
    const auto& row = report.rows[index];
    std::string description = "shbake " + std::string(kToolVersion) + " irradiance of " +
                              io::portable_path(run.input.path) + "\nrepresentation " + row.name +
                              ", max relative irradiance error " + num(row.error.worst()) +
                              "\nframe: shbake's, by --axes " + run.axes.to_string();
    files.push_back({snippet_path, io::format_representation_shader(row.representation, *run.shader, description)});
  }
  if (run.output != "-") files.push_back({run.output, primary});
  if (!files.empty()) write_outputs(diag, files);
  if (run.output == "-") write_output(diag, run.output, primary);
}

}  // namespace shbake::cli
