// SPDX-License-Identifier: MIT
#include <catch2/catch.hpp>

#include "core/axes.h"
#include "core/error.h"

namespace t_unit_core_axes_test {

using shbake::Axes;
using shbake::Vec3;

TEST_CASE("axes specs parse into signed permutations", "[core][axes]") {
  CHECK(Axes().is_identity());
  CHECK(Axes::parse("x,y,z").is_identity());
  CHECK(Axes::parse("+x,+y,+z").is_identity());
  const Axes a = Axes::parse("x,z,-y");
  CHECK(a.apply({1, 2, 3}) == Vec3{1, 3, -2});
  CHECK(a.to_string() == "x,z,-y");
  CHECK(a.determinant() == 1);
  CHECK(Axes::parse("-x,-y,z").apply({1, 2, 3}) == Vec3{-1, -2, 3});
  CHECK(Axes::parse("-x,y,z").determinant() == -1);
  CHECK(Axes::parse("y,x,z").determinant() == -1);
  CHECK(Axes::parse("Z,X,Y").to_string() == "z,x,y");
  const auto m = Axes::parse("z,-x,y").matrix();
  CHECK(m[0] == std::array<int, 3>{0, 0, 1});
  CHECK(m[1] == std::array<int, 3>{-1, 0, 0});
  CHECK(m[2] == std::array<int, 3>{0, 1, 0});
}

TEST_CASE("axes specs that are not signed permutations are refused", "[core][axes]") {
  for (const char* bad : {"", "x,y", "x,y,z,x", "x,x,z", "x,y,w", "xy,z", "--x,y,z", "x,,z", "x y z"}) {
    INFO("spec '" << bad << "'");
    CHECK_THROWS_MATCHES(Axes::parse(bad), shbake::Error,
                         Catch::Predicate<shbake::Error>([](const shbake::Error& e) {
                           return e.kind() == shbake::ErrorKind::invalid_argument &&
                                  std::string(e.what()).find("--axes") != std::string::npos;
                         }));
  }
}

}  // namespace t_unit_core_axes_test
