// SPDX-License-Identifier: MIT
// Rotation tables on disk (formats/sh-rotation-table.schema.json and
// formats/rotation-tables.md): a JSON description plus a little-endian binary sidecar.
//
// Sidecar layout: a 64-byte header, then each section at an offset that is a multiple of
// 64 bytes, zero padding in between, in the order the JSON lists them. Header: bytes 0-7
// the ASCII magic "SHBAKERT", 8-11 uint32 sidecar version (1), 12-15 uint32 bytes per
// real value (4 = float32, 8 = float64), 16-23 uint64 file size, 24-27 uint32 section
// count, 28-63 zero. Real sections hold IEEE-754 binary32 or binary64 values rounded to
// nearest from double; index sections hold uint32.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/cancel.h"
#include "core/mat3.h"
#include "core/word_table.h"

namespace shbake::io {

inline constexpr const char* kRotationTableFormat = "shbake.sh-rotation-table";
inline constexpr int kRotationTableSchemaVersion = 1;
inline constexpr const char* kRotationListFormat = "shbake.rotation-list";
inline constexpr char kSidecarMagic[9] = "SHBAKERT";
inline constexpr std::uint32_t kSidecarVersion = 1;
inline constexpr std::size_t kSidecarHeaderBytes = 64;
inline constexpr std::size_t kSidecarAlignment = 64;

/// One array of the table. Exactly one of `values` (written in the chosen precision) and
/// `indices` (written as uint32) is used, as `is_index` says.
struct TableSection {
  std::string name;
  std::string layout;  ///< what the elements are, in order (recorded in the JSON)
  bool is_index = false;
  std::vector<double> values;
  std::vector<std::uint32_t> indices;
  std::uint64_t count() const noexcept { return is_index ? indices.size() : values.size(); }
};

struct TableRotation {
  std::string name;
  std::string spec;  ///< as given (--rotation syntax)
  Mat3 matrix;
};

struct TableGrid {
  std::string type;  ///< "paraboloid", "octahedral" or "cube"
  int resolution = 0;
  int width = 0;
  int height = 0;
  std::string storage;  ///< "angles" or "matrices"
  std::string mapping;        ///< texel-to-direction formula, for the JSON
  std::string tangent_frame;  ///< tangent-frame convention, for the JSON
};

struct RotationTableDocument {
  std::string kind;  ///< "x90", "matrices" or "frames"
  int lmax = 0;
  std::uint64_t x90_nonzeros = 0;       ///< recorded when an x90 section is present
  std::vector<TableRotation> rotations;  ///< kind matrices
  std::optional<TableGrid> grid;         ///< kind frames
  std::vector<TableSection> sections;
};

enum class TablePrecision { float32, float64 };
/// Both by name, in declaration order (--precision, a manifest table's precision, the
/// sidecar's precision and section types).
const WordTable<TablePrecision>& table_precisions();

struct EncodedTable {
  std::string json;
  std::string sidecar;
};

/// Encodes the sidecar and the JSON describing it. `sidecar_name` is the sidecar's file
/// name as the JSON records it (relative to the JSON's folder). Throws Cancelled (polled
/// per value: a table holds up to a gigabyte) once `cancel` is set.
EncodedTable encode_rotation_table(const RotationTableDocument& doc, TablePrecision precision,
                                   const std::string& sidecar_name, const CancelToken& cancel = {});

/// An entry of a rotation list file (formats/sh-rotation-list.schema.json).
struct RotationListEntry {
  std::string name;
  std::string rotation;
};

/// Parses a rotation list: {"format": "shbake.rotation-list", "schema_version": 1,
/// "rotations": [{"name": ..., "rotation": SPEC}, ...]} (format and schema_version
/// optional). Throws Error(invalid_input) naming the file and the field.
std::vector<RotationListEntry> parse_rotation_list(std::string_view text, const std::string& name);

}  // namespace shbake::io
