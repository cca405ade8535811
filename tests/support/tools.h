// SPDX-License-Identifier: MIT
// External programs that tests use as independent checks (ninja, make, zsh, fish, ...).
//
// Policy, as for the real HDR maps (support/hdri.h): a test that needs a program runs
// whenever it is installed; when it is absent the test is skipped with a visible warning,
// except under CI=true, where its absence fails the test (tools/quickstart installs them).
#pragma once

#include <optional>
#include <string>

namespace shbake::test {

/// The program's path found on $PATH, or nullopt after WARN (or FAIL under CI=true).
/// Call from inside a TEST_CASE. `package` names the Debian package that provides it.
std::optional<std::string> find_tool(const std::string& name, const std::string& package);

}  // namespace shbake::test
