// SPDX-License-Identifier: MIT
#include "cli/irradiance_representations.h"

#include <algorithm>
#include <cstdio>

#include "bake/representation_targets.h"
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

bool is_engine(targets::Target t) noexcept { return t != targets::Target::native; }

// Whether every output of the run holds `spec`: each engine target (its lN SH up to the
// target's max_lmax), and a representation snippet (lN up to l2).
std::string refusal(const sh::RepresentationSpec& spec, const RepresentationRun& run) {
  for (const targets::Target t : run.out.targets) {
    if (bake::target_holds(spec, t)) continue;
    const targets::TargetInfo& info = targets::target_info(t);
    return "--target " + std::string(info.name) + " loads SH irradiance up to l" + std::to_string(info.max_lmax) +
           "; l1-hazel, zh3 and ambient-cube have no engine format (formats/targets.md): leave out --target for "
           "the representation file and its --shader snippet";
  }
  if (run.out.shader && spec.basis == sh::RepresentationBasis::sh && spec.lmax > io::kMaxShaderRepresentationLmax) {
    return "--shader: snippets hold lN up to l" + std::to_string(io::kMaxShaderRepresentationLmax);
  }
  return {};
}

// Refuses what a target cannot do whatever the representation: --axes with an engine
// frame, --target-axes with native, --divide-by-pi for a fixed quantity.
void check_target(const RepresentationRun& run, const bake::TargetRequest& request) {
  if (request.target == targets::Target::native && run.divide_by_pi) {
    throw Error(ErrorKind::invalid_argument,
                "--divide-by-pi: the representation file holds E; it applies to --target directx");
  }
  bake::IrradianceOptions o;
  o.lmax = 1;  // every target holds l1
  o.axes = run.axes;
  o.divide_by_pi = run.divide_by_pi;
  bake::check_request(o, request, false);
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

// The engine's file of the representation for an engine target, else the representation
// file (`native`); with --shader the matching snippet.
TargetTexts representation_texts(const io::TargetRepresentation& which, const RepresentationRun& run,
                                 const TargetOutput& out, const std::string& native) {
  const bake::RepresentationTarget target{out.request, run.divide_by_pi};
  if (is_engine(out.request.target)) {
    TargetTexts t{bake::representation_target_text(which, target), {}};
    if (run.out.shader) t.shader = bake::representation_target_shader(which, target, *run.out.shader);
    return t;
  }
  TargetTexts t{native, {}};
  if (run.out.shader) {
    const io::MeasuredRepresentation& row = which.report->rows[which.index];
    const std::string description = "shbake " + std::string(kToolVersion) + " irradiance of " +
                                    io::portable_path(run.input.path) + "\nrepresentation " + row.name +
                                    ", max relative irradiance error " + num(row.error.worst()) +
                                    "\nframe: shbake's, by --axes " + run.axes.to_string();
    t.shader = io::format_representation_shader(row.representation, *run.out.shader, description);
  }
  return t;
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
  CLI::Option* metric = add_choice(app, "--error-metric", args.metric, sh::error_metrics(),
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
  const bool engines = std::any_of(run.out.targets.begin(), run.out.targets.end(), is_engine);
  if (args.table && (engines || run.out.shader || !run.out.native_output.empty() || run.divide_by_pi)) {
    throw Error(ErrorKind::invalid_argument, std::string("--representations writes the comparison table; ") +
                                                 (run.out.shader ? "--shader" : engines ? "--target" : run.divide_by_pi ? "--divide-by-pi" : "--native-output") +
                                                 " goes with one representation (--representation or --max-irradiance-error)");
  }
  if (!run.out.native_output.empty() && !engines) {
    throw Error(ErrorKind::invalid_argument, "--native-output: -o already writes the representation file; "
                                             "--native-output goes beside an engine --target");
  }
  std::vector<sh::RepresentationSpec> candidates;
  if (!args.name.empty()) {
    candidates.push_back(sh::parse_representation(args.name));
    const std::string why = refusal(candidates.front(), run);
    if (!why.empty()) throw Error(ErrorKind::invalid_argument, "--representation " + args.name + ": " + why);
  } else {
    candidates = sh::default_representations(std::max(run.lmax, 2), true);
    const std::size_t all = candidates.size();
    std::erase_if(candidates, [&](const sh::RepresentationSpec& s) { return !refusal(s, run).empty(); });
    if (candidates.size() < all && args.budget) {
      diag.note("candidates: the " + std::to_string(candidates.size()) + " of " + std::to_string(all) +
                " representations every output holds (lN SH for engine targets and snippets)");
    }
  }
  const std::vector<TargetOutput> outputs =
      plan_target_outputs(run.out, [&](const bake::TargetRequest& r) { check_target(run, r); }, diag);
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
    write_output(diag, run.out.output, io::format_representations_json(report));
    if (run.out.output != "-") write_output(diag, "-", io::format_representations_text(report));
    return;
  }
  io::TargetRepresentation which{&report, 0, args.budget, args.metric};
  if (args.budget) {
    which.index = bake::require_budget(report, *args.budget, args.metric);
    const auto& chosen = report.rows[which.index];
    diag.note("chose " + chosen.name + ": irradiance error (" + std::string(sh::error_metric_name(args.metric)) + ") " +
              num(chosen.error.worst(args.metric)) + " <= " +
              num(*args.budget) + " with " + std::to_string(chosen.representation.floats()) + " floats");
  }
  const std::string native = io::format_representation_json(report, which.index, which.budget, which.metric);
  write_target_outputs(
      run.out, outputs, [&](const TargetOutput& out) { return representation_texts(which, run, out, native); },
      [&] { return native; }, diag);
}

}  // namespace shbake::cli
