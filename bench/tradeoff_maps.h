// SPDX-License-Identifier: MIT
// What bench_tradeoff measures on one map: the map decoded into memory, the projection
// stage of `shbake project` (envmap::QualityIntegrator, --method auto) run on it at a quality, and the errors of
// a result against the reference and against the brute-force irradiance of the map.
#pragma once

#include <array>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "bake/project_map.h"
#include "core/vec3.h"
#include "envmap/layout.h"
#include "envmap/quality.h"
#include "map_files.h"
#include "sh/coeffs.h"

namespace shbake::bench {

struct Decoded {
  std::unique_ptr<envmap::Layout> layout;
  std::vector<float> rgb;  ///< the whole map after the texel policy and colour conversion
};

/// Reads the map as `shbake project` does (bake::scan_map: same layout choice, texel policy
/// and colour conversion), keeping every strip.
Decoded decode(const MapFile& m);

struct StageRun {
  sh::ShCoeffs coeffs{0, 3};
  double seconds = 0;   ///< best of the repeats
  double heap_mib = 0;  ///< largest heap growth during a run (see heap_peak_since)
  std::string grid;  ///< projection.grid.kind: "source" or "latlong"
  int grid_width = 0, grid_height = 0;
};

/// Heap accounting the benchmark program provides (it replaces operator new): bytes in use
/// now, and the peak since the last reset_heap_peak().
std::size_t heap_now() noexcept;
std::size_t heap_peak() noexcept;
void reset_heap_peak() noexcept;

/// The projection stage at lmax and `quality` from memory, strips of 64 rows, all threads.
StageRun run_stage(const Decoded& d, int lmax, const envmap::QualityOptions& quality, int repeats);

/// n nearly uniform normals on a Fibonacci spiral.
std::vector<Vec3> fibonacci(int n);

/// The irradiance of the map itself at each normal, per channel: the sum over every texel
/// of L max(0, n . d) dOmega in double. Independent of SH.
struct TrueIrradiance {
  std::vector<Vec3> normals;
  std::vector<std::array<double, 3>> e;
  double min_over_mean = 0;  ///< smallest E(n) over normals and channels / that channel's mean
};
TrueIrradiance true_irradiance(const Decoded& d, const std::vector<Vec3>& normals);

/// max over channels and coefficients of |a - ref| / |ref_00|.
double coeff_error(const sh::ShCoeffs& a, const sh::ShCoeffs& ref);

/// |E_a(n) - E_b(n)| / E_true(n) over the normals and channels, E_x the irradiance of
/// coefficients x (sum A_l x_lm Y_lm(n)): its maximum and mean. Normals where E_true <= 0
/// (only maps with negative texels) are left out and counted.
struct IrradianceError {
  double max = 0, mean = 0;
  int skipped = 0;
};
IrradianceError irradiance_error(const sh::ShCoeffs& a, const sh::ShCoeffs& b, const TrueIrradiance& t);

/// The same with E_b replaced by E_true: the whole error a user sees, truncation included.
IrradianceError irradiance_error_vs_true(const sh::ShCoeffs& a, const TrueIrradiance& t);

}  // namespace shbake::bench
