// SPDX-License-Identifier: MIT
#include "support/json_checks.h"

#include <cmath>

namespace shbake::test {

std::string first_nonfinite(const nlohmann::json& j, const std::string& where) {
  if (j.is_number_float()) {
    return std::isfinite(j.get<double>()) ? std::string() : (where.empty() ? std::string("/") : where);
  }
  if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) {
      const std::string bad = first_nonfinite(j[i], where + "/" + std::to_string(i));
      if (!bad.empty()) return bad;
    }
  } else if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      const std::string bad = first_nonfinite(it.value(), where + "/" + it.key());
      if (!bad.empty()) return bad;
    }
  }
  return {};
}

}  // namespace shbake::test
