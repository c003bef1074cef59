// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include "io_test_helpers.h"
#include "tessera/common/resources.h"
#include "tessera/io/image.h"
#include "tessera/io/inr.h"

using namespace tessera;
using namespace tessera::io;
using io_test::fixture;
using io_test::temp_path;
namespace iod = tessera::io::detail;

namespace {
LabelImage sample(std::int32_t lo, std::int32_t hi) {
  LabelImage img;
  img.dims = {4, 5, 3};
  img.spacing = {0.25, 1.0 / 3.0, 7.0};
  img.origin = {1.5, -2.0, 0.1};
  for (std::size_t i = 0; i < 60; ++i) img.labels.push_back(lo + static_cast<std::int32_t>(i * 104729 % static_cast<std::size_t>(hi - lo + 1)));
  img.labels[3] = lo, img.labels[44] = hi;
  return img;
}
}  // namespace

TEST_CASE("inr: round trips for every voxel type, both CPUs, plain and gzip") {
  for (VoxelType t : {VoxelType::int8, VoxelType::uint8, VoxelType::int16, VoxelType::uint16, VoxelType::int32,
                      VoxelType::uint32, VoxelType::int64, VoxelType::uint64})
    for (int variant = 0; variant < 4; ++variant) {
      InrWriteOptions o;
      o.type = t;
      o.gzip = variant & 1;
      o.big_endian = variant & 2;
      const bool is_signed = t == VoxelType::int8 || t == VoxelType::int16 || t == VoxelType::int32 || t == VoxelType::int64;
      const std::int32_t hi = t == VoxelType::int8 ? 127 : t == VoxelType::uint8 ? 255 : 30000;
      LabelImage img = sample(is_signed ? -hi - 1 : 0, hi);
      const std::string path = temp_path(o.gzip ? "img.inr.gz" : "img.inr");
      INFO("type " << voxel_type_name(t) << " variant " << variant);
      write_inr(path, img, o);
      const std::string bytes = iod::read_file(path);
      if (!o.gzip) CHECK((bytes.size() - 60 * voxel_size(t)) % 256 == 0);
      LabelImage r = read_inr(path);
      CHECK(r.dims == img.dims);
      CHECK(r.spacing == img.spacing);
      CHECK(r.origin == img.origin);
      CHECK(r.labels == img.labels);
    }
}

TEST_CASE("inr: fixtures written by another writer") {
  LabelImage a = read_inr(fixture("u8.inr"));
  CHECK(a.dims == std::array<std::size_t, 3>{3, 2, 2});
  CHECK(a.spacing == std::array<double, 3>{0.5, 1, 2});
  CHECK(a.origin == std::array<double, 3>{1, 2, 3});
  for (int i = 0; i < 12; ++i) CHECK(a.labels[static_cast<std::size_t>(i)] == i);
  LabelImage b = read_inr(fixture("s16_sun.inr.gz"));
  for (int i = 0; i < 12; ++i) CHECK(b.labels[static_cast<std::size_t>(i)] == i - 5);
}

TEST_CASE("inr: read_image / write_image dispatch by extension") {
  LabelImage img = sample(0, 3);
  for (const char* name : {"d.nrrd", "d.inr", "d.INR.GZ"}) {
    write_image(temp_path(name), img);
    LabelImage r = read_image(temp_path(name));
    CHECK(r.labels == img.labels);
    CHECK(r.spacing == img.spacing);
  }
  IO_CHECK_INVALID(read_image(temp_path("d.png")), "unknown image file extension '.png'");
}

TEST_CASE("inr: errors") {
  IO_CHECK_INVALID(read_inr(fixture("float.inr")), "unsupported voxel type 'float'");
  IO_CHECK_INVALID(read_inr(fixture("short.inr")), "header/data size mismatch");
  IO_CHECK_INVALID(read_inr(temp_path("missing.inr")), "cannot open file");
  auto bad = [](const std::string& text) {
    iod::write_file(temp_path("bad.inr"), text);
    return read_inr(temp_path("bad.inr"));
  };
  IO_CHECK_INVALID(bad(""), "empty file");
  IO_CHECK_INVALID(bad("#INRIMAGE-5#{\n"), "bad magic");
  IO_CHECK_INVALID(bad("#INRIMAGE-4#{\nXDIM=2\n"), "no end mark");
  std::string h = "#INRIMAGE-4#{\nXDIM=2\nYDIM=1\nZDIM=1\nVDIM=3\nTYPE=unsigned fixed\nPIXSIZE=8 bits\n";
  h.append(252 - h.size(), '\n');
  IO_CHECK_INVALID(bad(h + "##}\n123456"), "unsupported VDIM");
  std::string g = "#INRIMAGE-4#{\nXDIM=2\nYDIM=1\nZDIM=1\nTYPE=unsigned fixed\nPIXSIZE=12 bits\n";
  g.append(252 - g.size(), '\n');
  IO_CHECK_INVALID(bad(g + "##}\n123456"), "PIXSIZE 12 bits");
  std::string z = "#INRIMAGE-4#{\nXDIM=0\nYDIM=1\nZDIM=1\nTYPE=unsigned fixed\nPIXSIZE=8 bits\n";
  z.append(252 - z.size(), '\n');
  IO_CHECK_INVALID(bad(z + "##}\n"), "xdim must be > 0");
  IO_CHECK_INVALID(bad(std::string("\x1f\x8b\x08\x00garbage", 11)), "gzip");
}

TEST_CASE("inr: gzip data beyond the voxels is not kept in memory (was a memory bomb)") {
  // Caught bug: a .inr.gz was inflated whole before its header was read: 4 MB of gzip (a 16^3
  // image and 4 GiB of trailing zeros) took 8 GiB. Here: the image, then 512 MiB of zeros in
  // 32 further gzip members (built from one 16 MiB buffer).
  write_inr(temp_path("small.inr"), sample(0, 9), InrWriteOptions{});
  std::string gz = iod::gzip_compress(iod::read_file(temp_path("small.inr")));
  const std::string zeros = iod::gzip_compress(std::string(std::size_t(16) << 20, '\0'));
  for (int i = 0; i < 32; ++i) gz += zeros;
  const std::uint64_t before = tessera::peak_rss_bytes();
  const LabelImage img = parse_inr(gz, "bomb.inr.gz");
  CHECK(img.labels == sample(0, 9).labels);
  CHECK(tessera::peak_rss_bytes() < before + (std::uint64_t(128) << 20));
  // The voxels' gzip member is still checked to its trailer.
  std::string cut = iod::gzip_compress(iod::read_file(temp_path("small.inr")));
  IO_CHECK_INVALID(parse_inr(cut.substr(0, cut.size() - 2), "cut.inr.gz"), "cut.inr.gz: truncated gzip data");
}

TEST_CASE("inr: random and truncated input only ever throws InvalidInput") {
  for (bool gz : {false, true}) {
    InrWriteOptions o;
    o.type = VoxelType::uint16;
    o.gzip = gz;
    write_inr(temp_path("fuzz_src.inr"), sample(0, 9), o);
    io_test::fuzz_bytes(iod::read_file(temp_path("fuzz_src.inr")), [](std::string_view d) {
      parse_inr(d, "fuzz.inr");
    }, gz ? 5 : 6, 100);
  }
}
