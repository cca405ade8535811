// SPDX-License-Identifier: MIT
#include "io/representation_json.h"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "io/files.h"
#include "io/json_text.h"
#include "io/records.h"
#include "io/representation_records.h"

namespace shbake::io {
namespace {

Json vec_json(Vec3 v, const std::string& what) { return finite_numbers({v.x, v.y, v.z}, what); }

const char* basis_name(sh::RepresentationBasis b) {
  switch (b) {
    case sh::RepresentationBasis::sh: return "sh";
    case sh::RepresentationBasis::l1_hazel: return "l1-hazel";
    case sh::RepresentationBasis::zh3: return "zh3";
    case sh::RepresentationBasis::zh3_hallucinated: return "zh3-hallucinated";
    case sh::RepresentationBasis::ambient_cube: return "ambient-cube";
  }
  return "";
}

const char* reconstruction(sh::RepresentationBasis b) {
  switch (b) {
    case sh::RepresentationBasis::sh: return "E(n) = sum_lm E_lm Y_lm(n)";
    case sh::RepresentationBasis::l1_hazel:
      return "e0 = E_00 Y_00, e1 = sqrt(3/(4 pi)) (E_11, E_1-1, E_10), r = min(|e1| / (2 e0), 1), "
             "q = (1 + n.e1/|e1|) / 2, p = 1 + 2 r, a = (1 - r) / (1 + r): E(n) = e0 (a + (1 - a) (p + 1) q^p) "
             "(Hazel, Geomerics); e0 + e1.n when e0 <= 0 or e1 = 0";
    case sh::RepresentationBasis::zh3:
    case sh::RepresentationBasis::zh3_hallucinated:
      return "E(n) = sum_{l<=1} E_lm Y_lm(n) + zonal sqrt(5/(16 pi)) (3 (axis.n)^2 - 1), axis = the unit luminance "
             "direction of the L1 terms (Roughton et al., ZH3)";
    case sh::RepresentationBasis::ambient_cube:
      return "E(n) = x^2 C[x >= 0 ? +X : -X] + y^2 C[y >= 0 ? +Y : -Y] + z^2 C[z >= 0 ? +Z : -Z] (Valve)";
  }
  return "";
}

Json error_json(const sh::RepresentationError& e) {
  Json j;
  j["max_relative"] = finite_numbers(e.max_relative, "max relative error");
  j["rms_relative"] = finite_numbers(e.rms_relative, "RMS relative error");
  j["max_over_peak"] = finite_numbers(e.max_over_peak, "max error over peak");
  j["minimum"] = finite_numbers(e.minimum, "minimum irradiance");
  j["peak"] = finite_numbers(e.peak, "peak irradiance");
  Json dirs = Json::array();
  for (Vec3 d : e.worst_direction) dirs.push_back(vec_json(d, "worst direction"));
  j["worst_direction"] = std::move(dirs);
  j["worst"] = finite_number(e.worst(), "worst error");
  return j;
}

Json measurement_json(const RepresentationsReport& r) {
  Json j;
  j["definition"] =
      "E(n) of the representation (lights included) against the brute-force irradiance E_ref(n) of the map's "
      "texels at the normals of a Gauss-Legendre x uniform grid; relative error |E - E_ref| / max(E_ref, "
      "relative_floor * peak); rms_relative weighted by solid angle; minimum: the lowest E at those normals";
  j["sample_rows"] = r.sample_rows;
  j["normals"] = r.normals;
  j["relative_floor"] = finite_number(r.relative_floor, "relative floor");
  Json ref;
  ref["columns"] = r.reference_columns;
  ref["rows"] = r.reference_rows;
  ref["bound_relative"] = finite_number(r.reference_bound, "reference bound");
  j["reference"] = std::move(ref);
  return j;
}

Json light_json(const LightRecord& l) {
  Json j;
  j["type"] = "distant";
  j["direction"] = vec_json(l.direction, "light direction");
  j["irradiance"] = rgb_json(l.irradiance, "light irradiance");
  j["solid_angle"] = finite_number(l.solid_angle, "light solid angle");
  j["flux_fraction"] = finite_number(l.flux_fraction, "light flux fraction");
  return j;
}

Json rgb_rows(const sh::ShCoeffs& c, const std::string& what) {
  Json rows = Json::array();
  for (int i = 0; i < c.size(); ++i) {
    std::vector<double> v;
    for (int ch = 0; ch < c.channels(); ++ch) v.push_back(c(i, ch));
    rows.push_back(finite_numbers(v, what));
  }
  return rows;
}

Json data_json(const sh::IrradianceRepresentation& rep) {
  Json j;
  const sh::RepresentationBasis b = rep.spec.basis;
  if (b != sh::RepresentationBasis::ambient_cube) {
    j["lmax"] = rep.coeffs.lmax();
    j["coefficients"] = rgb_rows(rep.coeffs, "coefficient");
  }
  if (b == sh::RepresentationBasis::zh3 || b == sh::RepresentationBasis::zh3_hallucinated) {
    Json z;
    z["axis"] = vec_json(rep.axis, "zonal axis");
    z["luminance_weights"] = finite_numbers(rep.luminance_weights, "luminance weights");
    z["zonal"] = finite_numbers(rep.zonal, "zonal coefficient");
    z["stored"] = b == sh::RepresentationBasis::zh3;
    z["definition"] = b == sh::RepresentationBasis::zh3
                          ? "zonal = A_2 sqrt(4 pi / 5) sum_m Y_2m(axis) L_2m, stored"
                          : "zonal = A_2 L_00 (0.08 rho + 0.6 rho^2), rho = |axis . (L_11, L_1-1, L_10)| / L_00, "
                            "computed from the L1 terms (not stored)";
    j["zh3"] = std::move(z);
  }
  if (b == sh::RepresentationBasis::ambient_cube) {
    Json colours = Json::array();
    for (int f = 0; f < sh::kCubeFaces; ++f) {
      std::vector<double> v;
      for (int c = 0; c < rep.channels; ++c) v.push_back(rep.cube.colour(f, c));
      colours.push_back(finite_numbers(v, "cube colour"));
    }
    j["ambient_cube"] = {{"faces", {"+X", "-X", "+Y", "-Y", "+Z", "-Z"}}, {"colours", std::move(colours)}};
  }
  if (!rep.rms_change.empty()) j["rms_change"] = finite_numbers(rep.rms_change, "RMS change");
  return j;
}

Json map_records(Json j, const RepresentationsReport& r) {
  const CoeffDocument& doc = r.map;
  j["color_space"] = color_space_json(doc.color_space);
  j["convention"] = convention_json(doc.axes, doc.frame_rotation);
  if (doc.source) j["source"] = source_json(*doc.source);
  if (doc.projection) j["projection"] = projection_json(*doc.projection);
  j["tool"] = tool_json();
  return j;
}

Json row_summary(const MeasuredRepresentation& m) {
  Json j;
  j["name"] = m.name;
  j["floats"] = m.representation.floats();
  j["floats_per_channel"] = finite_number(m.representation.floats() / static_cast<double>(m.representation.channels),
                                          "floats per channel");
  j["max_relative"] = finite_number(m.error.worst(), "max relative error");
  j["rms_relative"] = finite_number(m.error.worst_rms(), "RMS relative error");
  j["max_over_peak"] = finite_number(m.error.worst(sh::ErrorMetric::max_over_peak), "max error over peak");
  j["minimum"] = finite_number(*std::min_element(m.error.minimum.begin(), m.error.minimum.end()), "minimum");
  return j;
}

// The "error" record of a representation file: how it was measured, then the figures.
Json measured_json(const RepresentationsReport& report, const MeasuredRepresentation& m) {
  Json err = measurement_json(report);
  const Json measured = error_json(m.error);
  for (auto it = measured.begin(); it != measured.end(); ++it) err[it.key()] = it.value();
  return err;
}

Json choice_json(const RepresentationsReport& report, const MeasuredRepresentation& m, double budget,
                 sh::ErrorMetric metric) {
  Json c;
  c["budget"] = finite_number(budget, "budget");
  c["metric"] = std::string(sh::error_metric_name(metric)) + ": the largest " +
                (metric == sh::ErrorMetric::max_relative   ? "max_relative"
                 : metric == sh::ErrorMetric::rms_relative ? "rms_relative"
                                                           : "max_over_peak") +
                " over the channels";
  c["error"] = finite_number(m.error.worst(metric), "chosen error");
  c["rule"] = "the fewest floats among the candidates meeting the budget; ties to the smaller error";
  Json rows = Json::array();
  for (const auto& row : report.rows) rows.push_back(row_summary(row));
  c["candidates"] = std::move(rows);
  return c;
}

}  // namespace

std::string format_representation_json(const RepresentationsReport& report, std::size_t index,
                                       std::optional<double> budget, sh::ErrorMetric metric) {
  const MeasuredRepresentation& m = report.rows.at(index);
  const sh::IrradianceRepresentation& rep = m.representation;
  Json j;
  j["format"] = kRepresentationFormat;
  j["schema_version"] = kRepresentationSchemaVersion;
  j["representation"] = m.name;
  j["basis"] = basis_name(rep.spec.basis);
  j["quantity"] = "irradiance E (not E / pi), in the input's linear radiance units times steradians";
  j["channels"] = {"R", "G", "B"};
  j["floats"] = rep.floats();
  j["reconstruction"] = reconstruction(rep.spec.basis);
  Json data = data_json(rep);
  for (auto it = data.begin(); it != data.end(); ++it) j[it.key()] = it.value();
  Json lights = Json::array();
  if (rep.spec.sun) {
    for (const LightRecord& l : report.lights) lights.push_back(light_json(l));
  }
  j["lights"] = std::move(lights);
  j["error"] = measured_json(report, m);
  if (budget) j["choice"] = choice_json(report, m, *budget, metric);
  return to_json_text(map_records(std::move(j), report));
}

Json representation_summary_json(const RepresentationsReport& report, std::size_t index,
                                 std::optional<double> budget, sh::ErrorMetric metric) {
  const MeasuredRepresentation& m = report.rows.at(index);
  Json j;
  j["name"] = m.name;
  j["floats"] = m.representation.floats();
  j["error"] = measured_json(report, m);
  if (budget) j["choice"] = choice_json(report, m, *budget, metric);
  return j;
}

std::string format_representations_json(const RepresentationsReport& report) {
  Json j;
  j["format"] = kRepresentationsFormat;
  j["schema_version"] = kRepresentationSchemaVersion;
  j["error"] = measurement_json(report);
  Json rows = Json::array();
  for (const auto& m : report.rows) {
    Json row = row_summary(m);
    row["error"] = error_json(m.error);
    rows.push_back(std::move(row));
  }
  j["representations"] = std::move(rows);
  Json lights = Json::array();
  for (const LightRecord& l : report.lights) lights.push_back(light_json(l));
  j["lights"] = std::move(lights);
  j["notes"] = report.notes;
  return to_json_text(map_records(std::move(j), report));
}

std::string format_representations_text(const RepresentationsReport& report) {
  std::ostringstream out;
  char line[160];
  std::snprintf(line, sizeof line, "%-22s %10s %12s %12s %12s\n", "representation", "floats/ch", "max rel", "rms rel",
                "min E");
  out << line;
  for (const auto& m : report.rows) {
    const double fpc = m.representation.floats() / static_cast<double>(m.representation.channels);
    const double low = *std::min_element(m.error.minimum.begin(), m.error.minimum.end());
    std::snprintf(line, sizeof line, "%-22s %10.4g %12.4g %12.4g %12.4g\n", m.name.c_str(), fpc, m.error.worst(),
                  m.error.worst_rms(), low);
    out << line;
  }
  return out.str();
}

}  // namespace shbake::io
