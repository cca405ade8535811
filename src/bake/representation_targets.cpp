// SPDX-License-Identifier: MIT
#include "bake/representation_targets.h"

#include <algorithm>

#include "core/error.h"
#include "io/files.h"
#include "sh/irradiance.h"

namespace shbake::bake {
namespace {

std::string window_of(const sh::RepresentationSpec& spec) {
  if (spec.nonnegative_fit) return "nonnegative-fit";
  return std::string(sh::window_name(spec.window));
}

}  // namespace

bool target_holds(const sh::RepresentationSpec& spec, targets::Target t) noexcept {
  if (t == targets::Target::native) return true;
  return spec.basis == sh::RepresentationBasis::sh && spec.lmax <= targets::target_info(t).max_lmax;
}

IrradianceBake representation_bake(const io::TargetRepresentation& which, targets::Target t) {
  const io::RepresentationsReport& report = *which.report;
  const io::MeasuredRepresentation& row = report.rows.at(which.index);
  const sh::RepresentationSpec& spec = row.representation.spec;
  if (!target_holds(spec, t)) {
    const targets::TargetInfo& info = targets::target_info(t);
    throw Error(ErrorKind::invalid_argument,
                row.name + " is not SH of degree <= " + std::to_string(info.max_lmax) + ", which is what " +
                    std::string(info.name) +
                    " loads; l1-hazel, zh3 and ambient-cube have no engine format (formats/targets.md): write the "
                    "representation file and its shader snippet instead");
  }
  const sh::ShCoeffs& e = row.representation.coeffs;
  const int lmax = std::max(e.lmax(), t == targets::Target::directx ? 1 : 0);
  const std::vector<double> a = sh::lambert_coefficients(e.lmax());
  IrradianceBake out;
  out.radiance = sh::ShCoeffs(lmax, e.channels());
  out.document.coeffs = sh::ShCoeffs(lmax, e.channels());
  for (int l = 0; l <= e.lmax(); ++l) {
    for (int i = l * l; i < (l + 1) * (l + 1); ++i) {
      for (int c = 0; c < e.channels(); ++c) {
        out.document.coeffs(i, c) = e(i, c);
        out.radiance(i, c) = e(i, c) / a[static_cast<std::size_t>(l)];
      }
    }
  }
  io::IrradianceDocument& doc = out.document;
  const io::CoeffDocument& map = report.map;
  doc.channels = map.channels;
  doc.axes = map.axes;
  doc.frame_rotation = map.frame_rotation;
  doc.rotations = map.rotations;
  doc.color_space = map.color_space;
  doc.source = map.source;
  doc.projection = map.projection;
  doc.window.name = window_of(spec);
  doc.window.applied = doc.window.name != "none";
  if (spec.sun) {
    doc.sun_extraction = report.sun_extraction;
    doc.lights = report.lights;
  }
  return out;
}

IrradianceOptions representation_options(const IrradianceBake& bake, const io::RepresentationsReport& report,
                                         const RepresentationTarget& target) {
  IrradianceOptions o;
  o.lmax = bake.radiance.lmax();
  o.axes = Axes::parse(report.map.axes);
  o.divide_by_pi = target.divide_by_pi;
  return o;
}

std::string representation_target_text(const io::TargetRepresentation& which, const RepresentationTarget& target) {
  const IrradianceBake bake = representation_bake(which, target.request.target);
  const IrradianceOptions options = representation_options(bake, *which.report, target);
  return io::format_target(engine_data(bake, options, target.request), bake.document, target_label(bake.document), which);
}

std::string representation_target_shader(const io::TargetRepresentation& which, const RepresentationTarget& target,
                                         io::ShaderLanguage language) {
  const IrradianceBake bake = representation_bake(which, target.request.target);
  return shader_text(bake, representation_options(bake, *which.report, target), target.request, language);
}

}  // namespace shbake::bake
