// SPDX-License-Identifier: MIT
// Scene manifests (`shbake bake MANIFEST.json`, formats/manifest.schema.json): reading and
// checking the JSON. This layer checks the shape (types, required fields, unknown keys,
// number ranges the schema states, no NUL in any string); the meaning of names (layouts,
// models, targets) and the plan are bake/manifest_plan.h's. Paths are kept as written
// (relative to the manifest's folder). Unless ManifestParseOptions::allow_outside, no path
// (input or output folder) may be absolute or hold a `..` component.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace shbake::io {

inline constexpr const char* kManifestFormat = "shbake.manifest";
inline constexpr int kManifestSchemaVersion = 1;

/// Settings an environment takes from the manifest's `defaults` unless it sets them itself.
struct ManifestMapSettings {
  std::optional<std::string> layout;           ///< as `--layout`
  std::optional<std::string> cube_convention;  ///< as `--cube-convention`
  std::optional<std::string> color_space;      ///< as `--input-colorspace`
  std::optional<std::string> nonfinite;        ///< as `--nonfinite`
  std::optional<std::string> negative;         ///< as `--negative`
  std::optional<std::int64_t> max_pixels;      ///< as `--max-pixels`
  std::optional<int> max_resolution;           ///< as `--max-resolution`
  std::optional<std::vector<std::string>> targets;    ///< engine targets (`--target` names)
  std::optional<std::vector<std::string>> materials;  ///< names of the materials it lights
  /// As `shbake irradiance --max-irradiance-error`: the irradiance output becomes the
  /// cheapest representation within this error (bake/manifest_plan.h).
  std::optional<double> max_irradiance_error;
  std::optional<std::string> error_metric;     ///< as `--error-metric`
};

/// How a material's degree is chosen (as `shbake brdf --max-error ...`).
struct ManifestDegree {
  std::optional<double> max_error;
  std::optional<double> max_error_angle;
  std::optional<int> max_lmax;
};

struct ManifestMaterial {
  std::string name;
  std::string model;  ///< as `shbake brdf --model`
  std::optional<double> albedo, exponent, alpha, roughness, f0, sigma;
  std::optional<std::string> merl;         ///< MERL file, relative to the manifest's folder
  std::optional<std::string> merl_lookup;
  std::optional<int> lmax;                 ///< fixes the degree (as `shbake brdf --lmax`)
  ManifestDegree degree;                   ///< overrides the manifest's `degree`
};

struct ManifestEnvironment {
  std::string name;
  std::vector<std::string> paths;          ///< one image, or six face files
  std::vector<std::string> rotation;       ///< `--rotation` specs, applied in order
  std::optional<int> subimage;
  std::optional<std::string> layer;
  std::optional<int> lmax;                 ///< the radiance degree is at least this
  ManifestMapSettings settings;
};

struct ManifestBrdfTexture {
  std::optional<std::string> form;        ///< paraboloid | isotropic
  std::optional<int> resolution;
  std::optional<std::string> pixel_type;  ///< float | half
  /// exr | ktx2, each at most once (bake/manifest_plan_material.cpp: with both, the EXR is the
  /// sidecar's texture_file and the KTX2 array its ktx2_file)
  std::optional<std::vector<std::string>> containers;
};

struct ManifestRotationTable {
  std::string kind;                       ///< x90 | frames
  std::optional<std::string> precision;   ///< float32 | float64
  std::optional<std::string> grid;        ///< frames: paraboloid | octahedral | cube
  std::optional<int> resolution;          ///< frames
  std::optional<std::string> storage;     ///< frames: angles | matrices
};

struct ManifestDocument {
  std::string output;                     ///< output folder, relative to the manifest's folder
  std::optional<std::string> quality;     ///< as `--quality`; unset: the command line's default
  std::optional<std::string> working_color_space;
  std::optional<std::string> ocio_config;
  ManifestMapSettings defaults;
  ManifestDegree degree;
  ManifestBrdfTexture brdf_texture;
  std::vector<ManifestRotationTable> rotation_tables;
  std::vector<ManifestMaterial> materials;
  std::vector<ManifestEnvironment> environments;
};

struct ManifestParseOptions {
  /// Accept paths outside the manifest's folder, absolute or through `..`, for the inputs
  /// (maps, MERL files, the OCIO config) and the output folder: what
  /// `shbake bake --allow-outside` asks for.
  bool allow_outside = false;
};

/// Parses a manifest. `name` (the file, as given) starts every error message. Throws
/// Error(invalid_input) "NAME: reading the manifest: WHERE: WHAT", WHERE naming the field
/// ("environments[0].path"), for invalid JSON, a wrong `format` or `schema_version`, a
/// missing or mistyped field, an unknown key, a number out of the schema's range (printed
/// as written), a string holding NUL, a path outside the manifest's folder (see above), or
/// a name that is not a plain file-name stem.
ManifestDocument parse_manifest(std::string_view text, const std::string& name,
                                const ManifestParseOptions& options = {});

/// True for names environments and materials may have: [A-Za-z0-9][A-Za-z0-9._-]*, at most
/// 100 characters (they become file names in the output folder).
bool valid_item_name(std::string_view name) noexcept;

}  // namespace shbake::io
