// SPDX-License-Identifier: MIT
// shbake rotation-table: precomputed SH rotation data for engines (JSON + binary sidecar).
#include <filesystem>
#include <memory>
#include <utility>
#include <vector>

#include "bake/rotation_table.h"
#include "cli/choice.h"
#include "cli/command.h"
#include "cli/map_options.h"
#include "cli/output_options.h"
#include "cli/ranges.h"
#include "core/error.h"
#include "io/files.h"
#include "io/json_limits.h"
#include "io/rotation_table_io.h"
#include "sh/rotation.h"

namespace shbake::cli {
namespace {

struct TableArgs {
  bake::TableKind kind = bake::TableKind::x90;
  int lmax = 2;
  std::string output;
  std::string data;
  io::TablePrecision precision = io::TablePrecision::float32;
  std::string rotations;
  bake::GridOptions grid{envmap::DirectionGrid::paraboloid, 32, bake::FrameStorage::angles};
  Exec exec;
};

[[noreturn]] void usage(const std::string& what) {
  throw Error(ErrorKind::invalid_argument, what);
}

std::vector<bake::NamedRotation> read_rotation_list(const std::string& path) {
  std::vector<bake::NamedRotation> out;
  const std::string text = io::read_json_file({path, "reading the rotation list"});
  for (const io::RotationListEntry& e : io::parse_rotation_list(text, path)) {
    try {
      out.push_back({e.name, parse_rotation(e.rotation)});
    } catch (const Error& err) {
      throw Error(ErrorKind::invalid_input,
                  path + ": reading the rotation list: '" + e.name + "': " + err.what());
    }
  }
  return out;
}

void run_rotation_table(const TableArgs& args, const CLI::App& app, const Diagnostics& diag) {
  const std::filesystem::path out(args.output);
  if (args.output == "-") usage("-o: rotation tables need a file (they come with a binary sidecar)");
  std::string data = args.data;
  if (data.empty()) data = out.stem().string() + ".bin";
  if (data.find('/') != std::string::npos || data == "." || data == "..") {
    usage("--data '" + data + "': expected a file name; the sidecar is written next to the JSON");
  }
  const bool matrices = args.kind == bake::TableKind::matrices;
  const bool frames = args.kind == bake::TableKind::frames;
  if (matrices != !args.rotations.empty()) {
    usage(matrices ? "--kind matrices needs --rotations FILE" : "--rotations is only for --kind matrices");
  }
  if (!frames) {
    for (const char* opt : {"--grid", "--resolution", "--storage"}) {
      if (app.count(opt) > 0) usage(std::string(opt) + " is only for --kind frames");
    }
  }
  const std::string data_path = (out.parent_path() / data).string();
  claim_output(diag, args.data.empty() ? "the binary sidecar" : "--data", data_path);
  if (matrices) record_input(diag, args.rotations);
  record_lmax(diag, args.lmax);
  io::RotationTableDocument doc;
  switch (args.kind) {
    case bake::TableKind::x90: doc = bake::build_x90_table(args.lmax, diag.cancel); break;
    case bake::TableKind::matrices:
      doc = bake::build_matrices_table(args.lmax, read_rotation_list(args.rotations), diag.cancel);
      break;
    case bake::TableKind::frames: {
      Exec exec = args.exec;
      exec.cancel = diag.cancel;
      doc = bake::build_frames_table(args.lmax, args.grid, exec);
      break;
    }
  }
  io::EncodedTable encoded = io::encode_rotation_table(doc, args.precision, data, diag.cancel);
  // One group: either both files are replaced or neither (a failure must not leave the old
  // JSON without its sidecar, nor a new sidecar beside the old JSON).
  // Moved, not copied (an initializer list copies): a sidecar of a gigabyte is half a second
  // of copying between two checks.
  std::vector<io::OutputFile> files;
  files.push_back({args.output, std::move(encoded.json)});
  files.push_back({data_path, std::move(encoded.sidecar)});
  write_outputs(diag, files);
}

}  // namespace

Command setup_rotation_table(CLI::App& parent) {
  auto args = std::make_shared<TableArgs>();
  CLI::App* app = parent.add_subcommand(
      "rotation-table",
      "Write precomputed SH rotation tables (x90, matrices, frames) as JSON plus a binary sidecar");
  add_choice(*app, "--kind", args->kind, bake::table_kinds(),
             "x90: the sparse X(+90) table of zxzxz; matrices: dense band matrices for the "
             "rotations of --rotations; frames: per-texel world-to-local frames of a grid")
      ->required()
      ->default_str("");
  app->add_option("--lmax", args->lmax, "Highest SH degree")
      ->transform(integer_in(0, sh::kMaxRotationLmax))
      ->default_str("2");
  app->add_option("-o,--output", args->output, "Output JSON file")->required()->type_name("FILE");
  app->add_option("--data", args->data,
                  "Sidecar file name, written next to the JSON (default: OUT with .bin)")
      ->type_name("FILE");
  add_choice(*app, "--precision", args->precision, io::table_precisions(),
             "Real values in the sidecar: float32 or float64 (indices are always uint32)");
  app->add_option("--rotations", args->rotations,
                  "Rotation list JSON for --kind matrices (formats/sh-rotation-list.schema.json)")
      ->type_name("FILE");
  add_choice(*app, "--grid", args->grid.grid, envmap::direction_grids(),
             "Direction grid of --kind frames: paraboloid hemisphere, octahedral sphere, cube strip");
  app->add_option("--resolution", args->grid.resolution,
                  "Grid resolution R (R x R, or R x 6R for cube)")
      ->transform(integer_in(1, bake::kMaxGridResolution))
      ->default_str("32");
  add_choice(*app, "--storage", args->grid.storage, bake::frame_storages(),
             "Per texel: ZYZ angles plus the x90 table, or dense band matrices (lmax <= 8)");
  add_exec_options(*app, args->exec);
  add_output_options(*app);
  return {app, [args, app](const Diagnostics& diag) { run_rotation_table(*args, *app, diag); }};
}

}  // namespace shbake::cli
