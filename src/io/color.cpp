// SPDX-License-Identifier: MIT
#include "io/color.h"

#include <OpenColorIO/OpenColorIO.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <system_error>
#include <vector>

#include "core/error.h"
#include "core/text.h"
#include "io/color_ocio.h"
#include "io/files.h"
#include "io/rgbe_header.h"

namespace shbake::io {
namespace {

constexpr const char* kBuiltinLabel = "built-in";
constexpr const char* kSourceFlag = "flag";
constexpr const char* kSourceMetadata = "oiio:ColorSpace metadata";
constexpr const char* kSourceChromaticities = "chromaticities attribute";
constexpr const char* kSourceDefault = "format default";
constexpr const char* kSourcePrimariesLine = "PRIMARIES header line";  // ImageHeader's

// A composed matrix closer than this to the identity is the identity: applying it would
// change no float value by more than rounding (float resolution is 6e-8).
constexpr double kIdentityTolerance = 1e-12;
// Lists of known spaces in messages stop after this many names.
constexpr std::size_t kMaxListed = 40;

// ---------------------------------------------------------------------------------------
// Names.

// OpenImageIO's names that only say "linear, primaries not stated".
bool is_generic_linear(const std::string& name) { return name == "Linear" || name == "linear"; }

// "Gamma2.2" (OIIO <= 2.4) or "g22_rec709" (OIIO 2.5): a pure power function on Rec.709
// primaries. Returns the exponent, or nullopt.
std::optional<double> power_law_gamma(const std::string& name) {
  auto is_digit = [](char c) { return c >= '0' && c <= '9'; };
  std::string number;
  if (name.size() > 5 && (name.compare(0, 5, "Gamma") == 0 || name.compare(0, 5, "gamma") == 0)) {
    number = name.substr(5);  // digits, optionally '.' and more digits
    const auto dot = number.find('.');
    auto digits = [&](const std::string& s) {
      return !s.empty() && std::all_of(s.begin(), s.end(), is_digit);
    };
    if (!digits(number.substr(0, dot)) ||
        (dot != std::string::npos && !digits(number.substr(dot + 1)))) {
      return std::nullopt;
    }
  } else if (name.size() == 10 && name[0] == 'g' && is_digit(name[1]) && is_digit(name[2]) &&
             name.compare(3, 7, "_rec709") == 0) {
    number = std::string{name[1], '.', name[2]};
  } else {
    return std::nullopt;
  }
  double g = 0;
  const auto res = std::from_chars(number.data(), number.data() + number.size(), g);
  if (res.ec != std::errc() || !(g >= 0.1 && g <= 10)) return std::nullopt;
  return g;
}

std::string format_gamma(double g) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, g);
  return std::string(buf, res.ptr);
}

std::string name_list(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size() && i < kMaxListed; ++i) s += (i ? ", " : "") + names[i];
  if (names.size() > kMaxListed) {
    s += ", ... (" + std::to_string(names.size() - kMaxListed) + " more)";
  }
  return s;
}

// Float attribute values back to the decimals they were written from: the shortest
// decimal that reads back to the same float (0.64f -> 0.64, not 0.63999998569).
double shortest_double(float f) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, f);
  double d = 0;
  std::from_chars(buf, res.ptr, d);
  return d;
}

// "red (0.64, 0.33), green (...), blue (...), white (...)" for messages.
std::string primaries_text(const Primaries& p) {
  const auto xy = [](Chromaticity c) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "(%.4g, %.4g)", c.x, c.y);
    return std::string(buf);
  };
  return "red " + xy(p.red) + ", green " + xy(p.green) + ", blue " + xy(p.blue) + ", white " +
         xy(p.white);
}

bool readable_file(const std::string& path, std::string& why) {
  why = input_file_problem(path);
  return why.empty();
}

std::string one_line(const std::string& text) {
  std::string s = text;
  std::replace(s.begin(), s.end(), '\n', ' ');
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

// What the input is, before the processor is built.
struct InputSpace {
  std::string name;    // recorded name: canonical config name, "gamma2.2_rec709", ...
  std::string source;  // kSource*
  // Dynamic spaces: transform from file values to `anchor`, a colour space of the config.
  OCIO::ConstTransformRcPtr to_anchor;
  std::string anchor;
  std::optional<Primaries> chromaticities;
};

// Composes the processor's transforms into one matrix when all of them are 3x3 linear
// matrix transforms (no offset, alpha untouched). Returns false otherwise.
bool compose_matrix(const OCIO::ConstGroupTransformRcPtr& group, Mat3& out) {
  Mat3 total = Mat3::identity();
  for (int i = 0; i < group->getNumTransforms(); ++i) {
    auto mt = OCIO::DynamicPtrCast<const OCIO::MatrixTransform>(group->getTransform(i));
    if (!mt) return false;
    double m[16], offset[4];
    mt->getMatrix(m);
    mt->getOffset(offset);
    if (offset[0] != 0 || offset[1] != 0 || offset[2] != 0 || m[3] != 0 || m[7] != 0 ||
        m[11] != 0 || m[12] != 0 || m[13] != 0 || m[14] != 0) {
      return false;
    }
    Mat3 step = Mat3::from_rows({m[0], m[1], m[2]}, {m[4], m[5], m[6]}, {m[8], m[9], m[10]});
    if (mt->getDirection() == OCIO::TRANSFORM_DIR_INVERSE) step = inverse(step);
    total = step * total;
  }
  out = total;
  return true;
}

bool near_identity(const Mat3& m) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      if (std::fabs(m(i, j) - (i == j ? 1.0 : 0.0)) > kIdentityTolerance) return false;
    }
  }
  return true;
}

// OpenColorIO's text of each of the processor's transforms, for the record.
std::vector<std::string> transform_texts(const OCIO::ConstGroupTransformRcPtr& steps) {
  std::vector<std::string> out;
  for (int i = 0; i < steps->getNumTransforms(); ++i) {
    std::ostringstream text;
    text << *steps->getTransform(i);
    out.push_back(text.str());
  }
  return out;
}

}  // namespace

struct ColorContext::Impl {
  OCIO::ConstConfigRcPtr config;
  std::string config_label;   // "built-in" or the file as given
  std::string config_source;  // "built-in", "--ocio-config", "$OCIO"
  std::string working;        // canonical
  std::optional<InputSpace> flagged;

  std::string where() const {
    return config_source == kBuiltinLabel ? std::string("the built-in config")
                                          : "the OCIO config " + config_label;
  }
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    const int n = config->getNumColorSpaces(OCIO::SEARCH_REFERENCE_SPACE_ALL, OCIO::COLORSPACE_ALL);
    for (int i = 0; i < n; ++i) {
      out.emplace_back(config->getColorSpaceNameByIndex(OCIO::SEARCH_REFERENCE_SPACE_ALL,
                                                        OCIO::COLORSPACE_ALL, i));
    }
    return out;
  }
  std::string known() const {
    return "known: " + name_list(names()) + "; aliases and roles are accepted";
  }

  OCIO::ConstColorSpaceRcPtr find(const std::string& name) const {
    return name.empty() ? nullptr : config->getColorSpace(name.c_str());
  }

  // A named space or a power-law name; nullopt when the config does not know it.
  std::optional<InputSpace> lookup(const std::string& name, const char* source) const {
    if (const auto cs = find(name)) return InputSpace{cs->getName(), source, nullptr, {}, {}};
    if (const auto g = power_law_gamma(name)) {
      auto decode = OCIO::ExponentTransform::Create();
      const double e[4] = {*g, *g, *g, 1.0};
      decode->setValue(e);
      decode->setNegativeStyle(OCIO::NEGATIVE_MIRROR);
      return InputSpace{"gamma" + format_gamma(*g) + "_rec709", source, decode,
                        kDefaultWorkingSpace, {}};
    }
    return std::nullopt;
  }

  InputSpace from_chromaticities(const FileColor& file, const std::string& path) const {
    const Primaries& p = *file.chromaticities;
    const std::string& source = file.chromaticities_source;
    // Standard primaries: use the named space when the config has it.
    const std::pair<const char*, Primaries> known_sets[] = {
        {"lin_rec709", primaries::kRec709}, {"lin_rec2020", primaries::kRec2020},
        {"lin_p3d65", primaries::kP3D65},   {"ACEScg", primaries::kAp1},
        {"ACES2065-1", primaries::kAp0}};
    for (const auto& [name, set] : known_sets) {
      if (same_primaries(p, set, file.chromaticities_tolerance)) {
        if (const auto cs = find(name)) return InputSpace{cs->getName(), source, nullptr, {}, p};
      }
    }
    if (const std::string problem = primaries_problem(p); !problem.empty()) {
      throw Error(ErrorKind::invalid_input, path + ": reading the " + source + ": " + problem +
                                                "; give --input-colorspace");
    }
    if (!find(OCIO::ROLE_INTERCHANGE_SCENE)) {
      throw Error(ErrorKind::unsupported,
                  path + ": choosing the input colour space: the " + source +
                      " needs an aces_interchange role, which " + where() +
                      " does not define; give --input-colorspace");
    }
    // File RGB -> XYZ (file white) -> Bradford to the ACES white -> AP0.
    const Mat3 to_ap0 = rgb_conversion(p, primaries::kAp0);
    const char* name = source == kSourceChromaticities ? "exr_chromaticities" : "hdr_primaries";
    return InputSpace{name, source, color_ocio::matrix_transform(to_ap0), OCIO::ROLE_INTERCHANGE_SCENE, p};
  }

  // The input space of `file` (io/color.h, "Input space"); `note` gets what the user should
  // be told about the choice (ColorConversion::note).
  InputSpace input_space(const FileColor& file, const std::string& path, std::string& note) const;
  // The processor from `in` to the working space.
  OCIO::ConstProcessorRcPtr processor_for(const InputSpace& in, const std::string& path) const;
};

ColorContext::ColorContext(const ColorOptions& options) : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  const std::string file = config_file_in_use(options);
  if (file.empty()) {
    s.config = color_ocio::build_builtin_config();
    s.config_label = kBuiltinLabel;
    s.config_source = kBuiltinLabel;
  } else {
    s.config_label = file;
    s.config_source = !options.config_file.empty() ? "--ocio-config" : "$OCIO";
    std::string why;
    if (!readable_file(file, why)) {
      throw Error(ErrorKind::io,
                  file + ": reading the OCIO config (" + s.config_source + "): " + why);
    }
    try {
      s.config = OCIO::Config::CreateFromFile(file.c_str());
      s.config->validate();
    } catch (const OCIO::Exception& e) {
      throw Error(ErrorKind::invalid_input, file + ": reading the OCIO config (" +
                                                s.config_source + "): " + one_line(e.what()));
    }
  }

  const std::string working =
      options.working_space.empty() ? std::string(kDefaultWorkingSpace) : options.working_space;
  const auto cs = s.find(working);
  if (!cs) {
    throw Error(ErrorKind::invalid_argument,
                "--working-colorspace '" + working + "': no such colour space in " + s.where() +
                    " (" + s.known() + ")");
  }
  const std::string encoding = cs->getEncoding();
  if (cs->isData() || (!encoding.empty() && encoding != "scene-linear")) {
    throw Error(ErrorKind::invalid_argument,
                "--working-colorspace '" + working + "': the working space must be scene-linear "
                "light, but " + cs->getName() + " is " +
                    (cs->isData() ? std::string("data") : "encoded '" + encoding + "'") +
                    " (use --input-colorspace raw to skip colour management)");
  }
  s.working = cs->getName();

  if (!options.input_space.empty()) {
    s.flagged = s.lookup(options.input_space, kSourceFlag);
    if (!s.flagged) {
      throw Error(ErrorKind::invalid_argument,
                  "--input-colorspace '" + options.input_space + "': no such colour space in " +
                      s.where() + " (" + s.known() + ", and GammaX.Y)");
    }
  }
}

ColorContext::~ColorContext() = default;

std::vector<std::string> ColorContext::color_space_names() const { return impl_->names(); }
const std::string& ColorContext::working_space() const noexcept { return impl_->working; }

InputSpace ColorContext::Impl::input_space(const FileColor& file, const std::string& path,
                                          std::string& note) const {
  InputSpace in;
  if (flagged) {
    in = *flagged;
  } else if (!file.metadata.empty() && !is_generic_linear(file.metadata)) {
    const auto found = lookup(file.metadata, kSourceMetadata);
    if (!found) {
      throw Error(ErrorKind::unsupported,
                  path + ": choosing the input colour space: the file's oiio:ColorSpace '" +
                      printable(file.metadata) + "' is not a colour space of " + where() + " (" +
                      known() + "); give --input-colorspace");
    }
    in = *found;
    // A power law is defined on Rec.709 primaries: other stated primaries are not ignored.
    if (in.to_anchor && file.chromaticities &&
        !same_primaries(*file.chromaticities, primaries::kRec709, file.chromaticities_tolerance)) {
      throw Error(ErrorKind::unsupported,
                  path + ": choosing the input colour space: the file's " + printable(file.metadata) +
                      " is a power law on Rec.709 primaries, but its " + file.chromaticities_source +
                      " states " + primaries_text(*file.chromaticities) +
                      "; give --input-colorspace");
    }
  } else if (file.chromaticities) {
    in = from_chromaticities(file, path);
  } else if (file.linear_unstated_primaries) {
    in = *lookup(working, kSourceDefault);  // the working space: no conversion
    note = "the values are linear light with no stated primaries (PFM): taken to be in the "
           "working space " + working + ", unconverted";
  } else {
    const bool linear = !file.metadata.empty() || !file.integer_data;
    const std::string name = linear ? kDefaultWorkingSpace : "srgb_texture";
    const auto found = lookup(name, file.metadata.empty() ? kSourceDefault : kSourceMetadata);
    if (!found) {
      throw Error(ErrorKind::unsupported,
                  path + ": choosing the input colour space: the file is taken to be " + name +
                      ", which " + where() + " does not define; give --input-colorspace");
    }
    in = *found;
  }
  if (!in.anchor.empty() && !find(in.anchor)) {
    throw Error(ErrorKind::unsupported,
                path + ": choosing the input colour space: " + in.name + " is defined on " +
                    in.anchor + ", which " + where() +
                    " does not define; give --input-colorspace");
  }
  return in;
}

OCIO::ConstProcessorRcPtr ColorContext::Impl::processor_for(const InputSpace& in, const std::string& path) const {
  OCIO::ConstProcessorRcPtr processor;
  try {
    if (in.to_anchor) {
      auto group = OCIO::GroupTransform::Create();
      group->appendTransform(in.to_anchor->createEditableCopy());
      auto rest = OCIO::ColorSpaceTransform::Create();
      rest->setSrc(in.anchor.c_str());
      rest->setDst(working.c_str());
      group->appendTransform(rest);
      processor = config->getProcessor(group);
    } else {
      processor = config->getProcessor(in.name.c_str(), working.c_str());
    }
  } catch (const OCIO::Exception& e) {
    throw Error(ErrorKind::invalid_input, path + ": building the colour conversion " + in.name +
                                              " -> " + working + " in " + where() + ": " +
                                              one_line(e.what()));
  }
  return processor;
}

ColorConversion ColorContext::conversion(const FileColor& file, const std::string& path) const {
  const Impl& s = *impl_;
  std::string note;
  const InputSpace in = s.input_space(file, path, note);

  ColorConversion out;
  out.note_ = std::move(note);
  ColorSpaceRecord& r = out.record_;
  r.working = s.working;
  r.input = in.name;
  r.input_source = in.source;
  r.config = s.config_label;
  r.config_source = s.config_source;
  r.file_color_space = file.metadata;
  r.chromaticities = in.chromaticities;

  const OCIO::ConstProcessorRcPtr processor = s.processor_for(in, path);
  const OCIO::ConstGroupTransformRcPtr steps = processor->createGroupTransform();
  Mat3 m;
  if (processor->isNoOp() || steps->getNumTransforms() == 0) {
    out.kind_ = ColorConversion::Kind::none;
  } else if (compose_matrix(steps, m)) {
    if (near_identity(m)) {
      out.kind_ = ColorConversion::Kind::none;
    } else {
      out.kind_ = ColorConversion::Kind::matrix;
      out.matrix_ = m;
      r.matrix = m;
    }
  } else {
    try {
      auto cpu = std::make_shared<ColorConversion::Cpu>();
      cpu->processor = processor->getOptimizedCPUProcessor(
          OCIO::BIT_DEPTH_F32, OCIO::BIT_DEPTH_F32, OCIO::OPTIMIZATION_LOSSLESS);
      out.cpu_ = cpu;
    } catch (const OCIO::Exception& e) {
      throw Error(ErrorKind::invalid_input, path + ": building the colour conversion " +
                                                in.name + " -> " + s.working + ": " +
                                                one_line(e.what()));
    }
    out.kind_ = ColorConversion::Kind::ocio;
    r.ocio_ops = transform_texts(steps);
  }
  r.conversion = out.kind_ == ColorConversion::Kind::none     ? "none"
                 : out.kind_ == ColorConversion::Kind::matrix ? "matrix"
                                                              : "ocio";
  return out;
}

FileColor file_color(const ImageHeader& h) {
  FileColor f;
  f.metadata = h.color_space;
  if (h.chromaticities.size() == 8) {
    const auto& c = h.chromaticities;
    auto xy = [&](std::size_t i) {
      return Chromaticity{shortest_double(c[i]), shortest_double(c[i + 1])};
    };
    f.chromaticities = Primaries{xy(0), xy(2), xy(4), xy(6)};
  }
  const std::string type = h.channel_types.empty() ? "float" : h.channel_types.front();
  f.integer_data = type != "half" && type != "float" && type != "double";
  if (!h.chromaticities_source.empty()) f.chromaticities_source = h.chromaticities_source;
  if (h.chromaticities_source == kSourcePrimariesLine) {
    f.chromaticities_tolerance = kRadiancePrimariesTolerance;
  }
  f.linear_unstated_primaries = h.linear_unstated_primaries;
  return f;
}

std::string config_file_in_use(const ColorOptions& options) {
  return !options.config_file.empty() ? options.config_file : options.config_env;
}

}  // namespace shbake::io
