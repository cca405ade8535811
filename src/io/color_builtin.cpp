// SPDX-License-Identifier: MIT
// shbake's built-in OCIO config (io/color.h): scene-linear spaces defined by their published
// primaries, reference CIE XYZ (D65).
#include <initializer_list>
#include <sstream>
#include <string>

#include "core/colorimetry.h"
#include "io/color.h"
#include "io/color_ocio.h"

namespace shbake::io {
namespace color_ocio {

OCIO::MatrixTransformRcPtr matrix_transform(const Mat3& m) {
  const double m44[16] = {m(0, 0), m(0, 1), m(0, 2), 0, m(1, 0), m(1, 1), m(1, 2), 0,
                          m(2, 0), m(2, 1), m(2, 2), 0, 0,       0,       0,       1};
  auto t = OCIO::MatrixTransform::Create();
  t->setMatrix(m44);
  return t;
}

namespace {

// RGB of a space -> CIE XYZ with the D65 white (the built-in reference), adapting the
// space's white to D65 with Bradford.
Mat3 to_xyz_d65(const Primaries& p) {
  return bradford_adaptation(p.white, primaries::kD65) * rgb_to_xyz(p);
}

OCIO::ColorSpaceRcPtr linear_space(const char* name, const char* description,
                                   const char* family, const Primaries& p,
                                   std::initializer_list<const char*> aliases) {
  auto cs = OCIO::ColorSpace::Create(OCIO::REFERENCE_SPACE_SCENE);
  cs->setName(name);
  cs->setDescription(description);
  cs->setFamily(family);
  cs->setEncoding("scene-linear");
  for (const char* a : aliases) cs->addAlias(a);
  cs->setTransform(matrix_transform(to_xyz_d65(p)), OCIO::COLORSPACE_DIR_TO_REFERENCE);
  return cs;
}

// The reference space, CIE XYZ with the D65 white.
OCIO::ColorSpaceRcPtr reference_space() {
  auto xyz = OCIO::ColorSpace::Create(OCIO::REFERENCE_SPACE_SCENE);
  xyz->setName("cie_xyz_d65");
  xyz->setDescription("CIE 1931 XYZ, white D65 at Y = 1; the reference space");
  xyz->setFamily("Utility");
  xyz->setEncoding("scene-linear");
  xyz->addAlias("CIE-XYZ-D65");
  xyz->addAlias("XYZ");
  return xyz;
}

// sRGB's piecewise transfer function on Rec.709 primaries.
OCIO::ColorSpaceRcPtr srgb_texture_space() {
  auto srgb = OCIO::ColorSpace::Create(OCIO::REFERENCE_SPACE_SCENE);
  srgb->setName("srgb_texture");
  srgb->setDescription(
      "sRGB encoded (IEC 61966-2-1 piecewise transfer function), Rec.709 primaries, D65");
  srgb->setFamily("Utility");
  srgb->setEncoding("sdr-video");
  for (const char* a : {"sRGB", "srgb_tx", "srgb_rec709_scene", "sRGB - Texture",
                        "Utility - sRGB - Texture", "Input - Generic - sRGB - Texture"}) {
    srgb->addAlias(a);
  }
  auto decode = OCIO::ExponentWithLinearTransform::Create();
  const double gamma[4] = {2.4, 2.4, 2.4, 1.0};
  const double offset[4] = {0.055, 0.055, 0.055, 0.0};
  decode->setGamma(gamma);
  decode->setOffset(offset);
  auto group = OCIO::GroupTransform::Create();
  group->appendTransform(decode);
  group->appendTransform(matrix_transform(to_xyz_d65(primaries::kRec709)));
  srgb->setTransform(group, OCIO::COLORSPACE_DIR_TO_REFERENCE);
  return srgb;
}

// Values used as stored.
OCIO::ColorSpaceRcPtr raw_space() {
  auto raw = OCIO::ColorSpace::Create(OCIO::REFERENCE_SPACE_SCENE);
  raw->setName("raw");
  raw->setDescription("Data: values are used as stored, never converted");
  raw->setFamily("Utility");
  raw->setEncoding("data");
  raw->setIsData(true);
  raw->addAlias("Utility - Raw");
  raw->addAlias("Non-Color");
  return raw;
}

// The roles, the display and the file rules, naming the spaces above.
void set_roles(OCIO::Config& c) {
  c.setRole(OCIO::ROLE_SCENE_LINEAR, "lin_rec709");
  c.setRole(OCIO::ROLE_RENDERING, "lin_rec709");
  c.setRole(OCIO::ROLE_INTERCHANGE_SCENE, "ACES2065-1");
  c.setRole(OCIO::ROLE_DATA, "raw");
  c.setRole(OCIO::ROLE_COLOR_PICKING, "srgb_texture");
  // OCIO requires a display; this one only makes the config complete for other OCIO tools.
  c.addDisplayView("sRGB", "Standard", "srgb_texture", "");
  c.addDisplayView("sRGB", "Raw", "raw", "");
  auto rules = c.getFileRules()->createEditableCopy();
  rules->setDefaultRuleColorSpace("raw");
  c.setFileRules(rules);
}

}  // namespace

OCIO::ConstConfigRcPtr build_builtin_config() {
  namespace pr = primaries;
  auto config = OCIO::Config::Create();
  config->setMajorVersion(2);
  config->setMinorVersion(1);
  config->setName("shbake-builtin-1");
  config->setDescription(
      "shbake's built-in config: scene-linear spaces defined by their published primaries, "
      "reference CIE XYZ (D65), Bradford adaptation from the ACES white to D65");

  config->addColorSpace(reference_space());
  config->addColorSpace(linear_space(
      "lin_rec709", "Linear light, ITU-R BT.709 / sRGB primaries, D65 white", "Utility",
      pr::kRec709,
      {"lin_srgb", "lin_rec709_srgb", "lin_rec709_scene", "Linear Rec.709 (sRGB)",
       "Utility - Linear - sRGB", "Utility - Linear - Rec.709"}));
  config->addColorSpace(srgb_texture_space());
  config->addColorSpace(linear_space(
      "ACEScg", "ACEScg: linear, ACES AP1 primaries, ACES white (Academy S-2014-004)", "ACES",
      pr::kAp1, {"ACES - ACEScg", "lin_ap1", "lin_ap1_scene"}));
  config->addColorSpace(linear_space(
      "ACES2065-1", "ACES2065-1: linear, ACES AP0 primaries, ACES white (SMPTE ST 2065-1)",
      "ACES", pr::kAp0, {"ACES - ACES2065-1", "aces2065_1", "lin_ap0", "lin_ap0_scene"}));
  config->addColorSpace(linear_space(
      "lin_rec2020", "Linear light, ITU-R BT.2020 primaries, D65 white", "Utility",
      pr::kRec2020, {"lin_rec2020_scene", "Linear Rec.2020", "Utility - Linear - Rec.2020"}));
  config->addColorSpace(linear_space(
      "lin_p3d65", "Linear light, P3 primaries (SMPTE EG 432-1), D65 white (Display P3 gamut)",
      "Utility", pr::kP3D65,
      {"lin_p3d65_scene", "lin_displayp3", "Linear P3-D65", "Linear Display P3",
       "Utility - Linear - P3-D65"}));
  config->addColorSpace(raw_space());
  set_roles(*config);
  config->validate();
  return config;
}

}  // namespace color_ocio

std::string builtin_config_yaml() {
  std::ostringstream text;
  color_ocio::build_builtin_config()->serialize(text);
  return text.str();
}

}  // namespace shbake::io
