// SPDX-License-Identifier: MIT
// io/json_text.h: rows of numbers written one at a time give the bytes of the same array
// written from a Json tree (the second algorithm: to_json_text of the tree).
#include <catch2/catch.hpp>

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "core/cancel.h"
#include "core/error.h"
#include "io/json_text.h"

namespace t_unit_io_json_text_test {

using shbake::io::Json;
using shbake::io::NumberRows;
using shbake::io::to_json_text;

namespace {

// An object with members around `key`, the table in place of `key` as a tree.
Json document(const Json& table) {
  Json j;
  j["format"] = "test";
  j["flat"] = Json::array({1, 2.5, "x"});
  j["table"] = table;
  j["nested"] = Json{{"table", Json::array({Json::array({1.0})})}, {"n", 3}};
  j["last"] = 0.1;
  return j;
}

}  // namespace

TEST_CASE("number rows written one at a time match the tree writer byte for byte", "[io][json]") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  const std::vector<double> special{0.0,
                                    -0.0,
                                    1.0,
                                    -2.0,
                                    0.1,
                                    1e-300,
                                    std::numeric_limits<double>::denorm_min(),
                                    std::numeric_limits<double>::max(),
                                    1e15,
                                    1e16,
                                    1e-5,
                                    123456789.0,
                                    0.28209479177387814};
  for (const auto& [rows, columns] : std::vector<std::pair<std::size_t, std::size_t>>{
           {0, 3}, {1, 0}, {3, 0}, {1, 1}, {1, 3}, {5, 3}, {13, 1}, {40, 4}}) {
    std::vector<double> values(rows * columns);
    for (std::size_t i = 0; i < values.size(); ++i) {
      values[i] = i < special.size() ? special[i] : u(rng) * std::pow(10.0, std::round(u(rng) * 30));
    }
    Json table = Json::array();
    for (std::size_t r = 0; r < rows; ++r) {
      Json row = Json::array();
      for (std::size_t c = 0; c < columns; ++c) row.push_back(values[r * columns + c]);
      table.push_back(std::move(row));
    }
    const NumberRows streamed{rows, columns, [&](std::size_t r, std::size_t c) { return values[r * columns + c]; }};
    INFO(rows << " x " << columns);
    CHECK(to_json_text(document(nullptr), "table", streamed) == to_json_text(document(table)));
  }
}

TEST_CASE("number rows need the member they replace", "[io][json]") {
  const NumberRows none{1, 1, [](std::size_t, std::size_t) { return 1.0; }};
  CHECK_THROWS_AS(to_json_text(document(nullptr), "absent", none), shbake::Error);
  CHECK_THROWS_AS(to_json_text(Json::array({1}), "table", none), shbake::Error);
}

TEST_CASE("number rows refuse values JSON cannot hold", "[io][json]") {
  // nlohmann would print NaN and infinities as null: the writer refuses them instead.
  for (const double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity()}) {
    const NumberRows rows{3, 2, [bad](std::size_t r, std::size_t c) { return r == 2 && c == 1 ? bad : 1.0; }};
    CHECK_THROWS_WITH(to_json_text(document(nullptr), "table", rows),
                      Catch::Contains("table row 2 is not finite"));
  }
}

TEST_CASE("number rows stop within one poll interval of a stop request", "[io][json][cancel]") {
  // The request comes while row 1000 is formatted; the writer reads the flag once per
  // kCancelPollWork / (100 columns) rows (json_text.cpp: a number costs ~100 units), so
  // it formats at most that many rows more. A writer that checked only at the end would
  // format all 10^6.
  constexpr std::size_t kRows = 1000000, kColumns = 3, kRequestRow = 1000;
  const std::size_t interval = shbake::kCancelPollWork / (100 * kColumns);
  std::atomic<int> flag{0};
  std::size_t last_row = 0;
  const NumberRows rows{kRows, kColumns, [&](std::size_t r, std::size_t) {
                          if (r == kRequestRow) flag = SIGTERM;
                          last_row = r;
                          return 0.5;
                        }};
  CHECK_THROWS_AS(to_json_text(document(nullptr), "table", rows, shbake::CancelToken(flag)), shbake::Cancelled);
  CHECK(last_row >= kRequestRow);
  CHECK(last_row <= kRequestRow + interval);
}

}  // namespace t_unit_io_json_text_test
