// SPDX-License-Identifier: MIT
// A material: one BRDF model with validated parameters, as the bakers see it.
//
// Conventions: brdf/models.h (local frame z = normal, f in 1/sr). Scalar models have one
// channel; measured (MERL) tables have three (R, G, B in the table's linear RGB).
#pragma once

#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "brdf/merl.h"
#include "brdf/model_table.h"
#include "brdf/models.h"
#include "core/vec3.h"

namespace shbake::brdf {

struct MeasuredParams {
  std::shared_ptr<const MerlTable> table;
  MerlLookup lookup = MerlLookup::linear;
  std::string source;  ///< the file it came from, as given (records rebase it: the BRDF sidecar
                       ///< holds it relative to itself)
  std::string sha256;  ///< of that file (for records only)
};

/// Where a model's lobe f(., w_o) max(0, cos) is concentrated, for the quadrature:
/// the lobe axis (unit, axis.z >= 0), an angular width (radians) about it, the angle from
/// the axis beyond which f vanishes, and an angle at which f has a kink (or a negative
/// value for none). The quadrature is correct for any hint; a good one makes it cheap.
struct LobeHint {
  Vec3 axis{0, 0, 1};
  double width = 1.5707963267948966;
  double support = 3.141592653589793;
  double kink = -1.0;
  /// Integrate over the half vector h (polar about the normal; axis is then ignored and
  /// width is the width of the distribution of h).
  bool half_vector = false;
};

struct MaterialParameter {
  std::string name;
  std::variant<double, std::string> value;
};

class Material {
 public:
  using Params = std::variant<LambertParams, PhongParams, BlinnPhongParams, GgxParams,
                              OrenNayarParams, MeasuredParams>;

  /// Throws Error(invalid_argument) naming the parameter when a value is out of its range
  /// (brdf/model_table.h: albedo and F0 in [0, 1], exponent in [0, 1e6], alpha in
  /// [1e-3, 1], sigma in [0, 1.5] rad) or a measured table is missing.
  explicit Material(Params params);

  ModelKind kind() const noexcept;
  std::string_view name() const noexcept { return model_name(kind()); }
  /// 1 for analytic models, 3 (R, G, B) for measured ones.
  int channels() const noexcept;

  /// f(w_i, w_o) per channel into out[0 .. channels()). Preconditions as brdf/models.h.
  void eval(Vec3 wi, Vec3 wo, std::span<double> out) const noexcept;

  LobeHint lobe(Vec3 wo) const noexcept;

  /// The formula with its parameters, for output records.
  std::string description() const;
  std::vector<MaterialParameter> parameters() const;

  const Params& params() const noexcept { return params_; }

 private:
  Params params_;
};

}  // namespace shbake::brdf
