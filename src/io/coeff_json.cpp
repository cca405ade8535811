// SPDX-License-Identifier: MIT
#include "io/coeff_json.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>

#include "core/axes.h"
#include "core/error.h"
#include "io/json_text.h"
#include "io/records.h"

namespace shbake::io {
namespace {

[[noreturn]] void bad(const std::string& name, const std::string& what) {
  throw Error(ErrorKind::invalid_input, name + ": reading SH coefficients: " + what);
}

const Json& require(const Json& obj, const char* key, const std::string& name) {
  const auto it = obj.find(key);
  if (it == obj.end()) bad(name, std::string("missing field '") + key + "'");
  return *it;
}

}  // namespace

std::string portable_path(const std::string& path) {
  const std::filesystem::path p(path);
  return p.is_absolute() ? p.filename().string() : path;
}

std::string format_coeff_json(const CoeffDocument& doc) {
  const sh::ShCoeffs& c = doc.coeffs;
  if (static_cast<int>(doc.channels.size()) != c.channels()) {
    throw Error(ErrorKind::internal, "format_coeff_json: channel names do not match data");
  }
  Json j;
  j["format"] = kCoeffFormat;
  j["schema_version"] = kCoeffSchemaVersion;
  j["kind"] = doc.kind;
  j["lmax"] = c.lmax();
  j["num_coeffs"] = c.size();
  j["channels"] = doc.channels;
  j["color_space"] = color_space_json(doc.color_space);
  j["convention"] = convention_json(doc.axes);
  j["units"] = doc.kind == "radiance"
                   ? "L_lm = integral over the sphere of L(w) Y_lm(w) dw, L in the input's "
                     "linear radiance units, w in steradians"
                   : "see kind";
  Json coeffs = Json::array();
  for (int i = 0; i < c.size(); ++i) {
    Json row = Json::array();
    for (int ch = 0; ch < c.channels(); ++ch) {
      const double v = c(i, ch);
      if (!std::isfinite(v)) {
        throw Error(ErrorKind::internal, "format_coeff_json: coefficient " + std::to_string(i) +
                                             " is not finite");
      }
      row.push_back(v);
    }
    coeffs.push_back(std::move(row));
  }
  j["coefficients"] = std::move(coeffs);
  if (doc.source) j["source"] = source_json(*doc.source);
  if (doc.projection) j["projection"] = projection_json(*doc.projection);
  j["tool"] = tool_json();
  return to_json_text(j);
}

namespace {

CoeffDocument parse_checked(std::string_view text, const std::string& name) {
  Json j;
  try {
    j = Json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    bad(name, std::string("not valid JSON (") + e.what() + ")");
  }
  if (!j.is_object()) bad(name, "expected a JSON object");
  const Json& format = require(j, "format", name);
  if (!format.is_string() || format.get<std::string>() != kCoeffFormat) {
    bad(name, std::string("field 'format' must be \"") + kCoeffFormat + "\"");
  }
  const Json& version = require(j, "schema_version", name);
  if (!version.is_number_integer() || version.get<int>() != kCoeffSchemaVersion) {
    bad(name, "unsupported schema_version (this tool reads version " +
                  std::to_string(kCoeffSchemaVersion) + ")");
  }
  CoeffDocument doc;
  const Json& kind = require(j, "kind", name);
  if (!kind.is_string()) bad(name, "field 'kind' must be a string");
  doc.kind = kind.get<std::string>();
  const Json& lmax_j = require(j, "lmax", name);
  if (!lmax_j.is_number_integer()) bad(name, "field 'lmax' must be an integer");
  const auto lmax = lmax_j.get<std::int64_t>();
  if (lmax < 0 || lmax > sh::kMaxLmax) {
    bad(name, "lmax " + std::to_string(lmax) + " is out of range (0.." +
                  std::to_string(sh::kMaxLmax) + ")");
  }
  const Json& channels = require(j, "channels", name);
  if (!channels.is_array() || channels.empty()) bad(name, "field 'channels' must be a non-empty array");
  doc.channels.clear();
  for (const Json& ch : channels) {
    if (!ch.is_string()) bad(name, "field 'channels' must hold strings");
    doc.channels.push_back(ch.get<std::string>());
  }
  const int nch = static_cast<int>(doc.channels.size());
  doc.coeffs = sh::ShCoeffs(static_cast<int>(lmax), nch);
  const Json& coeffs = require(j, "coefficients", name);
  if (!coeffs.is_array() || static_cast<int>(coeffs.size()) != doc.coeffs.size()) {
    bad(name, "field 'coefficients' must hold (lmax+1)^2 = " + std::to_string(doc.coeffs.size()) +
                  " entries");
  }
  for (int i = 0; i < doc.coeffs.size(); ++i) {
    const Json& row = coeffs[static_cast<std::size_t>(i)];
    if (!row.is_array() || static_cast<int>(row.size()) != nch) {
      bad(name, "coefficient " + std::to_string(i) + " must hold one number per channel");
    }
    for (int c = 0; c < nch; ++c) {
      const Json& v = row[static_cast<std::size_t>(c)];
      if (!v.is_number()) bad(name, "coefficient " + std::to_string(i) + " is not a number");
      doc.coeffs(i, c) = v.get<double>();
    }
  }
  if (const auto conv = j.find("convention"); conv != j.end()) {
    if (conv->contains("condon_shortley_phase") && (*conv)["condon_shortley_phase"] != false) {
      bad(name, "coefficients with the Condon-Shortley phase are not the native basis");
    }
    if (conv->contains("frame") && (*conv)["frame"].contains("axes")) {
      try {
        doc.axes = Axes::parse((*conv)["frame"]["axes"].get<std::string>()).to_string();
      } catch (const Error& e) {
        bad(name, std::string("convention.frame.axes: ") + e.what());
      } catch (const nlohmann::json::exception&) {
        bad(name, "convention.frame.axes must be a string");
      }
    }
  }
  if (const auto cs = j.find("color_space"); cs != j.end() && cs->is_object()) {
    doc.color_space.working = cs->value("working", doc.color_space.working);
    doc.color_space.input = cs->value("input", std::string());
    doc.color_space.input_source = cs->value("input_source", std::string());
    doc.color_space.conversion = cs->value("conversion", std::string("none"));
  }
  return doc;
}

}  // namespace

CoeffDocument parse_coeff_json(std::string_view text, const std::string& name) {
  try {
    return parse_checked(text, name);
  } catch (const nlohmann::json::exception& e) {
    bad(name, std::string("unexpected value (") + e.what() + ")");
  }
}

}  // namespace shbake::io
