// SPDX-License-Identifier: MIT
// Checks on JSON that shbake wrote, shared by the hardening tests.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

namespace shbake::test {

/// The JSON pointer of the first number in `j` that is not finite, or "" when every number
/// is finite. (shbake writes only finite numbers: a NaN or infinity would be written as
/// null, which the schemas refuse; this looks at the parsed values themselves, e.g. an
/// exponent beyond the double range parsed as infinity.)
std::string first_nonfinite(const nlohmann::json& j, const std::string& where = "");

}  // namespace shbake::test
