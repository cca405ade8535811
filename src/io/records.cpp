// SPDX-License-Identifier: MIT
#include "io/records.h"

#include <cmath>

#include "core/axes.h"
#include "core/error.h"
#include "core/version.h"

namespace shbake::io {

Json convention_json(const std::string& axes) {
  const Axes a = Axes::parse(axes);
  Json frame;
  frame["base"] = "openexr-envmap";
  frame["base_description"] =
      "right-handed, +Y up; lat-long image centre = +Z; moving right in a lat-long image "
      "turns towards -X (OpenEXR ImfEnvmap)";
  frame["axes"] = a.to_string();
  frame["handedness"] = a.determinant() > 0 ? "right" : "left";
  Json c;
  c["basis"] = "real spherical harmonics";
  c["normalization"] = "orthonormal";
  c["condon_shortley_phase"] = false;
  c["index"] = "l*(l+1)+m";
  c["polar_axis"] = "+z";
  c["azimuth"] = "atan2(y, x)";
  c["frame"] = frame;
  return c;
}

Json color_space_json(const ColorSpaceRecord& cs) {
  Json j;
  j["working"] = cs.working;
  j["input"] = cs.input;
  j["input_source"] = cs.input_source;
  j["conversion"] = cs.conversion;
  return j;
}

Json source_json(const SourceRecord& s) {
  Json src;
  src["path"] = portable_path(s.path);
  src["sha256"] = s.sha256;
  src["width"] = s.width;
  src["height"] = s.height;
  src["subimage"] = s.subimage;
  src["layout"] = s.layout;
  src["layout_source"] = s.layout_source;
  src["channels"] = s.channels;
  return src;
}

Json projection_json(const ProjectionRecord& p) {
  Json pr;
  pr["quadrature"] = "texel centres, exact texel solid angles, double accumulation";
  pr["texels"] = p.texels;
  pr["solid_angle_sum"] = p.solid_angle_sum;
  pr["negative_values"] = p.negative_values;
  pr["negative_policy"] = p.negative_policy;
  pr["nonfinite_values"] = p.nonfinite_values;
  pr["nonfinite_policy"] = p.nonfinite_policy;
  return pr;
}

Json tool_json() {
  Json tool;
  tool["name"] = kToolName;
  tool["version"] = kToolVersion;
  return tool;
}

Json finite_number(double v, const std::string& what) {
  if (!std::isfinite(v)) throw Error(ErrorKind::internal, "JSON output: " + what + " is not finite");
  return Json(v);
}

}  // namespace shbake::io
