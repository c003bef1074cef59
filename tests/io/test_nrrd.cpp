// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include "io_test_helpers.h"
#include "tessera/io/nrrd.h"

using namespace tessera;
using namespace tessera::io;
using io_test::fixture;
using io_test::temp_path;
namespace iod = tessera::io::detail;

namespace {
LabelImage sample(std::int32_t lo, std::int32_t hi) {
  LabelImage img;
  img.dims = {5, 3, 4};
  img.spacing = {0.5, 1.0 / 3.0, 2.0};
  img.origin = {-1.25, 0.1, 1e6};
  const std::uint64_t span = static_cast<std::uint64_t>(static_cast<std::int64_t>(hi) - lo + 1);
  for (std::uint64_t i = 0; i < 60; ++i)
    img.labels.push_back(static_cast<std::int32_t>(lo + static_cast<std::int64_t>(i * 2654435761u % span)));
  img.labels[0] = lo, img.labels[59] = hi;
  return img;
}
void check_same(const LabelImage& a, const LabelImage& b, bool origin = true) {
  CHECK(a.dims == b.dims);
  CHECK(a.spacing == b.spacing);
  if (origin) CHECK(a.origin == b.origin);
  CHECK(a.labels == b.labels);
}
// Range of each voxel type, clipped to int32.
std::pair<std::int32_t, std::int32_t> range(VoxelType t) {
  switch (t) {
    case VoxelType::int8: return {-128, 127};
    case VoxelType::uint8: return {0, 255};
    case VoxelType::int16: return {-32768, 32767};
    case VoxelType::uint16: return {0, 65535};
    case VoxelType::uint32: case VoxelType::uint64: return {0, INT32_MAX};
    default: return {INT32_MIN, INT32_MAX};
  }
}
}  // namespace

TEST_CASE("nrrd: round trips for every voxel type, raw/gzip, both byte orders, attached/detached") {
  for (VoxelType t : {VoxelType::int8, VoxelType::uint8, VoxelType::int16, VoxelType::uint16, VoxelType::int32,
                      VoxelType::uint32, VoxelType::int64, VoxelType::uint64})
    for (int variant = 0; variant < 8; ++variant) {
      NrrdWriteOptions o;
      o.type = t;
      o.gzip = variant & 1;
      o.big_endian = variant & 2;
      o.detached = variant & 4;
      auto [lo, hi] = range(t);
      LabelImage img = sample(lo, hi);
      const std::string path = temp_path(o.detached ? "img.nhdr" : "img.nrrd");
      INFO("type " << voxel_type_name(t) << " variant " << variant);
      write_nrrd(path, img, o);
      check_same(read_nrrd(path), img);
    }
}

TEST_CASE("nrrd: spacings-only header keeps spacing (origin is not stored)") {
  LabelImage img = sample(0, 9);
  NrrdWriteOptions o;
  o.space_directions = false;
  write_nrrd(temp_path("sp.nrrd"), img, o);
  LabelImage r = read_nrrd(temp_path("sp.nrrd"));
  check_same(r, img, false);
  CHECK(r.origin == std::array<double, 3>{0, 0, 0});
}

TEST_CASE("nrrd: fixtures written by another writer") {
  std::vector<std::int32_t> ramp(12);
  for (int i = 0; i < 12; ++i) ramp[static_cast<std::size_t>(i)] = i;
  SUBCASE("detached gzip big-endian uint16 with spacings") {
    LabelImage r = read_nrrd(fixture("u16_be_gzip_detached.nhdr"));
    CHECK(r.dims == std::array<std::size_t, 3>{3, 2, 2});
    CHECK(r.spacing == std::array<double, 3>{0.5, 2, 3});
    CHECK(r.labels == ramp);
  }
  SUBCASE("ascii encoding with space origin") {
    LabelImage r = read_nrrd(fixture("ascii.nrrd"));
    CHECK(r.labels == ramp);
    CHECK(r.origin == std::array<double, 3>{10, 20, 30});
  }
  SUBCASE("int64 little endian, negative values") {
    LabelImage r = read_nrrd(fixture("i64_le.nrrd"));
    for (int i = 0; i < 12; ++i) CHECK(r.labels[static_cast<std::size_t>(i)] == -i);
  }
  SUBCASE("a negative direction flips the axis and keeps world positions") {
    LabelImage r = read_nrrd(fixture("flip_x.nrrd"));
    // Header: voxel i at x = 4 - 2 i. After the flip: spacing 2, origin 0, voxel i' = 2 - i.
    CHECK(r.spacing == std::array<double, 3>{2, 1, 1});
    CHECK(r.origin == std::array<double, 3>{0, 0, 0});
    for (std::size_t k = 0; k < 2; ++k)
      for (std::size_t j = 0; j < 2; ++j)
        for (std::size_t i = 0; i < 3; ++i) CHECK(r.at(i, j, k) == static_cast<std::int32_t>((2 - i) + 3 * j + 6 * k));
  }
}

TEST_CASE("nrrd: line skip, byte skip and byte skip -1") {
  const std::string raw = "skip this line\nXY" + std::string("\x01\x02\x03\x04\x05\x06\x07\x08", 8);
  iod::write_file(temp_path("skip.raw"), raw);
  iod::write_file(temp_path("skip.nhdr"),
                  "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\nencoding: raw\nline skip: 1\n"
                  "byte skip: 2\ndata file: skip.raw\n");
  LabelImage a = read_nrrd(temp_path("skip.nhdr"));
  CHECK(a.labels == std::vector<std::int32_t>{1, 2, 3, 4, 5, 6, 7, 8});
  iod::write_file(temp_path("end.nrrd"), "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\nbyte skip: -1\n\n"
                                         "junk" + std::string("\x01\x02\x03\x04\x05\x06\x07\x08", 8));
  LabelImage b = read_nrrd(temp_path("end.nrrd"));
  CHECK(b.labels == std::vector<std::int32_t>{1, 2, 3, 4, 5, 6, 7, 8});
}

TEST_CASE("nrrd: errors") {
  IO_CHECK_INVALID(read_nrrd(fixture("rotated.nrrd")), "not axis-aligned");
  IO_CHECK_INVALID(read_nrrd(fixture("float.nrrd")), "unsupported voxel type 'float'");
  IO_CHECK_INVALID(read_nrrd(fixture("i64_too_big.nrrd")), "does not fit in an int32 label");
  IO_CHECK_INVALID(read_nrrd(fixture("short_data.nrrd")), "header/data size mismatch");
  IO_CHECK_INVALID(read_nrrd(fixture("short_gzip.nrrd")), "header/data size mismatch");
  IO_CHECK_INVALID(read_nrrd(temp_path("missing.nrrd")), "cannot open file");
  auto bad = [](const std::string& text) {
    iod::write_file(temp_path("bad.nrrd"), text);
    return read_nrrd(temp_path("bad.nrrd"));
  };
  IO_CHECK_INVALID(bad(""), "empty file");
  IO_CHECK_INVALID(bad("P5\n"), "bad.nrrd:1: bad magic");
  IO_CHECK_INVALID(bad("NRRD0004\ntype: uchar\ndimension: 2\n"), "bad.nrrd:3: only 3D images");
  IO_CHECK_INVALID(bad("NRRD0004\ntype: quad\n"), "bad.nrrd:2: unsupported voxel type 'quad'");
  IO_CHECK_INVALID(bad("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2\n\n"), "'sizes' must list 3");
  IO_CHECK_INVALID(bad("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: bzip2\n\n"), "unsupported encoding");
  IO_CHECK_INVALID(bad("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nspacings: 1 0 1\n\n12345678"), "spacings must be finite and > 0");
  IO_CHECK_INVALID(bad("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: gzip\n\nnot gzip data"), "corrupt gzip");
  IO_CHECK_INVALID(bad("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\ndata file: nowhere.raw\n"), "cannot open file");
  IO_CHECK_INVALID(bad("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nnonsense line\n"), "bad.nrrd:5: bad header line");
  // Caught bug: a detached header naming a device read it until memory ran out (a hang).
  IO_CHECK_INVALID(bad("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\ndata file: /dev/zero\n"),
                   "'/dev/zero': not a regular file");
  IO_CHECK_INVALID(bad("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 100000 100000 100000\nencoding: gzip\n\nxx"),
                   "header/data size mismatch");
  IO_CHECK_INVALID(bad("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 4294967296 4294967296 4294967296\n\n"), "overflow");
  // Caught a bug: the voxels of a gzip file were taken without reading the gzip trailer, so a
  // file cut inside its trailer, or whose CRC-32 does not match its voxels, was accepted.
  const std::string hdr = "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: gzip\n\n";
  const std::string gz = iod::gzip_compress(std::string("\x01\x02\x03\x04\x05\x06\x07\x08", 8));
  CHECK(bad(hdr + gz).labels == std::vector<std::int32_t>{1, 2, 3, 4, 5, 6, 7, 8});
  IO_CHECK_INVALID(bad(hdr + gz.substr(0, gz.size() - 3)), "bad.nrrd: truncated gzip data");
  std::string flipped = gz;
  flipped[flipped.size() - 6] = static_cast<char>(flipped[flipped.size() - 6] ^ 0x10);
  IO_CHECK_INVALID(bad(hdr + flipped), "bad.nrrd: corrupt gzip data");
}

TEST_CASE("nrrd: random and truncated input only ever throws InvalidInput") {
  for (bool gz : {false, true}) {
    NrrdWriteOptions o;
    o.type = VoxelType::int16;
    o.gzip = gz;
    write_nrrd(temp_path("fuzz_src.nrrd"), sample(-5, 5), o);
    io_test::fuzz_bytes(iod::read_file(temp_path("fuzz_src.nrrd")), [](std::string_view d) {
      parse_nrrd(d, "fuzz.nrrd", "");
    }, gz ? 3 : 4, 100);
  }
}
