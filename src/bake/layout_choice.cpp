// SPDX-License-Identifier: MIT
#include "bake/layout_choice.h"

#include <array>
#include <numeric>

#include "core/error.h"
#include "envmap/latlong.h"
#include "envmap/probe.h"

namespace shbake::bake {
namespace {

using envmap::CubeArrangement;

// The layouts --layout auto may pick from the shape alone, in the order errors list them.
constexpr std::array<LayoutChoice, 7> kShapeLayouts{
    LayoutChoice::latlong, LayoutChoice::cross_h, LayoutChoice::cross_v, LayoutChoice::strip_h,
    LayoutChoice::strip_v, LayoutChoice::angular, LayoutChoice::mirrorball};

constexpr std::string_view kShapeList =
    "latlong 2:1, cross-h 4:3, cross-v 3:4, strip-h 6:1, strip-v 1:6, angular or "
    "mirrorball 1:1";

CubeArrangement arrangement(LayoutChoice c) {
  switch (c) {
    case LayoutChoice::cross_h: return CubeArrangement::cross_h;
    case LayoutChoice::cross_v: return CubeArrangement::cross_v;
    case LayoutChoice::strip_h: return CubeArrangement::strip_h;
    case LayoutChoice::faces: return CubeArrangement::faces;
    case LayoutChoice::strip_v:
    case LayoutChoice::automatic:
    case LayoutChoice::latlong:
    case LayoutChoice::angular:
    case LayoutChoice::mirrorball: break;
  }
  return CubeArrangement::strip_v;
}

// The shape a layout needs, for error messages.
std::string shape_of(LayoutChoice c) {
  switch (c) {
    case LayoutChoice::latlong: return "2:1";
    case LayoutChoice::cross_h: return "4:3 with square faces (4n x 3n)";
    case LayoutChoice::cross_v: return "3:4 with square faces (3n x 4n)";
    case LayoutChoice::strip_h: return "6:1 with square faces (6n x n)";
    case LayoutChoice::strip_v: return "1:6 with square faces (n x 6n)";
    case LayoutChoice::faces: return "square face images (n x n)";
    case LayoutChoice::angular:
    case LayoutChoice::mirrorball: return "square (n x n)";
    case LayoutChoice::automatic: break;
  }
  return "";
}

// Whether a w x h image has the shape of layout c (lat-long: exactly 2:1).
bool fits(LayoutChoice c, int w, int h) {
  switch (c) {
    case LayoutChoice::latlong: return w == 2 * h;
    case LayoutChoice::angular:
    case LayoutChoice::mirrorball: return w == h;
    case LayoutChoice::faces: return w == h;
    case LayoutChoice::automatic: return false;
    case LayoutChoice::cross_h:
    case LayoutChoice::cross_v:
    case LayoutChoice::strip_h:
    case LayoutChoice::strip_v: break;
  }
  return envmap::CubeLayout::face_size_for(arrangement(c), w, h) > 0;
}

std::string ratio(int w, int h) {
  const int g = std::gcd(w, h);
  return std::to_string(w / g) + ":" + std::to_string(h / g);
}

ChosenLayout make(LayoutChoice c, const LayoutRequest& request, const io::ImageHeader& h) {
  ChosenLayout out;
  switch (c) {
    case LayoutChoice::latlong:
      out.layout = std::make_unique<envmap::LatLongLayout>(h.width, h.height);
      break;
    case LayoutChoice::angular:
      out.layout = std::make_unique<envmap::ProbeLayout>(envmap::ProbeKind::angular, h.width);
      break;
    case LayoutChoice::mirrorball:
      out.layout = std::make_unique<envmap::ProbeLayout>(envmap::ProbeKind::mirrorball, h.width);
      break;
    case LayoutChoice::faces:
      out.layout = std::make_unique<envmap::CubeLayout>(CubeArrangement::faces, h.width,
                                                        request.cube_convention);
      break;
    case LayoutChoice::automatic:
      throw Error(ErrorKind::internal, "choose_layout: no layout chosen");
    case LayoutChoice::cross_h:
    case LayoutChoice::cross_v:
    case LayoutChoice::strip_h:
    case LayoutChoice::strip_v: {
      const CubeArrangement a = arrangement(c);
      out.layout = std::make_unique<envmap::CubeLayout>(
          a, envmap::CubeLayout::face_size_for(a, h.width, h.height), request.cube_convention);
    }
  }
  if (c == LayoutChoice::strip_h || c == LayoutChoice::strip_v || c == LayoutChoice::faces) {
    out.cube_convention = std::string(envmap::convention_name(request.cube_convention));
  }
  return out;
}

}  // namespace

const WordTable<LayoutChoice>& layout_names() {
  static const WordTable<LayoutChoice> table{
      {"auto", LayoutChoice::automatic}, {"latlong", LayoutChoice::latlong}, {"cross-h", LayoutChoice::cross_h},
      {"cross-v", LayoutChoice::cross_v}, {"strip-h", LayoutChoice::strip_h}, {"strip-v", LayoutChoice::strip_v},
      {"faces", LayoutChoice::faces},    {"angular", LayoutChoice::angular}, {"mirrorball", LayoutChoice::mirrorball}};
  return table;
}

std::string_view layout_name(LayoutChoice choice) noexcept { return word_of(layout_names(), choice); }

namespace {

// What the three ways of choosing a layout are told about the image.
struct LayoutContext {
  const std::string& path;
  const LayoutRequest& request;
  const io::ImageHeader& h;
  std::vector<std::string>& warnings;
  std::string size;       // "WxH"
  std::string stage;      // "PATH: choosing the layout: "
  std::string attribute;  // the layout the EXR envmap attribute names, if any
};

// The layout --layout (or six files) asks for.
ChosenLayout as_given(const LayoutContext& x, LayoutChoice wanted) {
  const io::ImageHeader& h = x.h;
  if (!fits(wanted, h.width, h.height)) {
    if (wanted == LayoutChoice::latlong) {
      x.warnings.push_back(x.path + ": lat-long map is " + x.size +
                           ", not 2:1; texels are not square in angle");
    } else {
      throw Error(ErrorKind::invalid_input,
                  x.stage + "a " + x.size + " image is not a " + std::string(layout_name(wanted)) +
                      " layout, which needs " + shape_of(wanted));
    }
  }
  if (!x.request.six_files && !x.attribute.empty() && x.attribute != layout_name(wanted)) {
    x.warnings.push_back(x.path + ": the EXR envmap attribute says " + x.attribute + "; using " +
                         std::string(layout_name(wanted)) + " as --layout asks");
  }
  ChosenLayout out = make(wanted, x.request, h);
  out.source = x.request.six_files && x.request.choice == LayoutChoice::automatic ? "input files"
                                                                                   : "flag";
  out.reason = out.source == "flag" ? "given by --layout" : "six face files";
  return out;
}

// The layout the EXR envmap attribute names.
ChosenLayout by_attribute(const LayoutContext& x) {
  const io::ImageHeader& h = x.h;
  const LayoutChoice c = x.attribute == "latlong" ? LayoutChoice::latlong : LayoutChoice::strip_v;
  if (c == LayoutChoice::strip_v && !fits(c, h.width, h.height)) {
    throw Error(ErrorKind::invalid_input,
                x.stage + "the EXR envmap attribute says cube, but a " + x.size +
                    " image is not an OpenEXR cube (" + shape_of(c) + ")");
  }
  if (c == LayoutChoice::latlong && !fits(c, h.width, h.height)) {
    x.warnings.push_back(x.path + ": lat-long map is " + x.size +
                         ", not 2:1; texels are not square in angle");
  }
  ChosenLayout out = make(c, x.request, h);
  out.source = "envmap attribute";
  out.reason = "EXR envmap attribute '" + h.texture_format + "'";
  return out;
}

// The one layout whose shape the image has.
ChosenLayout by_shape(const LayoutContext& x) {
  const io::ImageHeader& h = x.h;
  std::vector<LayoutChoice> candidates;
  for (const LayoutChoice c : kShapeLayouts) {
    if (fits(c, h.width, h.height)) candidates.push_back(c);
  }
  if (candidates.size() == 1) {
    ChosenLayout out = make(candidates.front(), x.request, h);
    out.source = "aspect ratio";
    out.reason = "aspect ratio " + ratio(h.width, h.height);
    return out;
  }
  if (candidates.empty()) {
    throw Error(ErrorKind::invalid_input,
                x.stage + "cannot tell the layout of a " + x.size + " image: no layout has a " +
                    ratio(h.width, h.height) + " shape (" + std::string(kShapeList) +
                    "); give --layout");
  }
  std::string list;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    if (i) list += i + 1 == candidates.size() ? " or " : ", ";
    list += layout_name(candidates[i]);
  }
  throw Error(ErrorKind::invalid_input, x.stage + "cannot tell the layout of a " + x.size +
                                            " image: its shape fits " + list +
                                            "; give --layout " + list);
}

}  // namespace

ChosenLayout choose_layout(const std::string& path, const LayoutRequest& request,
                           const io::ImageHeader& h, std::vector<std::string>& warnings) {
  LayoutContext x{path, request, h, warnings, std::to_string(h.width) + "x" + std::to_string(h.height),
                  path + ": choosing the layout: ", ""};
  if (request.six_files && request.choice != LayoutChoice::automatic &&
      request.choice != LayoutChoice::faces) {
    throw Error(ErrorKind::invalid_argument,
                x.stage + "six input files need --layout faces (or auto), not --layout " +
                    std::string(layout_name(request.choice)));
  }
  const LayoutChoice wanted = request.six_files ? LayoutChoice::faces : request.choice;
  if (h.texture_format == "LatLong Environment") x.attribute = "latlong";
  if (h.texture_format == "CubeFace Environment") x.attribute = "strip-v";
  if (x.attribute.empty() && !h.texture_format.empty() && h.texture_format != "Plain Texture") {
    warnings.push_back(path + ": textureformat '" + h.texture_format +
                       "' is not an environment layout; ignored");
  }
  if (wanted != LayoutChoice::automatic) return as_given(x, wanted);
  if (!x.attribute.empty()) return by_attribute(x);
  return by_shape(x);
}

std::vector<std::string> expand_face_pattern(const std::string& pattern) {
  static constexpr std::string_view kToken = "{face}";
  const auto at = pattern.find(kToken);
  if (at == std::string::npos) return {};
  std::vector<std::string> out;
  for (const char* face : {"px", "nx", "py", "ny", "pz", "nz"}) {
    std::string p = pattern;
    for (auto pos = p.find(kToken); pos != std::string::npos; pos = p.find(kToken, pos)) {
      p.replace(pos, kToken.size(), face);
      pos += 2;
    }
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace shbake::bake
