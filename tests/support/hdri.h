// SPDX-License-Identifier: MIT
// Access to the real HDR maps in ../shared/hdri (relative to the project root).
//
// Policy: tests that need them run whenever the folder exists. When it is absent they are
// skipped with a visible warning, except under CI=true, where its absence fails the test.
#pragma once

#include <filesystem>
#include <optional>

namespace shbake::test {

/// The folder, or nullopt after WARN (or FAIL under CI=true) when it is missing.
/// Call from inside a TEST_CASE.
std::optional<std::filesystem::path> hdri_dir();

}  // namespace shbake::test
