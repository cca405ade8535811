// SPDX-License-Identifier: MIT
// From an image file on disk to SH coefficients: the one place that strings the stages
// together, used by every command that reads an environment map. Stages, per strip:
//   1. decode (io::ImageReader; on a reader thread overlapped with stages 2-4 of the
//      previous strip when --threads allows, bake/strip_queue.h),
//   2. condition: texel policy and colour conversion (io/color.h),
//   3. observe (the caller's StripObserver),
//   4. integrate (envmap/projection_method.h: per-texel, row kernel or separable; at a
//      reduced quality, with a reduced grid beside it for the degrees above
//      envmap::kExactLmax, envmap/quality_projection.h),
// then the coefficients and every record. Stages 2-4 run on the calling thread in strip
// order, so the result is identical whether or not decoding overlaps. A stage that changes
// the texels' layout (such as resampling to a lower resolution) belongs between 3 and 4: it
// takes conditioned strips and feeds strips of its own layout to an integrator made for
// that layout (envmap::make_integrator).
//
// Texel layout within a strip (core/rgb_layout.h): the integrator's strip_layout(), planar
// rows for the row kernel (it reads them about a third faster), else interleaved; with
// an observer always interleaved. Conditioning gives the same values and report in both,
// so the coefficients are the same bytes either way (tests/unit/bake/project_map_test.cpp).
//
// Memory: every layout streams. Rows are read in strips and projected as they arrive,
// because each layout gives the geometry of any row on its own (envmap/layout.h); six face
// files are read one after the other as the rows of one virtual 1x6 strip. Peak memory is
// a few strips (StripQueueOptions::buffers) plus the accumulators, whatever the height.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "bake/layout_choice.h"
#include "envmap/projection_method.h"
#include "core/parallel.h"
#include "core/rgb_layout.h"
#include "core/rotation.h"
#include "envmap/project.h"
#include "envmap/quality.h"
#include "envmap/texel_policy.h"
#include "io/coeff_json.h"
#include "io/color.h"
#include "io/image_reader.h"

namespace shbake::bake {

struct MapInput {
  /// The image; for the faces layout either a pattern holding "{face}" (see
  /// expand_face_pattern) or, when face_paths is set, its first entry.
  std::string path;
  /// Six face files (+X, -X, +Y, -Y, +Z, -Z) when given one by one, else empty.
  std::vector<std::string> face_paths;
  LayoutChoice layout = LayoutChoice::automatic;
  envmap::CubeConvention cube_convention = envmap::CubeConvention::openexr;
  io::ReadOptions read;
  envmap::TexelPolicy texels;
  io::ColorOptions color;
  envmap::QualityOptions quality;  ///< integration grid (envmap/quality.h); reference by default
};

/// The files `input` names: one, or six for the faces layout. Throws
/// Error(invalid_argument) for --layout faces without six files or a "{face}" pattern.
std::vector<std::string> input_files(const MapInput& input);

struct ProjectedMap {
  io::CoeffDocument document;   ///< coefficients with every record filled in
  envmap::TexelReport texels;
  std::string negative_file;    ///< the file holding texels.first_negative
  std::vector<std::string> warnings;  ///< for the user, printed by the CLI on stderr
  std::vector<std::string> notes;     ///< e.g. which layout was chosen and why
};

/// Sees every strip of float RGB rows [y0, y0 + rows) of the layout (for six face files,
/// rows of the virtual 1x6 strip), interleaved (R, G, B per texel), after the texel
/// policy and colour conversion, in ascending order on the calling thread, with the
/// layout chosen for the map.
using StripObserver =
    std::function<void(const envmap::Layout& layout, int y0, int rows, std::span<const float> rgb)>;

/// A StripObserver that takes strips in whichever layout the integrator reads (core/
/// rgb_layout.h): watching the texels without making the row kernel read interleaved ones.
using AnyLayoutObserver = std::function<void(const envmap::Layout& layout, int y0, int rows,
                                             std::span<const float> rgb, RgbLayout texels)>;

/// How project_map integrates (see envmap/projection_method.h).
struct PipelineOptions {
  envmap::ProjectionMethod method = envmap::ProjectionMethod::automatic;
  /// Sees every strip as `observer` does (after it), in the strips' own layout.
  AnyLayoutObserver any_layout_observer;
};

/// Projects the map at `input.path`. Throws shbake::Error for every failure, with a message
/// naming the file and the stage (see io::ImageReader for the I/O cases); non-finite
/// texels under NonFinitePolicy::error give Error(invalid_input) with their count and the
/// first pixel. Colour errors are those of io::ColorContext: an unknown
/// --input-colorspace or --working-colorspace is Error(invalid_argument), raised before the
/// image is opened.
///
/// `rotations` are applied to the texel directions after options.axes and
/// options.rotation, in order, and recorded in the document's frame and `rotations`
/// (as is a non-identity options.rotation, as a matrix: step). `observer`, if set, sees
/// each strip (in working-space values, after the texel policy) before it is projected.
/// `pipeline.method` chooses the integration (envmap::resolve_projection_method, with its errors,
/// raised once the layout is known and before any pixel is read); the method used is
/// recorded in the document's projection record.
ProjectedMap project_map(const MapInput& input, const envmap::ProjectOptions& options,
                         std::span<const RotationSpec> rotations = {},
                         const StripObserver& observer = {},
                         const PipelineOptions& pipeline = {});

/// Reads the map strip by strip exactly as project_map does (same files, layout choice,
/// texel policy, colour conversion and errors) and shows every strip to `observer`,
/// without projecting: the second streaming pass of stages that need the texels
/// themselves. `exec` spreads the colour conversion (per texel: results do not depend on it).
void scan_map(const MapInput& input, const StripObserver& observer, const Exec& exec = {});

}  // namespace shbake::bake
