// SPDX-License-Identifier: MIT
#include "bake/brdf_texture.h"

#include <cmath>
#include <memory>
#include <string>
#include <variant>

#include "core/constants.h"
#include "core/error.h"
#include "io/files.h"
#include "io/merl_file.h"

namespace shbake::bake {
namespace {

constexpr int kMaxTextureLmax = 64;

void require(bool ok, const std::string& message) {
  if (!ok) throw Error(ErrorKind::invalid_argument, message);
}

}  // namespace

double default_tolerance(brdf::ModelKind model) noexcept {
  return model == brdf::ModelKind::measured ? 1e-4 : brdf::QuadratureOptions{}.tolerance;
}

brdf::Material make_material(const MaterialSpec& s) {
  switch (s.model) {
    case brdf::ModelKind::lambert: return brdf::Material(brdf::LambertParams{s.albedo});
    case brdf::ModelKind::phong: return brdf::Material(brdf::PhongParams{s.exponent, s.albedo});
    case brdf::ModelKind::blinn_phong:
      return brdf::Material(brdf::BlinnPhongParams{s.exponent, s.albedo});
    case brdf::ModelKind::ggx: {
      const double alpha = s.roughness ? brdf::ggx_alpha_from_roughness(*s.roughness) : s.alpha;
      if (s.roughness) brdf::check_range(brdf::ModelKind::ggx, brdf::Parameter::roughness, *s.roughness);
      return brdf::Material(brdf::GgxParams{alpha, s.f0});
    }
    case brdf::ModelKind::oren_nayar:
      return brdf::Material(brdf::OrenNayarParams{s.sigma, s.albedo});
    case brdf::ModelKind::measured: {
      brdf::MeasuredParams p;
      p.table = std::make_shared<const brdf::MerlTable>(io::read_merl(s.merl_path));
      p.lookup = s.merl_lookup;
      p.source = s.merl_path;
      p.sha256 = io::sha256_file(s.merl_path);
      return brdf::Material(std::move(p));
    }
  }
  throw Error(ErrorKind::internal, "make_material: unknown model");
}

namespace {

// The material as the sidecar records it: a measured table's source relative to the
// sidecar's folder, where readers of the sidecar (preview --material) look for it.
brdf::Material recorded_material(const brdf::Material& material, const std::string& sidecar) {
  const auto* measured = std::get_if<brdf::MeasuredParams>(&material.params());
  if (measured == nullptr) return material;
  brdf::MeasuredParams p = *measured;
  p.source = io::path_relative_to(measured->source, sidecar);
  return brdf::Material(std::move(p));
}

void check_job(const BrdfTextureJob& job) {
  if (job.form == io::TextureForm::isotropic) {
    require(job.resolution >= 2 && job.resolution <= 65536,
            "isotropic table size " + std::to_string(job.resolution) +
                " is out of range (expected 2..65536)");
  } else {
    require(job.resolution >= 1 && job.resolution <= 4096,
            "paraboloid resolution " + std::to_string(job.resolution) +
                " is out of range (expected 1..4096)");
  }
  require(job.max_lmax >= 0 && job.max_lmax <= kMaxTextureLmax,
          "max lmax " + std::to_string(job.max_lmax) + " is out of range (expected 0..64)");
  if (job.lmax) {
    require(*job.lmax >= 0 && *job.lmax <= kMaxTextureLmax,
            "lmax " + std::to_string(*job.lmax) + " is out of range (expected 0..64)");
  }
}

// The smallest w_o.z of the texels job.max_error_angle covers.
double min_view_z(const BrdfTextureJob& job) {
  return std::cos(job.max_error_angle * kPi / 180.0) - 1e-12;
}

// A choice that missed its bound examined only the most grazing samples: the bake at its
// lmax gives every texel's e(l) for l <= lmax, so the record becomes exact over the texels
// within the angle.
void complete_unmet_choice(brdf::DegreeChoice& choice, const brdf::LobeTable& table,
                           const BrdfTextureJob& job) {
  const std::vector<Vec3> dirs = job.form == io::TextureForm::isotropic
                                     ? brdf::isotropic_directions(job.resolution)
                                     : brdf::paraboloid_directions(job.resolution);
  const double min_z = min_view_z(job);
  choice.worst_by_lmax.assign(static_cast<std::size_t>(table.lmax) + 1, 0.0);
  choice.out_of_band = 0.0;
  for (int k = 0; k < table.count; ++k) {
    const Vec3 d = dirs[static_cast<std::size_t>(k)];
    if (d.z < min_z) continue;
    for (int l = 0; l <= table.lmax; ++l) {
      double& w = choice.worst_by_lmax[static_cast<std::size_t>(l)];
      w = std::fmax(w, table.out_of_band(k, l));
    }
    const double e = table.out_of_band(k, table.lmax);
    if (e > choice.out_of_band) {
      choice.out_of_band = e;
      choice.worst_wo = d;
    }
  }
}

}  // namespace

brdf::DegreeChoice choose_texture_lmax(const brdf::Material& material, const BrdfTextureJob& job) {
  check_job(job);
  require(job.max_error_angle > 0.0 && job.max_error_angle <= 90.0,
          "max error angle " + std::to_string(job.max_error_angle) +
              " is out of range (expected (0, 90] degrees)");
  const std::vector<Vec3> all = job.form == io::TextureForm::isotropic
                                    ? brdf::isotropic_directions(job.resolution)
                                    : brdf::paraboloid_radial_directions(job.resolution);
  std::vector<Vec3> samples;
  const double min_z = min_view_z(job);
  for (const Vec3 d : all) {
    if (d.z >= min_z) samples.push_back(d);
  }
  require(!samples.empty(), "no texel lies within --max-error-angle " +
                                std::to_string(job.max_error_angle) + " of the normal");
  const brdf::DegreeOptions d{job.max_error, job.max_lmax, job.unreachable, job.quadrature, job.exec};
  return brdf::choose_lmax(material, samples, d);
}

BrdfTextureResult bake_brdf_texture(const brdf::Material& material, const BrdfTextureJob& job) {
  check_job(job);
  const bool iso = job.form == io::TextureForm::isotropic;
  BrdfTextureResult result;
  io::DegreeRecord degree;
  degree.max_lmax = job.max_lmax;
  if (job.lmax) {
    result.lmax = *job.lmax;
    degree.source = "lmax";
  } else {
    result.choice = job.choice ? *job.choice : choose_texture_lmax(material, job);
    result.lmax = result.choice->lmax;
    degree.source = "max-error";
    degree.max_error = job.max_error;
    degree.max_error_angle = job.max_error_angle;
  }

  const brdf::BakeOptions bake{result.lmax, job.quadrature, job.exec};
  const brdf::LobeTable table = iso ? brdf::bake_isotropic(material, job.resolution, bake)
                                    : brdf::bake_paraboloid(material, job.resolution, bake);
  if (result.choice) {
    if (!result.choice->met) complete_unmet_choice(*result.choice, table, job);
    degree.worst_by_lmax = result.choice->worst_by_lmax;
  }
  for (int k = 0; k < table.count; ++k) {
    result.worst_out_of_band = std::fmax(result.worst_out_of_band, table.out_of_band(k, table.lmax));
    result.max_error_estimate =
        std::fmax(result.max_error_estimate, table.error_estimate[static_cast<std::size_t>(k)]);
    result.unconverged += table.converged[static_cast<std::size_t>(k)] ? 0 : 1;
  }

  const brdf::Material recorded = recorded_material(material, job.sidecar);
  io::BrdfTextureDocument doc;
  doc.form = job.form;
  doc.width = job.resolution;
  doc.height = iso ? 1 : job.resolution;
  doc.pixel_type = job.pixel_type;
  doc.texture_file = io::path_relative_to(job.output, job.sidecar);
  if (!job.ktx2_output.empty()) doc.ktx2_file = io::path_relative_to(job.ktx2_output, job.sidecar);
  doc.material = &recorded;
  doc.table = &table;
  doc.degree = degree;
  doc.quadrature = job.quadrature;
  result.files = io::encode_brdf_texture({job.output, job.ktx2_output, job.sidecar}, doc, job.exec.cancel);
  return result;
}

}  // namespace shbake::bake
