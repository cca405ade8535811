// SPDX-License-Identifier: MIT
#include "core/axes.h"

#include "core/error.h"

namespace shbake {
namespace {

[[noreturn]] void bad_spec(std::string_view spec, std::string_view why) {
  throw Error(ErrorKind::invalid_argument,
              "--axes '" + std::string(spec) + "': " + std::string(why) +
                  " (expected three comma-separated signed axes using each of x, y, z once, "
                  "e.g. -x,-y,z or x,z,-y)");
}

}  // namespace

Axes Axes::parse(std::string_view spec) {
  Axes a;
  std::array<bool, 3> used{false, false, false};
  std::size_t pos = 0;
  for (int i = 0; i < 3; ++i) {
    const std::size_t end = spec.find(',', pos);
    if ((i < 2) != (end != std::string_view::npos)) bad_spec(spec, "wrong number of entries");
    std::string_view item = spec.substr(pos, end == std::string_view::npos ? spec.npos : end - pos);
    pos = end == std::string_view::npos ? spec.size() : end + 1;
    double sign = 1.0;
    if (!item.empty() && (item.front() == '-' || item.front() == '+')) {
      sign = item.front() == '-' ? -1.0 : 1.0;
      item.remove_prefix(1);
    }
    if (item.size() != 1) bad_spec(spec, "entry " + std::to_string(i + 1) + " is not an axis");
    int axis = -1;
    switch (item.front()) {
      case 'x': case 'X': axis = 0; break;
      case 'y': case 'Y': axis = 1; break;
      case 'z': case 'Z': axis = 2; break;
      default: bad_spec(spec, "entry " + std::to_string(i + 1) + " is not an axis");
    }
    if (used[static_cast<std::size_t>(axis)]) bad_spec(spec, "an axis is used twice");
    used[static_cast<std::size_t>(axis)] = true;
    a.perm_[static_cast<std::size_t>(i)] = axis;
    a.sign_[static_cast<std::size_t>(i)] = sign;
  }
  return a;
}

std::string Axes::to_string() const {
  std::string s;
  for (std::size_t i = 0; i < 3; ++i) {
    if (i) s += ',';
    if (sign_[i] < 0) s += '-';
    s += "xyz"[perm_[i]];
  }
  return s;
}

bool Axes::is_identity() const noexcept {
  for (std::size_t i = 0; i < 3; ++i) {
    if (perm_[i] != static_cast<int>(i) || sign_[i] < 0) return false;
  }
  return true;
}

std::array<std::array<int, 3>, 3> Axes::matrix() const noexcept {
  std::array<std::array<int, 3>, 3> m{};
  for (std::size_t i = 0; i < 3; ++i) {
    m[i][static_cast<std::size_t>(perm_[i])] = sign_[i] < 0 ? -1 : 1;
  }
  return m;
}

int Axes::determinant() const noexcept {
  const auto m = matrix();
  return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
         m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
         m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

}  // namespace shbake
