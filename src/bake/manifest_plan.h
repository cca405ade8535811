// SPDX-License-Identifier: MIT
// The plan of a scene bake (`shbake bake`): from a parsed manifest (io/manifest_json.h) to
// the list of work items and the files each writes, with the reason for each and the SH
// degree chosen. No JSON and no image I/O here (measured materials read their MERL file,
// through bake::make_material, because their degree comes from the table).
//
// What is planned, and nothing else:
//  * every environment is projected once, at lmax = the highest of 2 (diffuse lighting and
//    engine targets), its own `lmax` and the degree of every glossy material it lights;
//    it writes NAME.radiance.json (coefficients at that lmax), NAME.irradiance.json
//    (irradiance, lmax 2) and one export per engine target (NAME.TARGET.json, Filament
//    NAME.filament.txt);
//  * with an irradiance budget (`max_irradiance_error`, its own or the defaults', with
//    `error_metric`), NAME.irradiance.json is instead the representation file
//    `shbake irradiance MAP --max-irradiance-error E --error-metric M --lmax N` writes
//    (bake/representations.h), N the environment's own `lmax` within 2..8 (2 when it has
//    none): the candidates are l0 .. lN and the other representations, each also "+sun"
//    (the --sun-* defaults). The choice needs the map's texels, so it is made when the item
//    is baked, not planned; the bake record keeps it (io/bake_record.h). A budget with
//    engine targets is refused (they take SH irradiance), and with a rotation (the
//    representations are measured in the map's frame: unsupported);
//  * every glossy material (any model but lambert) that some environment lights gets a BRDF
//    texture, NAME.brdf.exr with NAME.brdf.json, at its own degree: `lmax` if given, else the
//    smallest lmax whose out-of-band energy is at most `max_error` at the worst texel within
//    `max_error_angle` of the normal (bake::choose_texture_lmax). Lambert materials need only
//    the irradiance (their shading is albedo x E / pi): no texture, no extra degree;
//  * each requested rotation table (rotation-KIND.json + .bin), once, at the highest degree
//    of the glossy materials (what rotating lighting into their local frames needs), only if
//    there is one: diffuse lighting needs no rotation.
// Defaults follow `shbake brdf` (max_error 0.01, max_error_angle 90, max_lmax 32,
// paraboloid 64 x 64, float). GGX lobes at grazing views keep much energy out of band at
// any degree, so GGX materials need a max_error_angle below 90: for alpha 0.1 and
// max_error 0.01, views within 60 deg need lmax 29 on an 8 x 8 texture and more than 32 on
// a 64 x 64 one (whose texels come closer to 60 deg); within 45 deg and max_error 0.05,
// lmax 16.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "bake/brdf_texture.h"
#include "bake/project_map.h"
#include "bake/rotation_table.h"
#include "core/error.h"
#include "core/parallel.h"
#include "core/rotation.h"
#include "io/manifest_json.h"
#include "io/rotation_table_io.h"
#include "io/run_paths.h"
#include "sh/representation.h"
#include "sh/representation_error.h"
#include "targets/targets.h"

namespace shbake::bake {

enum class ItemKind { environment, material, rotation_table };

struct PlannedOutput {
  std::string path;  ///< output folder / file
  std::string file;  ///< the file name in the output folder
  std::string why;   ///< why the scene needs it
};

/// An environment's irradiance budget (see the file comment).
struct IrradianceBudget {
  double max_error = 0;
  sh::ErrorMetric metric = sh::kDefaultErrorMetric;
  int candidate_lmax = 2;        ///< the highest lN candidate
  std::string candidates;        ///< what is measured, e.g. "l0 .. l2 and the others, each also +sun"
  /// The environment's engine targets: the candidates are the forms every one holds
  /// (bake/representation_targets.h), as with `shbake irradiance --target`.
  std::vector<targets::Target> targets;
};

/// The candidates of `budget`, as `shbake irradiance --max-irradiance-error` (with the
/// environment's targets as --target) measures them.
std::vector<sh::RepresentationSpec> budget_candidates(const IrradianceBudget& budget);

struct PlannedEnvironment {
  MapInput input;                      ///< paths joined to the manifest's folder
  std::vector<std::string> manifest_paths;  ///< as the manifest writes them
  std::vector<RotationSpec> rotations;
  int lmax = 2;
  std::string lmax_reason;
  std::vector<targets::Target> targets;
  std::vector<std::string> materials;  ///< every material it lights (names)
  std::optional<IrradianceBudget> budget;
};

struct PlannedMaterial {
  MaterialSpec spec;
  std::string description;             ///< e.g. "ggx alpha 0.1 f0 0.04"
  std::optional<std::string> merl_manifest_path;  ///< as the manifest writes it
  BrdfTextureJob job;                  ///< with lmax or the choice made, and the output paths
  int lmax = 0;
  std::string lmax_reason;
  std::vector<std::string> lit_by;     ///< environments lighting it
  std::string options;                 ///< the item's canonical options text
  bool choice_reused = false;          ///< the degree choice came from the texture's record
};

struct PlannedTable {
  TableKind kind = TableKind::x90;
  int lmax = 0;
  GridOptions grid;
  io::TablePrecision precision = io::TablePrecision::float32;
};

/// Why an item would fail before any work (PlanItem::problem).
struct ItemProblem {
  ErrorKind kind = ErrorKind::io;
  std::string message;  ///< the error the bake would give, e.g. "sky.exr: cannot open input: no such file"
};

/// One unit of work: it either succeeds and writes all its outputs, or fails and writes none.
struct PlanItem {
  ItemKind kind = ItemKind::environment;
  std::string name;                    ///< "environment studio", "material floor", ...
  std::size_t index = 0;               ///< into Plan::environments / materials / tables
  std::vector<PlannedOutput> outputs;
  /// Canonical text of every option that shapes the outputs, one "key = value" per line
  /// (hashed into the up-to-date records; threads and progress are not in it).
  std::string options;
  /// Estimated work in basis-function evaluations: texels x (lmax + 1)^2 for a projection
  /// (texels filled in by the caller, who can read image headers; 0 until then); texels x
  /// (lmax + 1)^2 x kQuadraturePointsEstimate for a BRDF texture; table entries for tables.
  double cost = 0;
  std::int64_t texels = 0;             ///< environments: of the map (0 if not read)
  /// Set by bake::measure_plan when an input cannot be opened or a map's header cannot be
  /// read: what makes `bake --dry-run` fail as the bake would.
  std::optional<ItemProblem> problem;
};

/// A rough number of lobe quadrature points per BRDF texel, for cost estimates only (the
/// adaptive quadrature uses from a few hundred to several thousand).
inline constexpr double kQuadraturePointsEstimate = 1000.0;

struct Plan {
  std::string manifest;                ///< the manifest's path, as given
  std::string output_folder;           ///< joined to the manifest's folder
  std::string output_relative;         ///< as the manifest writes it, normalised
  bool allow_outside = false;          ///< PlanContext::allow_outside
  std::string quality;                 ///< as the manifest names it, else the default ("auto")
  std::vector<PlannedEnvironment> environments;   ///< in manifest order
  std::vector<PlannedMaterial> materials;          ///< those that need a texture
  std::vector<PlannedTable> tables;
  std::vector<PlanItem> items;         ///< environments, then materials, then tables
  std::vector<std::string> notes;      ///< what was left out and why
};

/// A degree choice made before for a texture with these options and inputs (the files to
/// open and their names as the manifest writes them), or nullopt to search again.
using ChoiceLookup = std::function<std::optional<brdf::DegreeChoice>(
    const std::string& texture_path, const std::string& options,
    const std::vector<std::string>& input_files, const std::vector<std::string>& input_names)>;

struct PlanContext {
  std::string manifest_path;           ///< as given; its folder anchors relative paths
  std::string ocio_env;                ///< $OCIO, read by the CLI
  Exec exec;                           ///< for the degree choices and the bake
  ChoiceLookup cached_choice;          ///< optional (bake::recorded_degree_choice)
  /// The output folder may lie outside the manifest's folder and be reached through
  /// symbolic links (`shbake bake --allow-outside`; see prepare_output_folder).
  bool allow_outside = false;
};

/// Builds the plan. Throws Error(invalid_input) naming the manifest and the field for
/// unknown names (layout, model, target, material, error metric), duplicate names,
/// parameters that do not apply to a model, an error_metric without a budget, a budget with
/// engine targets, Error(unsupported) for a budget with a rotation, an unknown or removed quality (draft, balanced: the message says what
/// to use instead); Error(limit) when a material's degree choice
/// fails (no lmax <= max_lmax meets max_error: the message names the material); others as
/// bake::make_material and bake::choose_texture_lmax.
Plan make_plan(const io::ManifestDocument& doc, const PlanContext& context);

/// Every input file an item reads (map files, OCIO config, MERL file), as paths to open.
std::vector<std::string> item_inputs(const Plan& plan, const PlanItem& item);

/// Every file the bake of `plan` writes (each item's outputs and their records, named by
/// the manifest: io::PathSource::input_file) and reads (each item's inputs), with the roles
/// messages name them by ("the record of environment sky"), so that an output that is an
/// input or another output is refused before the first item runs (io::RunPaths).
std::vector<io::PathClaim> plan_claims(const Plan& plan);

/// The same files as the manifest names them (for the records: independent of the folder
/// shbake runs in).
std::vector<std::string> item_manifest_inputs(const Plan& plan, const PlanItem& item);

}  // namespace shbake::bake
