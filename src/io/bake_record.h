// SPDX-License-Identifier: MIT
// The up-to-date record of a `shbake bake` output (formats/bake-record.schema.json): what the
// output was made from (the SHA-256 of every input file), a hash of the options that shaped
// it, the tool version and the SHA-256 of the output's bytes. `bake` skips an output whose
// record matches what it would use now and whose file still holds those bytes.
//
// Records live next to the outputs, in the output folder's `.shbake/` folder, one per
// output: `.shbake/NAME.record.json` for the output NAME (formats/conventions.md).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace shbake::io {

inline constexpr const char* kBakeRecordFormat = "shbake.bake-record";
inline constexpr int kBakeRecordSchemaVersion = 1;
/// The folder, inside the output folder, that holds the records.
inline constexpr const char* kRecordFolder = ".shbake";

struct RecordInput {
  std::string path;    ///< as the manifest names it (relative to the manifest's folder)
  std::string sha256;
  bool operator==(const RecordInput&) const = default;
};

/// The degree a BRDF texture's lmax was chosen with (brdf::DegreeChoice), kept in the
/// texture's record so that a later plan with the same options and inputs reuses it instead
/// of searching again (the search is the costly part of planning).
struct DegreeChoiceRecord {
  int lmax = 0;
  double out_of_band = 0;
  std::array<double, 3> worst_wo{};
  std::vector<double> worst_by_lmax;
  bool operator==(const DegreeChoiceRecord&) const = default;
};

/// One representation measured for an irradiance budget: its floats and its value of the
/// budget's metric.
struct RepresentationCandidateRecord {
  std::string name;
  int floats = 0;
  double error = 0;
  bool operator==(const RepresentationCandidateRecord&) const = default;
};

/// The representation an environment's irradiance budget chose (bake/representations.h),
/// kept in the record of its irradiance output so that a later plan can explain it
/// without measuring the map again.
struct RepresentationChoiceRecord {
  double budget = 0;
  std::string metric;     ///< sh::error_metric_name
  std::string chosen;     ///< the representation's name
  int floats = 0;
  double error = 0;
  std::vector<RepresentationCandidateRecord> candidates;  ///< every one measured, in order
  bool operator==(const RepresentationChoiceRecord&) const = default;
};

/// The candidates the choice passed over that cost no more floats than it: fewer floats
/// (error above the budget), or as many with a larger error; by floats, then in order.
std::vector<RepresentationCandidateRecord> cheaper_rejected(const RepresentationChoiceRecord& choice);

/// One line: "l1-hazel, 12 floats, max-over-peak error 0.031 <= 0.05; rejected with no more
/// floats: l0 (3 floats) 0.41 > 0.05, ...".
std::string explain_choice(const RepresentationChoiceRecord& choice);

struct BakeRecord {
  std::string output;            ///< the output's file name in the output folder
  std::string output_sha256;     ///< of the output's bytes
  std::vector<RecordInput> inputs;
  std::string options;           ///< the canonical options text (one "key = value" per line)
  std::string options_sha256;    ///< SHA-256 of `options`
  std::string tool_version;
  std::optional<DegreeChoiceRecord> degree_choice;  ///< BRDF textures whose lmax was chosen
  /// Irradiance outputs of an environment with an irradiance budget.
  std::optional<RepresentationChoiceRecord> representation_choice;
};

/// The record as JSON text (deterministic).
std::string format_bake_record(const BakeRecord& record);

/// Reads a record back; nullopt for anything that is not a record this version wrote
/// (a missing or damaged record, or one beyond the bounds of every JSON input, only means
/// "not up to date").
std::optional<BakeRecord> parse_bake_record(std::string_view text);

/// The path of the record of `output_path` (a file in the output folder).
std::string record_path(const std::string& output_path);

}  // namespace shbake::io
