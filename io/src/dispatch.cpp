// SPDX-License-Identifier: MIT
// Extension dispatch of surface.h, tet_mesh.h and image.h.
#include <algorithm>

#include "tessera/common/error.h"
#include "tessera/io/gmsh.h"
#include "tessera/io/image.h"
#include "tessera/io/inr.h"
#include "tessera/io/io_util.h"
#include "tessera/io/medit.h"
#include "tessera/io/nrrd.h"
#include "tessera/io/obj.h"
#include "tessera/io/off.h"
#include "tessera/io/ply.h"
#include "tessera/io/stl.h"
#include "tessera/io/surface.h"
#include "tessera/io/tet_mesh.h"
#include "tessera/io/vtu.h"

namespace tessera::io {

namespace {
TriangleSurface triangles_of(const TetMesh& m, const std::string& path) {
  if (m.triangles.empty()) detail::fail(path, "no triangles in this mesh file");
  TriangleSurface s{m.vertices, m.triangles, m.triangle_patches};
  return s;
}
TetMesh as_tet_mesh(const TriangleSurface& s) {
  TetMesh m;
  m.vertices = s.vertices;
  m.triangles = s.triangles;
  m.triangle_patches = s.patches.empty() ? std::vector<int>(s.triangles.size(), 0) : s.patches;
  return m;
}
}  // namespace

bool is_surface_file(const std::string& path) {
  const std::string e = detail::lower_extension(path);
  return e == ".off" || e == ".obj" || e == ".stl" || e == ".ply";
}

TriangleSurface read_surface(const std::string& path) {
  const std::string e = detail::lower_extension(path);
  if (e == ".off") return read_off(path);
  if (e == ".obj") return read_obj(path);
  if (e == ".stl") return read_stl(path);
  if (e == ".ply") return read_ply(path);
  if (e == ".vtu") return triangles_of(read_vtu(path), path);
  if (e == ".mesh") return triangles_of(read_medit(path), path);
  if (e == ".msh") return triangles_of(read_gmsh(path), path);
  detail::fail(path, "unknown surface file extension '" + e + "' (expected .off .obj .stl .ply)");
}

void write_surface(const std::string& path, const TriangleSurface& s, const SurfaceWriteOptions& o) {
  const std::string e = detail::lower_extension(path);
  if (e == ".off") return write_off(path, s);
  if (e == ".obj") return write_obj(path, s);
  if (e == ".stl") return write_stl(path, s, o.stl_binary);
  if (e == ".ply") return write_ply(path, s, o.ply);
  if (e == ".vtu") return write_vtu(path, s);
  if (e == ".mesh") return write_medit(path, as_tet_mesh(s));
  if (e == ".msh") return write_gmsh(path, as_tet_mesh(s));
  detail::fail(path, "unknown surface file extension '" + e + "' (expected .off .obj .stl .ply .vtu .mesh .msh)");
}

bool is_tet_mesh_file(const std::string& path) {
  const std::string e = detail::lower_extension(path);
  return e == ".mesh" || e == ".vtu" || e == ".msh";
}

TetMesh read_tet_mesh(const std::string& path) {
  const std::string e = detail::lower_extension(path);
  if (e == ".mesh") return read_medit(path);
  if (e == ".vtu") return read_vtu(path);
  if (e == ".msh") return read_gmsh(path);
  detail::fail(path, "unknown volume mesh file extension '" + e + "' (expected .mesh .vtu .msh)");
}

void write_tet_mesh(const std::string& path, const TetMesh& m) {
  const std::string e = detail::lower_extension(path);
  if (e == ".mesh") return write_medit(path, m);
  if (e == ".vtu") return write_vtu(path, m);
  if (e == ".msh") return write_gmsh(path, m);
  detail::fail(path, "unknown volume mesh file extension '" + e + "' (expected .mesh .vtu .msh)");
}

LabelImage read_image(const std::string& path) {
  const std::string e = detail::lower_extension(path);
  if (e == ".nrrd" || e == ".nhdr") return read_nrrd(path);
  if (e == ".inr" || e == ".inr.gz") return read_inr(path);
  detail::fail(path, "unknown image file extension '" + e + "' (expected .nrrd .nhdr .inr .inr.gz)");
}

void write_image(const std::string& path, const LabelImage& img) {
  const std::string e = detail::lower_extension(path);
  if (e == ".nrrd") {
    NrrdWriteOptions o;
    o.gzip = true;
    return write_nrrd(path, img, o);
  }
  if (e == ".inr" || e == ".inr.gz") {
    InrWriteOptions o;
    const bool small = std::all_of(img.labels.begin(), img.labels.end(), [](std::int32_t v) { return v >= 0 && v <= 255; });
    o.type = small ? VoxelType::uint8 : VoxelType::int32;
    o.gzip = e == ".inr.gz";
    return write_inr(path, img, o);
  }
  detail::fail(path, "unknown image file extension '" + e + "' (expected .nrrd .inr .inr.gz)");
}

}  // namespace tessera::io
