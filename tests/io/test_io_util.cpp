// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <cstring>
#include <random>

#include "io_test_helpers.h"

namespace iod = tessera::io::detail;

TEST_CASE("io_util: shortest decimal forms read back to the same double") {
  std::mt19937_64 rng(7);
  for (int k = 0; k < 20000; ++k) {
    std::uint64_t bits = rng();
    double v;
    std::memcpy(&v, &bits, 8);
    if (!std::isfinite(v)) continue;
    std::string s;
    iod::append_double(s, v);
    double r;
    REQUIRE(iod::parse_double(s, r));
    CHECK(std::memcmp(&r, &v, 8) == 0);
  }
}

TEST_CASE("io_util: number parsing takes whole tokens only") {
  double d;
  std::int64_t i;
  CHECK(iod::parse_double("+1.5", d));
  CHECK(d == 1.5);
  CHECK(!iod::parse_double("1.5x", d));
  CHECK(!iod::parse_double("", d));
  CHECK(!iod::parse_double("++1", d));
  CHECK(iod::parse_double("1e999", d));
  CHECK(std::isinf(d));
  CHECK(iod::parse_int64("-42", i));
  CHECK(i == -42);
  CHECK(!iod::parse_int64("4.2", i));
  CHECK(!iod::parse_int64("99999999999999999999", i));
}

TEST_CASE("io_util: gzip round trip, truncation and corruption") {
  std::string data;
  for (int k = 0; k < 100000; ++k) data += static_cast<char>(k * 31 % 251);
  const std::string gz = iod::gzip_compress(data);
  CHECK(iod::is_gzip(gz));
  CHECK(iod::gunzip(gz, data.size(), "x") == data);
  CHECK(iod::gunzip(gz, 100, "x") == data.substr(0, 100));
  CHECK(iod::gunzip(gz + gz, 2 * data.size(), "x") == data + data);  // concatenated members
  IO_CHECK_INVALID(iod::gunzip(gz.substr(0, gz.size() / 2), data.size(), "half.gz"), "half.gz: truncated gzip data");
  std::string bad = gz;
  bad[12] = static_cast<char>(bad[12] ^ 0x55);
  bad[13] = static_cast<char>(bad[13] ^ 0x55);
  IO_CHECK_INVALID(iod::gunzip(bad, data.size(), "bad.gz"), "bad.gz");
}

// Caught a bug: gunzip stopped as soon as it had max_out bytes, so the member's trailer (CRC-32
// and length) was never read: a file cut inside its trailer, or with a checksum that does not
// match, was accepted (an NRRD header asks for exactly the voxel bytes, so every NRRD hit this).
TEST_CASE("io_util: gunzip checks the trailer even when it has all the bytes asked for") {
  std::string data;
  for (int k = 0; k < 5000; ++k) data += static_cast<char>(k * 7 % 13);
  const std::string gz = iod::gzip_compress(data);
  REQUIRE(gz.size() > 8);
  for (std::size_t cut = 1; cut <= 8; ++cut)  // inside the 8-byte trailer
    IO_CHECK_INVALID(iod::gunzip(gz.substr(0, gz.size() - cut), data.size(), "cut.gz"),
                     "cut.gz: truncated gzip data");
  std::string crc = gz;
  crc[crc.size() - 8] = static_cast<char>(crc[crc.size() - 8] ^ 0x01);  // CRC-32, first byte
  IO_CHECK_INVALID(iod::gunzip(crc, data.size(), "crc.gz"), "crc.gz: corrupt gzip data");
  IO_CHECK_INVALID(iod::gunzip(crc, 10, "crc.gz"), "crc.gz: corrupt gzip data");
  std::string len = gz;
  len[len.size() - 4] = static_cast<char>(len[len.size() - 4] ^ 0x01);  // ISIZE
  IO_CHECK_INVALID(iod::gunzip(len, data.size(), "len.gz"), "len.gz: corrupt gzip data");
  CHECK(iod::gunzip(gz, 0, "x").empty());
  CHECK(iod::gunzip(gz, 10, "x") == data.substr(0, 10));
}

TEST_CASE("io_util: extensions") {
  CHECK(iod::lower_extension("a/B.OBJ") == ".obj");
  CHECK(iod::lower_extension("x.inr.GZ") == ".inr.gz");
  CHECK(iod::lower_extension("dir.d/noext") == "");
  CHECK(iod::lower_extension(".hidden") == "");
  CHECK(iod::directory_of("a/b/c.nhdr") == "a/b/");
  CHECK(iod::directory_of("c.nhdr") == "");
}

TEST_CASE("io_util: error messages are one printable line") {
  // Caught bug: a token quoted from a binary file put a NUL (the message was cut there when
  // printed), CRs or escape sequences into the one-line error; a token without line breaks put
  // megabytes into it.
  IO_CHECK_INVALID(iod::fail("b.mesh", 1, std::string("bad '\x01\0\r\x1b[2J'", 13)), "b.mesh:1: bad '\\x01\\x00\\x0d\\x1b[2J'");
  try {
    iod::fail("long.xyz", "not a number: '" + std::string(1 << 20, '7') + "'");
  } catch (const tessera::InvalidInput& e) {
    CHECK(std::strlen(e.what()) < 400);
    CHECK(std::string(e.what()).find("...") != std::string::npos);
  }
}

TEST_CASE("io_util: reading a directory or a missing file is InvalidInput") {
  IO_CHECK_INVALID(iod::read_file(TESSERA_SOURCE_DIR), "is a directory");
  IO_CHECK_INVALID(iod::read_file(io_test::temp_path("no/such/file")), "cannot open file");
  IO_CHECK_INVALID(iod::write_file(io_test::temp_path("no/such/dir/file"), "x"), "cannot open file");
  // Caught bug: a device was read until memory ran out (/dev/zero never ends).
  IO_CHECK_INVALID(iod::read_file("/dev/zero"), "cannot open file '/dev/zero': not a regular file");
}
