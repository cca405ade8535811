// SPDX-License-Identifier: MIT
#include "io/brdf_texture.h"

#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/version.h"
#include "io/brdf_layers.h"
#include "io/json_text.h"
#include "sh/coeffs.h"

namespace shbake::io {
namespace {

Json convention_block() {
  Json frame;
  frame["name"] = "local";
  frame["description"] =
      "the surface's tangent frame: z = surface normal, x and y tangent, right-handed; x is "
      "the texture's +s (right), y its +t (up); w_i points towards the light, w_o towards "
      "the viewer";
  frame["handedness"] = "right";
  Json c;
  c["basis"] = "real spherical harmonics";
  c["normalization"] = "orthonormal";
  c["condon_shortley_phase"] = false;
  c["index"] = "l*(l+1)+m";
  c["polar_axis"] = "+z (the surface normal)";
  c["azimuth"] = "atan2(y, x)";
  c["frame"] = frame;
  return c;
}

Json map_block(TextureForm form) {
  Json m;
  if (form == TextureForm::paraboloid) {
    m["kind"] = "paraboloid";
    m["reference"] = "W. Heidrich, H.-P. Seidel, View-independent Environment Maps, 1998";
    m["forward"] = "(s, t) = (x, y) / (1 + z) for w_o = (x, y, z), z >= 0";
    m["inverse"] = "w_o = (2 s, 2 t, 1 - s^2 - t^2) / (1 + s^2 + t^2)";
    m["jacobian"] = "dw = 4 / (1 + s^2 + t^2)^2 ds dt (2 pi over the unit disk)";
    m["texel_centre"] =
        "texel (i, j) of an R x R image, column i from the left, row j from the top: "
        "s = 2 (i + 0.5) / R - 1, t = 1 - 2 (j + 0.5) / R";
    m["outside_disk"] =
        "texels whose centre has s^2 + t^2 > 1 hold the value of the rim direction "
        "(s, t, 0) / |(s, t)|, so bilinear filtering does not bleed";
    m["lookup"] = "texture coordinates u = (s + 1) / 2 to the right, v = (1 - t) / 2 downwards";
  } else {
    m["kind"] = "isotropic";
    m["texel_centre"] =
        "texel k of N: r_k = k / (N - 1) (first and last texel centres on the normal and on "
        "the horizon), theta_o = 2 atan(r_k), w_o = (sin theta_o, 0, cos theta_o)";
    m["lookup"] =
        "r = tan(theta_o / 2) = sin(theta_o) / (1 + cos(theta_o)), texture coordinate "
        "u = (0.5 + r (N - 1)) / N";
    m["rotation"] =
        "for w_o with azimuth phi_o = atan2(y, x): B_l,0(w_o) = T_l,0(theta_o); for m > 0 "
        "B_l,m(w_o) = T_l,m(theta_o) cos(m phi_o) and B_l,-m(w_o) = T_l,m(theta_o) "
        "sin(m phi_o), T the table (the z rotation of sh/z_rotation.h)";
    m["omitted"] = "the m < 0 coefficients of the table, zero by the mirror symmetry y -> -y";
  }
  return m;
}

Json material_json(const brdf::Material& mat) {
  Json m;
  m["model"] = std::string(mat.name());
  m["description"] = mat.description();
  Json params = Json::object();
  for (const auto& p : mat.parameters()) {
    if (const double* v = std::get_if<double>(&p.value)) {
      params[p.name] = *v;
    } else {
      params[p.name] = std::get<std::string>(p.value);
    }
  }
  m["parameters"] = params;
  m["channels"] = mat.channels() == 1 ? Json::array({"value"}) : Json::array({"R", "G", "B"});
  return m;
}

Json degree_json(const BrdfTextureDocument& doc) {
  Json deg;
  deg["source"] = doc.degree.source;
  deg["max_error"] = doc.degree.max_error ? Json(*doc.degree.max_error) : Json(nullptr);
  deg["max_error_angle_deg"] =
      doc.degree.max_error_angle ? Json(*doc.degree.max_error_angle) : Json(nullptr);
  deg["max_lmax"] = doc.degree.max_lmax;
  deg["worst_out_of_band_by_lmax"] = doc.degree.worst_by_lmax;
  return deg;
}

// The largest and the mean out-of-band energy over the texels.
Json out_of_band_json(const brdf::LobeTable& t, int width) {
  double worst = 0.0, mean = 0.0;
  int worst_k = 0;
  for (int k = 0; k < t.count; ++k) {
    const double e = t.out_of_band(k, t.lmax);
    mean += e;
    if (e > worst) {
      worst = e;
      worst_k = k;
    }
  }
  mean /= t.count;
  Json oob;
  oob["definition"] =
      "per texel and colour channel, e = 1 - sum_{l <= lmax} B_lm^2 / |g|^2 with "
      "g(w_i) = f(w_i, w_o) max(0, w_i . z) and |g|^2 its squared L2 norm over the sphere";
  oob["shading_bound"] =
      "|L_o - L_o(lmax)| <= |L| |g| sqrt(e) for any lighting L (Cauchy-Schwarz, L2 norms over "
      "the sphere)";
  oob["worst"] = worst;
  oob["worst_texel"] = Json::array({worst_k % width, worst_k / width});
  oob["mean"] = mean;
  return oob;
}

Json coefficients_json() {
  Json co;
  co["definition"] =
      "B_lm(w_o) = integral over the sphere of f(w_i, w_o) max(0, w_i . z) Y_lm(w_i) dw_i, "
      "w_i and w_o in the local frame";
  co["shading"] =
      "L_o(w_o) = sum_lm (D(R_world->local) L)_lm B_lm(w_o): L_lm the radiance coefficients of "
      "the environment in the world frame (shbake project), D(R) the SH rotation matrix of the "
      "rotation taking world directions to the local frame, w_o the view direction in the "
      "local frame";
  co["units"] =
      "f in 1/sr, so B_lm has the units of Y_lm (1/sqrt(sr)) times sr: L_o has the units of "
      "the radiance L";
  return co;
}

Json quadrature_json(const BrdfTextureDocument& doc, const brdf::LobeTable& t) {
  double max_est = 0.0;
  int unconverged = 0;
  for (int k = 0; k < t.count; ++k) {
    max_est = std::fmax(max_est, t.error_estimate[static_cast<std::size_t>(k)]);
    unconverged += t.converged[static_cast<std::size_t>(k)] ? 0 : 1;
  }
  Json q;
  q["method"] =
      "Gauss-Legendre product rules in polar coordinates about the lobe axis (or over the half "
      "vector), panels graded from the lobe width, orders raised 1.3x per level until two "
      "levels agree, over half the azimuths of a mirror-symmetric lobe, one lobe per distinct "
      "view elevation turned about the normal to each texel's azimuth (src/brdf/lobe_quadrature.h, "
      "src/brdf/sh_texture.h)";
  q["tolerance"] = doc.quadrature.tolerance;
  q["max_level"] = doc.quadrature.max_level;
  q["max_error_estimate"] = max_est;
  q["unconverged_texels"] = unconverged;
  q["points_per_texel"] = static_cast<double>(t.points) / t.count;
  return q;
}

}  // namespace

const WordTable<PixelType>& pixel_types() {
  static const WordTable<PixelType> table{{"float", PixelType::float32}, {"half", PixelType::half}};
  return table;
}

const WordTable<TextureForm>& texture_forms() {
  static const WordTable<TextureForm> table{{"paraboloid", TextureForm::paraboloid},
                                            {"isotropic", TextureForm::isotropic}};
  return table;
}

std::string path_relative_to(const std::string& target, const std::string& from) {
  namespace fs = std::filesystem;
  const fs::path t = fs::absolute(fs::path(target)).lexically_normal();
  const fs::path base = fs::absolute(fs::path(from)).lexically_normal().parent_path();
  const fs::path rel = t.lexically_relative(base);
  return rel.empty() ? t.filename().string() : rel.generic_string();
}

std::string format_brdf_sidecar(const BrdfTextureDocument& doc) {
  if (doc.material == nullptr || doc.table == nullptr ||
      doc.table->count != doc.width * doc.height) {
    throw Error(ErrorKind::internal, "format_brdf_sidecar: incomplete document");
  }
  const brdf::LobeTable& t = *doc.table;
  Json j;
  j["format"] = kBrdfTextureFormat;
  j["schema_version"] = kBrdfTextureSchemaVersion;
  j["form"] = word_of(texture_forms(), doc.form);
  j["texture"] = texture_json(doc);
  j["material"] = material_json(*doc.material);
  j["lmax"] = t.lmax;
  j["num_coeffs"] = sh::num_coeffs(t.lmax);
  j["stored_coeffs"] = doc.form == TextureForm::isotropic ? (t.lmax + 1) * (t.lmax + 2) / 2 : sh::num_coeffs(t.lmax);
  j["degree"] = degree_json(doc);
  j["out_of_band_energy"] = out_of_band_json(t, doc.width);
  j["convention"] = convention_block();
  j["coefficients"] = coefficients_json();
  j["map"] = map_block(doc.form);
  j["layers"] = layers_json(brdf_texture_layers(doc.form, t.lmax, t.channels), t.channels);
  j["quadrature"] = quadrature_json(doc, t);
  Json tool;
  tool["name"] = kToolName;
  tool["version"] = kToolVersion;
  j["tool"] = tool;
  return to_json_text(j);
}

}  // namespace shbake::io
