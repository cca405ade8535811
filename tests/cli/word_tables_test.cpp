// SPDX-License-Identifier: MIT
// The word tables (core/word_table.h): each enum's one list of names, which the CLI's
// choices, the manifest planning and the records read. Each table holds exactly the words
// the man pages and formats/ document, in their order (written out here, independently of
// the tables), every value once under one name, each name reads back as its value, the
// library's own name function agrees, and --help lists exactly the table's words.
#include <catch2/catch.hpp>

#include <functional>
#include <regex>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "bake/rotation_table.h"
#include "brdf/merl.h"
#include "core/word_table.h"
#include "envmap/cube.h"
#include "envmap/direction_grid.h"
#include "envmap/project.h"
#include "envmap/quality.h"
#include "envmap/texel_policy.h"
#include "io/brdf_texture.h"
#include "io/rotation_table_io.h"
#include "sh/representation_error.h"
#include "sh/window.h"
#include "targets/targets.h"
#include "support/run.h"

namespace t_cli_word_tables_test {

namespace t = shbake::test;
using shbake::WordTable;

namespace {

// `table` lists `words` in order, each value once, and every name reads back as its value.
// `name_of`, when given, is the library's own name function and must agree.
template <class T>
void check_table(const WordTable<T>& table, const std::vector<std::string>& words,
                 const std::function<std::string_view(T)>& name_of = {}) {
  std::vector<std::string> names;
  std::set<T> values;
  for (const auto& [word, value] : table) {
    names.push_back(word);
    values.insert(value);
    CHECK(shbake::value_of(table, word) == value);
    CHECK(shbake::word_of(table, value) == word);
    if (name_of) CHECK(name_of(value) == word);
  }
  CHECK(names == words);
  CHECK(std::set<std::string>(names.begin(), names.end()).size() == names.size());
  CHECK(values.size() == table.size());
  CHECK_FALSE(shbake::value_of(table, "no-such-word").has_value());
}

// The words `shbake COMMAND --help` shows for `option` ("--form paraboloid|isotropic").
std::string help_words(const std::vector<std::string>& command, const std::string& option) {
  std::vector<std::string> args = command;
  args.push_back("--help");
  const t::RunResult help = t::run_shbake(args);
  REQUIRE(help.exit_code == 0);
  std::smatch m;
  const std::regex re(option + " ([a-z0-9|-]+)");
  REQUIRE(std::regex_search(help.out, m, re));
  return m[1];
}

template <class T>
std::string joined(const WordTable<T>& table) {
  std::string out;
  for (const auto& [word, value] : table) out += (out.empty() ? "" : "|") + word;
  return out;
}

}  // namespace

TEST_CASE("each word table lists its documented words once, and the names read back", "[cli][words]") {
  namespace env = shbake::envmap;
  namespace sh = shbake::sh;
  namespace io = shbake::io;
  namespace bake = shbake::bake;
  namespace brdf = shbake::brdf;
  check_table<env::NonFinitePolicy>(env::nonfinite_policies(), {"error", "zero", "clamp"},
                                    [](env::NonFinitePolicy v) { return env::policy_name(v); });
  check_table<env::NegativePolicy>(env::negative_policies(), {"keep", "clamp"},
                                   [](env::NegativePolicy v) { return env::policy_name(v); });
  check_table<env::CubeConvention>(env::cube_conventions(), {"openexr", "gl"}, env::convention_name);
  check_table<env::DirectionGrid>(env::direction_grids(), {"paraboloid", "octahedral", "cube"}, env::grid_name);
  check_table<env::Quality>(env::qualities(), {"auto", "reference"}, env::quality_name);
  check_table<env::ProjectionMethod>(env::projection_methods(), {"auto", "per-texel", "separable", "row-kernel"},
                                     env::projection_method_name);
  check_table<sh::ErrorMetric>(sh::error_metrics(), {"max-over-peak", "max-relative", "rms-relative"},
                               sh::error_metric_name);
  check_table<sh::WindowKind>(
      sh::window_kinds(), {"none", "hann", "lanczos", "gaussian", "sinc4", "nonnegative", "nonnegative-fit"},
      sh::window_name);
  check_table<brdf::MerlLookup>(brdf::merl_lookups(), {"linear", "reference"});
  check_table<io::TextureForm>(io::texture_forms(), {"paraboloid", "isotropic"});
  check_table<io::PixelType>(io::pixel_types(), {"float", "half"});
  check_table<io::TablePrecision>(io::table_precisions(), {"float32", "float64"});
  check_table<bake::TableKind>(bake::table_kinds(), {"x90", "matrices", "frames"}, bake::kind_name);
  check_table<bake::FrameStorage>(bake::frame_storages(), {"angles", "matrices"}, bake::storage_name);
  namespace tg = shbake::targets;
  const std::vector<std::string> engines{"three", "unity", "unreal", "godot", "babylon", "gltf", "filament", "directx"};
  std::vector<std::string> all{"native"};
  all.insert(all.end(), engines.begin(), engines.end());
  const auto target_name = [](tg::Target v) { return tg::target_info(v).name; };
  check_table<tg::Target>(tg::target_words(), all, target_name);
  check_table<tg::Target>(tg::engine_target_words(), engines, target_name);
}

TEST_CASE("a message lists a table's words as prose", "[cli][words]") {
  const WordTable<int> none, one{{"a", 1}}, two{{"a", 1}, {"b", 2}}, three{{"a", 1}, {"b", 2}, {"c", 3}};
  CHECK(shbake::word_list(none).empty());
  CHECK(shbake::word_list(one) == "a");
  CHECK(shbake::word_list(two) == "a or b");
  CHECK(shbake::word_list(three) == "a, b or c");
  CHECK(shbake::word_list(three, "and") == "a, b and c");
  CHECK(shbake::word_list(shbake::io::texture_forms()) == "paraboloid or isotropic");
}

TEST_CASE("each choice's --help lists exactly its word table", "[cli][words]") {
  namespace env = shbake::envmap;
  CHECK(help_words({"project"}, "--nonfinite") == joined(env::nonfinite_policies()));
  CHECK(help_words({"project"}, "--negative") == joined(env::negative_policies()));
  CHECK(help_words({"project"}, "--cube-convention") == joined(env::cube_conventions()));
  CHECK(help_words({"project"}, "--quality") == joined(env::qualities()));
  CHECK(help_words({"project"}, "--method") == joined(env::projection_methods()));
  CHECK(help_words({"irradiance"}, "--window") == joined(shbake::sh::window_kinds()));
  CHECK(help_words({"irradiance"}, "--error-metric") == joined(shbake::sh::error_metrics()));
  CHECK(help_words({"brdf"}, "--merl-lookup") == joined(shbake::brdf::merl_lookups()));
  CHECK(help_words({"brdf"}, "--form") == joined(shbake::io::texture_forms()));
  CHECK(help_words({"brdf"}, "--pixel-type") == joined(shbake::io::pixel_types()));
  CHECK(help_words({"rotation-table"}, "--kind") == joined(shbake::bake::table_kinds()));
  CHECK(help_words({"rotation-table"}, "--precision") == joined(shbake::io::table_precisions()));
  CHECK(help_words({"rotation-table"}, "--grid") == joined(env::direction_grids()));
  CHECK(help_words({"rotation-table"}, "--storage") == joined(shbake::bake::frame_storages()));
  CHECK(help_words({"irradiance"}, "--target") == joined(shbake::targets::target_words()));
  CHECK(help_words({"verify"}, "--target") == joined(shbake::targets::engine_target_words()));
}

}  // namespace t_cli_word_tables_test
