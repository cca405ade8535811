// SPDX-License-Identifier: MIT
// Precomputed rotation tables for engines (`shbake rotation-table`): their content as
// plain arrays, before encoding (io/rotation_table_io.h; layout in
// formats/rotation-tables.md).
//
//  * x90: the X = D(Rx(+90 deg)) table of zxzxz (sh/rotation.h) as CSR non-zeros.
//  * matrices: dense band matrices D(M) for a list of rotations.
//  * frames: for every texel of a direction grid (envmap/direction_grid.h) the normal n,
//    the world-to-local rotation W of its tangent frame, and either W's ZYZ angles (plus
//    the x90 table, so zxzxz can run from them) or the dense band matrices D(W).
// Values are computed in double (X in long double); they are rounded only when encoded.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/parallel.h"
#include "core/rotation.h"
#include "core/word_table.h"
#include "envmap/direction_grid.h"
#include "io/rotation_table_io.h"

namespace shbake::bake {

enum class TableKind { x90, matrices, frames };
enum class FrameStorage { angles, matrices };

/// Highest lmax for --storage matrices: sum (2l+1)^2 = 969 values per texel at 8.
inline constexpr int kMaxFrameMatricesLmax = 8;
/// Highest grid resolution.
inline constexpr int kMaxGridResolution = 4096;
/// Most values a table may hold (1 GiB as double), checked before anything is built.
inline constexpr std::uint64_t kMaxTableValues = std::uint64_t{1} << 27;

struct NamedRotation {
  std::string name;
  RotationSpec spec;
};

struct GridOptions {
  envmap::DirectionGrid grid = envmap::DirectionGrid::paraboloid;
  int resolution = 0;
  FrameStorage storage = FrameStorage::angles;
};

/// Every kind and storage by name, in declaration order (--kind and --storage, a manifest
/// table's kind and storage, the tables' kind and grid.storage).
const WordTable<TableKind>& table_kinds();
const WordTable<FrameStorage>& frame_storages();
std::string_view kind_name(TableKind kind) noexcept;
std::string_view storage_name(FrameStorage storage) noexcept;

/// Each throws Error(invalid_argument) for lmax outside [0, sh::kMaxRotationLmax] (or
/// kMaxFrameMatricesLmax with FrameStorage::matrices), an empty rotation list or a bad
/// resolution, and Error(limit) when the table would exceed kMaxTableValues; Cancelled
/// (checked per band of the X90 table and of every matrix, and per grid row) once the
/// token is set.
io::RotationTableDocument build_x90_table(int lmax, const CancelToken& cancel = {});
io::RotationTableDocument build_matrices_table(int lmax, std::span<const NamedRotation> rotations,
                                               const CancelToken& cancel = {});
io::RotationTableDocument build_frames_table(int lmax, const GridOptions& grid, const Exec& exec);

}  // namespace shbake::bake
