# SPDX-License-Identifier: MIT
# tests/ mirrors the source tree: tests/<layer>/test_<unit>.cpp, one executable per file, named
# <layer>_<unit>, registered with CTest and labelled by layer ("unit" for everything that the
# sanitizer stage runs; "reference" for the CGAL differential tests; "cli" for tool smoke tests).
find_package(doctest REQUIRED)

function(tessera_add_layer_tests layer libs labels)
  file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/test_*.cpp)
  foreach(src ${tests})
    get_filename_component(stem ${src} NAME_WE)
    string(REGEX REPLACE "^test_" "" unit ${stem})
    tessera_add_test(${layer}_${unit} SOURCES ${src} LIBS ${libs} LABELS ${labels})
  endforeach()
endfunction()

tessera_add_layer_tests(kernel "tessera_kernel" "unit;kernel")
tessera_add_layer_tests(delaunay "tessera_delaunay;tessera_io" "unit;delaunay")
tessera_add_layer_tests(oracles "tessera_oracles;tessera_io" "unit;oracles")
tessera_add_layer_tests(refine "tessera_refine;tessera_io" "unit;refine")
tessera_add_layer_tests(optimize "tessera_optimize;tessera_io" "unit;optimize")
# The batch conflict searches of Triangulation3 and Triangulation4 run AVX2 copies when the CPU
# has it; the SSE2 copies (the fallback) run the same tests with TESSERA_DISABLE_AVX2 set.
foreach(t delaunay_triangulation3 delaunay_triangulation3_regular delaunay_triangulation4
          delaunay_triangulation4_lanes)
  add_test(NAME ${t}_sse2 COMMAND ${t})
  set_tests_properties(${t}_sse2 PROPERTIES ENVIRONMENT TESSERA_DISABLE_AVX2=1
                       LABELS "unit;delaunay" TIMEOUT 600)
endforeach()
# Triangulation4's determinants also have an AVX-512 copy, picked before the AVX2 one: the AVX2
# copy runs the same tests with TESSERA_DISABLE_AVX512 set.
foreach(t delaunay_triangulation4 delaunay_triangulation4_lanes)
  add_test(NAME ${t}_avx2 COMMAND ${t})
  set_tests_properties(${t}_avx2 PROPERTIES ENVIRONMENT TESSERA_DISABLE_AVX512=1
                       LABELS "unit;delaunay" TIMEOUT 600)
endforeach()
tessera_add_layer_tests(io "tessera_io;tessera_oracles" "unit;io")

# Differential tests against CGAL (the reference, never linked into the library).
if(TESSERA_WITH_CGAL AND CGAL_FOUND)
  file(GLOB ref_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/reference/test_*.cpp)
  foreach(src ${ref_tests})
    get_filename_component(stem ${src} NAME_WE)
    string(REGEX REPLACE "^test_" "" unit ${stem})
    tessera_add_test(reference_${unit} SOURCES ${src} LIBS tessera CGAL::CGAL CGAL::Eigen3_support LABELS "reference" TIMEOUT 1200)
  endforeach()
endif()

# CLI smoke tests (tools/): scripts that run the binaries and check exit codes and JSON.
if(TESSERA_BUILD_TOOLS)
  add_subdirectory(tools)
endif()

# The outside-consumer test: install tessera into a scratch prefix, then configure, build and
# run a tiny project that does find_package(tessera) and links tessera::tessera.
add_test(NAME consumer_install
  COMMAND ${CMAKE_COMMAND} --install ${CMAKE_BINARY_DIR} --prefix ${CMAKE_BINARY_DIR}/consumer-prefix)
add_test(NAME consumer_build
  COMMAND ${CMAKE_COMMAND} -E env --unset=MAKEFLAGS
          ${CMAKE_CTEST_COMMAND} --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/consumer
          ${CMAKE_BINARY_DIR}/consumer-build --build-generator ${CMAKE_GENERATOR}
          --build-options -DCMAKE_PREFIX_PATH=${CMAKE_BINARY_DIR}/consumer-prefix -DCMAKE_BUILD_TYPE=Release
          --test-command ${CMAKE_BINARY_DIR}/consumer-build/consumer)
set_tests_properties(consumer_install PROPERTIES FIXTURES_SETUP consumer LABELS consumer)
set_tests_properties(consumer_build PROPERTIES FIXTURES_REQUIRED consumer LABELS consumer TIMEOUT 600)
