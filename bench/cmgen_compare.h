// SPDX-License-Identifier: MIT
// Part 2 of bench_tradeoff: `shbake project --lmax 2` against Filament's `cmgen --sh=3`
// (Debian libfilament-tools 1.9.25) on the same maps, end to end as processes, both
// tools' errors against the same reference.
//
// What cmgen's numbers are (tools/cmgen/src/cmgen.cpp, libs/ibl/src/CubemapSH.cpp,
// CubemapUtils.cpp, libs/imageio/src/ImageDecoder.cpp of that version):
//  * `cmgen --sh=3 MAP` decodes the map, resamples it to a 256 x 256 x 6 cube map
//    (equirectangularToCubemap: each cube texel is the plain mean of about as many
//    Hammersley point samples as it covers source pixels, each the nearest pixel at
//    (u (W - 1), v (H - 1))), mirrors the cube (the default; --no-mirror skips it), builds
//    every mip level, and projects level 0 (computeSH): the sum over cube texels of colour x
//    solid angle (CubemapUtils::solidAngle, float) x P_l^|m|(z) {cos, sin}(|m| phi) from a
//    recurrence seeded with (1 - 2m), times K_lm = sqrt((2l + 1) / (4 pi) (l - |m|)! /
//    (l + |m|)!) and sqrt(2) for m != 0, accumulated in float. It prints the nine results
//    on stdout as "(r, g, b); // Llm".
//  * So they are radiance coefficients L_lm, orthonormal, of the real SH WITH the
//    Condon-Shortley phase; no 1/pi and no clamped-cosine factor (those come with
//    --sh-irradiance, which multiplies by A_l, and --sh-shader, Filament's pre-scaled E/pi).
//    In shbake's basis (no phase): L_lm = (-1)^m L_cmgen.
//  * Frame: cmgen looks the cube direction s up at u = (atan2(s.x, s.z) / pi + 1) / 2,
//    v = (1 - asin(s.y) 2 / pi) / 2, so its unmirrored cube has +Z at the image centre and
//    +X at u = 3/4, which is shbake's -X; the mirror (texel N takes the unmirrored cube at
//    (-N.x, N.y, N.z)) undoes that, so the mirrored cube's directions are shbake's
//    (formats/targets.md, filament). phi = atan2(y, x) of those directions, as in shbake.
//  * Its default --sh-window=auto windows the bands whenever the reconstruction would dip
//    below zero; shbake applies no window unless asked, so the comparison passes
//    --sh-window=no.
//  * Its RGBE decoder returns (m + 0.5) 2^(e - 136) where shbake (and OpenImageIO)
//    returns m 2^(e - 136): 0.2-0.4 % brighter on the Poly Haven maps. The "cmgen, shbake's
//    texels" rows run cmgen on a float EXR of exactly the texels shbake integrates, which
//    separates its integration from that decoding difference.
// check_cmgen_convention verifies all of this on a map of known coefficients before any
// error is reported.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "plot_png.h"
#include "tradeoff_maps.h"

namespace shbake::bench {

struct CmgenSettings {
  std::filesystem::path root;      ///< ../shared/hdri
  std::string shbake_exe;
  std::vector<Vec3> normals;
  int repeats = 3;                 ///< processes are timed best of this many runs
  std::string out_dir;             ///< cmgen.csv goes here
  bool markdown = false;
  double floor_error = 1e-7;       ///< where a zero error is drawn on the log plot
  double target = 1e-3;            ///< the 0.1 % line
};

/// True if `name` is an executable on $PATH.
bool have_program(const std::string& name);

/// Runs the comparison on polyhaven-1k-hdr, prints its tables, writes cmgen.csv and adds
/// its panel to `panels`. Returns false (after saying why) when cmgen is missing or fails
/// the convention check.
bool compare_with_cmgen(const CmgenSettings& s, std::vector<Panel>& panels);

}  // namespace shbake::bench
