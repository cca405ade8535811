// SPDX-License-Identifier: MIT
#include "bake/manifest_bake.h"

#include <algorithm>
#include <filesystem>
#include <new>
#include <optional>
#include <system_error>
#include <utility>

#include "bake/irradiance.h"
#include "bake/representation_targets.h"
#include "bake/representations.h"
#include "core/error.h"
#include "core/sha256.h"
#include "core/version.h"
#include "io/bake_record.h"
#include "io/coeff_json.h"
#include "io/image_reader.h"
#include "io/representation_json.h"
#include "io/rotation_table_io.h"

namespace shbake::bake {
namespace {

namespace fs = std::filesystem;

// The records an item's outputs would get, without the output hashes.
struct Expected {
  std::vector<io::RecordInput> inputs;
  std::string options_sha256;
};

// Hashes every input (and check_outputs every output) a MiB at a time, checking `cancel`:
// maps of hundreds of megabytes are seconds of hashing.
Expected expected_record(const Plan& plan, const PlanItem& item, BakeSink* sink, const CancelToken& cancel) {
  const std::vector<std::string> files = item_inputs(plan, item);
  const std::vector<std::string> names = item_manifest_inputs(plan, item);
  Expected e;
  for (std::size_t k = 0; k < files.size(); ++k) {
    if (sink != nullptr) sink->input(files[k]);
    e.inputs.push_back({names[k], io::sha256_file(files[k], cancel)});
  }
  e.options_sha256 = sha256_hex(item.options);
  return e;
}

// Refuses an output (or record) path that is a link or not a regular file.
void check_output_path(const std::string& path) {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(path, ec);
  if (ec || st.type() == fs::file_type::not_found) return;
  if (st.type() == fs::file_type::symlink) {
    throw Error(ErrorKind::invalid_input,
                path + ": is a symbolic link; shbake bake does not write through links");
  }
  if (st.type() != fs::file_type::regular) {
    throw Error(ErrorKind::invalid_input, path + ": exists and is not a regular file");
  }
}

std::optional<std::string> read_if_regular(const std::string& path) {
  std::error_code ec;
  if (fs::symlink_status(path, ec).type() != fs::file_type::regular) return std::nullopt;
  try {
    return io::read_text_file(path);
  } catch (const Error&) {
    return std::nullopt;
  }
}

// Checks every output against its record; on success `kept` holds their bytes.
ItemCheck check_outputs(const PlanItem& item, const Expected& e, std::vector<std::string>* kept,
                        const CancelToken& cancel) {
  for (const PlannedOutput& out : item.outputs) {
    const std::optional<std::string> record_text = read_if_regular(io::record_path(out.path));
    if (!record_text) return {false, out.file + ": no record"};
    const std::optional<io::BakeRecord> r = io::parse_bake_record(*record_text);
    if (!r) return {false, out.file + ": record unreadable"};
    if (r->tool_version != kToolVersion) return {false, out.file + ": made by shbake " + r->tool_version};
    if (r->options_sha256 != e.options_sha256) return {false, out.file + ": options changed"};
    if (r->inputs != e.inputs) return {false, out.file + ": inputs changed"};
    const std::optional<std::string> bytes = read_if_regular(out.path);
    if (!bytes) return {false, out.file + ": missing"};
    if (sha256_hex(*bytes, cancel) != r->output_sha256) return {false, out.file + ": changed since it was written"};
    if (kept != nullptr) kept->push_back(*bytes);
  }
  return {true, "up to date"};
}

// What an item's bake chose, for its outputs' records.
struct Choices {
  std::optional<brdf::DegreeChoice> degree;                          ///< output 0 (the texture)
  std::optional<io::RepresentationChoiceRecord> representation;      ///< kIrradianceOutput
};

// The index of NAME.irradiance.json among an environment's outputs.
constexpr std::size_t kIrradianceOutput = 1;

void write_records(const PlanItem& item, const Expected& e, std::span<const io::OutputFile> files,
                   const Choices& choices, const BakeOptions& options) {
  for (std::size_t k = 0; k < files.size(); ++k) {
    io::BakeRecord r;
    r.output = item.outputs[k].file;
    r.output_sha256 = sha256_hex(files[k].bytes, options.exec.cancel);
    r.inputs = e.inputs;
    r.options = item.options;
    r.options_sha256 = e.options_sha256;
    r.tool_version = kToolVersion;
    if (const auto& choice = choices.degree; k == 0 && choice) {
      r.degree_choice = io::DegreeChoiceRecord{
          choice->lmax, choice->out_of_band, {choice->worst_wo.x, choice->worst_wo.y, choice->worst_wo.z},
          choice->worst_by_lmax};
    }
    if (item.kind == ItemKind::environment && k == kIrradianceOutput) r.representation_choice = choices.representation;
    const std::string path = io::record_path(files[k].path);
    check_output_path(path);
    // Not cancellable: the outputs are in place, and a record that matches them saves the
    // next bake from doing this item again.
    io::write_file_atomically(path, io::format_bake_record(r),
                              io::WriteOptions{.keep_identical = true, .temps = options.temps});
  }
}

std::string portable(const std::string& manifest_path) { return io::portable_path(manifest_path); }

// Sources as the manifest names them: the files do not depend on the folder shbake ran in.
void name_sources(std::optional<io::SourceRecord>& source, const PlannedEnvironment& env) {
  if (!source) return;
  source->path = portable(env.manifest_paths.front());
  for (std::size_t k = 0; k < source->faces.size() && k < env.manifest_paths.size(); ++k) {
    source->faces[k].path = portable(env.manifest_paths[k]);
  }
}

// The representation the environment's budget chooses, as `shbake irradiance
// --max-irradiance-error [--target ...]` writes it: the representation file, then one file
// per engine target; Error(limit) when none meets the budget.
std::vector<std::string> budget_representation(const PlannedEnvironment& env, const BakeOptions& options,
                                               BakeSink& sink, std::optional<io::RepresentationChoiceRecord>& choice) {
  const IrradianceBudget& budget = *env.budget;
  RepresentationsOptions ro;
  ro.exec = options.exec;
  io::RepresentationsReport report = measure_representations(env.input, budget_candidates(budget), ro);
  name_sources(report.map.source, env);
  for (const auto& w : report.warnings) sink.warn(w);
  for (const auto& n : report.notes) sink.note(n);
  const std::size_t index = require_budget(report, budget.max_error, budget.metric);
  io::RepresentationChoiceRecord c;
  c.budget = budget.max_error;
  c.metric = std::string(sh::error_metric_name(budget.metric));
  c.chosen = report.rows[index].name;
  c.floats = report.rows[index].representation.floats();
  c.error = report.rows[index].error.worst(budget.metric);
  for (const io::MeasuredRepresentation& row : report.rows) {
    c.candidates.push_back({row.name, row.representation.floats(), row.error.worst(budget.metric)});
  }
  choice = c;
  std::vector<std::string> out{io::format_representation_json(report, index, budget.max_error, budget.metric)};
  const io::TargetRepresentation which{&report, index, budget.max_error, budget.metric};
  for (const targets::Target t : env.targets) {
    RepresentationTarget target;
    target.request.target = t;
    out.push_back(representation_target_text(which, target));
  }
  return out;
}

std::vector<io::OutputFile> bake_environment(const Plan& plan, const PlanItem& item, const BakeOptions& options,
                                             BakeSink& sink, std::optional<io::RepresentationChoiceRecord>& choice) {
  const PlannedEnvironment& env = plan.environments[item.index];
  envmap::ProjectOptions po;
  po.lmax = env.lmax;
  po.exec = options.exec;
  // A budget's measurement reads the map three more times (measure_plan's cost).
  const double share = env.budget ? 0.25 : 1.0;
  ProjectedMap map = project_map(env.input, po, env.rotations,
                                 [&](const envmap::Layout& layout, int y0, int rows, std::span<const float>) {
                                   sink.item_progress(share * (y0 + rows) / layout.height());
                                 });
  for (const auto& n : map.notes) sink.note(n);
  for (const auto& w : map.warnings) sink.warn(w);
  if (map.texels.negative > 0) {
    sink.warn(map.negative_file + ": " + std::to_string(map.texels.negative) +
              " negative texel values (policy " + std::string(envmap::policy_name(env.input.texels.negative)) + ")");
  }
  name_sources(map.document.source, env);
  std::vector<io::OutputFile> files;
  const auto add = [&](std::string bytes) {
    files.push_back({item.outputs[files.size()].path, std::move(bytes)});
  };
  add(io::format_coeff_json(map.document, options.exec.cancel));
  if (env.budget) {
    for (std::string& bytes : budget_representation(env, options, sink, choice)) add(std::move(bytes));
    sink.note(item.name + ": irradiance as " + io::explain_choice(*choice));
    return files;
  }
  IrradianceOptions irr;
  irr.lmax = 2;
  irr.exec = options.exec;
  const IrradianceBake e = irradiance_from_projection(map, irr);
  add(output_text(e, irr, TargetRequest{}));
  for (const targets::Target t : env.targets) {
    TargetRequest request;
    request.target = t;
    add(output_text(e, irr, request));
  }
  return files;
}

std::vector<io::OutputFile> bake_material(const Plan& plan, const PlanItem& item, const BakeOptions& options,
                                          BakeSink& sink) {
  const PlannedMaterial& pm = plan.materials[item.index];
  const brdf::Material material = make_material(pm.spec);
  BrdfTextureJob job = pm.job;
  job.exec = options.exec;
  sink.item_progress(0.0);
  BrdfTextureResult r = bake_brdf_texture(material, job);
  if (r.unconverged > 0) {
    sink.warn(item.name + ": " + std::to_string(r.unconverged) + " texels did not reach the quadrature tolerance");
  }
  std::vector<io::OutputFile> files;  // moved, not copied from an initializer list
  files.push_back({job.output, std::move(r.files.texture)});
  if (!job.ktx2_output.empty()) files.push_back({job.ktx2_output, std::move(r.files.ktx2)});
  files.push_back({job.sidecar, std::move(r.files.sidecar)});
  return files;
}

std::vector<io::OutputFile> bake_table(const Plan& plan, const PlanItem& item, const BakeOptions& options) {
  const PlannedTable& t = plan.tables[item.index];
  const io::RotationTableDocument doc = t.kind == TableKind::x90
                                            ? build_x90_table(t.lmax, options.exec.cancel)
                                            : build_frames_table(t.lmax, t.grid, options.exec);
  io::EncodedTable encoded =
      io::encode_rotation_table(doc, t.precision, item.outputs[1].file, options.exec.cancel);
  std::vector<io::OutputFile> files;  // moved, not copied from an initializer list
  files.push_back({item.outputs[0].path, std::move(encoded.json)});
  files.push_back({item.outputs[1].path, std::move(encoded.sidecar)});
  return files;
}

std::optional<std::pair<ErrorKind, std::string>> bake_item(const Plan& plan, const PlanItem& item,
                                                           const BakeOptions& options, BakeSink& sink,
                                                           bool& skipped) {
  try {
    const Expected e = expected_record(plan, item, &sink, options.exec.cancel);
    if (!options.force) {
      std::vector<std::string> kept;
      if (check_outputs(item, e, &kept, options.exec.cancel).up_to_date) {
        for (std::size_t k = 0; k < kept.size(); ++k) sink.kept(item.outputs[k].path, kept[k]);
        skipped = true;
        return std::nullopt;
      }
    }
    for (const PlannedOutput& out : item.outputs) check_output_path(out.path);
    std::vector<io::OutputFile> files;
    Choices choices;
    switch (item.kind) {
      case ItemKind::environment:
        files = bake_environment(plan, item, options, sink, choices.representation);
        break;
      case ItemKind::material: files = bake_material(plan, item, options, sink); break;
      case ItemKind::rotation_table: files = bake_table(plan, item, options); break;
    }
    sink.write(files);
    if (item.kind == ItemKind::material && !plan.materials[item.index].job.lmax) {
      choices.degree = plan.materials[item.index].job.choice;
    }
    write_records(item, e, files, choices, options);
    return std::nullopt;
  } catch (const Error& err) {
    return std::make_pair(err.kind(), std::string(err.what()));
  } catch (const std::bad_alloc&) {
    return std::make_pair(ErrorKind::limit, std::string("out of memory"));
  }
}

void check_folder(const fs::path& p) {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(p, ec);
  if (st.type() == fs::file_type::not_found) {
    if (!fs::create_directory(p, ec) && ec) {
      throw Error(ErrorKind::io, p.string() + ": cannot create the output folder: " + ec.message());
    }
    return;
  }
  if (st.type() == fs::file_type::symlink) {
    throw Error(ErrorKind::invalid_input,
                p.string() + ": is a symbolic link; the output folder must be a real folder inside the "
                             "manifest's folder");
  }
  if (st.type() != fs::file_type::directory) {
    throw Error(ErrorKind::invalid_input, p.string() + ": exists and is not a folder");
  }
}

// The plan's account of a budget: the choice the record of an up-to-date irradiance
// output keeps (the bake that wrote it measured the map), else none yet.
io::PlanBudgetRecord budget_record(const IrradianceBudget& budget, const PlanItem& item, bool up_to_date) {
  io::PlanBudgetRecord b;
  b.max_error = budget.max_error;
  b.metric = std::string(sh::error_metric_name(budget.metric));
  b.candidates = budget.candidates;
  if (!up_to_date) return b;
  const std::optional<std::string> text = read_if_regular(io::record_path(item.outputs[kIrradianceOutput].path));
  if (!text) return b;
  if (const std::optional<io::BakeRecord> r = io::parse_bake_record(*text)) b.choice = r->representation_choice;
  return b;
}

}  // namespace

void measure_plan(Plan& plan) {
  for (PlanItem& item : plan.items) {
    try {
      for (const std::string& f : item_inputs(plan, item)) io::check_input_file(f);
    } catch (const Error& e) {
      item.problem = ItemProblem{e.kind(), e.what()};
    }
    if (item.kind != ItemKind::environment) continue;
    const PlannedEnvironment& env = plan.environments[item.index];
    std::int64_t texels = 0;
    try {
      for (const std::string& f : input_files(env.input)) {
        const io::ImageReader reader(f, env.input.read);
        texels += std::int64_t{reader.header().width} * reader.header().height;
      }
    } catch (const Error& e) {
      texels = 0;
      if (!item.problem) item.problem = ItemProblem{e.kind(), e.what()};
    }
    item.texels = texels;
    item.cost = static_cast<double>(texels) * (env.lmax + 1.0) * (env.lmax + 1.0);
    if (env.budget) {
      // The measurement reads the map three times (projection with the brute-force bins,
      // then twice for the "+sun" candidates).
      const double n = env.budget->candidate_lmax + 1.0;
      item.cost += 3.0 * static_cast<double>(texels) * n * n;
    }
  }
}

void prepare_output_folder(const Plan& plan) {
  if (plan.allow_outside) {
    // Wherever the folder is, through links or not; only the record folder inside it is
    // checked like the files (a link there would redirect the records).
    std::error_code ec;
    fs::create_directories(plan.output_folder, ec);
    std::error_code st;
    if (fs::is_directory(plan.output_folder, st)) {
      check_folder(fs::path(plan.output_folder) / io::kRecordFolder);
      return;
    }
    if (fs::exists(plan.output_folder, st)) {
      throw Error(ErrorKind::invalid_input, plan.output_folder + ": exists and is not a folder");
    }
    throw Error(ErrorKind::io, plan.output_folder + ": cannot create the output folder: " +
                                   (ec ? ec.message() : std::string("unknown error")));
  }
  fs::path cur = fs::path(plan.manifest).parent_path();
  for (const fs::path& part : fs::path(plan.output_relative)) {
    if (part == "." || part.empty()) continue;
    if (part == "..") {
      throw Error(ErrorKind::invalid_input, plan.output_folder + ": leaves the manifest's folder");
    }
    cur /= part;
    check_folder(cur);
  }
  check_folder(fs::path(plan.output_folder) / io::kRecordFolder);
}

ItemCheck check_item(const Plan& plan, const PlanItem& item) {
  try {
    return check_outputs(item, expected_record(plan, item, nullptr, {}), nullptr, {});
  } catch (const Error& err) {
    return {false, err.what()};
  }
}

std::optional<brdf::DegreeChoice> recorded_degree_choice(const std::string& texture_path,
                                                         const std::string& options,
                                                         const std::vector<std::string>& input_files,
                                                         const std::vector<std::string>& input_names) {
  const std::optional<std::string> text = read_if_regular(io::record_path(texture_path));
  if (!text) return std::nullopt;
  const std::optional<io::BakeRecord> r = io::parse_bake_record(*text);
  if (!r || !r->degree_choice || r->tool_version != kToolVersion || r->options_sha256 != sha256_hex(options)) {
    return std::nullopt;
  }
  std::vector<io::RecordInput> inputs;
  try {
    for (std::size_t k = 0; k < input_files.size(); ++k) {
      inputs.push_back({input_names[k], io::sha256_file(input_files[k])});
    }
  } catch (const Error&) {
    return std::nullopt;
  }
  if (inputs != r->inputs) return std::nullopt;
  const io::DegreeChoiceRecord& d = *r->degree_choice;
  brdf::DegreeChoice c;
  c.lmax = d.lmax;
  c.out_of_band = d.out_of_band;
  c.worst_wo = Vec3{d.worst_wo[0], d.worst_wo[1], d.worst_wo[2]};
  c.worst_by_lmax = d.worst_by_lmax;
  return c;
}

io::PlanRecord describe_plan(const Plan& plan) {
  io::PlanRecord r;
  r.manifest = plan.manifest;
  r.output_folder = plan.output_folder;
  r.quality = plan.quality;
  for (const PlanItem& item : plan.items) {
    io::PlanItemRecord i;
    i.name = item.name;
    i.inputs = item_inputs(plan, item);
    i.texels = item.texels;
    i.cost = item.cost;
    switch (item.kind) {
      case ItemKind::environment: {
        const PlannedEnvironment& env = plan.environments[item.index];
        i.kind = "environment";
        i.lmax = env.lmax;
        i.lmax_reason = env.lmax_reason;
        i.lit = env.materials;
        break;
      }
      case ItemKind::material: {
        const PlannedMaterial& m = plan.materials[item.index];
        i.kind = "material";
        i.lmax = m.lmax;
        i.lmax_reason = m.lmax_reason;
        i.lit = m.lit_by;
        i.texels = std::int64_t{m.job.resolution} *
                   (m.job.form == io::TextureForm::paraboloid ? m.job.resolution : 1);
        break;
      }
      case ItemKind::rotation_table: {
        const PlannedTable& t = plan.tables[item.index];
        i.kind = "rotation-table";
        i.lmax = t.lmax;
        i.lmax_reason = "the highest degree of the glossy materials";
        break;
      }
    }
    r.lmax = std::max(r.lmax, i.lmax);
    const ItemCheck check = check_item(plan, item);
    i.up_to_date = check.up_to_date;
    i.state = check.reason;
    if (item.kind == ItemKind::environment && plan.environments[item.index].budget) {
      i.budget = budget_record(*plan.environments[item.index].budget, item, check.up_to_date);
    }
    for (const PlannedOutput& o : item.outputs) i.outputs.push_back({o.path, o.why});
    r.items.push_back(std::move(i));
  }
  r.notes = plan.notes;
  return r;
}

BakeSummary run_plan(const Plan& plan, const BakeOptions& options, BakeSink& sink) {
  prepare_output_folder(plan);
  BakeSummary summary;
  for (std::size_t k = 0; k < plan.items.size(); ++k) {
    const PlanItem& item = plan.items[k];
    options.exec.cancel.check();
    if (summary.failed > 0 && !options.keep_going) {
      ++summary.not_run;
      sink.item_finished(item, {item.name, io::ItemStatus::skipped,
                                "not run: an earlier item failed (--no-keep-going)"});
      continue;
    }
    sink.item_started(item, k, plan.items.size());
    bool skipped = false;
    const auto failure = bake_item(plan, item, options, sink, skipped);
    if (failure) {
      if (summary.failed++ == 0) {
        summary.first_failure_kind = failure->first;
        summary.first_failure = item.name + ": " + failure->second;
      }
      sink.item_finished(item, {item.name, io::ItemStatus::failed, failure->second});
    } else if (skipped) {
      ++summary.skipped;
      sink.item_finished(item, {item.name, io::ItemStatus::skipped, "up to date"});
    } else {
      ++summary.ok;
      sink.item_finished(item, {item.name, io::ItemStatus::ok, ""});
    }
  }
  return summary;
}

}  // namespace shbake::bake
