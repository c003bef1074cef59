// SPDX-License-Identifier: MIT
// Independent-reader check: files written by tessera are read back by meshio (Debian's
// python3-meshio) through tests/io/check_meshio.py. Without meshio the test fails, unless the
// environment sets TESSERA_NO_MESHIO=1 (then it is skipped with a message).
#include <doctest/doctest.h>

#include <cstdlib>
#include <filesystem>

#include "io_test_helpers.h"
#include "tessera/io/gmsh.h"
#include "tessera/io/medit.h"
#include "tessera/io/vtu.h"

using namespace tessera;
using namespace tessera::io;
using io_test::temp_path;
namespace iod = tessera::io::detail;

namespace {

std::string python() {
  // Debian's interpreter is the one python3-meshio installs into; a pyenv or venv python3
  // earlier on PATH would not see it.
  return std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
}

bool skip_meshio() {
  const char* v = std::getenv("TESSERA_NO_MESHIO");
  return v && std::string(v) == "1";
}

template <std::size_t N>
void put_cells(std::string& j, const char* key, const std::vector<std::array<Index, N>>& cells,
               const std::vector<int>& labels) {
  j += "\"", j += key, j += "\": [";
  for (std::size_t i = 0; i < cells.size(); ++i) {
    j += i ? ",[" : "[";
    for (std::size_t k = 0; k < N; ++k) j += k ? "," : "", iod::append_int(j, cells[i][k]);
    j += "]";
  }
  j += "], \"", j += key, j += "_labels\": [";
  for (std::size_t i = 0; i < labels.size(); ++i) j += i ? "," : "", iod::append_int(j, labels[i]);
  j += "]";
}

std::string expected_json(const TetMesh& m, bool tets, bool tris) {
  std::string j = "{\"points\": [";
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    j += i ? ",[" : "[";
    for (int c = 0; c < 3; ++c) j += c ? "," : "", iod::append_double(j, m.vertices[i][c]);
    j += "]";
  }
  j += "], ";
  static const std::vector<std::array<Index, 4>> no_tets;
  static const std::vector<std::array<Index, 3>> no_tris;
  static const std::vector<int> none;
  put_cells(j, "tetra", tets ? m.tets : no_tets, tets ? m.tet_labels : none);
  j += ", ";
  put_cells(j, "triangle", tris ? m.triangles : no_tris, tris ? m.triangle_patches : none);
  j += "}\n";
  return j;
}

void check_with_meshio(const std::string& file, const TetMesh& m, bool tets, bool tris) {
  const std::string json = file + ".expected.json";
  iod::write_file(json, expected_json(m, tets, tris));
  const std::string script = std::string(TESSERA_SOURCE_DIR) + "/tests/io/check_meshio.py";
  const std::string cmd = python() + " '" + script + "' '" + file + "' '" + json + "' > '" + file + ".log' 2>&1";
  const int rc = std::system(cmd.c_str());
  std::string log;
  try {
    log = iod::read_file(file + ".log");
  } catch (const InvalidInput&) {
  }
  INFO("command: " << cmd);
  INFO("output: " << log);
  if (rc != 0 && log.find("python3-meshio is not installed") != std::string::npos)
    FAIL("python3-meshio is not installed (apt-get install python3-meshio), or set TESSERA_NO_MESHIO=1 to skip");
  CHECK(rc == 0);
  MESSAGE(log);
}

TetMesh sample() {
  // Labels 1 and 2 on the tets, patches 7 and 8 on the triangles; plus one tet of label 3 so
  // that the three formats carry three groups.
  TetMesh m = io_test::kuhn_cube();
  m.tet_labels[5] = 3;
  return m;
}

}  // namespace

TEST_CASE("meshio: reads tessera's .mesh, .vtu and .msh 4.1 with the same counts and labels") {
  if (skip_meshio()) {
    MESSAGE("TESSERA_NO_MESHIO=1: the meshio cross-check is skipped");
    return;
  }
  const TetMesh m = sample();
  write_medit(temp_path("meshio.mesh"), m);
  check_with_meshio(temp_path("meshio.mesh"), m, true, true);
  write_vtu(temp_path("meshio.vtu"), m, VtuCells::both);
  check_with_meshio(temp_path("meshio.vtu"), m, true, true);
  write_vtu(temp_path("meshio_tets.vtu"), m);
  check_with_meshio(temp_path("meshio_tets.vtu"), m, true, false);
  write_gmsh(temp_path("meshio.msh"), m);
  check_with_meshio(temp_path("meshio.msh"), m, true, true);
}

TEST_CASE("meshio: the check itself fails on a wrong expectation") {
  if (skip_meshio()) return;
  TetMesh m = sample();
  write_medit(temp_path("wrong.mesh"), m);
  TetMesh wrong = m;
  wrong.tet_labels[0] += 10;
  const std::string json = temp_path("wrong.mesh") + ".expected.json";
  iod::write_file(json, expected_json(wrong, true, true));
  const std::string cmd = python() + " '" + std::string(TESSERA_SOURCE_DIR) + "/tests/io/check_meshio.py' '" +
                          temp_path("wrong.mesh") + "' '" + json + "' > /dev/null 2>&1";
  CHECK(std::system(cmd.c_str()) != 0);
}
