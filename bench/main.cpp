// SPDX-License-Identifier: MIT
// tessera-bench: dispatches to one benchmark per subcommand. Each benchmark runs our code and
// CGAL's on the same input in this process, prints a table and writes JSON with ratios.
#include <cstdio>
#include <cstring>
#include <string>

// Each benchmark lives in bench_<name>.cpp. Declared weak so that a benchmark whose file is not
// part of this build reports "not built" instead of breaking the link.
int bench_predicates(int argc, char** argv) __attribute__((weak));
int bench_delaunay3(int argc, char** argv) __attribute__((weak));
int bench_remove3(int argc, char** argv) __attribute__((weak));
int bench_delaunay4(int argc, char** argv) __attribute__((weak));
int bench_mesh(int argc, char** argv) __attribute__((weak));

namespace {
struct Entry {
  const char* name;
  int (*fn)(int, char**);
  const char* what;
};

void usage(const Entry* entries, int n) {
  std::fprintf(stderr, "usage: tessera-bench <benchmark> [options]   (--help after a benchmark for its options)\n");
  for (int i = 0; i < n; ++i)
    std::fprintf(stderr, "  %-12s %s%s\n", entries[i].name, entries[i].what, entries[i].fn ? "" : " (not built)");
}
}  // namespace

int main(int argc, char** argv) {
  const Entry entries[] = {
      {"predicates", bench_predicates, "ns/call of the exact predicates vs naive double and CGAL"},
      {"delaunay3", bench_delaunay3, "3D Delaunay/regular triangulation vs CGAL Triangulation_3"},
      {"remove3", bench_remove3, "removal of vertices from a 3D Delaunay triangulation vs CGAL"},
      {"delaunay4", bench_delaunay4, "4D Delaunay/regular triangulation vs CGAL dD triangulation"},
      {"mesh", bench_mesh, "surface and volume meshing vs CGAL Mesh_3 / make_surface_mesh"},
  };
  const int n = int(sizeof entries / sizeof entries[0]);
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
    usage(entries, n);
    return argc < 2 ? 2 : 0;
  }
  for (const Entry& e : entries) {
    if (std::string(argv[1]) != e.name) continue;
    if (!e.fn) {
      std::fprintf(stderr, "tessera-bench: benchmark '%s' is not built in this version\n", e.name);
      return 2;
    }
    try {
      return e.fn(argc - 1, argv + 1);
    } catch (const std::exception& ex) {
      std::fprintf(stderr, "tessera-bench %s: %s\n", e.name, ex.what());
      return 1;
    }
  }
  std::fprintf(stderr, "tessera-bench: unknown benchmark '%s'\n", argv[1]);
  usage(entries, n);
  return 2;
}
