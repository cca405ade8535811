// SPDX-License-Identifier: MIT
// SHA-256 against the FIPS 180-4 example vectors and against coreutils' sha256sum.
#include <catch2/catch.hpp>

#include <atomic>
#include <csignal>
#include <random>
#include <string>

#include "core/sha256.h"
#include "io/files.h"
#include "support/maps.h"
#include "support/run.h"
#include "support/temp_dir.h"

namespace t_unit_core_sha256_test {

namespace {
std::string sha(const std::string& s, shbake::Sha256Engine engine = shbake::Sha256Engine::automatic) {
  shbake::Sha256 h(engine);
  h.update(s);
  return h.hex_digest();
}
}  // namespace

TEST_CASE("sha256 matches the FIPS 180-4 example vectors", "[core][sha256]") {
  CHECK(sha("", shbake::Sha256Engine::portable) == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  CHECK(sha("abc", shbake::Sha256Engine::portable) ==
        "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  CHECK(sha(std::string(1000000, 'a'), shbake::Sha256Engine::portable) ==
        "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  CHECK(sha("") == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  CHECK(sha("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  CHECK(sha("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq") ==
        "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  CHECK(sha(std::string(1000000, 'a')) ==
        "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST_CASE("sha256 is independent of how the data is split", "[core][sha256]") {
  std::string data(10007, '\0');
  std::mt19937 rng(5);
  for (char& c : data) c = static_cast<char>(rng());
  const std::string whole = sha(data);
  for (std::size_t piece : {1u, 55u, 56u, 63u, 64u, 65u, 1000u}) {
    shbake::Sha256 h;
    for (std::size_t i = 0; i < data.size(); i += piece) h.update(std::string_view(data).substr(i, piece));
    CHECK(h.hex_digest() == whole);
  }
}

TEST_CASE("sha256: the hardware rounds equal the portable ones", "[core][sha256]") {
  // On a CPU without the SHA extensions both are the portable rounds and this is trivial;
  // on one with them (x86-64 since Goldmont / Zen) it compares the two implementations.
  std::mt19937 rng(17);
  for (std::size_t n : {0u, 1u, 63u, 64u, 65u, 127u, 128u, 1000u, 4096u, 100003u}) {
    std::string data(n, '\0');
    for (char& c : data) c = static_cast<char>(rng());
    CHECK(sha(data) == sha(data, shbake::Sha256Engine::portable));
  }
}

TEST_CASE("sha256 of a file equals coreutils sha256sum", "[core][sha256]") {
  shbake::test::TempDir dir;
  std::string data(123457, '\0');
  std::mt19937 rng(9);
  for (char& c : data) c = static_cast<char>(rng());
  const std::string path = dir.file("blob.bin");
  shbake::test::write_bytes(path, data);
  const auto r = shbake::test::run_program("/usr/bin/sha256sum", {path});
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.substr(0, 64) == shbake::io::sha256_file(path));
}

TEST_CASE("sha256_hex hashes a MiB at a time with the same digest, and stops when asked", "[core][sha256]") {
  // 2.5 MiB: two whole chunks and a part, with chunk edges inside 64-byte blocks.
  std::mt19937 rng(11);
  std::string data(std::size_t{5} << 19, '\0');
  for (char& c : data) c = static_cast<char>(rng());
  CHECK(shbake::sha256_hex(data) == sha(data));
  CHECK(shbake::sha256_hex("") == sha(""));
  std::atomic<int> flag{SIGTERM};
  CHECK_THROWS_AS(shbake::sha256_hex(data, shbake::CancelToken(flag)), shbake::Cancelled);
}

}  // namespace t_unit_core_sha256_test
