// SPDX-License-Identifier: MIT
#include "bake/rotation_table.h"

#include <algorithm>
#include <span>
#include <string>
#include <vector>

#include "core/error.h"
#include "sh/rotation.h"

namespace shbake::bake {
namespace {

void check_lmax(int lmax, int highest, const std::string& why) {
  if (lmax < 0 || lmax > highest) {
    throw Error(ErrorKind::invalid_argument, "rotation-table: --lmax " + std::to_string(lmax) +
                                                 " is out of range (expected 0.." +
                                                 std::to_string(highest) + why + ")");
  }
}

void check_size(std::uint64_t values) {
  if (values > kMaxTableValues) {
    throw Error(ErrorKind::limit, "rotation-table: the table would hold " +
                                      std::to_string(values) + " values, more than the limit of " +
                                      std::to_string(kMaxTableValues) +
                                      "; lower --lmax or --resolution");
  }
}

std::uint64_t x90_size_bound(int lmax) {
  // The non-zeros are about a quarter of sum (2l+1)^2; bound by a third, plus row starts.
  return sh::band_matrices_size(lmax) / 3 + 2 * static_cast<std::uint64_t>(sh::num_coeffs(lmax));
}

// A copy of `from`, a few million values at a time with `cancel` checked in between: an x90
// section holds up to 45 million values, 0.1 s or more of copying and page faults.
template <class T>
std::vector<T> copy_checked(std::span<const T> from, const CancelToken& cancel) {
  constexpr std::size_t kChunk = std::size_t{1} << 22;
  std::vector<T> out;
  out.reserve(from.size());
  for (std::size_t at = 0; at < from.size(); at += kChunk) {
    cancel.check();
    const std::span<const T> part = from.subspan(at, std::min(kChunk, from.size() - at));
    out.insert(out.end(), part.begin(), part.end());
  }
  return out;
}

void add_x90_sections(io::RotationTableDocument& t, const sh::X90Table& x90, const CancelToken& cancel) {
  io::TableSection rs{"x90_row_start",
                  "num_coeffs + 1 offsets: row i = sh_index(l, m) of X = D(Rx(+90 deg)) holds "
                  "entries row_start[i] .. row_start[i+1]-1 of x90_column and x90_value",
                  true, {}, copy_checked(x90.row_start(), cancel)};
  io::TableSection col{"x90_column", "column j = sh_index(l, n) of each non-zero, ascending per row",
                   true, {}, copy_checked(x90.column(), cancel)};
  io::TableSection val{"x90_value", "X_ij of each non-zero", false, copy_checked(x90.value(), cancel), {}};
  t.sections.push_back(std::move(rs));
  t.sections.push_back(std::move(col));
  t.sections.push_back(std::move(val));
  t.x90_nonzeros = x90.nonzeros();
}

/// Dense D(m) for an orthogonal m, by zxzxz (mirrors through the inversion).
void append_band_matrices(const sh::X90Table& x90, const Mat3& m,
                          const std::optional<EulerZyz>& exact, std::vector<double>& out,
                          const CancelToken& cancel = {}) {
  const sh::ProperSplit split = sh::split_proper(m);
  const EulerZyz e = exact && !split.inversion ? *exact : zyz_from_matrix(split.rotation);
  const sh::BandMatrices d = sh::zxzxz_band_matrices(x90, e, x90.lmax(), cancel);
  for (int l = 0; l <= x90.lmax(); ++l) {
    cancel.check();
    const double sign = split.inversion && l % 2 ? -1.0 : 1.0;
    for (double v : d.band(l)) out.push_back(sign * v);
  }
}

const char* kMatricesLayout =
    "for each item, bands l = 0..lmax in order; band l at offset l(2l-1)(2l+1)/3 within the "
    "item, (2l+1)^2 values row-major: row m (output coefficient), column n (input), m and n "
    "from -l to l";

std::string grid_mapping(envmap::DirectionGrid grid) {
  switch (grid) {
    case envmap::DirectionGrid::paraboloid:
      return "Heidrich-Seidel paraboloid of the hemisphere z >= 0 (envmap/paraboloid.h): "
             "s = 2 (i + 0.5) / R - 1, t = 1 - 2 (j + 0.5) / R, d = (2s, 2t, 1 - s^2 - t^2) / "
             "(1 + s^2 + t^2); centres outside the unit disk stand for the rim direction "
             "(s, t, 0) / |(s, t)|";
    case envmap::DirectionGrid::octahedral:
      return "octahedral map of the sphere: u = 2 (i + 0.5) / R - 1, v = 1 - 2 (j + 0.5) / R, "
             "p = (u, v, 1 - |u| - |v|); where p_z < 0, (p_x, p_y) = ((1 - |v|) sgn u, "
             "(1 - |u|) sgn v) with sgn 0 = +1; d = p / |p|";
    case envmap::DirectionGrid::cube:
      return "OpenEXR cube-map strip (ImfEnvmap), R x 6R, faces +X, -X, +Y, -Y, +Z, -Z from "
             "the top: u = 2 (i + 0.5) / R - 1, v = 1 - 2 (j mod R + 0.5) / R; +X (1, v, u), "
             "-X (-1, v, -u), +Y (u, 1, v), -Y (u, -1, -v), +Z (-u, v, 1), -Z (u, v, -1), "
             "normalised";
  }
  return {};
}

constexpr const char* kTangentFrame =
    "W has rows t, b, n (local = W world; local lighting = D(W) world lighting): (t, b, n) is "
    "(x, y, z) turned by the shortest-arc rotation taking +z to n, t = (1 - nx^2 / (1 + nz), "
    "-nx ny / (1 + nz), -nx), b = (-nx ny / (1 + nz), 1 - ny^2 / (1 + nz), -ny); at n = -z "
    "exactly t = -x, b = +y. W = Rz(phi + pi) Ry(theta) Rz(-phi - pi) with theta = "
    "atan2(hypot(nx, ny), nz), phi = atan2(ny, nx) (0 when nx = ny = 0)";

}  // namespace

const WordTable<TableKind>& table_kinds() {
  static const WordTable<TableKind> table{
      {"x90", TableKind::x90}, {"matrices", TableKind::matrices}, {"frames", TableKind::frames}};
  return table;
}

const WordTable<FrameStorage>& frame_storages() {
  static const WordTable<FrameStorage> table{{"angles", FrameStorage::angles}, {"matrices", FrameStorage::matrices}};
  return table;
}

std::string_view kind_name(TableKind kind) noexcept { return word_of(table_kinds(), kind); }

std::string_view storage_name(FrameStorage storage) noexcept { return word_of(frame_storages(), storage); }

io::RotationTableDocument build_x90_table(int lmax, const CancelToken& cancel) {
  check_lmax(lmax, sh::kMaxRotationLmax, "");
  check_size(x90_size_bound(lmax));
  io::RotationTableDocument t;
  t.kind = kind_name(TableKind::x90);
  t.lmax = lmax;
  add_x90_sections(t, sh::X90Table(lmax, cancel), cancel);
  return t;
}

io::RotationTableDocument build_matrices_table(int lmax, std::span<const NamedRotation> rotations,
                                               const CancelToken& cancel) {
  check_lmax(lmax, sh::kMaxRotationLmax, "");
  if (rotations.empty()) {
    throw Error(ErrorKind::invalid_argument, "rotation-table: the rotation list is empty");
  }
  check_size(rotations.size() * sh::band_matrices_size(lmax));
  io::RotationTableDocument t;
  t.kind = kind_name(TableKind::matrices);
  t.lmax = lmax;
  for (const NamedRotation& r : rotations) t.rotations.push_back({r.name, r.spec.text, r.spec.matrix});
  const sh::X90Table x90(lmax, cancel);
  io::TableSection s{"matrices", std::string(kMatricesLayout) + "; one item per rotation, in list order",
                 false, {}, {}};
  s.values.reserve(rotations.size() * sh::band_matrices_size(lmax));
  for (const NamedRotation& r : rotations) {
    append_band_matrices(x90, r.spec.matrix, r.spec.zyz, s.values, cancel);
  }
  t.sections.push_back(std::move(s));
  return t;
}

io::RotationTableDocument build_frames_table(int lmax, const GridOptions& grid, const Exec& exec) {
  const bool dense = grid.storage == FrameStorage::matrices;
  check_lmax(lmax, dense ? kMaxFrameMatricesLmax : sh::kMaxRotationLmax,
             dense ? " with --storage matrices; use --storage angles above" : "");
  if (grid.resolution < 1 || grid.resolution > kMaxGridResolution) {
    throw Error(ErrorKind::invalid_argument,
                "rotation-table: --resolution " + std::to_string(grid.resolution) +
                    " is out of range (expected 1.." + std::to_string(kMaxGridResolution) + ")");
  }
  const int width = envmap::grid_width(grid.grid, grid.resolution);
  const int height = envmap::grid_height(grid.grid, grid.resolution);
  const auto texels = static_cast<std::uint64_t>(width) * static_cast<std::uint64_t>(height);
  const std::uint64_t per_texel = 12 + (dense ? sh::band_matrices_size(lmax) : 3);
  check_size(texels * per_texel + (dense ? 0 : x90_size_bound(lmax)));

  io::RotationTableDocument t;
  t.kind = kind_name(TableKind::frames);
  t.lmax = lmax;
  t.grid = io::TableGrid{std::string(envmap::grid_name(grid.grid)), grid.resolution, width, height,
                         std::string(storage_name(grid.storage)), grid_mapping(grid.grid),
                         kTangentFrame};
  const auto n = static_cast<std::size_t>(texels);
  const auto w = static_cast<std::size_t>(width);
  io::TableSection normal{"frame_normal", "per texel (row-major, row 0 at the top): n_x, n_y, n_z",
                      false, std::vector<double>(3 * n), {}};
  io::TableSection frame{"frame_world_to_local",
                     "per texel: W row-major (rows t, b, n), local = W world", false,
                     std::vector<double>(9 * n), {}};
  io::TableSection angles{"frame_zyz", "per texel: alpha, beta, gamma in radians, W = Rz(alpha) Ry(beta) Rz(gamma)",
                      false, {}, {}};
  io::TableSection mats{"frame_matrices", std::string(kMatricesLayout) + "; one item per texel: D(W)",
                    false, {}, {}};
  if (dense) {
    mats.values.resize(n * sh::band_matrices_size(lmax));
  } else {
    angles.values.resize(3 * n);
  }
  const sh::X90Table x90(lmax, exec.cancel);
  const std::size_t stride = sh::band_matrices_size(lmax);
  // Each row writes only its own texels, so the result does not depend on the threads.
  parallel_for(exec, static_cast<std::size_t>(height), [&](std::size_t j) {
    std::vector<double> d;
    for (std::size_t i = 0; i < w; ++i) {
      const std::size_t k = j * w + i;
      const Vec3 nrm = envmap::grid_texel_dir(grid.grid, static_cast<int>(i), static_cast<int>(j),
                                              grid.resolution);
      const Mat3 wl = envmap::tangent_frame(nrm);
      const EulerZyz e = envmap::tangent_frame_zyz(nrm);
      for (int c = 0; c < 3; ++c) normal.values[3 * k + static_cast<std::size_t>(c)] = nrm[c];
      for (int r = 0; r < 9; ++r) frame.values[9 * k + static_cast<std::size_t>(r)] = wl(r / 3, r % 3);
      if (dense) {
        d.clear();
        append_band_matrices(x90, wl, e, d);
        std::copy(d.begin(), d.end(), mats.values.begin() + static_cast<std::ptrdiff_t>(k * stride));
      } else {
        angles.values[3 * k] = e.alpha;
        angles.values[3 * k + 1] = e.beta;
        angles.values[3 * k + 2] = e.gamma;
      }
    }
  });
  t.sections.push_back(std::move(normal));
  t.sections.push_back(std::move(frame));
  if (dense) {
    t.sections.push_back(std::move(mats));
  } else {
    t.sections.push_back(std::move(angles));
    add_x90_sections(t, x90, exec.cancel);
  }
  return t;
}

}  // namespace shbake::bake
