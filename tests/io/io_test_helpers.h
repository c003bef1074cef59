// SPDX-License-Identifier: MIT
#pragma once
// Helpers shared by the tests/io test files: scratch paths, small meshes, error checks, fuzzing.
#include <doctest/doctest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <random>
#include <string>

#include "tessera/common/error.h"
#include "tessera/common/mesh_data.h"
#include "tessera/io/io_util.h"

namespace io_test {

/// A fresh scratch directory for this test process; `name` inside it.
/// The directory is removed when the test process exits.
inline std::string temp_path(const std::string& name) {
  struct Dir {
    std::filesystem::path path;
    Dir() : path(std::filesystem::temp_directory_path() / ("tessera_io_test_" + std::to_string(::getpid()))) {
      std::filesystem::create_directories(path);
    }
    ~Dir() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  };
  static const Dir dir;
  return (dir.path / name).string();
}

/// Path of a committed fixture in tests/io/data.
inline std::string fixture(const std::string& name) { return std::string(TESSERA_SOURCE_DIR) + "/tests/io/data/" + name; }

/// Runs `f`; checks that it throws tessera::InvalidInput whose one-line message contains `part`.
#define IO_CHECK_INVALID(expr, part)                                                        \
  do {                                                                                      \
    bool thrown_ = false;                                                                   \
    try {                                                                                   \
      (void)(expr);                                                                         \
    } catch (const tessera::InvalidInput& e_) {                                             \
      thrown_ = true;                                                                       \
      std::string m_ = e_.what();                                                           \
      INFO("message: " << m_);                                                              \
      CHECK(m_.find(part) != std::string::npos);                                            \
      CHECK(m_.find('\n') == std::string::npos);                                            \
    }                                                                                       \
    CHECK_MESSAGE(thrown_, "expected InvalidInput containing: " << (part));                \
  } while (0)

/// A closed, consistently oriented surface: the unit cube as 12 triangles, patch = face + 1,
/// with non-trivial coordinates (shortest decimal forms must round trip).
inline tessera::TriangleSurface cube_surface(bool patches = true) {
  tessera::TriangleSurface s;
  const double a = 0.1, b = 1.0 / 3.0;  // 1/3 has no short decimal form
  for (int i = 0; i < 8; ++i) s.vertices.push_back({i & 1 ? b : -a, i & 2 ? b : -a, i & 4 ? b * 7 : -a * 1e-7});
  const int q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (int f = 0; f < 6; ++f) {
    s.triangles.push_back({tessera::Index(q[f][0]), tessera::Index(q[f][1]), tessera::Index(q[f][2])});
    s.triangles.push_back({tessera::Index(q[f][0]), tessera::Index(q[f][2]), tessera::Index(q[f][3])});
    if (patches) s.patches.push_back(f + 1), s.patches.push_back(f + 1);
  }
  return s;
}

/// A small labeled tet mesh: a cube split into 6 tets (Kuhn), labels 1 (x<y) and 2 (x>=y),
/// boundary triangles with patch 7, and interface triangles with patch 8.
inline tessera::TetMesh kuhn_cube() {
  tessera::TetMesh m;
  for (int i = 0; i < 8; ++i) m.vertices.push_back({i & 1 ? 1.25 : -0.5, i & 2 ? 1.0 / 7.0 : 0.0, i & 4 ? 3.0 : 1e-300});
  // Kuhn triangulation along the diagonal 0-7: one tet per permutation of the axes.
  const int perm[6][3] = {{1, 2, 4}, {1, 4, 2}, {2, 1, 4}, {2, 4, 1}, {4, 1, 2}, {4, 2, 1}};
  for (const auto& p : perm) {
    int v1 = p[0], v2 = p[0] | p[1], v3 = 7;
    m.tets.push_back({0, tessera::Index(v1), tessera::Index(v2), tessera::Index(v3)});
    m.tet_labels.push_back(p[0] == 1 ? 2 : 1);
  }
  m.triangles = {{0, 1, 3}, {0, 3, 2}, {4, 6, 7}, {4, 7, 5}, {0, 3, 7}};
  m.triangle_patches = {7, 7, 7, 7, 8};
  return m;
}

/// Feeds `good` (a valid file's bytes), its truncations, and random mutations and random bytes
/// to `parse`; only tessera::InvalidInput may come out (never a crash or another exception).
/// The environment variable TESSERA_IO_FUZZ_SCALE=N multiplies the number of mutations (longer
/// local fuzzing runs; the default keeps sanitizer CI fast).
inline void fuzz_bytes(const std::string& good, const std::function<void(std::string_view)>& parse,
                       unsigned seed = 1, int mutations = 200) {
  if (const char* s = std::getenv("TESSERA_IO_FUZZ_SCALE")) mutations *= std::max(1, std::atoi(s));
  std::mt19937 rng(seed);
  auto run = [&](const std::string& data) {
    try {
      parse(data);
    } catch (const tessera::InvalidInput&) {
    } catch (const std::exception& e) {
      FAIL_CHECK("unexpected exception type: " << e.what());
    }
  };
  const std::size_t step = std::max<std::size_t>(1, good.size() / 97);
  for (std::size_t n = 0; n < good.size(); n += step) run(good.substr(0, n));
  for (int k = 0; k < mutations; ++k) {
    std::string d = good;
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits && !d.empty(); ++e) {
      std::size_t at = rng() % d.size();
      switch (rng() % 4) {
        case 0: d[at] = static_cast<char>(rng()); break;
        case 1: d.erase(at, 1 + rng() % 8); break;
        case 2: d.insert(at, 1, "0123456789-.e \n#/"[rng() % 17]); break;
        default: d[at] = "0123456789"[rng() % 10]; break;
      }
    }
    run(d);
  }
  for (int k = 0; k < 20; ++k) {
    std::string d(static_cast<std::size_t>(rng() % 600), '\0');
    for (char& c : d) c = static_cast<char>(rng());
    run(d);
  }
}

}  // namespace io_test
