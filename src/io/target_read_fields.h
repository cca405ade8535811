// SPDX-License-Identifier: MIT
// What the readers of io/target_read.h share (internal to src/io): messages that name the
// file and the field's path, field access, the agreement of redundant fields, and one
// reader per engine layout. Every reader fills a TargetFile from the document as the
// engine reads it (io/target_read.h says what each one takes).
#pragma once

#include <array>
#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include "core/constants.h"
#include "core/error.h"
#include "core/mat3.h"
#include "io/json_input.h"
#include "io/target_read.h"
#include "sh/coeffs.h"
#include "targets/lights.h"

namespace shbake::io::target_fields {

inline constexpr const char* kStage = "reading SH coefficients";
inline constexpr double kDegrees = 180.0 / kPi;
// Redundant fields (shader constants, forward vectors, linear colours) agree with the
// fields the engine takes to this much, relative to the largest magnitude: shbake writes
// both from the same doubles (they agree exactly); a file saved again in float keeps 6e-8.
inline constexpr double kAgreement = 1e-6;

/// Error(invalid_input) "NAME: reading SH coefficients: WHAT".
[[noreturn]] void bad(const std::string& name, const std::string& what);
/// Error(unsupported), the same message.
[[noreturn]] void unsupported(const std::string& name, const std::string& what);

// Field access with messages naming the field's path.
class Fields {
 public:
  explicit Fields(const std::string& name) : name_(name) {}

  const InputJson& get(const InputJson& obj, const char* key, const std::string& where) const {
    if (!obj.is_object()) bad(name_, where + " must be an object");
    const auto it = obj.find(key);
    if (it == obj.end()) bad(name_, "missing field '" + path(where, key) + "'");
    return *it;
  }
  const InputJson* find(const InputJson& obj, const char* key) const {
    if (!obj.is_object()) return nullptr;
    const auto it = obj.find(key);
    return it == obj.end() ? nullptr : &*it;
  }
  double number(const InputJson& v, const std::string& field) const {
    if (!v.is_number()) bad(name_, field + " must be a number");
    const double x = v.get<double>();
    if (!std::isfinite(x)) bad(name_, field + " must be finite");
    return x;
  }
  double number_or(const InputJson& obj, const char* key, double fallback, const std::string& where) const {
    const InputJson* v = find(obj, key);
    return v ? number(*v, path(where, key)) : fallback;
  }
  std::vector<double> numbers(const InputJson& v, std::size_t n, const std::string& field) const {
    if (!v.is_array() || v.size() != n) bad(name_, field + " must hold " + std::to_string(n) + " numbers");
    std::vector<double> out;
    for (std::size_t i = 0; i < n; ++i) out.push_back(number(v[i], field));
    return out;
  }
  std::array<double, 3> rgb(const InputJson& v, const std::string& field, bool alpha_allowed = false) const {
    const std::size_t n = alpha_allowed && v.is_array() && v.size() == 4 ? 4 : 3;
    const auto x = numbers(v, n, field);
    return {x[0], x[1], x[2]};
  }
  Vec3 vec(const InputJson& v, const std::string& field) const {
    const auto x = numbers(v, 3, field);
    return {x[0], x[1], x[2]};
  }
  Vec3 unit(const InputJson& v, const std::string& field) const {
    const Vec3 d = vec(v, field);
    if (!(length(d) > 0.0)) bad(name_, field + " must be a non-zero vector");
    return normalize(d);
  }
  // Rows of `columns` numbers: index-major numbers of `rows` coefficients.
  sh::ShCoeffs rows(const InputJson& v, int lmax, std::size_t columns, const std::string& field) const {
    sh::ShCoeffs c(lmax, 3);
    const auto n = static_cast<std::size_t>(c.size());
    if (!v.is_array() || v.size() != n) bad(name_, field + " must hold " + std::to_string(n) + " entries");
    for (std::size_t i = 0; i < n; ++i) {
      const auto x = numbers(v[i], columns, field + "[" + std::to_string(i) + "]");
      for (int ch = 0; ch < 3; ++ch) c(static_cast<int>(i), ch) = x[static_cast<std::size_t>(ch)];
    }
    return c;
  }
  const std::string& name() const { return name_; }
  static std::string path(const std::string& where, const char* key) {
    return where.empty() ? key : where + "." + key;
  }

 private:
  const std::string& name_;
};

/// Error(invalid_input) unless `written` is within kAgreement * scale of `expected`.
void agree(const Fields& f, double written, double expected, double scale, const std::string& what);
void agree_vec(const Fields& f, Vec3 written, Vec3 expected, const std::string& what);
std::array<double, 3> srgb_decoded(const std::array<double, 3>& c);
targets::EngineLight light_of(Vec3 to_light, const std::array<double, 3>& color, double intensity, double radius);
/// obj[key] when it is there (then it must be an array), else nullptr.
const InputJson* array_or_null(const Fields& f, const InputJson& obj, const char* key, const std::string& where);

/// shbake's provenance record `p` at `where`, checked against the layout `structure` and
/// the lmax of the numbers the file holds.
TargetProvenance read_provenance(const Fields& f, const InputJson& p, targets::Target structure, int numbers_lmax,
                                 const std::string& where);

// One reader per layout.
void read_three(const Fields& f, const InputJson& j, TargetFile& out);     // target_read_scene.cpp
void read_gltf(const Fields& f, const InputJson& j, TargetFile& out);      // target_read_scene.cpp
void read_unity(const Fields& f, const InputJson& j, TargetFile& out);     // target_read_engines.cpp
void read_unreal(const Fields& f, const InputJson& j, TargetFile& out);    // target_read_engines.cpp
void read_godot(const Fields& f, const InputJson& j, TargetFile& out);     // target_read_engines.cpp
void read_babylon(const Fields& f, const InputJson& j, TargetFile& out);   // target_read_engines.cpp
void read_directx(const Fields& f, const InputJson& j, TargetFile& out);   // target_read_engines.cpp
/// cmgen's sh.txt (target_read_filament.cpp).
void read_filament(std::string_view text, const std::string& name, TargetFile& out);

}  // namespace shbake::io::target_fields
