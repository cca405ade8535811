// SPDX-License-Identifier: MIT
// BRDF coefficient textures: an OpenEXR image of the coefficients and its JSON sidecar
// (formats/brdf-sh-texture.schema.json), encoded in memory to be written together or not
// at all (io::write_files_atomically).
//
// The coefficients are stored four to an RGBA layer (io/brdf_layers.h: order and names),
// written as a multi-part OpenEXR image (one part per layer, io/exr_parts.h) or a KTX2
// texture array (one array layer per layer, io/ktx2.h), as the texture path's extension
// says, optionally both. The sidecar indexes the layers: per layer its name, BRDF colour
// component and the i, l, m of its R, G, B, A.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "brdf/material.h"
#include "brdf/sh_texture.h"
#include "core/word_table.h"

namespace shbake::io {

inline constexpr const char* kBrdfTextureFormat = "shbake.brdf-sh-texture";
inline constexpr int kBrdfTextureSchemaVersion = 2;

enum class PixelType { float32, half };
enum class TextureForm { paraboloid, isotropic };
/// Each by name, in declaration order: --pixel-type and --form, a manifest's
/// brdf_texture.pixel_type and .form, the sidecar's texture.pixel_type and form.
const WordTable<PixelType>& pixel_types();
const WordTable<TextureForm>& texture_forms();

/// The file that holds the layers: a multi-part OpenEXR image or a KTX2 texture array.
enum class TextureContainer { exr, ktx2 };

/// ktx2 for a path ending in ".ktx2" (any case), else exr.
TextureContainer container_for(const std::string& path);

struct DegreeRecord {
  std::string source;                ///< "max-error" or "lmax"
  std::optional<double> max_error;   ///< the bound, when source is max-error
  std::optional<double> max_error_angle;  ///< degrees from the normal the bound covers
  int max_lmax = 0;
  std::vector<double> worst_by_lmax; ///< from the degree choice (empty for source lmax)
};

struct BrdfTextureDocument {
  TextureForm form = TextureForm::paraboloid;
  int width = 0;   ///< R (paraboloid) or N (isotropic)
  int height = 0;  ///< R or 1
  PixelType pixel_type = PixelType::float32;
  std::string texture_file;  ///< the texture relative to the sidecar (path_relative_to)
  std::string ktx2_file;     ///< an extra KTX2 array relative to the sidecar, or empty
  const brdf::Material* material = nullptr;
  const brdf::LobeTable* table = nullptr;  ///< width x height entries, row-major from the top
  DegreeRecord degree;
  brdf::QuadratureOptions quadrature;
};

/// `target` relative to the folder of `from` (both as given, relative to the working folder
/// or absolute), e.g. the EXR as the sidecar refers to it. Never absolute.
std::string path_relative_to(const std::string& target, const std::string& from);

/// The sidecar JSON (deterministic: fixed key order, shortest round-trip numbers).
std::string format_brdf_sidecar(const BrdfTextureDocument& doc);

/// Where the caller will write the files of a texture.
struct BrdfTexturePaths {
  std::string texture;  ///< the layers, in container_for(texture)
  std::string ktx2;     ///< an extra KTX2 array of the same layers, or empty
  std::string sidecar;
};

/// The bytes of a texture's files (no time stamps: a function of the content).
struct BrdfTextureFiles {
  std::string texture;  ///< multi-part OpenEXR (ZIP) or KTX2
  std::string ktx2;     ///< when paths.ktx2 is set
  std::string sidecar;  ///< format_brdf_sidecar
};

/// Encodes the texture in memory (the texture files name the sidecar relative to
/// themselves). Throws Error(limit) if a coefficient does not fit the half range with
/// PixelType::half, Error(io) if OpenEXR cannot encode, Cancelled once `cancel` is set (a
/// texture of hundreds of megabytes is seconds of compression). Write all of them with
/// io::write_files_atomically, so that a failure leaves none.
BrdfTextureFiles encode_brdf_texture(const BrdfTexturePaths& paths, const BrdfTextureDocument& doc,
                                     const CancelToken& cancel = {});

}  // namespace shbake::io
